# Run in /work/venv with swarmsched: access windows of the RAX 6 h instance -> contacts.json
import json, sys
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
from swarmsched.network.design import load_network, build_all
d = sys.argv[1]
inp = load_network(f"{d}/sat.yaml", f"{d}/cat.geojson", f"{d}/costs.yaml")
b = build_all(inp)
t0 = b.scenario.start_utc
fees = {c.name: inp.costs.fees[i] for i, c in enumerate(inp.candidates)}
prov = {c.name: c.provider for c in inp.candidates}
rate = {c.name: c.station.fixed_rate_bps["sband"] for c in inp.candidates}
out = {"horizon_s": b.problem.horizon_s, "stations": [{"name": n, "provider": prov[n], "monthly_usd": fees[n]["monthly_usd"], "rate_bps": rate[n]} for n in fees],
       "contacts": [{"station": w.station, "satellite": w.satellite, "t_start": (w.aos_utc - t0).total_seconds(),
                     "t_end": (w.los_utc - t0).total_seconds()} for w in b.geometry.windows if w.station in fees]}
json.dump(out, open(f"{d}/contacts.json", "w"), indent=1)
print(len(out["contacts"]), "contacts")
