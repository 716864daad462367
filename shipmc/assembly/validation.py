"""Validation: range checks the schema's types cannot express, run once before anything runs.

Every check names the key as the user writes it, the value and the allowed range, e.g.
``waves.Hs=-2.0 is out of range: allowed [0, 20] m (0 = calm sea)``; the CLI prints it
as one line with exit code 2, the Python API raises it as :class:`~shipmc.base.errors.ConfigError`.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
import typing
from enum import Enum
from pathlib import Path

from omegaconf import DictConfig, ListConfig, OmegaConf

from shipmc.assembly.build import (
    make_sea_model,
    make_ship,
    make_spectrum,
    make_track,
    mmg_params,
    norrbin_truth,
    plugin_class,
    sensor_spec,
)
from shipmc.assembly.config import MOVED, RENAMED
from shipmc.base.errors import ConfigError
from shipmc.base.ranges import range_of
from shipmc.control.observer import RK4_STABILITY
from shipmc.environment import windload
from shipmc.environment.waves import encounter_frequency
from shipmc.plants.mmg import MMG, MMGParams

MAX_STEPS = 1e8


def _check(ok: bool, key: str, value, allowed: str):
    if not ok:
        if isinstance(value, Enum):  # a setting's choice, quoted as the string it was given as
            value = value.value
        raise ConfigError(f"{key}={value!r} is out of range: allowed {allowed}")


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


#: options that are gone, and what says the same now
REMOVED_OPTIONS = {
    "scenario=physical": "the physical sea is the default (conf/config.yaml): leave scenario out",
    "waves.yaw_model=physical": "the sea acting through the hull is waves.sea (waves=physical sets it)",
}


def refuse_renamed(overrides) -> None:
    """Refuse an override of a key renamed by the unit rule, naming the new key, and an option
    that is gone, saying what replaces it."""
    for o in overrides:
        line = str(o).lstrip("+~")
        if line in REMOVED_OPTIONS:
            raise ConfigError(f"{line}: no such option; {REMOVED_OPTIONS[line]}")
        key = re.split(r"[=]", str(o), maxsplit=1)[0].lstrip("+~")
        if key in MOVED:
            raise ConfigError(f"{key} moved to {MOVED[key]} (the physical sea's own settings, waves/sea=hull)")
        if key in RENAMED:
            raise ConfigError(
                f"{key} was renamed {RENAMED[key]} (SI units are implicit in key names; "
                "only other units such as _deg, _deg_s, _pct are named)"
            )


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


def no_such_key(key: str, keys) -> str:
    """``waves.chi: no such key; did you mean waves.chi_deg?``: the nearest of ``keys`` (full dotted
    names) in the same group (a key the typo begins or ends, then by similarity of the last part),
    else over all keys; where none is near, the group's keys."""
    group, _, leaf = key.rpartition(".")
    # Hydra's own keys (_target_, _convert_) are not settings a user would mean
    siblings = [k for k in keys if k.rpartition(".")[0] == group and not k.rpartition(".")[2].startswith("_")]

    def score(k: str) -> tuple[bool, float]:
        other = k.rpartition(".")[2].lower()
        return other.startswith(leaf.lower()) or leaf.lower().startswith(other), difflib.SequenceMatcher(
            None, leaf.lower(), other
        ).ratio()

    near = [k for k in sorted(siblings, key=score, reverse=True) if score(k)[0] or score(k)[1] >= 0.6][:3]
    near = near or difflib.get_close_matches(key, list(keys), n=3, cutoff=0.8)
    if near:
        return f"{key}: no such key; did you mean {' or '.join(near)}?"
    leaves = sorted(k.rpartition(".")[2] for k in siblings)
    return f"{key}: no such key in {group or 'the config'} (its keys: {', '.join(leaves)})"


def keys_of(node, prefix: str = "") -> list[str]:
    """Every key of a config, dotted (``waves.chi_deg``), groups included."""
    out = []
    for k in node.keys():
        out.append(f"{prefix}{k}")
        child = node._get_node(k)
        if isinstance(child, DictConfig) and not child._is_none() and not child._is_missing():
            out += keys_of(child, f"{prefix}{k}.")
    return out


def refuse_unknown_keys(node: DictConfig, path: str = "") -> None:
    """A key the schema does not declare (a typo added with Hydra's ``+key=``, which Hydra itself
    suggests) would be ignored silently: refuse it, naming the keys that exist."""
    t = OmegaConf.get_type(node)
    if dataclasses.is_dataclass(t):
        allowed = {f.name for f in dataclasses.fields(t)}
        for k in node.keys():
            if k not in allowed:
                raise ConfigError(no_such_key(f"{path}{k}", [f"{path}{a}" for a in allowed]))
    for k in node.keys():
        child = node._get_node(k)
        if isinstance(child, DictConfig) and not child._is_none() and not child._is_missing():
            refuse_unknown_keys(child, f"{path}{k}.")


def check_declared(node: DictConfig, path: str = "", checked: set | None = None) -> set:
    """Check every field whose schema declares a range (``shipmc.base.ranges``) against it, in the
    order of the config; returns the keys checked."""
    checked = set() if checked is None else checked
    t = OmegaConf.get_type(node)
    if dataclasses.is_dataclass(t):
        for name, hint in typing.get_type_hints(t, include_extras=True).items():
            r = range_of(hint)
            if r is None or name not in node:
                continue
            child = node._get_node(name)
            if child._is_missing() or child._is_none():
                continue
            v = node[name]
            if isinstance(v, DictConfig):  # {key: number}: each value in the range
                for k, x in v.items():
                    _check(r.allows(x), f"{path}{name}.{k}", x, r.text())
            else:
                values = list(v) if isinstance(v, ListConfig) else [v]
                shown = OmegaConf.to_container(v) if isinstance(v, ListConfig) else v
                for x in values:
                    _check(r.allows(x), f"{path}{name}", shown, r.text())
            checked.add(f"{path}{name}")
    for k in node.keys():
        child = node._get_node(k)
        if isinstance(child, DictConfig) and not child._is_none() and not child._is_missing():
            check_declared(child, f"{path}{k}.", checked)
    return checked


def validate(cfg: DictConfig) -> None:
    """Raise ConfigError for the first value out of its range: the declared ranges first, then
    NaN or inf in any other number (a plug-in's own parameters), then the checks that relate keys."""
    refuse_unknown_keys(cfg)
    declared = check_declared(cfg)
    for key, v in _numbers(OmegaConf.to_container(cfg, resolve=True)):
        if key.split("[")[0] in declared:
            continue
        # a NaN anywhere (a gain, a threshold, a speed) would silently change the physics
        _check(math.isfinite(v), key, v, "a finite number")
    s, mc, w, sh = cfg.sim, cfg.mc, cfg.waves, cfg.ship
    _check(0 < w.f_lo < w.f_hi, "waves.f_lo", w.f_lo, "0 < f_lo < f_hi")
    # the spectrum's peak frequency goes as Hs^-1/2: a vanishing sea is a calm one (Hs = 0)
    _check(w.Hs == 0 or w.Hs >= 0.01, "waves.Hs", w.Hs, "0 (calm sea) or >= 0.01 m")
    sp = w.get("spectrum")
    if sp is not None and sp.get("Hs") is not None:  # the spectrum's own, where given apart from waves.Hs
        _check(sp.Hs == 0 or sp.Hs >= 0.01, "waves.spectrum.Hs", sp.Hs, "0 (calm sea) or >= 0.01 m")
    _check(_finite(s.dt) and 0 < s.dt <= s.duration, "sim.dt", s.dt, "0 < dt <= sim.duration")
    steps = s.duration / s.dt
    # a bound on cost: 1e8 steps are 116 days of ship time at 0.1 s, hours of computing
    _check(
        steps <= MAX_STEPS,
        "sim.duration",
        s.duration,
        f"at most {MAX_STEPS:.0e} steps of sim.dt = {s.dt} s (sim.duration / sim.dt = {steps:.3g})",
    )
    _check(
        abs(steps - round(steps)) < 1e-9 * max(1.0, steps),
        "sim.duration",
        s.duration,
        f"a whole number of steps sim.dt = {s.dt} s (it would simulate {round(steps) * s.dt:g} s)",
    )
    # a window of a few samples makes its RMS the last sample (RMS = max): the steady window and
    # the scored one after the run-in keep the last tenth of the run at least
    for key in ("steady_after", "run_in"):
        v = cfg.metrics[key]
        _check(
            v is None or v <= 0.9 * s.duration,
            f"metrics.{key}",
            v,
            f"<= 0.9 sim.duration = {0.9 * s.duration:g} s (a window of the last tenth of the run at least), or null",
        )
    _check_consistency(cfg)
    for k in ("K_pct", "T_pct", "alpha_pct"):
        v = mc.perturb[k]
        _check(
            v == 0 or norrbin_truth(sh),
            f"mc.perturb.{k}",
            v,
            f"0 with ship.model={sh.model} (the perturbation acts on the Norrbin plant only)",
        )
    if sh.model == "mmg":
        _check(
            sh.mmg is not None or sh.get("mmg_data") is not None,
            "ship.model",
            sh.model,
            "mmg only for a ship with mmg parameters or mmg_data (ship=kvlcc2, esso_osaka)",
        )
    if s.mode == "sampled":
        _check(_finite(s.Ts) and s.Ts >= s.dt, "sim.Ts", s.Ts, f">= sim.dt = {s.dt} s")
        ratio = s.Ts / s.dt
        _check(abs(ratio - round(ratio)) < 1e-9, "sim.Ts", s.Ts, f"a whole multiple of sim.dt = {s.dt} s")
        # the autopilot's samples cover the run: a Ts beyond the duration computes no metric, and
        # a duration that is not a whole number of samples would end between two of them
        _check(s.Ts <= s.duration, "sim.Ts", s.Ts, f"<= sim.duration = {s.duration} s")
        samples = s.duration / s.Ts
        _check(
            abs(samples - round(samples)) < 1e-9 * max(1.0, samples),
            "sim.duration",
            s.duration,
            f"a whole number of autopilot samples sim.Ts = {s.Ts} s",
        )
    # a DSC filter faster than the controller's step is a numerical instability, not a controller
    tau, step = cfg.controller.get("tau"), s.Ts if s.mode == "sampled" else s.dt
    if isinstance(tau, int | float):
        _check(tau >= step, "controller.tau", tau, f">= the control step {step:g} s")
    w0 = cfg.controller.get("w0")
    if s.mode == "continuous" and s.scheme == "rk4" and w0 is not None:
        _check(
            w0 * s.dt <= RK4_STABILITY,
            "sim.dt",
            s.dt,
            f"<= {RK4_STABILITY / w0:.4g} s for the ESO bandwidth controller.w0 = {w0} rad/s (or sim.scheme=etdrk4)",
        )
    _check(
        w.get("sea") is None or w.yaw_model == "none",
        "waves.yaw_model",
        w.yaw_model,
        "none with waves.sea (the sea acts through the hull; waves.sea=null for a calibrated sea)",
    )
    for k in ("velocity_std", "velocity_gm_std"):  # errors of a velocity the receiver does not output
        _check(
            cfg.sensors.velocity or not cfg.sensors[k], f"sensors.{k}", cfg.sensors[k], "0 unless sensors.velocity=true"
        )
    measured = (
        w.get("sea") is not None
        or cfg.wave_filter.kind != "none"
        or sensor_spec(cfg).noisy
        or cfg.sensors.position_filter_wn > 0
        or cfg.autopilot.yaw_deadband_deg > 0
        or cfg.autopilot.rudder_deadband_deg > 0
    )
    _check(
        not measured or s.mode == "sampled",
        "sim.mode",
        s.mode,
        "sampled with a physical sea, noisy sensors, a wave filter, a position filter or an autopilot deadband "
        "(the digital autopilot has them)",
    )


def eso_bandwidth_limit(cfg: DictConfig, psi0: float) -> float | None:
    """On the physical sea, a third of its peak encounter frequency on the initial course (psi0 [rad]
    the initial heading) [rad/s]: the highest ESO bandwidth ``controller.w0`` that leaves the
    wave-frequency yaw to the wave filter (above it the observer takes the waves for a disturbance
    to cancel, and the rudder answers them); None on any other sea."""
    w = cfg.waves
    if w.Hs <= 0 or w.get("sea") is None:
        return None
    beta = math.remainder(math.radians(w.chi_deg) - psi0, 2 * math.pi)
    return abs(float(encounter_frequency(make_spectrum(w).peak_frequency, make_ship(cfg.ship).U, beta))) / 3


def advisories(cfg: DictConfig, psi0: float) -> list[str]:
    """Warnings (not refusals) on a valid config, psi0 [rad] the initial heading: the ESO's bandwidth
    ``controller.w0`` above :func:`eso_bandwidth_limit`; a ship faster than its hydrodynamic data."""
    out, w, ship = [], cfg.waves, make_ship(cfg.ship)
    # a controller configured without its ESO (backstepping_noeso) keeps a w0 it does not use
    w0 = cfg.controller.get("w0") if cfg.controller.get("use_eso", True) else None
    limit = eso_bandwidth_limit(cfg, psi0)
    if w0 is not None and limit is not None and w0 > limit:
        out.append(
            f"controller.w0={w0:.3g} rad/s is above a third of the sea's peak encounter frequency on the "
            f"initial course ({3 * limit:.3g} rad/s / 3 = {limit:.3g}): the ESO will take wave-frequency yaw for "
            "a disturbance"
        )
    model = make_sea_model(w)
    if model is not None and hasattr(model, "advisories"):
        out += model.advisories(ship)
    return out


def _check_consistency(cfg: DictConfig) -> None:
    """Values each inside its range whose combination means nothing: a ship wider than long, speed
    tables that cannot be interpolated, MMG coefficients of another hull, a start already beyond the
    divergence limits (every replicate would count as a controller failure at t = 0), a recorded
    replicate twice or one the job does not run."""
    sh, s, rc = cfg.ship, cfg.sim, cfg.record
    _check(sh.B < sh.L, "ship.B", sh.B, f"< ship.L = {sh.L} m")
    _check(sh.d < sh.B, "ship.d", sh.d, f"< ship.B = {sh.B} m")
    # main dimensions of a hull (catamaran demihulls reach L/B 15, barges B/d 10): beyond, the
    # sea's Froude-Krylov and drift formulas and the Clarke derivatives mean nothing
    _check(sh.L / sh.B <= 30, "ship.B", sh.B, f">= ship.L / 30 = {sh.L / 30:.4g} m (L/B <= 30)")
    _check(sh.B / sh.d <= 20, "ship.d", sh.d, f">= ship.B / 20 = {sh.B / 20:.4g} m (B/d <= 20)")
    if sh.table_U is not None:
        U = list(sh.table_U)
        _check(all(a < b for a, b in zip(U, U[1:])), "ship.table_U", U, "increasing speeds")
        for k in ("table_K", "table_T", "table_n3"):
            t = sh.get(k)
            _check(t is None or len(t) == len(U), f"ship.{k}", t, f"one value per ship.table_U speed ({len(U)})")
    _check(sh.windage in windload.TYPES, "ship.windage", sh.windage, ", ".join(windload.TYPES))
    if sh.get("mmg_fit"):
        hints = typing.get_type_hints(MMGParams, include_extras=True)
        coefficients = [f"ship.mmg_fit.{k}" for k, h in hints.items() if range_of(h) is not None]
        for k, v in sh.mmg_fit.items():
            r = range_of(hints.get(k))
            if r is None:  # a coefficient the plant does not have would be ignored silently
                raise ConfigError(no_such_key(f"ship.mmg_fit.{k}", coefficients))
            _check(r.allows(v), f"ship.mmg_fit.{k}", v, r.text())
    # read once where the plant needs them: a missing coefficient file is one line now
    params = mmg_params(sh) if sh.model == "mmg" or sh.get("mmg") is not None else None
    if params is not None:
        hull = sh.Cb * sh.L * sh.B * sh.d
        _check(
            abs(params.nabla / hull - 1) <= 0.1,
            "ship.mmg.nabla",
            params.nabla,
            f"within 10 % of the ship's Cb L B d = {hull:.6g} m^3 (MMG coefficients belong to one hull)",
        )
    if sh.model == "mmg" and params is not None:  # a propeller that cannot push: one line now
        MMG(params).bind(make_ship(sh))
    if sh.hydro is not None:
        ok = sh.hydro == "s175" or Path(sh.hydro).expanduser().is_file()
        _check(ok, "ship.hydro", sh.hydro, "s175 or an existing MSS vessel .mat file")
    # every plug-in node's class against its contract before anything it names is called (the
    # track and waves.sea are built below, through the same check)
    for kind in ("controller", "guidance", "ship.model", "waves.spectrum", "waves.yaw_model"):
        node = OmegaConf.select(cfg, kind)
        if isinstance(node, DictConfig):
            plugin_class(node, kind)
    model = make_sea_model(cfg.waves)  # a bad node, or a hull database that is none, is one line now
    if model is not None and hasattr(model, "hull"):
        model.hull(make_ship(sh))  # a file that is no vessel: one line now
    if getattr(model, "speed_loss", False):  # a plant that holds its surge would not slow down
        _check(
            sh.model in (None, "norrbin", "mmg") or isinstance(sh.model, DictConfig),
            "ship.model",
            sh.model,
            "norrbin, mmg or a plug-in with waves.sea.speed_loss=true (clarke holds its surge at U)",
        )
    # the track now (a bad route file of one swept value is found before any job runs), and one
    # at least as long as the ship: a route given in degrees or a vanishing lap ends at once
    track = make_track(cfg.track)
    length = track.length
    if not length >= sh.L:
        raise ConfigError(
            f"track: {length:.3g} m long, shorter than the ship (ship.L = {sh.L} m); allowed: a track at "
            "least as long as the ship (waypoints in metres, not degrees)"
        )
    # the start inside the divergence limit at 4 standard deviations of its spread
    _check(
        4 * cfg.mc.init_dy_std < s.diverge_xte,
        "mc.init_dy_std",
        cfg.mc.init_dy_std,
        f"< sim.diverge_xte / 4 = {s.diverge_xte / 4:g} m",
    )
    init = s.init
    # a start off the track's ends is projected onto its end point, kilometres away
    _check(
        track.sigma_start <= init.sigma0 <= track.sigma_end,
        "sim.init.sigma0",
        init.sigma0,
        f"on the track: [{track.sigma_start:g}, {track.sigma_end:g}]",
    )
    _check(abs(init.dy) < s.diverge_xte, "sim.init.dy", init.dy, f"|dy| < sim.diverge_xte = {s.diverge_xte} m")
    _check(
        abs(init.r_deg_s) < s.diverge_r_deg_s,
        "sim.init.r_deg_s",
        init.r_deg_s,
        f"|r| < sim.diverge_r_deg_s = {s.diverge_r_deg_s} deg/s",
    )
    if rc.sink != "none":
        reps = list(rc.replicates)
        _check(len(set(reps)) == len(reps), "record.replicates", reps, "distinct replicates")
        _check(all(r < cfg.mc.runs for r in reps), "record.replicates", reps, f"replicates < mc.runs = {cfg.mc.runs}")
