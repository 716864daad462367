"""Small helpers shared by test modules: test ships and settings stated here, independently of the
configs."""

import dataclasses

import numpy as np
from conftest import make_cfg

from shipmc import build
from shipmc.integrator import Settings
from shipmc.metrics import MetricSettings
from shipmc.vessel import Ship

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
