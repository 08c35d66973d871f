"""Open-circuit voltage tables: the default Li-ion cell curve and a vectorised C1 interpolant.

Default curve. Tremblay, Dessaint and Dekkiche (2007), "A generic battery model for the
dynamic simulation of hybrid electric vehicles", IEEE Vehicle Power and Propulsion
Conference, pp. 284-289, give a Shepherd-type discharge law

    V = E0 - K Q / (Q - q) + A exp(-B q) - R i      (q: charge drawn [Ah], Q: capacity [Ah])

and a procedure to extract its constants from three points of a datasheet discharge curve
at a typical current i (full, end of the exponential zone, end of the nominal zone):

    A = V_full - V_exp,  B = 3 / Q_exp,
    K = (V_full - V_nom + A (exp(-B Q_nom) - 1)) (Q - Q_nom) / Q_nom,
    E0 = V_full + K + R i - A.

The points used are those of the Panasonic CGR18650DA Li-ion cell (3.6 V, 2.45 Ah nominal) as
tabulated from its datasheet in ns-3's energy module (src/energy/model/generic-battery-model.h,
preset PANASONIC_CGR18650DA_LION): V_full 4.17 V, Q 2.33 Ah, V_nom 3.57 V at Q_nom 2.14 Ah,
V_exp 3.714 V at Q_exp 1.74 Ah, R 0.083 ohm, i 0.466 A. At zero current and q = (1 - SOC) Q the
law gives the open-circuit curve E(SOC) = E0 - K / SOC + A exp(-B Q (1 - SOC)), sampled below on a
SOC grid. It diverges at SOC = 0, so the grid starts at 2 %; below it the table extrapolates linearly.
"""

from __future__ import annotations

import numpy as np

# Panasonic CGR18650DA datasheet points (ns-3 preset; volts, amp-hours, ohms, amps)
CGR18650DA = {"V_full": 4.17, "Q": 2.33, "V_nom": 3.57, "Q_nom": 2.14, "V_exp": 3.714, "Q_exp": 1.74,
              "R": 0.0830, "i": 0.466}
DEFAULT_SOC = (0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0)


def tremblay_constants(points: dict) -> dict:
    """E0, K, A, B, Q of the Tremblay (2007) law from datasheet discharge-curve points."""
    a = points["V_full"] - points["V_exp"]
    b = 3.0 / points["Q_exp"]
    q, q_nom = points["Q"], points["Q_nom"]
    k = (points["V_full"] - points["V_nom"] + a * (np.exp(-b * q_nom) - 1.0)) * (q - q_nom) / q_nom
    e0 = points["V_full"] + k + points["R"] * points["i"] - a
    return {"E0": e0, "K": k, "A": a, "B": b, "Q": q}


def tremblay_voltage(q_drawn, current, points: dict = CGR18650DA):
    """Cell terminal voltage of the Tremblay law after drawing q_drawn [Ah] at `current` [A]."""
    c = tremblay_constants(points)
    q_drawn = np.asarray(q_drawn, dtype=float)
    return (c["E0"] - c["K"] * c["Q"] / (c["Q"] - q_drawn) + c["A"] * np.exp(-c["B"] * q_drawn)
            - points["R"] * current)


def tremblay_ocv(soc, points: dict = CGR18650DA):
    """Zero-current cell voltage of the Tremblay law at state of charge `soc` (0 < soc <= 1)."""
    soc = np.asarray(soc, dtype=float)
    return tremblay_voltage((1.0 - soc) * points["Q"], 0.0, points)


DEFAULT_OCV = tuple(round(float(x), 6) for x in tremblay_ocv(DEFAULT_SOC))  # to 1 uV


def pchip_tables(xs: list[np.ndarray], ys: list[np.ndarray]):
    """Padded breakpoints, values and pchip slopes of per-instance tables (built once per group).

    Each row is padded past its last breakpoint by continuing the last spacing, with the end
    value and slope, so one vectorised lookup serves tables of different lengths.
    """
    from scipy.interpolate import PchipInterpolator

    width = max(len(x) for x in xs)
    lengths = np.array([len(x) for x in xs])
    ax = np.empty((len(xs), width))
    val = np.empty_like(ax)
    slope = np.empty_like(ax)
    for i, (x, y) in enumerate(zip(xs, ys, strict=True)):
        n = len(x)
        d = PchipInterpolator(x, y).derivative()(x)
        step = x[-1] - x[-2]
        ax[i, :n], val[i, :n], slope[i, :n] = x, y, d
        ax[i, n:] = x[-1] + step * np.arange(1, width - n + 1)
        val[i, n:], slope[i, n:] = y[-1], d[-1]
    return ax, val, slope, lengths


def pchip_eval(tables, q: np.ndarray) -> np.ndarray:
    """Value of each instance's table at q: cubic Hermite inside, linear with the end
    slope outside, so the curve stays C1 when an iterate (or a deep discharge) leaves the table."""
    ax, val, slope, lengths = tables
    # flat indices into the (instances, width) tables: np.take is cheaper than 2-D fancy indexing
    base = np.arange(len(q)) * ax.shape[1]
    last = base + lengths - 1
    fax, fval, fslope = ax.ravel(), val.ravel(), slope.ravel()
    x_lo, x_hi = fax.take(base), fax.take(last)
    u = np.minimum(np.maximum(q, x_lo), x_hi)  # np.clip without its Python-level overhead
    k = base + np.minimum(np.maximum((ax <= u[:, None]).sum(axis=1) - 1, 0), lengths - 2)
    k1 = k + 1
    x0, x1 = fax.take(k), fax.take(k1)
    h = x1 - x0
    s = (u - x0) / h
    y0, y1 = fval.take(k), fval.take(k1)
    d0, d1 = fslope.take(k) * h, fslope.take(k1) * h
    s2, s3 = s * s, s * s * s
    y = y0 * (2 * s3 - 3 * s2 + 1) + d0 * (s3 - 2 * s2 + s) + y1 * (3 * s2 - 2 * s3) + d1 * (s3 - s2)
    below, above = q < x_lo, q > x_hi
    if below.any():  # (the usual case, inside the table, needs neither)
        y = np.where(below, fval.take(base) + fslope.take(base) * (q - x_lo), y)
    if above.any():
        y = np.where(above, fval.take(last) + fslope.take(last) * (q - x_hi), y)
    return y
