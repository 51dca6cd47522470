"""interp1 and k_interp1 give numpy's bits (the schedules and profiles, the area-Mach inversion and the
forward kinematics use them in every step)."""

import math

import numpy as np

from tvsim.models.interp import interp1, k_interp1


def test_interp1_equals_numpy_bit_for_bit() -> None:
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(400):
        xs = np.unique(rng.normal(0.0, 10.0, int(rng.integers(1, 8))))
        ys = rng.normal(0.0, 100.0, xs.size) * 10.0 ** int(rng.integers(-5, 5))
        for x in [*rng.normal(0.0, 15.0, 12), *xs, xs[0] - 1.0, xs[-1] + 1.0]:
            want = float(np.interp(x, xs, ys))
            got = interp1(float(x), tuple(xs.tolist()), tuple(ys.tolist()))
            assert got == want, (x, xs, ys, got, want)
            assert k_interp1(float(x), xs, ys) == want, (x, xs, ys, want)
            checked += 1
    assert checked > 5000


def test_interp1_ends_and_nan() -> None:
    xs, ys = (0.0, 1.0, 3.0), (10.0, 20.0, -5.0)
    assert interp1(-1.0, xs, ys) == 10.0 and interp1(9.0, xs, ys) == -5.0
    assert interp1(1.0, xs, ys) == 20.0 and interp1(2.0, xs, ys) == 7.5
    assert math.isnan(interp1(math.nan, xs, ys))
    a, b = np.array(xs), np.array(ys)
    assert k_interp1(-1.0, a, b) == 10.0 and k_interp1(9.0, a, b) == -5.0
    assert k_interp1(1.0, a, b) == 20.0 and k_interp1(2.0, a, b) == 7.5
    assert math.isnan(k_interp1(math.nan, a, b))
    assert k_interp1(0.5, np.array([0.0]), np.array([4.0])) == 4.0  # one point: held
