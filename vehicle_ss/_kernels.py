"""Compiled time-domain loops (numba): road profiles, linear and nonlinear runs.

Each kernel advances a state over one chunk of samples and writes the
chunk's outputs, so long runs stream in chunks with bounded memory. They
trust their inputs (contiguous float64 arrays of consistent shapes, checked
by :mod:`vehicle_ss.timedomain`). Compiled code is cached on disk
(``cache=True``): only the first call on a machine pays the compile time.
The kernels release the GIL, so realisations can run in threads.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = []  # private

# Every kernel divides only by positive numbers checked at the public
# boundary, so numpy's error model (no zero-division checks: 2.3x faster) is
# safe; fast-math reassociation and contraction add 12 %, but not the
# no-NaN/no-inf assumptions: an absent bump stop is an infinite travel.
_FAST = {"reassoc", "contract", "nsz", "arcp"}


@njit(cache=True, nogil=True, error_model="numpy", fastmath=_FAST)
def profile_steps(state, transition, noise, c_u, c_du, elevation, slope):
    """Road filter in distance: ``x_k = Phi x_{k-1} + e_k``, from ``state`` (x_{-1}).

    Writes ``elevation[k] = c_u x_k`` and ``slope[k] = c_du x_k`` for every
    row ``e_k`` of ``noise``; returns the last state.
    """
    m = state.shape[0]
    x = state.copy()
    new = np.empty(m)
    for k in range(noise.shape[0]):
        for i in range(m):
            total = noise[k, i]
            for j in range(m):
                total += transition[i, j] * x[j]
            new[i] = total
        x[:] = new
        e = 0.0
        s = 0.0
        for i in range(m):
            e += c_u[i] * x[i]
            s += c_du[i] * x[i]
        elevation[k] = e
        slope[k] = s
    return x


@njit(cache=True, nogil=True, error_model="numpy", fastmath=_FAST)
def linear_steps(state, inputs, Ad, B0, B1, C, D, outputs):
    """Exact first-order-hold recursion ``x_{k+1} = Ad x_k + B0 u_k + B1 u_{k+1}``.

    ``inputs`` is ``(n_inputs, K + 1)``, ``state`` the state at its first
    column; writes ``outputs[:, k] = C x_k + D u_k`` for all ``K + 1``
    columns and returns the state at the last.
    """
    nx = state.shape[0]
    ni = inputs.shape[0]
    ny = C.shape[0]
    x = state.copy()
    new = np.empty(nx)
    for k in range(inputs.shape[1]):
        if k > 0:
            for i in range(nx):
                total = 0.0
                for j in range(nx):
                    total += Ad[i, j] * x[j]
                for j in range(ni):
                    total += B0[i, j] * inputs[j, k - 1] + B1[i, j] * inputs[j, k]
                new[i] = total
            x[:] = new
        for i in range(ny):
            total = 0.0
            for j in range(nx):
                total += C[i, j] * x[j]
            for j in range(ni):
                total += D[i, j] * inputs[j, k]
            outputs[i, k] = total
    return x


@njit(cache=True, nogil=True, error_model="numpy", fastmath=_FAST, inline="always")
def _forces(
    q,
    qd,
    u,
    du,
    slots,
    kt,
    ct,
    loads,
    lift_off,
    deflection,
    friction,
    friction_velocity,
    travel,
    bump_stiffness,
    tyre,
    suspension,
):
    """Tyre contact forces (dynamic part, N) and the elements' nonlinear forces (N, resisting extension).

    The elements are the rows of ``deflection``: the suspensions (one per
    tyre, first), then any mounts and the seat (docs/model.md section 19).
    """
    n = slots.shape[0]
    nq = q.shape[0]
    for j in range(n):
        s = slots[j]
        f = -(kt[j] * (q[s] - u[j]) + ct[j] * (qd[s] - du[j]))
        if lift_off and f < -loads[j]:
            f = -loads[j]
        tyre[j] = f
    for j in range(deflection.shape[0]):
        d = 0.0
        rate = 0.0
        for i in range(nq):
            d += deflection[j, i] * q[i]
            rate += deflection[j, i] * qd[i]
        g = 0.0
        if friction[j] > 0.0:
            g += friction[j] * math.tanh(rate / friction_velocity)
        if d > travel[j]:
            g += bump_stiffness[j] * (d - travel[j])
        elif d < -travel[j]:
            g += bump_stiffness[j] * (d + travel[j])
        suspension[j] = g


@njit(cache=True, nogil=True, error_model="numpy", fastmath=_FAST, inline="always")
def _derivative(
    x,
    u,
    du,
    MK,
    MC,
    MT,
    MD,
    MZ,
    ZR,
    ZZ,
    slots,
    kt,
    ct,
    loads,
    lift_off,
    deflection,
    friction,
    friction_velocity,
    travel,
    bump_stiffness,
    dx,
    tyre,
    suspension,
):
    """``dx = [q', q'', z']`` of the nonlinear vehicle; fills ``tyre`` and ``suspension`` too.

    ``z`` are the first-order internal states after ``[q, q']`` (linked air
    springs, docs/model.md section 25; none on most vehicles): ``q''`` owes
    ``MZ z`` to them and ``z' = ZR q' + ZZ z``.
    """
    nq = MK.shape[0]
    n = slots.shape[0]
    ni = ZZ.shape[0]
    q = x[:nq]
    qd = x[nq : 2 * nq]
    _forces(
        q,
        qd,
        u,
        du,
        slots,
        kt,
        ct,
        loads,
        lift_off,
        deflection,
        friction,
        friction_velocity,
        travel,
        bump_stiffness,
        tyre,
        suspension,
    )
    for i in range(nq):
        dx[i] = qd[i]
        total = 0.0
        for j in range(nq):
            total -= MK[i, j] * q[j] + MC[i, j] * qd[j]
        for j in range(n):
            total += MT[i, j] * tyre[j] - MD[i, j] * suspension[j]
        # Mounts and the seat after the suspensions (none on most vehicles:
        # the loop above is then the whole sum, as it always was).
        for j in range(n, MD.shape[1]):
            total -= MD[i, j] * suspension[j]
        # The internal states' forces (none without linked air springs: no term, the sum as it always was).
        for j in range(ni):
            total += MZ[i, j] * x[2 * nq + j]
        dx[nq + i] = total
    for i in range(ni):
        total = 0.0
        for j in range(nq):
            total += ZR[i, j] * qd[j]
        for j in range(ni):
            total += ZZ[i, j] * x[2 * nq + j]
        dx[2 * nq + i] = total


@njit(cache=True, nogil=True, error_model="numpy", fastmath=_FAST)
def nonlinear_steps(
    state,
    u,
    du,
    step,
    substeps,
    MK,
    MC,
    MT,
    MD,
    MZ,
    ZR,
    ZZ,
    slots,
    kt,
    ct,
    loads,
    lift_off,
    deflection,
    friction,
    friction_velocity,
    travel,
    bump_stiffness,
    Cx,
    Cacc,
    Cf,
    Du,
    Ddu,
    outputs,
):
    """Fixed-step RK4 of the vehicle with lift-off, smoothed friction and bump stops.

    ``u``, ``du`` are ``(n_axles, K + 1)`` road heights and rates, linear in
    time between samples ``step`` s apart; ``state`` is the state at the
    first sample. Writes ``outputs[:, k] = Cx x + Cacc q'' + Cf F + Du u +
    Ddu du`` (``F`` the dynamic contact forces, followed by every element's
    nonlinear force where ``Cf`` has more columns than there are tyres) for
    all ``K + 1`` samples and returns the state at the last. The elements
    (rows of ``deflection``, columns of ``MD``) are the suspensions, one per
    tyre, then any mounts and the seat. The state is ``[q, q', z]``, ``z``
    the internal states (``MZ``, ``ZR``, ``ZZ``: see ``_derivative``; empty
    without linked air springs).
    """
    nx = state.shape[0]
    nq = MK.shape[0]
    n = slots.shape[0]
    ny = Cx.shape[0]
    x = state.copy()
    k1 = np.empty(nx)
    k2 = np.empty(nx)
    k3 = np.empty(nx)
    k4 = np.empty(nx)
    trial = np.empty(nx)
    tyre = np.empty(n)
    suspension = np.empty(deflection.shape[0])
    u_a = np.empty(n)
    du_a = np.empty(n)
    u_b = np.empty(n)
    du_b = np.empty(n)
    u_c = np.empty(n)
    du_c = np.empty(n)
    h = step / substeps
    for k in range(u.shape[1]):
        if k > 0:
            for s in range(substeps):
                a0 = s / substeps
                a1 = (s + 0.5) / substeps
                a2 = (s + 1.0) / substeps
                for j in range(n):
                    span = u[j, k] - u[j, k - 1]
                    rate_span = du[j, k] - du[j, k - 1]
                    u_a[j] = u[j, k - 1] + a0 * span
                    u_b[j] = u[j, k - 1] + a1 * span
                    u_c[j] = u[j, k - 1] + a2 * span
                    du_a[j] = du[j, k - 1] + a0 * rate_span
                    du_b[j] = du[j, k - 1] + a1 * rate_span
                    du_c[j] = du[j, k - 1] + a2 * rate_span
                _derivative(
                    x,
                    u_a,
                    du_a,
                    MK,
                    MC,
                    MT,
                    MD,
                    MZ,
                    ZR,
                    ZZ,
                    slots,
                    kt,
                    ct,
                    loads,
                    lift_off,
                    deflection,
                    friction,
                    friction_velocity,
                    travel,
                    bump_stiffness,
                    k1,
                    tyre,
                    suspension,
                )
                for i in range(nx):
                    trial[i] = x[i] + 0.5 * h * k1[i]
                _derivative(
                    trial,
                    u_b,
                    du_b,
                    MK,
                    MC,
                    MT,
                    MD,
                    MZ,
                    ZR,
                    ZZ,
                    slots,
                    kt,
                    ct,
                    loads,
                    lift_off,
                    deflection,
                    friction,
                    friction_velocity,
                    travel,
                    bump_stiffness,
                    k2,
                    tyre,
                    suspension,
                )
                for i in range(nx):
                    trial[i] = x[i] + 0.5 * h * k2[i]
                _derivative(
                    trial,
                    u_b,
                    du_b,
                    MK,
                    MC,
                    MT,
                    MD,
                    MZ,
                    ZR,
                    ZZ,
                    slots,
                    kt,
                    ct,
                    loads,
                    lift_off,
                    deflection,
                    friction,
                    friction_velocity,
                    travel,
                    bump_stiffness,
                    k3,
                    tyre,
                    suspension,
                )
                for i in range(nx):
                    trial[i] = x[i] + h * k3[i]
                _derivative(
                    trial,
                    u_c,
                    du_c,
                    MK,
                    MC,
                    MT,
                    MD,
                    MZ,
                    ZR,
                    ZZ,
                    slots,
                    kt,
                    ct,
                    loads,
                    lift_off,
                    deflection,
                    friction,
                    friction_velocity,
                    travel,
                    bump_stiffness,
                    k4,
                    tyre,
                    suspension,
                )
                for i in range(nx):
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        for j in range(n):
            u_a[j] = u[j, k]
            du_a[j] = du[j, k]
        _derivative(
            x,
            u_a,
            du_a,
            MK,
            MC,
            MT,
            MD,
            MZ,
            ZR,
            ZZ,
            slots,
            kt,
            ct,
            loads,
            lift_off,
            deflection,
            friction,
            friction_velocity,
            travel,
            bump_stiffness,
            k1,
            tyre,
            suspension,
        )
        for i in range(ny):
            total = 0.0
            for j in range(nx):
                total += Cx[i, j] * x[j]
            for j in range(nq):
                total += Cacc[i, j] * k1[nq + j]
            for j in range(n):
                total += Cf[i, j] * tyre[j] + Du[i, j] * u_a[j] + Ddu[i, j] * du_a[j]
            # A mount's force output owes its friction and stop forces too:
            # Cf's columns beyond the tyres are the elements (none without
            # mounts or a seat).
            for j in range(n, Cf.shape[1]):
                total += Cf[i, j] * suspension[j - n]
            outputs[i, k] = total
    return x
