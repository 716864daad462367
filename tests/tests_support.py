"""Small helpers shared by test modules: test ships and settings stated here, independently of the
configs, and a calm closed loop with a recorder of its signals."""

import dataclasses

import numpy as np
from conftest import make_cfg

from shipmc.assembly import build
from shipmc.control.guidance import TanhGuidance
from shipmc.control.tracks import Sinusoid
from shipmc.environment.waves import PiersonMoskowitz, SeaState, realise, yaw_forcing
from shipmc.plants.vessel import Ship
from shipmc.simulation.integrator import Settings, simulate
from shipmc.simulation.loop import Loop
from shipmc.simulation.metrics import Metrics, MetricSettings
from shipmc.simulation.monitor import Monitor

#: the usual servo of this literature: K_E = 1, T_E = 2.5 s, 35 deg, 3 deg/s
SERVO = dict(K_E=1.0, T_E=2.5, delta_max=np.deg2rad(35.0), rate_max=np.deg2rad(3.0))


def yulong(**kw) -> Ship:
    """YULONG as the paper gives it (L, B, d, Cb, U, K, T, alpha), with :data:`SERVO`."""
    return Ship("yulong", 126, 20.8, 8.0, 0.681, 7.2, 0.478, 216, 30, **{**SERVO, **kw})


def sim_settings(duration, dt, **kw) -> Settings:
    """Continuous-time ETD-RK4 settings without a sea build-up."""
    return Settings(**{**dict(duration=duration, dt=dt, mode="continuous", scheme="etdrk4", Ts=dt, ramp=0.0), **kw})


def metric_settings(cfg=None, **kw) -> MetricSettings:
    """The metric settings of ``cfg`` (default config if None), with fields replaced by ``kw``."""
    return dataclasses.replace(build.metric_settings(cfg if cfg is not None else make_cfg()), **kw)


def cfg_waves(spectrum: str):
    return make_cfg(f"waves/spectrum={spectrum}", "waves.Hs=4")


class Constant:
    """A controller that holds delta_E (tests only)."""

    n_states, uses_eso = 0, False

    def __init__(self, delta_E):
        self.delta_E = delta_E

    def bind(self, ship):
        return self

    def init(self, sig):
        return np.zeros((0, sig.e1.shape[0]))

    def __call__(self, sig, states):
        return np.full_like(sig.e1, self.delta_E), states, {}


class Recorder:
    """Keeps every signal named in ``keys`` (extras included)."""

    def __init__(self, keys):
        self.keys, self.rows = keys, {k: [] for k in keys}

    def update(self, sig):
        for k in self.keys:
            v = sig.extras[k] if k in getattr(sig, "extras", {}) else getattr(sig, k)
            self.rows[k].append(np.array(v, float).copy())

    def flush(self):
        pass

    def __getitem__(self, k):
        return np.array(self.rows[k])


def calm_loop(ship, controller, N=1, dpsi=0.0):
    calm = SeaState(PiersonMoskowitz(0.0), chi=0.0)
    real = realise(calm, ship.U, [np.random.default_rng(i) for i in range(N)])
    forcing = yaw_forcing("none", real, calm, ship, ship.b)
    x0 = np.zeros((5, N))
    x0[2] = np.arctan(300 * 2 * np.pi / 5000) + dpsi
    one = np.ones(N)
    return Loop(
        ship=ship,
        plant=ship.perturbed(one, one, one),
        track=Sinusoid(),
        guidance=TanhGuidance(),
        controller=controller,
        forcing=forcing,
        x0=x0,
    )


def measured(loop, ms: MetricSettings, uses_eso: bool = True):
    """(the metric accumulators, the monitor) of ``loop`` with the settings ``ms``, as
    ``simulate`` takes them."""
    return Metrics(loop.N, loop.ship, loop.track, ms, uses_eso), Monitor(
        loop.N, loop.track, ms.diverge_xte, ms.diverge_r
    )


def run(loop, st, rec):
    """Simulate with divergence detection off."""
    m, mon = measured(loop, metric_settings(diverge_xte=1e9), loop.observer is not None)
    simulate(loop, st, m, mon, trace=rec)
    return m
