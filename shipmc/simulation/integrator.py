r"""Integrator: fixed-step time stepping of a :class:`~shipmc.simulation.loop.ClosedLoop` over a batch.

Three schemes behind one interface (:class:`Scheme`: ``sample`` the signals at step n, ``hold``
the autopilot's output after a sample, ``step`` from t_n to t_n + dt), selected by ``sim.mode``
and ``sim.scheme``:

``RK4`` (continuous, ``scheme=rk4``)
    guidance, observer and controller are evaluated inside every RK4 stage and integrated with the
    plant: the analog idealisation the paper simulates.  The explicit ESO limits the step to
    w0 dt <= 2.78 (dt <= 0.0278 s at w0 = 100 rad/s).
``ETDRK4`` (continuous, ``scheme=etdrk4``, the default)
    the same closed loop; the ESO's stiff linear part is integrated exactly (Cox-Matthews ETD-RK4
    in observer-error coordinates, classical RK4 on every other row), so the step is set by the
    plant and controller alone.  At w0 = 100 rad/s and the paper preset's dt = 0.25 s (w0 dt = 25)
    the scheme runs in its stiff, order-reduced regime: it converges, but not at fourth order
    (``python -m pipelines.bench --accuracy`` measures it against a fine reference).
``Sampled`` (``mode=sampled``)
    a digital autopilot (``shipmc.simulation.autopilot``) at sample time Ts (a whole multiple of dt): it
    samples the sensors, decides the order and holds it (zero-order hold) between samples; the
    plant is integrated by RK4 at dt between samples.

The environment's loads on the hull (``contracts.Loads``: the sea's through the hull, the wind's
on a 3-DOF hull) are evaluated once per step at its start and held over it (:func:`loads_at`).
Signals at t_k (for metrics and traces) come from the first RK4 stage of step k, so they cost
nothing extra.  A replicate that the metrics flag (diverged or done) is frozen in one place
(:func:`simulate`): its state is reset to a finite one and its increments are zeroed, so it can
neither overflow nor change the numbers of the rest of the batch.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from shipmc.base.batchmath import matvec, wrap
from shipmc.base.contracts import DECISIONS
from shipmc.environment.forcing import Forcing
from shipmc.plants.vessel import servo
from shipmc.simulation.autopilot import Autopilot, total_motion
from shipmc.simulation.loop import ClosedLoop, Loop


@dataclass
class Settings:
    """Integration settings (validated from ``sim`` by ``validation.validate``).
    duration, dt, Ts [s]; ramp [s]: build-up time of the disturbances."""

    duration: float
    dt: float
    mode: str  #: continuous | sampled
    scheme: str  #: rk4 | etdrk4 (continuous mode)
    Ts: float
    ramp: float

    @property
    def n_steps(self) -> int:
        return int(round(self.duration / self.dt))

    @property
    def substeps(self) -> int:
        return int(round(self.Ts / self.dt)) if self.mode == "sampled" else 1


class Scheme:
    """One time-stepping scheme. ``sample(X, w, n, loads)`` returns the signals at step n when it
    is a sample instant (else None); ``hold(X, sig, live)`` applies the autopilot's update after
    the metrics have seen a sample; ``step(X, F, live, loads)`` advances X by dt in place,
    increments scaled by ``live`` (0 for frozen replicates), the environment's ``loads`` held."""

    error_coordinates = False

    def __init__(self, loop: Loop, st: Settings):
        self.cl = ClosedLoop(loop, self.error_coordinates)
        self.loop, self.h = loop, st.dt
        self.sample_dt = st.dt
        self.k = None
        self.sigma_init = None

    def start(self):
        X = self.cl.initial_state()
        self.k = [np.empty((self.cl.nx, self.loop.N)) for _ in range(4)]
        self.sigma_init = self.cl.sigma.copy()
        return X

    def reset_warm_starts(self, stop):
        """The track-projection warm starts of the frozen replicates ``stop`` back to their start
        (the scheme owns every warm start; a frozen replicate's state is its initial one)."""
        self.cl.sigma = np.where(stop, self.sigma_init, self.cl.sigma)

    def sample(self, X, w, n, loads=None):
        return self.cl.rhs(X, w, self.k[0], loads)

    def hold(self, X, sig, live):
        pass

    def step(self, X, F, live, loads=None):
        raise NotImplementedError


class RK4(Scheme):
    """Classical RK4 on every row (continuous-time control)."""

    def step(self, X, F, live, loads=None):
        cl, k, h = self.cl, self.k, self.h
        F.half_step()
        wm = F.value()
        cl.rhs(X + (0.5 * h) * k[0], wm, k[1], loads)
        cl.rhs(X + (0.5 * h) * k[1], wm, k[2], loads)
        F.half_step()
        cl.rhs(X + h * k[2], F.value(), k[3], loads)
        X += (k[0] + 2 * k[1] + 2 * k[2] + k[3]) * ((h / 6) * live)


class ETDRK4(Scheme):
    """Cox-Matthews ETD-RK4: exact linear part on the ESO rows (error coordinates), RK4 on the
    rest (a loop without an ESO has no linear part: plain RK4)."""

    error_coordinates = True

    def __init__(self, loop, st):
        super().__init__(loop, st)
        self.C = loop.observer.etd_coefficients(st.dt)

    def start(self):
        X = super().start()
        X[self.cl.iz] -= np.stack((X[2], X[3], 0 * X[3]))  # z -> eps
        return X

    def step(self, X, F, live, loads=None):
        cl, k, h, C, iz = self.cl, self.k, self.h, self.C, self.cl.iz
        z = X[iz]
        Ez = matvec(C["E2"], z)
        F.half_step()
        wm = F.value()
        Xa = X + (0.5 * h) * k[0]
        za = Xa[iz] = Ez + matvec(C["P2"], k[0][iz])
        cl.rhs(Xa, wm, k[1], loads)
        Xb = X + (0.5 * h) * k[1]
        Xb[iz] = Ez + matvec(C["P2"], k[1][iz])
        cl.rhs(Xb, wm, k[2], loads)
        F.half_step()
        Xc = X + h * k[2]
        Xc[iz] = matvec(C["E2"], za) + matvec(C["P2"], 2 * k[2][iz] - k[0][iz])
        cl.rhs(Xc, F.value(), k[3], loads)
        znew = (
            matvec(C["E"], z)
            + matvec(C["F1"], k[0][iz])
            + matvec(C["F2"], k[1][iz] + k[2][iz])
            + matvec(C["F3"], k[3][iz])
        )
        X += (k[0] + 2 * k[1] + 2 * k[2] + k[3]) * ((h / 6) * live)
        X[iz] = np.where(live > 0, znew, z)


class Sampled(Scheme):
    """The digital autopilot (``autopilot.Autopilot``) at Ts = m dt, its order held on the gear;
    RK4 on the plant rows between samples.

    With sensors or a physical sea the autopilot sees the measured (and wave-filtered) pose; the
    signals returned for the metrics are then the truth: the true position's track frame and the
    total heading psi + psi_w, with the autopilot's decisions (``contracts.DECISIONS``)."""

    def __init__(self, loop, st):
        super().__init__(loop, st)
        self.m = st.substeps
        self.sample_dt = self.m * st.dt
        self.pilot = Autopilot(self.cl, st.Ts)
        self.rows = self.cl.truth.rows  # plant rows: x, y, psi, r, delta (u, v, ...)
        self.Xa = np.empty((self.rows, loop.N))
        self.order = None  #: this sample's order to the gear
        self.sigma_true = None  #: the warm start of the true pose's projection (the autopilot's is cl.sigma)

    def start(self):
        X = super().start()
        self.sigma_true = self.cl.sigma.copy()
        return X

    def reset_warm_starts(self, stop):
        super().reset_warm_starts(stop)
        self.sigma_true = np.where(stop, self.sigma_init, self.sigma_true)

    def _truth(self, sig, X, loads):
        """The metrics' signals: the true pose's track frame and kinematics, the autopilot's decisions."""
        cl, sea = self.cl, self.loop.sea
        psi, r = total_motion(X, sea)
        true = cl.geometry(X[0], X[1], psi, r, sig.w, self.sigma_true, cl.truth.states(X), loads=loads)
        self.sigma_true = true.frame.sigma
        return replace(
            true,
            **{f: getattr(sig, f) for f in DECISIONS},
            e1=wrap(psi - sig.psi_d),
            psi_meas=self.pilot.psi_meas,
            psi_hat=sig.psi,
            psi_w=sea.psi_w if sea is not None else None,
        )

    def sample(self, X, w, n, loads=None):
        if n % self.m:
            return None
        cl = self.cl
        sig, self.order = self.pilot.sample(X, w, loads)
        if self.pilot.measured:
            sig = self._truth(sig, X, loads)
        sig.r_dot = cl.truth.yaw_accel(X, sig.delta, w, loads)
        sig.delta_dot = None if cl.ideal_servo else servo(X[4], self.order, self.loop.ship)
        return sig

    def hold(self, X, sig, live):
        self.pilot.hold(X, sig, self.order, live)

    def step(self, X, F, live, loads=None):
        cl, k, h, Xa, dE, p = self.cl, self.k, self.h, self.Xa, self.pilot.delta_E, self.rows
        Xp = X[:p]
        cl.truth.rates(Xp, dE, F.value(), k[0], loads)
        F.half_step()
        wm = F.value()
        np.multiply(k[0][:p], 0.5 * h, out=Xa)
        Xa += Xp
        cl.truth.rates(Xa, dE, wm, k[1], loads)
        np.multiply(k[1][:p], 0.5 * h, out=Xa)
        Xa += Xp
        cl.truth.rates(Xa, dE, wm, k[2], loads)
        F.half_step()
        np.multiply(k[2][:p], h, out=Xa)
        Xa += Xp
        cl.truth.rates(Xa, dE, F.value(), k[3], loads)
        X[:p] += (k[0][:p] + 2 * k[1][:p] + 2 * k[2][:p] + k[3][:p]) * ((h / 6) * live)


def scheme(loop: Loop, st: Settings) -> Scheme:
    """The scheme ``sim.mode`` and ``sim.scheme`` select."""
    if st.mode == "sampled":
        return Sampled(loop, st)
    return ETDRK4(loop, st) if st.scheme == "etdrk4" and loop.observer is not None else RK4(loop, st)


class _Called:
    """A plug-in whose calls go through ``call`` (Python finds ``__call__`` on the type, so a
    bound method cannot be swapped on the instance); everything else passes through."""

    def __init__(self, obj, call):
        self._obj, self._call = obj, call

    def __call__(self, *a, **k):
        return self._call(*a, **k)

    def __getattr__(self, name):
        return getattr(self._obj, name)


def instrument(loop: Loop, sch: Scheme, F: Forcing, metrics, monitor, timer) -> None:
    """Route the calls of each stage of this batch through ``timer(stage, fn) -> fn`` (a
    profiler's wrapper, ``python -m pipelines.bench --profile``): sea, sensors, wave filter,
    navigation, projection (the track), guidance, controller, observer, plant (the truth's rates
    and yaw acceleration), kinematics (the closed loop's geometry), forcing, metrics, monitor.
    The wrappers replace this batch's instances' methods only; a wrapper that returns what ``fn``
    returns changes no number."""
    parts = (
        ("sea", loop.sea, ("update",)),
        ("sensors", loop.sensors, ("measure",)),
        ("wave filter", loop.wave_filter, ("update", "predict")),
        ("navigation", loop.navigation, ("update",)),
        ("projection", loop.track, ("project",)),
        ("observer", loop.observer, ("correct", "predict")),
        ("plant", sch.cl.truth, ("rates", "yaw_accel")),
        ("kinematics", sch.cl, ("geometry",)),
        ("forcing", F, ("value", "half_step")),
        ("metrics", metrics, ("update",)),
        ("monitor", monitor, ("update",)),
    )
    for stage, obj, names in parts:
        for name in names if obj is not None else ():
            setattr(obj, name, timer(stage, getattr(obj, name)))
    loop.guidance = _Called(loop.guidance, timer("guidance", loop.guidance.__call__))
    loop.controller = _Called(loop.controller, timer("controller", loop.controller.__call__))


def loads_at(loop: Loop, truth, X, t: float, gain):
    """The environment's loads on the hull at the state X and time t [s], to be held over the
    step: the wind's on a 3-DOF hull and the sea's through the hull (``gain``: its build-up)
    summed; None where there is neither."""
    loads = loop.hull_wind.loads(truth, X, t) if loop.hull_wind is not None else None
    if loop.sea is not None:
        sea = loop.sea.update(X, t, gain)
        loads = sea if loads is None else sea + loads
    return loads


def simulate(
    loop: Loop,
    st: Settings,
    metrics,
    monitor,
    trace=None,
    progress: Callable[[float, float], None] | None = None,
    timer: Callable[[str, Callable], Callable] | None = None,
):
    """Integrate a batch. At every sample instant (every step in continuous mode) ``monitor``
    (``shipmc.simulation.monitor.Monitor``) says which replicates diverged or are done (they are frozen) and
    which the metrics count, then ``metrics.update(sig, dt, counted)`` measures; ``trace.update(sig)``,
    if given, records selected replicates; ``timer``, if given, sees every stage's calls
    (:func:`instrument`)."""
    sch = scheme(loop, st)
    F = Forcing(loop.forcing, st.dt, ramp=st.ramp, with_elevation=trace is not None)
    if timer is not None:
        instrument(loop, sch, F, metrics, monitor, timer)
    X = sch.start()
    X_init = X.copy()
    live = np.ones(loop.N)
    n_steps = st.n_steps
    report = max(1, n_steps // 10)
    t0 = time.perf_counter()
    sea, truth = loop.sea, sch.cl.truth
    for n in range(n_steps + 1):
        loads = loads_at(loop, truth, X, n * st.dt, F.gain())
        sig = sch.sample(X, F.value(), n, loads)
        if sig is not None:
            sig.t, sig.live = n * st.dt, live
            if trace is not None:
                sig.eta = sea.eta if sea is not None else F.elevation()
                trace.update(sig)
            verdict = monitor.update(sig)
            metrics.update(sig, sch.sample_dt, verdict.counted)
            stop = verdict.freeze
            if stop.any():
                # frozen at their initial state: finite, and their increments are zeroed
                live[stop] = 0.0
                X[:, stop] = X_init[:, stop]
                sch.reset_warm_starts(stop)
            sch.hold(X, sig, live)
        if n == n_steps or not live.any():
            break
        sch.step(X, F, live, loads)
        if progress and (n + 1) % report == 0:
            progress((n + 1) / n_steps, time.perf_counter() - t0)
    if trace is not None:
        trace.flush()
    return metrics
