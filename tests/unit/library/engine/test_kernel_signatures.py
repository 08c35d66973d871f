"""Every compiled kernel of the gas path runs with one signature through a whole network run (trim,
batched Jacobians, transient, batched recording). numba types a read-only array apart from a writeable
one (the memoised sonic states and area-ratio roots are read-only), so a kernel that saw both would
compile a second signature at its first sight in a run: about half a second inside the run's timing."""

from pathlib import Path

from hitecc.library.engine import isentrope_kernels
from hitecc.library.gas.thermo import kernels as thermo_kernels
from hitecc.library.maps import hermite
from hitecc.simulate import Simulation

NETWORKS = Path(__file__).resolve().parents[4] / "networks"


def test_gas_path_kernels_have_one_signature_each():
    sim = Simulation.from_file(NETWORKS / "turbojet.yaml", ["solver.t_end=2 s"])
    result = sim.run()
    assert result.status == "ok"
    kernels = {"area_ratio_T": isentrope_kernels.area_ratio_T, "states": isentrope_kernels.states,
               "sonic_states": isentrope_kernels.sonic_states, "surface": hermite._surface_kernel,
               "point": thermo_kernels.point, "points": thermo_kernels.points}
    for name, kernel in kernels.items():
        assert len(kernel.signatures) == 1, (name, kernel.signatures)
