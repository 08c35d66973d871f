"""The dense LU equilibrates before factorising: its pivot check does not depend on units.

A hydraulic Jacobian in SI mixes volume-flow rows (entries ~1e-11 m^3/s per Pa) with force rows
(~1e-3 m^2 per Pa, 1e4 N per m) and pressure columns (1e7 Pa) with angle columns (1 rad). Such a
matrix is R A C with A well conditioned and R, C diagonal: an LU should solve it as accurately as
A itself and must not call it singular. A singular matrix must stay singular whatever its scaling.
The reference answers are numpy.linalg.solve on the same matrix and the known solution.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from hitecc.solve import linear
from hitecc.solve.linear import LinearSolver, available_backends, equilibrate, factorize

BACKENDS = available_backends()


@pytest.fixture(autouse=True)
def _fresh(monkeypatch):
    monkeypatch.delenv(linear.ENV_VAR, raising=False)
    linear.clear_cache()
    yield
    linear.clear_cache()


def well_conditioned(n: int, seed: int) -> np.ndarray:
    """Diagonally dominant nonsymmetric random matrix: condition number ~ a few."""
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, n)) * (rng.uniform(size=(n, n)) < 0.3)
    a += np.diag(rng.choice([-1.0, 1.0], n) * (2.0 + np.abs(a).sum(axis=1)))
    return a


def badly_scaled(n: int, seed: int, decades_rows: float = 16.0, decades_cols: float = 10.0):
    """(R A C, R, C): A well conditioned, rows over `decades_rows` decades, columns over `decades_cols`."""
    rng = np.random.default_rng(1000 + seed)
    r = 10.0 ** rng.uniform(-decades_rows / 2, decades_rows / 2, n)
    c = 10.0 ** rng.uniform(-decades_cols / 2, decades_cols / 2, n)
    return r[:, None] * well_conditioned(n, seed) * c[None, :], r, c


def test_the_old_unscaled_pivot_test_called_such_a_matrix_singular():
    """The premise: without equilibration, the pivot ratio of this well-conditioned matrix is tiny."""
    import scipy.linalg

    a, _, _ = badly_scaled(23, 0)
    assert np.linalg.cond(well_conditioned(23, 0)) < 20.0
    piv = np.abs(np.diag(scipy.linalg.lu_factor(a)[0]))
    assert piv.min() < 1e-14 * piv.max()


@pytest.mark.parametrize("n", [2, 7, 23, 44, 60])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_badly_scaled_well_conditioned_matrix_factorises_and_solves(n, seed):
    a, r, c = badly_scaled(n, seed)
    rng = np.random.default_rng(seed)
    # unknowns of their columns' natural sizes: x_j ~ 1 / c_j (pressures 1e7 next to angles 1)
    x_true = rng.standard_normal(n) / c
    b = a @ x_true
    lu = factorize(sp.csc_matrix(a))
    assert lu.backend == "dense"
    x = lu.solve(b)
    reference = np.linalg.solve(a, b)
    # componentwise in the columns' units: the error each unknown has relative to its own scale
    assert np.max(np.abs((x - x_true) * c)) < 1e-12
    # numpy's unscaled LU is the less accurate of the two (1.6e-12 from x_true for n = 60 with the
    # OpenBLAS of numpy 2.4): agreement within the sum of both errors
    reference_error = np.max(np.abs((reference - x_true) * c))
    assert np.max(np.abs((x - reference) * c)) < 1e-12 + reference_error
    # several right-hand sides at once
    bb = np.column_stack((b, 2.0 * b))
    xx = lu.solve(bb)
    assert np.max(np.abs((xx[:, 1] - 2.0 * x_true) * c)) < 1e-12


@pytest.mark.parametrize("backend", BACKENDS)
def test_every_backend_solves_the_si_hydraulic_like_matrix(backend):
    a, _, c = badly_scaled(44, 3)
    x_true = np.random.default_rng(3).standard_normal(44) / c
    x = LinearSolver(sp.csc_matrix(a), backend=backend).solve(a @ x_true)
    assert np.max(np.abs((x - x_true) * c)) < 1e-11


def test_equilibration_is_exact_and_in_powers_of_two():
    a, _, _ = badly_scaled(30, 4)
    scaled, r, c = equilibrate(a)
    assert np.all(np.frexp(r)[0] == 0.5) and np.all(np.frexp(c)[0] == 0.5)  # exact powers of two
    assert np.array_equal(scaled, a * r[:, None] * c[None, :])
    assert np.array_equal(scaled / c[None, :] / r[:, None], a)  # no digit lost
    cmax = np.abs(scaled).max(axis=0)
    rmax = np.abs(scaled).max(axis=1)
    assert np.all((cmax >= 0.5) & (cmax < 1.0))
    assert np.all((rmax >= 0.5) & (rmax < 1.0))


def singular_but_badly_scaled(n: int, seed: int):
    """Singular matrices, then scaled over many decades: rank deficiency is scale-invariant."""
    rng = np.random.default_rng(seed)
    base = well_conditioned(n, seed)
    dependent = base.copy()
    dependent[-1] = 0.3 * base[0] - 1.7 * base[1]  # a row that is a combination of two others
    yield "dependent row", dependent
    low_rank = rng.standard_normal((n, n - 1)) @ rng.standard_normal((n - 1, n))  # rank n - 1
    yield "rank n - 1", low_rank
    dep_col = base.copy()
    dep_col[:, 2] = 2.0 * base[:, 0] + 1e-3 * base[:, 1]  # dependent column, small coefficient
    yield "dependent column", dep_col
    zero_row = base.copy()
    zero_row[n // 2] = 0.0
    yield "zero row", zero_row
    zero_col = base.copy()
    zero_col[:, n // 3] = 0.0
    yield "zero column", zero_col


@pytest.mark.parametrize("n", [3, 23, 60])
@pytest.mark.parametrize("decades", [0.0, 16.0])
def test_a_truly_singular_matrix_is_still_reported(n, decades):
    rng = np.random.default_rng(n)
    r = 10.0 ** rng.uniform(-decades / 2, decades / 2, n)
    c = 10.0 ** rng.uniform(-decades / 4, decades / 4, n)
    for name, s in singular_but_badly_scaled(n, n):
        m = r[:, None] * s * c[None, :]
        assert np.linalg.matrix_rank(s) < n, name  # the premise, independently
        with pytest.raises(np.linalg.LinAlgError):
            factorize(sp.csc_matrix(m))
            pytest.fail(f"{name} (decades {decades}) was not reported singular")


def test_a_row_proportional_to_another_is_rejected_whatever_its_units():
    """Equal rows up to the units of one equation (and the round-off of converting them)."""
    a = well_conditioned(10, 5)
    a[9] = a[0]
    for scale in (1e-12, 1.0, 1e12):
        m = a.copy()
        m[9] *= scale  # the units of that one equation
        with pytest.raises(np.linalg.LinAlgError):
            factorize(sp.csc_matrix(m))


def test_the_si_hydraulic_network_matrix_factorises():
    """The nozzle network's iteration matrix in SI units: too badly scaled for the old unscaled pivot test
    (condition number 4e14), well conditioned once equilibrated (3e4); factorize() solves it to 1e-12 of
    each unknown's scale, more accurately than LAPACK on the unscaled matrix."""
    import scipy.linalg

    from hitecc.simulate import Simulation

    sim = Simulation.from_file(Path(__file__).parents[3] / "networks" / "nozzle_flap_actuator.yaml")
    y, yd = sim.trim(0.0)
    jy, jyd = sim.system.jacobians(0.0, y, yd)
    m = linear.IterationMatrix(jy, jyd).at(1e-3)
    dense = m.toarray()
    piv = np.abs(np.diag(scipy.linalg.lu_factor(dense)[0]))
    assert piv.min() < 1e-14 * piv.max()  # the old test would have called it singular
    scaled, r, c = equilibrate(dense)
    assert np.linalg.cond(scaled) < 1e6
    scale = sim.system.scale  # the unknowns' nominal sizes (Pa, m^3/s, rad, ...)
    x_true = scale * np.random.default_rng(0).standard_normal(len(y))
    b = dense @ x_true
    err = np.max(np.abs((factorize(m).solve(b) - x_true) / scale))
    err_numpy = np.max(np.abs((np.linalg.solve(dense, b) - x_true) / scale))  # LAPACK on the unscaled matrix
    assert err < 1e-12
    assert err <= err_numpy  # measured: 1.5e-14 against 1.8e-9
