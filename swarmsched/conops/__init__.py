"""ConOps: timelines on the real orbit, the timeline-choice planner, differential drag.

    conops(scenario, days=, method=, sequence=)  -> (ConopsProblem, PlanResult)   planner.py
    differential_drag(model, timelines, low, high, beta_deg) -> DragResult       drag.py
    orbit_rows / summary_rows / to_markdown / to_csv / plan_document             table.py
"""
from swarmsched.conops.drag import DragResult, differential_drag
from swarmsched.conops.planner import METHODS, PlanResult, best_single, conops, evaluate
from swarmsched.conops.realorbit import ConopsProblem, conops_problem, fixed_schedule
from swarmsched.conops.table import orbit_rows, plan_document, summary_rows, to_csv, to_markdown

__all__ = ["DragResult", "differential_drag", "METHODS", "PlanResult", "best_single", "conops", "evaluate",
           "ConopsProblem", "conops_problem", "fixed_schedule", "orbit_rows", "plan_document", "summary_rows",
           "to_csv", "to_markdown"]
