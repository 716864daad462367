r"""Integrator: fixed-step RK4 of the closed loop over a batch of replicates.

State of a replicate: plant (x, y, psi, r, delta) and autopilot (guidance states, ESO z1..z3,
controller states).  Two controller modes (model.md §5):

``continuous``
    guidance, observer and controller are evaluated inside every RK4 stage and integrated with
    the plant: the analog idealisation the paper simulates, and the only mode its gains survive.
    ``scheme=rk4``: classical RK4 on everything; the explicit ESO limits the step to
    w0 dt <= 2.78 (dt <= 0.0278 s at w0 = 100 rad/s).  ``scheme=etdrk4`` (default): the ESO's
    stiff linear part is integrated exactly (Cox-Matthews ETD-RK4, which is classical RK4 on every
    other state), so the step is set by the plant and controller alone; at the paper's gains
    dt = 0.1 s agrees with RK4 at dt = 0.01 s to well under 1 % (``pipelines.bench``).
``sampled``
    a digital autopilot at sample time Ts (a multiple of dt): position, heading, yaw rate and
    rudder angle are sampled, the command is held (zero-order hold) between samples, the ESO is
    the discrete current-estimator ESO (``observer``, stable at any Ts), guidance and controller
    states advance by forward Euler over Ts.  The plant is integrated by RK4 at dt between samples.

Forcing: the yaw disturbance is a sum of cosines whose phasors are rotated by
exp(i omega_e dt/2) every half step, so it is exact at every RK4 stage time at the cost of two
complex multiplications per component and step.

Signals at t_k (for metrics and traces) come from the first RK4 stage of step k, so they cost
nothing extra.  A replicate whose state stops being finite, whose cross-track error or yaw rate
exceeds the bounds, or which circles (heading relative to the path beyond 2 pi) is flagged with
its time and frozen: its derivatives are zeroed so it cannot produce overflows in the batch.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Callable

import numpy as np

from .observer import LESO, RK4_STABILITY
from .vessel import Ship, ShipBatch, ideal_rudder, servo
from .waves import YawForcing

PLANT = ("x", "y", "psi", "r", "delta")


def wrap(a):
    """Angle wrapped to [-pi, pi)."""
    return (a + np.pi) % (2 * np.pi) - np.pi


@dataclass
class Settings:
    """Integration settings. duration, dt, Ts [s]; bounds in SI units."""

    duration: float = 600.0
    dt: float = 0.1
    mode: str = "continuous"
    scheme: str = "etdrk4"
    Ts: float = 0.1
    diverge_xte: float = 1000.0  #: [m]
    diverge_r: float = np.deg2rad(30.0)  #: [rad/s]
    ramp: float = 0.0  #: build-up time of the disturbances [s]

    @property
    def n_steps(self) -> int:
        return int(round(self.duration / self.dt))

    @property
    def substeps(self) -> int:
        return int(round(self.Ts / self.dt)) if self.mode == "sampled" else 1


@dataclass
class Loop:
    """Everything one batch of replicates needs: the models and the per-replicate data."""

    ship: Ship  #: nominal ship (the controller's model, servo, speed)
    plant: ShipBatch  #: the truth: per-replicate coefficients, or a user's PlantModel
    track: object
    guidance: object
    controller: object
    forcing: YawForcing
    x0: np.ndarray  #: initial state (5, N): x, y, psi, r, delta
    w0: float = 100.0  #: ESO bandwidth [rad/s]
    current: tuple = (0.0, 0.0)  #: current velocity (north, east) [m/s]
    observer: LESO | None = field(default=None, init=False)

    def __post_init__(self):
        self.controller.bind(self.ship)
        if self.controller.uses_eso:
            self.observer = LESO(self.w0, self.ship.b)

    @property
    def N(self) -> int:
        return self.x0.shape[1]


class ClosedLoop:
    """Right-hand side and discrete updates of a :class:`Loop`; owns the state layout."""

    def __init__(self, loop: Loop):
        self.L = loop
        g, c = loop.guidance.n_states, loop.controller.n_states
        self.ig = slice(5, 5 + g)
        self.iz = slice(5 + g, 5 + g + (3 if loop.observer else 0))
        self.ic = slice(self.iz.stop, self.iz.stop + c)
        self.nx = self.ic.stop
        self.ideal_servo = loop.ship.T_E <= 0
        self.sigma = None
        #: ETD-RK4: the observer rows hold eps = z - (psi, r, 0) and rhs() gives only their input
        self.split = False

    def initial_state(self):
        L = self.L
        X = np.zeros((self.nx, L.N))
        X[:5] = L.x0
        self.sigma = L.track.initial_sigma(X[0], X[1])
        sig = self.signals(X, 0.0, init=True)
        X[self.ig] = L.guidance.init(sig)
        if L.observer:
            X[self.iz] = L.observer.init(X[2], X[3])
        sig = self.signals(X, 0.0, init=True)
        X[self.ic] = L.controller.init(sig)
        return X

    def signals(self, X, w, init=False):
        """Everything the autopilot computes from the state, without the derivatives."""
        L = self.L
        x, y, psi, r, delta = X[:5]
        fr = L.track.project(x, y, self.sigma)
        self.sigma = fr.sigma
        tx, ty = fr.tx, fr.ty
        vx, vy = self.velocity(psi)
        sig = SimpleNamespace(frame=fr, dy=fr.dy, psi_p=fr.psi_p, x=x, y=y, psi=psi, r=r, w=w,
                              b0=L.ship.b,
                              dy_dot=-vx * ty + vy * tx, vx=vx, vy=vy)
        sig.s_dot = (vx * tx + vy * ty) / (1 - fr.kappa * fr.dy)
        sig.psi_p_dot = fr.kappa * sig.s_dot
        if init:
            sig.psi_d, sig.psi_d_dot = fr.psi_p, sig.psi_p_dot
            sig.e1 = wrap(psi - sig.psi_d)
            sig.r_hat, sig.h_hat, sig.delta = r, 0.0 * r, delta
            if X.shape[0] > 5:
                self._autopilot(sig, X, with_controller=False)
            return sig
        self._autopilot(sig, X)
        return sig

    def _autopilot(self, sig, X, with_controller=True):
        L = self.L
        sig.psi_d, sig.psi_d_dot, sig.dg = L.guidance(sig, X[self.ig])
        sig.e1 = wrap(sig.psi - sig.psi_d)
        if L.observer:
            z = X[self.iz]
            sig.r_hat = z[1] + sig.r if self.split else z[1]
            sig.h_hat = z[2]
        else:
            sig.r_hat = sig.r
            sig.h_hat = -L.ship.a1 * sig.r - L.ship.a2 * sig.r ** 3
        if not with_controller:
            return
        sig.delta_E, sig.dc, sig.extras = L.controller(sig, X[self.ic])
        sig.delta = ideal_rudder(sig.delta_E, L.ship) if self.ideal_servo else X[4]

    def velocity(self, psi):
        """Ground velocity (north, east) [m/s]: surge U along psi plus the current."""
        L = self.L
        return L.ship.U * np.cos(psi) + L.current[0], L.ship.U * np.sin(psi) + L.current[1]

    def plant_rates(self, X, delta_E, w, out, v=None):
        """Plant derivatives into out[:5]; returns the rudder angle acting. ``v``: the ground
        velocity if the caller has it already."""
        L, P = self.L, self.L.plant
        psi, r = X[2], X[3]
        if self.ideal_servo:
            delta = ideal_rudder(delta_E, L.ship)
            out[4] = 0.0
        else:
            delta = X[4]
            out[4] = servo(delta, delta_E, L.ship)
        out[0], out[1] = v if v is not None else self.velocity(psi)
        out[2] = r
        out[3] = P.yaw_accel(r, delta, w)
        return delta

    def rhs(self, X, w, out):
        """Full continuous-mode derivative into ``out``; returns the signals."""
        sig = self.signals(X, w)
        sig.delta = self.plant_rates(X, sig.delta_E, w, out, (sig.vx, sig.vy))
        # views of the stage's rows: read (metrics, trace) before the next step rewrites them
        sig.r_dot = out[3]
        sig.delta_dot = None if self.ideal_servo else out[4]
        out[self.ig] = sig.dg
        if self.L.observer:
            obs = self.L.observer
            out[self.iz] = (obs.error_inputs(sig.delta, sig.r_dot) if self.split
                            else obs.derivative(X[self.iz], X[2], sig.delta))
        out[self.ic] = sig.dc
        return sig


class Forcing:
    """Phasor form of w(t) = ramp(t) [mean + sum c_i cos(omega_e,i t + phi_i)], advanced by half
    steps.  ramp(t) = (1 - cos(pi t / t_ramp)) / 2 for t < t_ramp, then 1: the sea builds up
    smoothly instead of striking a ship whose rudder and observer start from rest."""

    def __init__(self, f: YawForcing, dt: float, ramp: float = 0.0, with_elevation: bool = False):
        self.mean, self.c, self.a = f.mean, f.c, f.real.a if with_elevation else None
        self.Z = np.exp(1j * f.real.phi)
        self.R = np.exp(0.5j * dt * f.real.omega_e)
        self.active = self.c.size > 0 and np.any(self.c != 0)
        self.half, self.ramp, self.k = 0.5 * dt, ramp, 0
        self._cached = (-1, None)

    def gain(self):
        t = self.k * self.half
        return 0.5 * (1 - np.cos(np.pi * t / self.ramp)) if t < self.ramp else 1.0

    def value(self):
        """w at the current half step, computed once per half step (stage 4 and the next
        step's stage 1 share it)."""
        if self._cached[0] != self.k:
            g = self.gain()
            w = g * self.mean if not self.active else g * (self.mean + np.einsum("ij,ij->i", self.c, self.Z.real))
            self._cached = (self.k, w)
        return self._cached[1]

    def elevation(self):
        if self.a is None or not self.a.size:
            return 0.0
        return self.gain() * np.einsum("ij,ij->i", self.a, self.Z.real)

    def half_step(self):
        self.k += 1
        if self.Z.size:
            self.Z *= self.R


def mat3(M, v):
    """M @ v for a 3x3 matrix and (3, N) rows, written out: einsum or BLAS change the rounding
    with the batch size (caught by the batch = single-runs test)."""
    return np.stack([M[i, 0] * v[0] + M[i, 1] * v[1] + M[i, 2] * v[2] for i in range(3)])


def check_settings(loop: Loop, st: Settings):
    """Reject settings the scheme cannot integrate (one line naming the field and the range)."""
    if st.mode not in ("continuous", "sampled"):
        raise ValueError(f"sim.mode={st.mode!r}: allowed continuous, sampled")
    if st.mode == "sampled":
        m = st.Ts / st.dt
        if st.Ts < st.dt or abs(m - round(m)) > 1e-9:
            raise ValueError(f"sim.dt={st.dt}: must divide sim.Ts={st.Ts} (a whole number of steps per sample)")
    elif st.scheme not in ("rk4", "etdrk4"):
        raise ValueError(f"sim.scheme={st.scheme!r}: allowed rk4, etdrk4")
    elif st.scheme == "rk4" and loop.observer and loop.w0 * st.dt > RK4_STABILITY:
        raise ValueError(f"sim.dt={st.dt}: explicit RK4 of the ESO (w0={loop.w0}) needs "
                         f"dt <= {RK4_STABILITY / loop.w0:.4g} s; lower dt or w0, or use sim.scheme=etdrk4")


def simulate(loop: Loop, st: Settings, metrics, trace=None,
             progress: Callable[[float, float], None] | None = None):
    """Integrate a batch. ``metrics.update(sig, dt)`` sees the signals at every step
    (continuous) or sample (sampled) and returns the replicates to freeze (diverged or done);
    ``trace.update(sig)``, if given, records selected replicates."""
    check_settings(loop, st)
    cl = ClosedLoop(loop)
    X = cl.initial_state()
    X_init, sigma_init = X.copy(), cl.sigma.copy()
    N, h = loop.N, st.dt
    F = Forcing(loop.forcing, h, ramp=st.ramp, with_elevation=trace is not None)
    live = np.ones(N)
    k = [np.empty((cl.nx, N)) for _ in range(4)]
    n_steps, m = st.n_steps, st.substeps
    sampled = st.mode == "sampled"
    if sampled:
        Phi, Gamma, Lobs = loop.observer.discretise(st.Ts) if loop.observer else (None,) * 3
        Xa = np.empty((5, N))
    etd = not sampled and st.scheme == "etdrk4" and loop.observer is not None
    if etd:
        cl.split = True
        C = loop.observer.etd_coefficients(h)
        iz = cl.iz
        X[iz] -= np.stack((X[2], X[3], 0 * X[3]))  # z -> eps
    report = max(1, n_steps // 10)
    t0 = time.perf_counter()
    for n in range(n_steps + 1):
        w = F.value()
        if not sampled:
            sig = cl.rhs(X, w, k[0])
        if n % m == 0:
            if sampled:
                if loop.observer:
                    X[cl.iz] = LESO.correct(X[cl.iz], X[2], Lobs)
                sig = cl.signals(X, w)
                sig.r_dot = loop.plant.yaw_accel(X[3], sig.delta, w)
                sig.delta_dot = None if cl.ideal_servo else servo(X[4], sig.delta_E, loop.ship)
            sig.t = n * h
            if trace is not None:
                sig.eta = F.elevation()
                trace.update(sig)
            stop = metrics.update(sig, m * h)
            if stop is not None and stop.any():
                # frozen at their initial state: finite, and its derivatives are zeroed below
                live[stop] = 0.0
                X[:, stop] = X_init[:, stop]
                cl.sigma = np.where(stop, sigma_init, cl.sigma)
            if sampled:
                # the autopilot's own update: ESO prediction, guidance and controller forward Euler
                X[cl.ig] += st.Ts * sig.dg * live
                X[cl.ic] += st.Ts * sig.dc * live
                if loop.observer:
                    X[cl.iz] = LESO.predict(X[cl.iz], sig.delta, Phi, Gamma)
                delta_E = sig.delta_E
        if n == n_steps or not live.any():
            break
        if sampled:
            Xp = X[:5]
            cl.plant_rates(Xp, delta_E, w, k[0])
            F.half_step()
            wm = F.value()
            np.multiply(k[0][:5], 0.5 * h, out=Xa); Xa += Xp
            cl.plant_rates(Xa, delta_E, wm, k[1])
            np.multiply(k[1][:5], 0.5 * h, out=Xa); Xa += Xp
            cl.plant_rates(Xa, delta_E, wm, k[2])
            F.half_step()
            np.multiply(k[2][:5], h, out=Xa); Xa += Xp
            cl.plant_rates(Xa, delta_E, F.value(), k[3])
            X[:5] += (k[0][:5] + 2 * k[1][:5] + 2 * k[2][:5] + k[3][:5]) * ((h / 6) * live)
        elif etd:
            # Cox-Matthews ETD-RK4: RK4 on every row but the ESO's, exact linear part on those
            z = X[iz]
            Ez = mat3(C["E2"], z)
            F.half_step()
            wm = F.value()
            Xa = X + (0.5 * h) * k[0]
            za = Xa[iz] = Ez + mat3(C["P2"], k[0][iz])
            cl.rhs(Xa, wm, k[1])
            Xb = X + (0.5 * h) * k[1]
            Xb[iz] = Ez + mat3(C["P2"], k[1][iz])
            cl.rhs(Xb, wm, k[2])
            F.half_step()
            Xc = X + h * k[2]
            Xc[iz] = mat3(C["E2"], za) + mat3(C["P2"], 2 * k[2][iz] - k[0][iz])
            cl.rhs(Xc, F.value(), k[3])
            znew = (mat3(C["E"], z) + mat3(C["F1"], k[0][iz]) + mat3(C["F2"], k[1][iz] + k[2][iz])
                    + mat3(C["F3"], k[3][iz]))
            X += (k[0] + 2 * k[1] + 2 * k[2] + k[3]) * ((h / 6) * live)
            X[iz] = np.where(live > 0, znew, z)
        else:
            F.half_step()
            wm = F.value()
            cl.rhs(X + (0.5 * h) * k[0], wm, k[1])
            cl.rhs(X + (0.5 * h) * k[1], wm, k[2])
            F.half_step()
            cl.rhs(X + h * k[2], F.value(), k[3])
            X += (k[0] + 2 * k[1] + 2 * k[2] + k[3]) * ((h / 6) * live)
        if progress and (n + 1) % report == 0:
            progress((n + 1) / n_steps, time.perf_counter() - t0)
    if trace is not None:
        trace.flush()
    return metrics
