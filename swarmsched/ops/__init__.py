"""The daily operations loop: plan from a measured state, keep what is uplinked, compare
the prediction with telemetry, and carry what a plan assumed with it.

* :mod:`~swarmsched.ops.inputs`: the scenario at another start, horizon and element-set file;
* :mod:`~swarmsched.ops.state`: the start state from a telemetry file;
* :mod:`~swarmsched.ops.keep`: the commands of a previous plan kept over a frozen span;
* :mod:`~swarmsched.ops.replay`: a plan's predicted state of charge and buffers against telemetry;
* :mod:`~swarmsched.ops.assumptions`: what a plan assumed (element-set ages, state, frozen span).
"""
