"""The constant-property water model at its reference point against CoolProp (IAPWS-95 et al.)."""

from __future__ import annotations

import numpy as np
import pytest
from CoolProp.CoolProp import PropsSI

from hitecc.library.liquid.fluids import FLUIDS

T0, P0 = 300.0, 101325.0
WATER = FLUIDS["water"]


def coolprop(key: str) -> float:
    return PropsSI(key, "T", T0, "P", P0, "Water")


def test_reference_state():
    assert WATER.T0 == T0 and WATER.p0 == P0


@pytest.mark.parametrize("attr, key, rel", [
    ("rho0", "D", 1e-4),        # 0.01 %
    ("cp", "C", 5e-4),          # 0.05 %
    ("mu", "V", 5e-3),          # 0.5 %
    ("k", "L", 5e-3),           # 0.5 %
])
def test_property(attr, key, rel):
    assert getattr(WATER, attr) == pytest.approx(coolprop(key), rel=rel)


def test_bulk_modulus():
    beta = 1.0 / coolprop("ISOTHERMAL_COMPRESSIBILITY")
    assert WATER.beta == pytest.approx(beta, rel=1e-2)


def test_expansion_coefficient():
    assert WATER.alpha == pytest.approx(coolprop("ISOBARIC_EXPANSION_COEFFICIENT"), rel=1e-2)


def test_properties_method_at_and_near_reference():
    """The model's published properties: exact at (p0, T0), first-order right nearby."""
    h0 = WATER.h_from_T(P0, T0)
    props = WATER.properties(np.array([P0]), np.array([h0]))
    assert props["T"][0] == pytest.approx(T0, rel=1e-14)
    assert props["rho"][0] == pytest.approx(WATER.rho0, rel=1e-14)
    # 5 bar and 5 K away the linearised density is still within 0.01 % of CoolProp
    p, T = P0 + 5e5, T0 + 5.0
    props = WATER.properties(np.array([p]), np.array([WATER.h_from_T(p, T)]))
    assert props["rho"][0] == pytest.approx(PropsSI("D", "T", T, "P", p, "Water"), rel=1e-4)
    # the derivatives are those of the formula
    assert props["drho_dp"][0] == pytest.approx(WATER.rho0 / WATER.beta, rel=1e-14)
    assert props["drho_dh"][0] == pytest.approx(-WATER.rho0 * WATER.alpha / WATER.cp, rel=1e-14)
