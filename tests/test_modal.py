"""Modal analysis against independent eigen solves."""

import control
import numpy as np
import scipy.linalg

import vehicle_ss as vs


def test_state_matrix_modes_match_control_damp(loaded):
    m = vs.modes(loaded)
    system = vs.vehicle_system(loaded)
    wn, zeta, poles = control.damp(system, doprint=False)
    keep = poles.imag >= 0
    order = np.argsort(wn[keep])
    np.testing.assert_allclose(m.natural_frequency, wn[keep][order] / (2 * np.pi), rtol=1e-10)
    np.testing.assert_allclose(m.damping_ratio, zeta[keep][order], rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(m.damped_frequency, np.abs(poles[keep][order].imag) / (2 * np.pi), rtol=1e-10)
    assert np.all(np.diff(m.natural_frequency) >= 0)
    assert len(m) == 6  # six oscillatory modes, each listed once


def test_undamped_modes_match_generalised_eigenproblem(unloaded):
    m = vs.modes(unloaded)
    w2 = scipy.linalg.eigvalsh(unloaded.stiffness_matrix, unloaded.mass_matrix)
    np.testing.assert_allclose(m.undamped_frequency, np.sqrt(w2) / (2 * np.pi), rtol=1e-10)
    # Mass-normalised shapes: phi^T M phi = I, phi^T K phi = diag(w^2).
    phi = m.undamped_shapes.T
    np.testing.assert_allclose(phi.T @ unloaded.mass_matrix @ phi, np.eye(6), atol=1e-10)
    np.testing.assert_allclose(phi.T @ unloaded.stiffness_matrix @ phi, np.diag(w2), rtol=1e-9, atol=1e-6)


def test_mode_names_and_shapes(loaded):
    m = vs.modes(loaded)
    assert set(m.names) == {"tractor bounce", "tractor pitch", "trailer pitch", "axle 1 hop", "axle 2 hop", "axle 3 hop"}
    # The axle hops are the three highest modes, the body modes the lowest.
    assert all(name.endswith("hop") for name in m.names[3:])
    # Each shape is an eigenvector: (lambda^2 M + lambda C + K) phi = 0.
    for lam, shape in zip(m.eigenvalues, m.shapes):
        residual = (lam**2 * loaded.mass_matrix + lam * loaded.damping_matrix + loaded.stiffness_matrix) @ shape
        assert np.linalg.norm(residual) < 1e-8 * np.linalg.norm(loaded.stiffness_matrix) * np.linalg.norm(shape)
        assert np.max(np.abs(shape)) >= 1.0 - 1e-12


def test_overdamped_modes_are_listed_and_named():
    car = vs.quarter_car(400.0, 40.0, 1e4, 2e4, 2e5)  # heavily overdamped body
    m = vs.modes(car)
    assert any("overdamped" in name for name in m.names)
    real = [lam for lam in m.eigenvalues if lam.imag == 0]
    assert real and all(z == 1.0 for z, lam in zip(m.damping_ratio, m.eigenvalues) if lam.imag == 0)
    assert len(m.eigenvalues) == 3  # one complex pair (wheel hop) and two real
