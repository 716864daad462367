"""Validation: range checks the schema's types cannot express, run once before anything runs.

Every check names the key as the user writes it, the value and the allowed range, e.g.
``waves.Hs=-2.0 is out of range: allowed a finite value >= 0 m (0 = calm sea)``; the CLI prints it
as one line with exit code 2, the Python API raises it as :class:`~shipmc.errors.ConfigError`.
"""

from __future__ import annotations

import dataclasses
import math
import re

from omegaconf import DictConfig, OmegaConf

from .config import RENAMED
from .errors import ConfigError
from .montecarlo import sensor_spec
from .observer import RK4_STABILITY


def _check(ok: bool, key: str, value, allowed: str):
    if not ok:
        raise ConfigError(f"{key}={value!r} is out of range: allowed {allowed}")


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def refuse_renamed(overrides) -> None:
    """Refuse an override of a key renamed by the unit rule, naming the new key."""
    for o in overrides:
        key = re.split(r"[=]", str(o), maxsplit=1)[0].lstrip("+~")
        if key in RENAMED:
            raise ConfigError(
                f"{key} was renamed {RENAMED[key]} (SI units are implicit in key names; "
                "only other units such as _deg, _deg_s, _pct are named)"
            )


#: keys whose value may be infinite (an unbounded track)
INFINITE_OK = {"track.length_x"}


def _numbers(node, prefix=""):
    """(key, value) of every float in a resolved config container."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _numbers(v, f"{prefix}{k}.")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _numbers(v, f"{prefix[:-1]}[{i}].")
    elif isinstance(node, float):
        yield prefix[:-1], node


def refuse_unknown_keys(node: DictConfig, path: str = "") -> None:
    """A key the schema does not declare (a typo added with Hydra's ``+key=``, which Hydra itself
    suggests) would be ignored silently: refuse it, naming the keys that exist."""
    t = OmegaConf.get_type(node)
    if dataclasses.is_dataclass(t):
        allowed = {f.name for f in dataclasses.fields(t)}
        for k in node.keys():
            if k not in allowed:
                where = path[:-1] or "the config"
                raise ConfigError(f"{path}{k}: no such key in {where} (its keys: {', '.join(sorted(allowed))})")
    for k in node.keys():
        child = node._get_node(k)
        if isinstance(child, DictConfig) and not child._is_none() and not child._is_missing():
            refuse_unknown_keys(child, f"{path}{k}.")


def validate(cfg: DictConfig) -> None:
    """Raise ConfigError for the first value out of its range."""
    refuse_unknown_keys(cfg)
    for key, v in _numbers(OmegaConf.to_container(cfg, resolve=True)):
        # a NaN anywhere (a gain, a threshold, a speed) would silently change the physics
        _check(not math.isnan(v) and (math.isfinite(v) or key in INFINITE_OK), key, v, "a finite number")
    s, mc, w, sh = cfg.sim, cfg.mc, cfg.waves, cfg.ship
    _check(_finite(w.Hs) and w.Hs >= 0, "waves.Hs", w.Hs, "a finite value >= 0 m (0 = calm sea)")
    _check(w.n_components >= 0, "waves.n_components", w.n_components, ">= 0")
    _check(0 < w.f_lo < w.f_hi, "waves.f_lo", w.f_lo, "0 < f_lo < f_hi")
    speed = sh.U if sh.speed is None else sh.speed
    _check(_finite(speed) and speed > 0, "ship.speed", speed, "> 0 m/s")
    for f in ("K", "T", "L", "B", "d"):
        _check(_finite(sh[f]) and sh[f] > 0, f"ship.{f}", sh[f], "> 0")
    _check(sh.T_E >= 0, "ship.T_E", sh.T_E, ">= 0 s (0 = ideal servo)")
    if sh.norrbin_beta is not None:
        _check(
            _finite(sh.norrbin_beta) and sh.norrbin_beta > 0,
            "ship.norrbin_beta",
            sh.norrbin_beta,
            "a finite value > 0, or null (1/K: a1 = 1/T)",
        )
    _check(0 < sh.delta_max_deg <= 90, "ship.delta_max_deg", sh.delta_max_deg, "(0, 90] deg")
    _check(sh.rate_max_deg_s > 0, "ship.rate_max_deg_s", sh.rate_max_deg_s, "> 0 deg/s")
    _check(_finite(s.duration) and s.duration > 0, "sim.duration", s.duration, "> 0 s")
    _check(_finite(s.dt) and 0 < s.dt <= s.duration, "sim.dt", s.dt, "0 < dt <= sim.duration")
    steps = s.duration / s.dt
    _check(
        abs(steps - round(steps)) < 1e-9 * max(1.0, steps),
        "sim.duration",
        s.duration,
        f"a whole number of steps sim.dt = {s.dt} s (it would simulate {round(steps) * s.dt:g} s)",
    )
    _check(sh.K_E > 0, "ship.K_E", sh.K_E, "> 0 (servo gain)")
    for key, v, allowed in (
        ("sim.diverge_xte", s.diverge_xte, "> 0 m"),
        ("sim.diverge_r_deg_s", s.diverge_r_deg_s, "> 0 deg/s"),
        ("metrics.xte_band", cfg.metrics.xte_band, "> 0 m"),
        ("metrics.s_band", cfg.metrics.s_band, "> 0 rad"),
    ):
        _check(v > 0, key, v, allowed)
    for key, v in (
        ("metrics.steady_after", cfg.metrics.steady_after),
        ("metrics.reversal_deadband_deg", cfg.metrics.reversal_deadband_deg),
        ("waves.ramp", w.ramp),
        ("wind.speed", cfg.wind.speed),
        ("current.speed", cfg.current.speed),
        ("mc.init_dy_std", mc.init_dy_std),
        ("mc.init_dpsi_std_deg", mc.init_dpsi_std_deg),
    ):
        _check(v >= 0, key, v, ">= 0")
    for k in ("K_pct", "T_pct", "alpha_pct"):
        v = mc.perturb[k]
        _check(0 <= v < 100, f"mc.perturb.{k}", v, "[0, 100) % (a factor 1 +- pct/100 must stay positive)")
        _check(
            v == 0 or sh.model in (None, "norrbin"),
            f"mc.perturb.{k}",
            v,
            f"0 with ship.model={sh.model} (the perturbation acts on the Norrbin plant only)",
        )
    if sh.model == "mmg":
        _check(sh.mmg is not None, "ship.model", sh.model, "mmg only for a ship with mmg parameters (ship=kvlcc2)")
    _check(mc.seed >= 0, "mc.seed", mc.seed, ">= 0 (numpy seeds are non-negative)")
    _check(s.mode in ("continuous", "sampled"), "sim.mode", s.mode, "continuous, sampled")
    if s.mode == "sampled":
        _check(_finite(s.Ts) and s.Ts >= s.dt, "sim.Ts", s.Ts, f">= sim.dt = {s.dt} s")
        ratio = s.Ts / s.dt
        _check(abs(ratio - round(ratio)) < 1e-9, "sim.Ts", s.Ts, f"a whole multiple of sim.dt = {s.dt} s")
    _check(s.scheme in ("rk4", "etdrk4"), "sim.scheme", s.scheme, "rk4, etdrk4")
    w0 = cfg.controller.get("w0")
    if s.mode == "continuous" and s.scheme == "rk4" and w0 is not None:
        _check(
            w0 * s.dt <= RK4_STABILITY,
            "sim.dt",
            s.dt,
            f"<= {RK4_STABILITY / w0:.4g} s for the ESO bandwidth controller.w0 = {w0} rad/s (or sim.scheme=etdrk4)",
        )
    for k in ("heading_std_deg", "rate_std_deg_s", "position_std", "heading_bias_std_deg", "position_period"):
        v = cfg.sensors[k]
        _check(_finite(v) and v >= 0, f"sensors.{k}", v, "a finite value >= 0")
    _check(_finite(s.Ts) and s.Ts > 0, "sim.Ts", s.Ts, "> 0 s")
    measured = w.yaw_model == "physical" or cfg.wave_filter.kind != "none" or sensor_spec(cfg).noisy
    _check(
        not measured or s.mode == "sampled",
        "sim.mode",
        s.mode,
        "sampled with a physical sea, noisy sensors or a wave filter (the autopilot samples them)",
    )
    _check(
        cfg.wave_filter.kind in ("none", "kalman", "notch"),
        "wave_filter.kind",
        cfg.wave_filter.kind,
        "none, kalman, notch",
    )
    _check(_finite(w.transfer_update) and w.transfer_update > 0, "waves.transfer_update", w.transfer_update, "> 0 s")
    _check(mc.runs >= 1, "mc.runs", mc.runs, ">= 1")
    _check(mc.batch >= 1, "mc.batch", mc.batch, ">= 1")
    _check(mc.workers >= 0, "mc.workers", mc.workers, ">= 0 (0 = automatic)")
