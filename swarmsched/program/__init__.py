"""swarmsched.program: the scheduling program, solver-neutral.

::

    build_program(problem, method, ...) -> (LinearModel, Index)   one builder per constraint family (families.py)
    LinearModel                           named, shape-checked blocks and rows; HiGHS, cvxpy, MPS / LP (model.py)
    add_pass_loss_budget, guaranteed_utility   the Bertsimas-Sim pass-loss budget (robust.py)

The optimisers (:mod:`swarmsched.solvers`), the ConOps planner and the network design build
on it; it imports nothing above :mod:`swarmsched.judge`.
"""
