"""InputError's one line prints plain numbers."""
import numpy as np

from swarmsched.errors import InputError


def test_numpy_values_print_as_plain_numbers():
    line = str(InputError.one("x.yaml", "battery.capacity_wh", np.float64(1e15), "a capacity <= 1e6 Wh"))
    assert "np.float64" not in line and "got 1000000000000000.0;" in line
    line = str(InputError.one("x.yaml", "rates", [np.int64(3), np.float32(0.5)], "rates > 1"))
    assert "got [3, 0.5];" in line
