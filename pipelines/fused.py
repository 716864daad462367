r"""A fused, compiled kernel of the paper preset: the measurement behind the decision on a compiled
backend (README, Performance).  Not a backend: shipmc's numpy path stays the only one.

``run(cfg, indices)`` integrates the same closed loop as ``python -m shipmc scenario=paper``
(sinusoid track, tanh guidance, ESO-BFTSM, Norrbin plant with the first-order rate-limited servo,
the calibrated phasor forcing with its ramp) with the same scheme (Cox-Matthews ETD-RK4 on the
ESO in error coordinates, RK4 on every other row, warm-started two-step Newton projection), one
replicate at a time and every stage fused into scalar code: no array temporaries, the replicate's
64 wave phasors in L1.  With numba installed (``pip install numba``) the loop is compiled
(``@njit``, one thread); without it the same code runs as plain Python (slow; what the tests use
to check it against shipmc).  Its data (the ship's perturbed coefficients, the sea's draw, the
initial state, the ETD matrices) come from shipmc's own loop builder, so it computes the same
replicates and its metrics are checked against shipmc's (``xte_rms_m``, ``xte_max_m``,
``heading_err_rms_deg``, ``rudder_max_deg``, ``rudder_travel_deg``; same definitions as
``shipmc.simulation.metrics``).  Replicates that diverge are not detected: the probe is for timing.
"""

from __future__ import annotations

import math
import time

import numpy as np

from shipmc.assembly import build
from shipmc.control.controllers import EsoBftsm
from shipmc.control.tracks import Sinusoid
from shipmc.simulation.integrator import ETDRK4
from shipmc.simulation.metrics import STEP_INVARIANT

try:
    from numba import njit

    COMPILED = True
except ImportError:  # the same code as plain Python
    COMPILED = False

    def njit(f):
        return f


METRICS = STEP_INVARIANT


@njit
def _spow(v, a):
    return math.copysign(abs(v) ** a, v)


@njit
def _rhs(X, w, sig, P, out):
    """Derivatives of one replicate's 11 rows (x, y, psi, r, delta, dpsi_d, eps1..3, r_d, E) into
    out; the warm-started projection sig[0] is updated.  Returns (dy, e1, delta) for the metrics."""
    A, k, U, l0, l1, l2 = P[0], P[1], P[2], P[3], P[4], P[5]
    c1, tau, gamma, lam, alpha, beta, mn, mu, eta = P[6], P[7], P[8], P[9], P[10], P[11], P[12], P[13], P[14]
    b0, a1, a2, b, K_E, T_E, dmax, rmax = P[15], P[16], P[17], P[18], P[19], P[20], P[21], P[22]
    x, y, psi, r, delta, dpsi_d = X[0], X[1], X[2], X[3], X[4], X[5]
    h_hat, r_d, E = X[8], X[9], X[10]
    s = sig[0]
    for _ in range(2):  # Newton on the squared distance to (s, A sin ks)
        ex, ey = s - x, A * math.sin(k * s) - y
        dyds, d2 = A * k * math.cos(k * s), -A * k * k * math.sin(k * s)
        gp = 1.0 + dyds * dyds + ey * d2
        s = max(s - (ex + ey * dyds) / max(gp, 0.1 * (1.0 + dyds * dyds)), 0.0)
    sig[0] = s
    sn, cs = math.sin(k * s), math.cos(k * s)
    dyds, d2 = A * k * cs, -A * k * k * sn
    n = math.sqrt(1.0 + dyds * dyds)
    tx, ty = 1.0 / n, dyds / n
    dy = -(x - s) * ty + (y - A * sn) * tx
    psi_p, kappa = math.atan2(dyds, 1.0), d2 / (n * n * n)
    vx, vy = U * math.cos(psi), U * math.sin(psi)
    psi_p_dot = kappa * ((vx * tx + vy * ty) / (1.0 - kappa * dy))
    rate = -l2 * math.tanh((-vx * ty + vy * tx) + l1 * math.tanh(l0 * dy))
    a = psi - (dpsi_d + psi_p)
    e1 = a - 2 * math.pi * math.floor((a + math.pi) * (1 / (2 * math.pi)))
    r_d_dot = ((-c1 * e1 + (rate + psi_p_dot)) - r_d) / tau
    e2 = r - r_d
    sv = E + alpha * _spow(E, gamma) + beta * _spow(e2, lam)
    gain = (1 + alpha * gamma * abs(E) ** (gamma - 1)) / (beta * lam)
    delta_E = -(h_hat - r_d_dot + gain * _spow(e2, 2 - lam) + mu * _spow(sv, mn) + eta * sv) / b0
    target = min(max(K_E * delta_E, -dmax), dmax)
    r_dot = -a1 * r - a2 * r * r * r + b * delta + w
    out[0], out[1], out[2], out[3] = vx, vy, r, r_dot
    out[4] = min(max((target - delta) * (1.0 / T_E), -rmax), rmax)
    out[5], out[6], out[7], out[8], out[9], out[10] = rate, 0.0, b0 * delta - r_dot, 0.0, r_d_dot, e2
    return dy, e1, delta


@njit
def _kernel(X0, sigma0, P, mean, c, phi, om, ramp, dt, n_steps, C, out):
    N, n = X0.shape[1], c.shape[1]
    half = 0.5 * dt
    E, E2, P2, F1, F2, F3 = C[0], C[1], C[2], C[3], C[4], C[5]
    X, Xs = np.empty(11), np.empty(11)
    k0, k1, k2, k3 = np.empty(11), np.empty(11), np.empty(11), np.empty(11)
    Zr, Zi, Rr, Ri = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    za, Ez, tmp = np.empty(3), np.empty(3), np.empty(3)
    sig = np.empty(1)
    for j in range(N):
        Pj = P[:, j]
        for i in range(11):
            X[i] = X0[i, j]
        sig[0] = sigma0[j]
        for i in range(n):
            Zr[i], Zi[i] = math.cos(phi[j, i]), math.sin(phi[j, i])
            Rr[i], Ri[i] = math.cos(half * om[j, i]), math.sin(half * om[j, i])
        kh = 0
        T = dy2 = dymax = e12 = dmax = travel = 0.0
        prev = X[4]
        w = 0.0
        for step in range(n_steps + 1):
            # w at the current half step kh (the same for stage 4 and the next stage 1)
            t = kh * half
            g = 0.5 * (1 - math.cos(math.pi * t / ramp)) if t < ramp else 1.0
            acc = 0.0
            for i in range(n):
                acc += c[j, i] * Zr[i]
            w = g * (mean[j] + acc)
            dy, e1, delta = _rhs(X, w, sig, Pj, k0)
            T += dt
            dy2 += dt * dy * dy
            dymax = max(dymax, abs(dy))
            e12 += dt * e1 * e1
            dmax = max(dmax, abs(delta))
            travel += abs(delta - prev)
            prev = delta
            if step == n_steps:
                break
            for m in range(2):  # two half steps of the phasors
                for i in range(n):
                    zr = Zr[i] * Rr[i] - Zi[i] * Ri[i]
                    Zi[i] = Zr[i] * Ri[i] + Zi[i] * Rr[i]
                    Zr[i] = zr
                kh += 1
                t = kh * half
                g = 0.5 * (1 - math.cos(math.pi * t / ramp)) if t < ramp else 1.0
                acc = 0.0
                for i in range(n):
                    acc += c[j, i] * Zr[i]
                if m == 0:
                    wm = g * (mean[j] + acc)
                    # stage 2
                    for r in range(3):
                        Ez[r] = E2[r, 0] * X[6] + E2[r, 1] * X[7] + E2[r, 2] * X[8]
                    for i in range(11):
                        Xs[i] = X[i] + half * k0[i]
                    for r in range(3):
                        za[r] = Ez[r] + P2[r, 0] * k0[6] + P2[r, 1] * k0[7] + P2[r, 2] * k0[8]
                        Xs[6 + r] = za[r]
                    _rhs(Xs, wm, sig, Pj, k1)
                    # stage 3
                    for i in range(11):
                        Xs[i] = X[i] + half * k1[i]
                    for r in range(3):
                        Xs[6 + r] = Ez[r] + P2[r, 0] * k1[6] + P2[r, 1] * k1[7] + P2[r, 2] * k1[8]
                    _rhs(Xs, wm, sig, Pj, k2)
                else:
                    we = g * (mean[j] + acc)
            # stage 4
            for i in range(11):
                Xs[i] = X[i] + dt * k2[i]
            for r in range(3):
                tmp[r] = 2 * k2[6 + r] - k0[6 + r]
            for r in range(3):
                Xs[6 + r] = (E2[r, 0] * za[0] + E2[r, 1] * za[1] + E2[r, 2] * za[2]) + (
                    P2[r, 0] * tmp[0] + P2[r, 1] * tmp[1] + P2[r, 2] * tmp[2]
                )
            _rhs(Xs, we, sig, Pj, k3)
            for r in range(3):
                tmp[r] = (
                    (E[r, 0] * X[6] + E[r, 1] * X[7] + E[r, 2] * X[8])
                    + (F1[r, 0] * k0[6] + F1[r, 1] * k0[7] + F1[r, 2] * k0[8])
                    + (F2[r, 0] * (k1[6] + k2[6]) + F2[r, 1] * (k1[7] + k2[7]) + F2[r, 2] * (k1[8] + k2[8]))
                    + (F3[r, 0] * k3[6] + F3[r, 1] * k3[7] + F3[r, 2] * k3[8])
                )
            for i in range(11):
                X[i] += (k0[i] + 2 * k1[i] + 2 * k2[i] + k3[i]) * (dt / 6)
            for r in range(3):
                X[6 + r] = tmp[r]
        out[0, j] = math.sqrt(dy2 / T)
        out[1, j] = dymax
        out[2, j] = math.degrees(math.sqrt(e12 / T))
        out[3, j] = math.degrees(dmax)
        out[4, j] = math.degrees(travel)


def inputs(cfg, indices):
    """The kernel's arguments for replicates ``indices`` of a ``scenario=paper`` config, from
    shipmc's own builders (so that both compute the same replicates)."""
    loop = build.build_loop(cfg, indices)
    if not (isinstance(loop.track, Sinusoid) and isinstance(loop.controller, EsoBftsm)):
        raise ValueError("the fused kernel covers scenario=paper only: track=sinusoid, controller=eso_bftsm")
    if loop.controller.anti_windup or loop.controller.use_r_hat or loop.ship.T_E <= 0:
        raise ValueError("the fused kernel covers the paper's ESO-BFTSM without anti-windup, r_hat or ideal servo")
    st = build.settings(cfg)
    sch = ETDRK4(loop, st)
    X0 = sch.start()  # x, y, psi, r, delta, dpsi_d, eps (z - (psi, r, 0)), r_d, E
    sh, g, ct, pl, N = loop.ship, loop.guidance, loop.controller, loop.plant, loop.N
    one = np.ones(N)
    P = np.stack(
        [
            loop.track.A[0, 0] * one,
            loop.track.k[0, 0] * one,
            sh.U * one,
            *(v * one for v in (g.l0, g.l1, g.l2)),
            *(v * one for v in (ct.c1, ct.tau, ct.gamma, ct.lam, ct.alpha, ct.beta, ct.m_over_n, ct.mu, ct.eta)),
            sh.b * one,
            pl.a1,
            pl.a2,
            pl.b,
            *(v * one for v in (sh.K_E, sh.T_E, sh.delta_max, sh.rate_max)),
        ]
    )
    f = loop.forcing
    C = np.stack([sch.C[k] for k in ("E", "E2", "P2", "F1", "F2", "F3")])
    return (X0, sch.cl.sigma.copy(), P, f.mean, f.c, f.real.phi, f.real.omega_e, st.ramp, st.dt, st.n_steps, C)


def run(cfg, indices, compiled: bool = True):
    """(metrics dict of arrays, wall seconds of the kernel alone) for replicates ``indices``;
    ``compiled=False``: the plain-Python kernel even where numba is installed."""
    args = inputs(cfg, indices)
    out = np.empty((len(METRICS), len(indices)))
    kernel = _kernel if compiled or not COMPILED else _kernel.py_func
    t = time.perf_counter()
    kernel(*args, out)
    wall = time.perf_counter() - t
    return dict(zip(METRICS, out)), wall
