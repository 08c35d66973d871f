"""Flight condition helpers (atmosphere input errors, free stream) and the MIL-E-5008B ram recovery."""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.errors import InputError
from hitecc.library.engine.atmosphere import altitude_from_pressure, constant_q_altitude, freestream, us76
from hitecc.library.engine.recovery import BLEND_HALF_WIDTH, ram_recovery
from hitecc.library.gas.thermo import get_gas_model


@pytest.mark.parametrize("z", [-1.0, 86000.1, np.nan, [0.0, 1e5]])
def test_altitude_outside_model(z):
    with pytest.raises(InputError, match="outside"):
        us76(z)


def test_pressure_outside_model():
    with pytest.raises(InputError, match="outside"):
        altitude_from_pressure(101325.0 * 1.01)
    with pytest.raises(InputError, match="outside"):
        altitude_from_pressure(0.1)


@pytest.mark.parametrize("mach", [0.0, -1.0, np.nan])
def test_non_positive_mach(mach):
    with pytest.raises(InputError, match="Mach"):
        constant_q_altitude(47.9e3, mach)
    if not mach == 0.0:
        with pytest.raises(InputError, match="Mach"):
            freestream(get_gas_model("perfect"), 10000.0, mach)


def test_static_freestream():
    fs = freestream(get_gas_model("nasa-frozen"), 0.0, 0.0)
    assert fs.V0 == 0.0 and fs.Pt0 == pytest.approx(101325.0, rel=1e-14) and fs.Tt0 == pytest.approx(288.15, rel=1e-14)


def test_constant_q_below_sea_level_names_the_lowest_mach():
    with pytest.raises(InputError) as info:
        constant_q_altitude(47.9e3, 0.8)  # p = 106.9 kPa > sea level
    assert "Mach 0.8" in info.value.message
    assert "0.8218" in info.value.allowed  # sqrt(47.9e3 / (0.7 * 101325))


@pytest.mark.parametrize("model", [("perfect", {}), ("nasa-frozen", {"fuel": "jet-a"})])
def test_freestream_totals(model):
    gas = get_gas_model(model[0], **model[1])
    z = constant_q_altitude(47.9e3, np.array([2.5, 4.0]))
    fs = freestream(gas, z, np.array([2.5, 4.0]))
    atm = us76(z)
    assert np.allclose(fs.p0, atm.p, rtol=0, atol=0) and np.allclose(fs.T0, atm.T, rtol=0, atol=0)
    a0 = np.sqrt(gas.gamma(atm.T, 0.0) * gas.R(atm.T, 0.0) * atm.T)
    assert np.allclose(fs.V0, fs.mach * a0, rtol=1e-14)
    assert np.allclose(fs.a0 / atm.a, 1.0, atol=5e-4)  # gas model (R, gamma(T)) vs the table's 1.4 R T
    # energy: h(Tt0) = h(T0) + V0^2 / 2; isentropic: s(Tt0, Pt0) = s(T0, p0)
    assert np.allclose(gas.h(fs.Tt0, 0.0), gas.h(fs.T0, 0.0) + 0.5 * fs.V0 ** 2, rtol=1e-12)
    assert np.allclose(gas.s(fs.Tt0, fs.Pt0, 0.0), gas.s(fs.T0, fs.p0, 0.0), rtol=0, atol=1e-9)
    if model[0] == "perfect":  # closed forms, gamma 1.4
        m2 = fs.mach ** 2
        assert np.allclose(fs.Tt0, fs.T0 * (1 + 0.2 * m2), rtol=1e-12)
        assert np.allclose(fs.Pt0, fs.p0 * (1 + 0.2 * m2) ** 3.5, rtol=1e-12)


def test_freestream_mach4_total_temperature():
    fs = freestream(get_gas_model("nasa-frozen"), constant_q_altitude(47.9e3, 4.0), 4.0)
    assert 880.0 < fs.Tt0 < 930.0  # the "Tt2 about 920 K at Mach 4"


# --- ram recovery


def _published(M):
    M = np.asarray(M, dtype=float)
    return np.where(M <= 1, 1.0, np.where(M <= 5, 1 - 0.075 * np.abs(M - 1) ** 1.35, 800 / (M ** 4 + 935)))


@pytest.mark.parametrize(("M", "eta"), [(0.0, 1.0), (0.8, 1.0), (1.0, 1.0), (1.5, 1 - 0.075 * 0.5 ** 1.35),
                                        (2.0, 0.925), (3.0, 1 - 0.075 * 2 ** 1.35), (4.0, 1 - 0.075 * 3 ** 1.35),
                                        (4.9, 1 - 0.075 * 3.9 ** 1.35), (5.1, 800 / (5.1 ** 4 + 935)),
                                        (6.0, 800 / 2231.0), (8.0, 800 / (4096 + 935.0))])
def test_published_values_away_from_the_blend(M, eta):
    assert ram_recovery(M) == pytest.approx(eta, rel=1e-15)
    assert ram_recovery(M, blend=False) == pytest.approx(eta, rel=1e-15)


def test_raw_law_jump_at_mach_5():
    below, above = ram_recovery(5.0, blend=False), ram_recovery(np.nextafter(5.0, 6.0), blend=False)
    assert below == pytest.approx(1 - 0.075 * 4 ** 1.35, rel=1e-15)
    assert above - below == pytest.approx(1.719e-4, abs=1e-6)


def test_blend_is_c1_and_close_to_the_published_law():
    M = np.linspace(0.0, 8.0, 160001)  # step 5e-5
    eta = ram_recovery(M)
    assert np.max(np.abs(eta - _published(M))) < 2e-4  # <= the jump, within 1e-3
    outside = np.abs(M - 5.0) >= BLEND_HALF_WIDTH
    assert np.array_equal(eta[outside], _published(M)[outside])
    slope = np.diff(eta) / np.diff(M)
    assert np.max(np.abs(np.diff(eta))) < 1e-5  # continuous: no step larger than slope * dM
    # continuous slope (C1) away from M = 1 (where eta'' ~ (M - 1)^-0.65 is infinite but eta' -> 0)
    away = M[1:-1] > 1.5
    assert np.max(np.abs(np.diff(slope)[away])) < 1e-5
    raw_slope = np.diff(_published(M)) / np.diff(M)
    assert np.max(np.abs(np.diff(raw_slope)[away])) > 1.0  # the raw law's step at M = 5 shows
    # at M = 1: one-sided slopes both -> 0
    assert abs(ram_recovery(1.0 + 1e-8) - 1.0) / 1e-8 < 1e-3


def test_recovery_rejects_negative_mach():
    with pytest.raises(InputError):
        ram_recovery(-0.1)
