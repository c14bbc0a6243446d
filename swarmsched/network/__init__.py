"""Ground-network design: which stations and providers to contract (docs/network.md).

* :mod:`~swarmsched.network.catalogue`: candidate stations (GeoJSON Points, gsopt's lists
  as they are, or a stations CSV);
* :mod:`~swarmsched.network.costs`: the cost file and the period a cost is counted over;
* :mod:`~swarmsched.network.select`: the selection MILP on top of the plan program;
* :mod:`~swarmsched.network.design`: the inputs, the chosen network's scenario, a plan's
  cost, the cost-vs-data front.
"""
from __future__ import annotations

__all__ = ["load_network", "select_network", "NetworkOptions", "pareto_front"]


def __getattr__(name):
    if name in ("load_network", "pareto_front"):
        from swarmsched.network import design
        return getattr(design, name)
    if name in ("select_network", "NetworkOptions"):
        from swarmsched.network import select
        return getattr(select, name)
    raise AttributeError(name)
