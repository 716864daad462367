"""The Hydra application: ``python -m shipmc`` runs one configuration as a Monte-Carlo batch.

Writes into its run folder (``results/runs/<date>/<time>/`` by default): ``metrics.csv`` (one row
per replicate), ``summary.csv`` (per metric statistics) and ``config.yaml`` (the resolved config).
"""
from __future__ import annotations

import logging
import math
import os
import sys
import time
from pathlib import Path

import hydra
import pandas as pd
from hydra.core.hydra_config import HydraConfig
from hydra.errors import InstantiationException
from omegaconf import DictConfig, OmegaConf

from . import aggregation, config, montecarlo

log = logging.getLogger("shipmc")
config.register()


class ConfigError(ValueError):
    """A config value outside its allowed range; str() is the one-line message."""


def _check(ok: bool, field: str, value, allowed: str):
    if not ok:
        raise ConfigError(f"{field}={value!r} is out of range: allowed {allowed}")


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def validate(cfg: DictConfig) -> None:
    """Range checks the schema's types cannot express (one line per problem, first one raised)."""
    s, mc, w, sh = cfg.sim, cfg.mc, cfg.waves, cfg.ship
    _check(_finite(w.Hs) and w.Hs >= 0, "waves.Hs", w.Hs, "a finite value >= 0 m (0 = calm sea)")
    _check(w.n_components >= 0, "waves.n_components", w.n_components, ">= 0")
    _check(0 < w.f_lo < w.f_hi, "waves.f_lo", w.f_lo, "0 < f_lo < f_hi")
    speed = sh.U if sh.speed is None else sh.speed
    _check(_finite(speed) and speed > 0, "ship.speed", speed, "> 0 m/s")
    for f in ("K", "T", "L", "B", "d"):
        _check(_finite(sh[f]) and sh[f] > 0, f"ship.{f}", sh[f], "> 0")
    _check(sh.T_E >= 0, "ship.T_E", sh.T_E, ">= 0 s (0 = ideal servo)")
    _check(0 < sh.delta_max_deg <= 90, "ship.delta_max_deg", sh.delta_max_deg, "(0, 90] deg")
    _check(sh.rate_max_deg_s > 0, "ship.rate_max_deg_s", sh.rate_max_deg_s, "> 0 deg/s")
    _check(_finite(s.duration_s) and s.duration_s > 0, "sim.duration_s", s.duration_s, "> 0 s")
    _check(_finite(s.dt_s) and 0 < s.dt_s <= s.duration_s, "sim.dt_s", s.dt_s, "0 < dt <= sim.duration_s")
    _check(s.mode in ("continuous", "sampled"), "sim.mode", s.mode, "continuous, sampled")
    if s.mode == "sampled":
        _check(_finite(s.Ts_s) and s.Ts_s >= s.dt_s, "sim.dt_s", s.dt_s, f"<= sim.Ts_s = {s.Ts_s} s")
        ratio = s.Ts_s / s.dt_s
        _check(abs(ratio - round(ratio)) < 1e-9, "sim.dt_s", s.dt_s,
               f"a whole fraction of sim.Ts_s = {s.Ts_s} s")
    _check(s.scheme in ("rk4", "etdrk4"), "sim.scheme", s.scheme, "rk4, etdrk4")
    w0 = cfg.controller.get("w0")
    if s.mode == "continuous" and s.scheme == "rk4" and w0 is not None:
        from .observer import RK4_STABILITY
        _check(w0 * s.dt_s <= RK4_STABILITY, "sim.dt_s", s.dt_s,
               f"<= {RK4_STABILITY / w0:.4g} s for the ESO bandwidth controller.w0 = {w0} rad/s "
               "(or sim.scheme=etdrk4)")
    _check(mc.runs >= 1, "mc.runs", mc.runs, ">= 1")
    _check(mc.batch >= 1, "mc.batch", mc.batch, ">= 1")
    _check(mc.workers >= 0, "mc.workers", mc.workers, ">= 0 (0 = automatic)")


def workers(cfg: DictConfig) -> int:
    """mc.workers, with 0 meaning all cores for a single run and 1 inside a multirun (whose
    launcher already runs one job per core)."""
    if cfg.mc.workers:
        return cfg.mc.workers
    multirun = HydraConfig.initialized() and str(HydraConfig.get().mode).endswith("MULTIRUN")
    return 1 if multirun else (os.cpu_count() or 1)


def _config_text(cfg: DictConfig) -> str:
    c = OmegaConf.to_container(cfg, resolve=True)
    c.pop("resume", None)
    return OmegaConf.to_yaml(c)


def run_job(cfg: DictConfig, out: Path) -> pd.DataFrame:
    """Validate, simulate, write metrics.csv, summary.csv and config.yaml into ``out``.

    With ``resume=true`` a folder that already holds this job's results (same config) is kept
    as it is and the job is skipped: re-running a killed sweep into its folder runs only the
    jobs that had not finished."""
    validate(cfg)
    montecarlo.build_loop(cfg, [0])  # construction errors (a bad route file...) here, not in a worker
    done = out / "metrics.csv"
    if cfg.get("resume") and done.exists():
        saved = (out / "config.yaml").read_text() if (out / "config.yaml").exists() else ""
        if saved != _config_text(cfg):
            raise ConfigError(f"resume=true: {out} holds results of a different config; "
                              "allowed: the same config, or a new folder")
        log.info("resume: %s is complete, skipped", out)
        return pd.read_csv(done)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    last = [-1]

    def progress(frac, _elapsed):
        pct = int(frac * 10) * 10
        if pct > last[0]:
            last[0] = pct
            log.info("%3d%% simulated (%.1f s)", pct, time.perf_counter() - t0)

    df = montecarlo.run(cfg, workers=workers(cfg), progress=progress, out=out)
    summary = aggregation.summarise(df)
    (out / "config.yaml.tmp").write_text(_config_text(cfg))
    os.replace(out / "config.yaml.tmp", out / "config.yaml")
    # summary before metrics: a job counts as finished when metrics.csv exists
    aggregation.write_csv(summary, out / "summary.csv")
    aggregation.write_csv(df, out / "metrics.csv")
    elapsed = time.perf_counter() - t0
    show = summary[summary.metric.isin(aggregation.HEADLINE)].set_index("metric")
    n_ok, n_div = int(show.n_ok.iloc[0]), int(show.n_diverged.iloc[0])
    print(f"\n{cfg.controller._target_.rsplit('.', 1)[-1]} on {cfg.ship.name}, Hs = {cfg.waves.Hs} m: "
          f"{len(df)} replicates, {n_ok} ok, {n_div} diverged, {cfg.sim.duration_s:g} s simulated "
          f"in {elapsed:.1f} s")
    print(show[["mean", "std", "p5", "p50", "p95", "n"]].to_string(float_format=lambda v: f"{v:.4g}"))
    rrds = sorted(out.glob("*.rrd"))
    if rrds:
        print(f"recordings: rerun {rrds[0]}" + (f" (and {len(rrds) - 1} more)" if len(rrds) > 1 else ""))
    print(f"results: {out}")
    return df


# an absolute path: with ``python -m`` Hydra would resolve a relative one as a Python module
@hydra.main(config_path=config.CONF_DIR, config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    try:
        run_job(cfg, Path(HydraConfig.get().runtime.output_dir))
    except (ConfigError, InstantiationException, ValueError) as e:
        # one line: the innermost message names the field (e.g. track.path=...: row 3 ...)
        while e.__cause__ is not None:
            e = e.__cause__
        msg = str(e).strip().splitlines()[-1] if str(e).strip() else type(e).__name__
        print(f"error: {msg}", file=sys.stderr)
        sys.exit(2)
