"""The compiled evaluation of the real-fluid tables (library/liquid/table_kernels.py): its building
blocks follow numpy's semantics (searchsorted, clip, NaN), the spline kernel is scipy's spline, the
seam enthalpies are exact inverses of h_from_T, the state kept by `properties` serves the boiling
guard, and each kernel runs with one signature (the point arrays real_fluids passes are always
1-d contiguous writeable float64)."""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.errors import DomainError
from hitecc.library.liquid import real_fluids as rf
from hitecc.library.liquid import table_kernels as tk

pytest.importorskip("CoolProp")


def test_count_and_clip_follow_numpy():
    edges = np.array([0.0, 0.5, 0.5, 1.0, 2.0])
    for v in (-1.0, 0.0, 0.25, 0.5, 0.75, 1.0, 2.0, 3.0, np.nan, np.inf, -np.inf):
        assert tk._count_le(edges, v, 0, len(edges)) == edges.searchsorted(v, side="right")
        assert tk._count_le(edges, v, 1, 4) == edges[1:4].searchsorted(v, side="right")
        clipped = tk._clip01(v)
        np.testing.assert_array_equal(clipped, np.minimum(np.maximum(v, 0.0), 1.0))


def test_cubic_is_the_scipy_spline_extended_linearly():
    from scipy.interpolate import CubicSpline

    knots = np.array([1.0, 1.5, 2.5, 3.0, 4.5])
    spline = rf._Cubic1D(knots, np.sin(knots))
    reference = CubicSpline(knots, np.sin(knots))
    inside = np.linspace(1.0, 4.5, 41)
    y, dy = spline(inside)
    np.testing.assert_allclose(y, reference(inside), rtol=0, atol=1e-14)
    np.testing.assert_allclose(dy, reference(inside, 1), rtol=0, atol=1e-13)
    outside = np.array([0.0, 5.0])
    y, dy = spline(outside)
    ends = np.array([1.0, 4.5])
    np.testing.assert_allclose(y, reference(ends) + reference(ends, 1) * (outside - ends), rtol=0, atol=1e-14)
    np.testing.assert_array_equal(dy, [spline.d0, spline.d1])
    assert np.isnan(spline(np.array([np.nan]))[0]).all()
    assert spline(2.0)[0].shape == () and spline(np.ones((2, 3)))[0].shape == (2, 3)


@pytest.mark.parametrize("name", ["n-dodecane", "hydrogen"])
def test_seam_enthalpy_is_h_from_T_at_saturation(name):
    """h_from_T(p, T_sat(p)) is the saturated-liquid enthalpy of `properties` to the last bit (the
    same cubic in the same order), so a state set to saturated liquid is on the liquid side of the
    seam, not in the two-phase band."""
    model = rf.tabulated(name)
    p = np.geomspace(model.p_min, 0.99 * model.p_critical, 25)
    h_l = model.h_from_T(p, model.saturation_temperature(p))
    state = model._solve(model._x(p), h_l)
    np.testing.assert_array_equal(state[5], h_l)
    assert not state[3].any() and not state[4].any()  # liquid side, not in the two-phase band
    np.testing.assert_allclose(model.properties(p, h_l)["T"], model.saturation_temperature(p), rtol=1e-13)


def test_properties_keep_the_state_for_the_boiling_guard():
    model = rf.tabulated("n-dodecane")
    p = np.array([0.3e6, 1e6, 3e6])
    h = model.h_from_T(p, np.array([350.0, 600.0, 400.0]))
    model.properties(p, h)
    kept = model._last_solve_at(model._x(p), h)
    assert kept is not None  # the kernels' ln p is the same function: equal bits
    fresh = model.__class__._state(*_solve_fresh(model, p, h))
    for a, b in zip(kept, fresh, strict=True):
        np.testing.assert_array_equal(a, b)
    assert model.boiling(p, h).tolist() == [False, False, False]  # 600 K at 1 MPa: 14 K subcooled
    assert model.out_of_range(p, h).tolist() == [False, False, False]


def _solve_fresh(model, p, h):
    x = model._x(p)
    out, cells = np.empty((tk.N_SOLVE, len(p))), np.empty((tk.N_CELLS, len(p)), np.int64)
    assert tk.solve(model._table, x, h, out, cells) == tk.OK
    return out, cells


def test_kernel_status_is_a_domain_error():
    model = rf.tabulated("n-dodecane")
    with pytest.raises(DomainError, match="not monotonic"):
        model._check(tk.NOT_MONOTONIC)
    with pytest.raises(DomainError, match="did not converge"):
        model._check(tk.NOT_CONVERGED)
    model._check(tk.OK)


def test_inputs_of_any_layout_give_the_contiguous_numbers():
    model = rf.tabulated("hydrogen")
    p = np.geomspace(0.2e6, 5e6, 12)
    h = model.h_from_T(p, 25.0)
    reference = model.properties(p, h)
    strided_p, strided_h = np.repeat(p, 2)[::2], np.repeat(h, 2)[::2]  # non-contiguous views
    readonly_p, readonly_h = p.copy(), h.copy()
    readonly_p.flags.writeable = readonly_h.flags.writeable = False
    for args in ((strided_p, strided_h), (readonly_p, readonly_h), (p.tolist(), h.tolist())):
        for key, value in model.properties(*args).items():
            np.testing.assert_array_equal(value, reference[key])
    np.testing.assert_array_equal(model.h_from_T(p, 25.0), model.h_from_T(p, np.full(12, 25.0)))
    np.testing.assert_array_equal(model.h_from_T(p, np.float32(25.0)), model.h_from_T(p, 25.0))


def test_one_signature_per_kernel():
    model = rf.tabulated("n-dodecane")
    p = np.array([1e6, 2e6])
    h = model.h_from_T(p, 300.0)
    q = model.properties(p, h)
    model.saturation_pressure(q["T"]), model.saturation_temperature(p), model.out_of_range(p, h + 1.0)
    model.boiling(p, h + 2.0)
    for kernel in (tk.properties, tk.solve, tk.h_of_T, tk.seam_temperature, tk.seam_enthalpies,
                   tk.ln_pressure, tk.cubic, tk.vapour_pressure):
        assert len(kernel.signatures) == 1, (kernel, kernel.signatures)
