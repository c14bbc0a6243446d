"""JSON without float noise: swarmsched.jsonout.strict."""
import json

import numpy as np

from swarmsched.jsonout import dumps, strict


def test_noise_and_negative_zero_are_gone():
    doc = strict({"onboard_end_bits": np.float64(-2.5e-07), "sum": 0.1 + 0.2, "soc": -0.0,
                  "energy_j": [np.float64(1234.5678901234567), -1e-9], "period_s": 5578.223893336176, "mip_gap": 6.04e-16, "n": 3, "ok": True,
                  "bad": float("nan")})
    # a quarter of a millionth of a bit on board is round-off: 0; 0.1 + 0.2 is 0.3 to 15 digits;
    # other figures keep 15 digits (a nanojoule stays)
    assert doc == {"onboard_end_bits": 0.0, "sum": 0.3, "soc": 0.0, "energy_j": [1234.56789012346, -1e-9], "period_s": 5578.22389333618,
                   "mip_gap": 6.04e-16, "n": 3, "ok": True, "bad": None}
    text = dumps({"x_bits": -1e-12, "y": -0.0})
    assert "-0" not in text and json.loads(text)["x_bits"] == 0
