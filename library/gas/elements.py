"""Gas flow elements for a calorically perfect gas."""

from __future__ import annotations

import numpy as np

from hitecc.model.component import Component
from hitecc.model.declarations import Equation, Output, Param, Port, Unknown
from hitecc.model.registry import register
from hitecc.model.smooth import upwind


def flow_function_sq(pr: np.ndarray, gamma: np.ndarray) -> np.ndarray:
    """psi^2 = (2 gamma/(gamma-1)) (pr^(2/g) - pr^((g+1)/g)), pr clipped at the critical ratio."""
    pr_crit = (2.0 / (gamma + 1.0)) ** (gamma / (gamma - 1.0))
    pr = np.clip(pr, pr_crit, 1.0)
    return 2.0 * gamma / (gamma - 1.0) * (pr ** (2.0 / gamma) - pr ** ((gamma + 1.0) / gamma))


@register("gas-orifice")
class GasOrifice(Component):
    """Isentropic compressible orifice (nozzle) between a and b, choked or not.

    Ports: a, b (gas). Unknown: m_dot [kg/s], a -> b.
    With the upstream state (p_u, T_u) and pr = p_d / p_u:
        m = Cd A p_u / sqrt(R T_u) * psi,   psi^2 = 2g/(g-1) (pr^(2/g) - pr^((g+1)/g))
    for pr above the critical ratio (2/(g+1))^(g/(g-1)), and psi held at its critical
    value below it (choked; psi is C1 across the choking point because it is at its
    maximum there). Near pr = 1 psi = sqrt(psi^2) is replaced by
    psi^2 / (psi^4 + psi_lam^4)^(1/4) (laminar, linear through zero flow);
    psi_lam^2 = 2 dp_rel_laminar. Reverse flow uses b as upstream; the conductance
    factor Cd A / sqrt(R T_u) is blended across zero flow so the law is C1.
    Energy: adiabatic, H = m cp T_upstream (smoothed upwind).
    Parameters: area [m^2], cd, dp_rel_laminar (default 1e-5), m_nominal.
    Outputs: pr (downstream/upstream pressure ratio), choked (1 when choked).
    """

    ports = {"a": Port("gas"), "b": Port("gas")}
    params = {
        "area": Param("m^2", bounds=(0.0, None), strictly_positive=True, doc="throat area"),
        "cd": Param("1", 1.0, (0.0, 1.0), "discharge coefficient", strictly_positive=True),
        "dp_rel_laminar": Param("1", 1e-5, (0.0, 1.0), "relative pressure difference of laminar blend",
                                strictly_positive=True),
        "m_nominal": Param("kg/s", 1.0, (0.0, None), "nominal mass flow", strictly_positive=True),
    }
    flow_sources = {"m_dot": ("m_dot",), "H_dot": ("m_dot", "a.T", "b.T")}
    unknowns = {"m_dot": Unknown("kg/s", "m_nominal")}
    equations = {"flow": Equation("kg/s", "m_nominal")}
    outputs = {"pr": Output("1", 1.0), "choked": Output("1", 1.0)}

    def evaluate(self, v) -> None:
        pa, pb = v.port("a"), v.port("b")
        forward = pa.p >= pb.p
        p_up = np.where(forward, pa.p, pb.p)
        p_dn = np.where(forward, pb.p, pa.p)
        gamma = np.where(forward, pa.gamma, pb.gamma)
        pr = p_dn / p_up
        psi_sq = flow_function_sq(pr, gamma)
        psi_lam_sq = 2.0 * v["dp_rel_laminar"]
        psi = psi_sq / (psi_sq * psi_sq + psi_lam_sq * psi_lam_sq) ** 0.25
        # conductance blended smoothly between the two upstream candidates
        dp = pa.p - pb.p
        w = 0.5 * (1.0 + np.tanh(dp / (v["dp_rel_laminar"] * p_up)))
        k_a = pa.p / np.sqrt(pa.R * pa.T)
        k_b = pb.p / np.sqrt(pb.R * pb.T)
        k = w * k_a + (1.0 - w) * k_b
        m_law = np.sign(dp) * v["cd"] * v["area"] * k * psi
        m = v["m_dot"]
        v.residual("flow", m - m_law)
        m_eps = 1e-9 * v["m_nominal"]
        H = upwind(m, pa.cp * pa.T, pb.cp * pb.T, m_eps)
        v.flow("a", m_dot=m, H_dot=H)
        v.flow("b", m_dot=-m, H_dot=-H)
        pr_crit = (2.0 / (gamma + 1.0)) ** (gamma / (gamma - 1.0))
        v.output("pr", pr)
        v.output("choked", (pr <= pr_crit).astype(float))
