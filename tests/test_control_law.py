"""Shared pieces of the mode controllers: the tick's quadratic form against numpy and the generic sum."""

from __future__ import annotations

from operator import mul

import numpy as np
import pytest

from hybrid.control.law import gain_rows, gain_times, linear_map, quadratic_form


@pytest.mark.parametrize("n", [2, 4, 6])
def test_quadratic_form_is_the_generic_sum_bit_for_bit_and_x_p_x(n):
    rng = np.random.default_rng(n)
    a = rng.normal(size=(n, n))
    p = a @ a.T + n * np.eye(n) + 0.1 * rng.normal(size=(n, n))       # not symmetric, as control.lyap gives it
    form = quadratic_form(p)
    columns = gain_rows(p.T)
    for _ in range(50):
        x = rng.normal(size=n).tolist()
        assert form(x) == sum(map(mul, gain_times(columns, x), x))        # the same roundings
        assert form(x) == pytest.approx(float(np.asarray(x) @ p @ np.asarray(x)), rel=1e-12)
    assert form([0.0] * n) == 0.0


@pytest.mark.parametrize("shape", [(3, 6), (2, 4)])
def test_linear_map_is_gain_times_bit_for_bit(shape):
    rng = np.random.default_rng(shape[1])
    k = rng.normal(size=shape)
    apply = linear_map(k)
    for _ in range(50):
        x = rng.normal(size=shape[1]).tolist()
        assert apply(x) == gain_times(gain_rows(k), x)
        np.testing.assert_allclose(apply(x), k @ np.asarray(x), rtol=1e-12, atol=1e-15)
