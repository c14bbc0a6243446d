"""The pinned instance of the gsopt comparison (docs/network.md): the acceptance test's RAX
satellite (tests/test_network.py) with a battery that never binds, written into DIR."""
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))
import test_network  # noqa: E402  (the instance's files)

out = Path(sys.argv[1])
out.mkdir(parents=True, exist_ok=True)
model = yaml.safe_load((ROOT / "models/rax.yaml").read_text())
model["battery"]["capacity_wh"] = 1.0e5          # energy unconstrained
(out / "rax-unconstrained.yaml").write_text(yaml.safe_dump(model, sort_keys=False))
test_network._write(out)
scen = yaml.safe_load((out / "sat.yaml").read_text())
scen["spacecraft"][0]["model"] = str((out / "rax-unconstrained.yaml").resolve())
(out / "sat.yaml").write_text(yaml.safe_dump(scen, sort_keys=False))
