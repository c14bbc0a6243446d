# Run in /work/venv-gsopt: gsopt's own MILP classes (milp_core, milp_objectives, milp_constraints of
# sisl/ground-station-optimizer @ 2c7184c) on the exported contacts, HiGHS through Pyomo.
import json, sys, time
from itertools import groupby
from types import SimpleNamespace as NS
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent))
import pyomo.kernel as pk
import pyomo.environ as pe
from gsopt.milp_core import ProviderNode, StationNode, ContactNode
from gsopt.milp_objectives import MaxDataDownlinkObjective
from gsopt.milp_constraints import (MaxOperationalCostConstraint, SatelliteContactExclusionConstraint,
                                    StationContactExclusionConstraint)
from gsopt.models import OptimizationWindow

d = json.load(open(sys.argv[1]))
budget = float(sys.argv[2])
H = d["horizon_s"]
month = 365.25 * 86400 / 12        # gsopt's month: MaxOperationalCostConstraint scales contact costs to 1/12 year
win = OptimizationWindow(0.0, month, 0.0, H)
providers = {p: NS(id=p, name=p, integration_cost=0.0) for p in {s["provider"] for s in d["stations"]}}
stations = {s["name"]: NS(id=s["name"], name=s["name"], provider=s["provider"], monthly_cost=s["monthly_usd"], setup_cost=0.0,
                          per_satellite_license_cost=0.0, antennas=1, datarate=s["rate_bps"]) for s in d["stations"]}
sats = {c["satellite"]: NS(id=c["satellite"], name=c["satellite"], satcat_id=c["satellite"]) for c in d["contacts"]}
m = pk.block()
m.pn = pk.block_dict({k: ProviderNode(obj=v) for k, v in providers.items()})
m.sn = pk.block_dict({k: StationNode(obj=v, provider=providers[v.provider]) for k, v in stations.items()})
cn = {}
for i, c in enumerate(d["contacts"]):
    st = stations[c["station"]]
    dur = c["t_end"] - c["t_start"]
    model = NS(id=str(i), t_start=c["t_start"], t_end=c["t_end"], t_duration=dur, datarate=st.datarate,
               data_volume=st.datarate * dur, cost_per_minute=0.0, cost_per_pass=0.0)
    cn[str(i)] = ContactNode(obj=model, station=st, provider=providers[st.provider], satellite=sats[c["satellite"]])
m.cn = pk.block_dict(cn)
# the node links of gsopt's MilpOptimizer._generate_variable_constraints (station <-> contact, provider <-> station)
m.links = pk.constraint_list()
for gs, group in groupby(sorted(cn.values(), key=lambda x: x.station.id), key=lambda x: x.station.id):
    group = list(group)
    m.links.append(pk.constraint(sum(c.var for c in group) <= len(group) * m.sn[gs].var))
    m.links.append(pk.constraint(sum(c.var for c in group) >= m.sn[gs].var))
for p, group in groupby(sorted(m.sn.values(), key=lambda x: x.provider.id), key=lambda x: x.provider.id):
    group = list(group)
    m.links.append(pk.constraint(sum(s.var for s in group) <= len(group) * m.pn[p].var))
stations_without = [k for k in stations if not any(c.station.id == k for c in cn.values())]
for k in stations_without:     # a station with no contact: gsopt gives it no contact rows; it is not bought
    m.links.append(pk.constraint(m.sn[k].var == 0))
inputs = dict(provider_nodes=dict(m.pn.items()), station_nodes=dict(m.sn.items()), contact_nodes=cn, opt_window=win,
              station_satellite_nodes={})
m.obj_block = MaxDataDownlinkObjective()
m.obj_block._generate_objective(**inputs)
m.cons = pk.block_list()
for c in (MaxOperationalCostConstraint(value=budget), SatelliteContactExclusionConstraint(), StationContactExclusionConstraint()):
    c._generate_constraints(**inputs)
    m.cons.append(c)
t = time.perf_counter()
# pyomo.kernel models are not taken by Pyomo's HiGHS interfaces (appsi): Pyomo writes the MILP
# (CPLEX LP, symbolic names) and HiGHS (highspy) solves that file
smap = m.write(str(__import__("pathlib").Path(sys.argv[1]).with_name("gsopt.lp")), symbolic_solver_labels=True)
import highspy
h = highspy.Highs()
h.setOptionValue("output_flag", False)
h.readModel(str(__import__("pathlib").Path(sys.argv[1]).with_name("gsopt.lp")))
h.run()
values = dict(zip(h.getLp().col_names_, h.getSolution().col_value))
val = lambda v: values.get(smap.getSymbol(v), 0.0)
chosen = sorted(k for k, s in m.sn.items() if val(s.var) > 0.5)
data = sum(c.model.data_volume for c in cn.values() if val(c.var) > 0.5)
print(json.dumps({"termination": h.modelStatusToString(h.getModelStatus()), "chosen": chosen,
                  "monthly_usd": sum(stations[k].monthly_cost for k in chosen), "downlinked_bits": round(data),
                  "objective_bits": round(h.getInfo().objective_function_value * H / month),
                  "contacts_used": sum(1 for c in cn.values() if val(c.var) > 0.5), "seconds": round(time.perf_counter() - t, 3)}))
