"""The standard figures of a run: python -m pipelines.plot RUN_DIR [--replicate K] [--ensemble N].

A job keeps metrics, not trajectories.  This reruns replicates of the job from its own resolved
``config.yaml`` (same seed, so the same numbers: a replicate depends only on the seed and its
index, not on the batch) and draws, into RUN_DIR/figures/:

- ``replicate_<K>.{png,pdf}``: the quick look's panels (``shipmc.reporting.quicklook``) of replicate K at
  full rate, at page width (7.16 in): the path over the track, the cross-track error (a divergence
  marked where it happened), the true, compass, filtered and desired headings, and the rudder
  angle with its command clipped to the gear's limit (the raw command is in the recording's events);
- with ``--ensemble N``, ``ensemble.{png,pdf}``: replicates 0..N-1 at once, the 5-95 % and 25-75 %
  bands and the median of the cross-track error and of the rudder angle over time; a replicate
  that diverged leaves the bands at its divergence and is counted in the title.

The run-in the metrics do not score (``metrics.run_in``) is shaded grey on every time axis.
Prints the figures it wrote and, for each replicate drawn, its cross-track RMS recomputed from the
trace over the scored window beside the job's metrics.csv value (they agree: the figure is of the
run that was measured).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from pipelines.args import ArgumentParser
from pipelines.common import PAGE, figure, save
from shipmc.assembly import build
from shipmc.base import labels
from shipmc.base.errors import ConfigError
from shipmc.reporting import quicklook
from shipmc.running import api
from shipmc.simulation.metrics import run_in
from shipmc.storage import files

PERCENTILES = (5, 25, 50, 75, 95)


def _trace(cfg, replicates, every: int = 1) -> pd.DataFrame:
    df = api.trace(cfg, replicates=list(replicates), every=every)
    return df[df.live > 0]  # up to a divergence (frozen after it)


def _name(cfg, run_dir: Path) -> str:
    """``ESO-BFTSM on YULONG``: the controller by its label (its config option, from Hydra's record
    of the job's choices), the ship by its display name."""
    hydra = run_dir / ".hydra" / "hydra.yaml"
    key = OmegaConf.select(OmegaConf.load(hydra), "hydra.runtime.choices.controller") if hydra.exists() else None
    target = cfg.controller.get("_target_")
    name = labels.label(key, target) if key else str(target).rsplit(".", 1)[-1]
    return f"{name} on {labels.ship(cfg.ship.name)}"


def replicate_figure(cfg, k: int, run_dir: Path, status=None) -> tuple[list[Path], pd.DataFrame]:
    """The quick look's panels (``shipmc.reporting.quicklook.panels``) of replicate ``k`` at full rate; with
    its metrics row ``status`` (status, t_diverged_s), a divergence is marked where it happened."""
    a = _trace(cfg, [k])
    fig, ax = figure(PAGE, 5.0, nrows=2, ncols=2)
    (path, xte), (head, rud) = ax
    quicklook.panels((path, xte, head, rud), cfg, {c: a[c].to_numpy() for c in a.columns}, build.make_track(cfg.track))
    if status is not None and status.status == "diverged":
        xte.plot(a.t.iloc[-1], a.dy.iloc[-1], "rx", ms=6, label=f"diverged at {status.t_diverged_s:g} s")
        xte.legend(loc="best", fontsize=6)
    fig.suptitle(f"replicate {k}: {_name(cfg, run_dir)}, Hs = {cfg.waves.Hs:g} m", fontsize=8)
    return save(fig, run_dir / files.FIGURES / f"replicate_{k:03d}.png"), a


def ensemble_figure(cfg, n: int, run_dir: Path, every: int) -> list[Path]:
    a = _trace(cfg, range(n), every=every)
    t = np.sort(a.t.unique())
    fig, (xte, rud) = figure(PAGE, 2.6, ncols=2)
    for axis, col, scale, unit in (
        (xte, "dy", 1.0, "cross-track error [m]"),
        (rud, "delta", np.rad2deg(1), "rudder [deg]"),
    ):
        wide = a.pivot(index="t", columns="replicate", values=col).reindex(t) * scale
        q = np.nanpercentile(wide.to_numpy(), PERCENTILES, axis=1)
        axis.fill_between(t, q[0], q[4], color="C0", alpha=0.18, lw=0, label="5-95 %")
        axis.fill_between(t, q[1], q[3], color="C0", alpha=0.35, lw=0, label="25-75 %")
        axis.plot(t, q[2], color="C0", label="median")
        axis.set(xlabel="t [s]", ylabel=unit)
    quicklook.shade_run_in(cfg, xte, rud)
    xte.legend(loc="best")
    diverged = n - int((a.groupby("replicate").t.max() >= t.max()).sum())
    fig.suptitle(f"{n} replicates ({diverged}/{n} diverged, left out after it): {_name(cfg, run_dir)}", fontsize=8)
    return save(fig, run_dir / files.FIGURES / "ensemble.png")


def main(argv=None) -> int:
    p = ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir", type=Path, help="a job folder (results/runs/<date>/<time>, or a sweep's job)")
    p.add_argument("--replicate", type=int, default=0)
    p.add_argument("--ensemble", type=int, default=0, metavar="N", help="also the bands of replicates 0..N-1")
    p.add_argument("--every", type=int, default=10, help="keep every n-th sample in the ensemble")
    args = p.parse_args(argv)
    f = args.run_dir / files.CONFIG
    try:
        cfg = files.read_config(args.run_dir)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    for name, value, top in (
        ("--replicate", args.replicate, cfg.mc.runs - 1),
        ("--ensemble", args.ensemble, cfg.mc.runs),
    ):
        if not 0 <= value <= top:
            print(
                f"error: {name}={value} is out of range: allowed 0 to {top} (mc.runs = {cfg.mc.runs})", file=sys.stderr
            )
            return 2
    (args.run_dir / files.FIGURES).mkdir(exist_ok=True)
    metrics = args.run_dir / files.METRICS
    m = pd.read_csv(metrics).set_index("replicate").loc[args.replicate] if metrics.exists() else None
    try:  # the folder's plug-ins are checked before anything of theirs is called (build.plugin)
        written, a = replicate_figure(cfg, args.replicate, args.run_dir, m)
    except ConfigError as e:
        print(f"error: {f}: {e}", file=sys.stderr)
        return 2
    if m is not None and m.status == "diverged":
        print(
            f"replicate {args.replicate}: diverged at {m.t_diverged_s:g} s ({m.diverged_reason}); its metrics are NaN"
        )
    elif m is not None:
        rms = np.sqrt(np.mean(a.dy[a.t >= run_in(cfg.metrics.get("run_in", 0.0), cfg.sim.duration)] ** 2))
        print(
            f"replicate {args.replicate}: cross-track RMS {rms:.6g} m from the trace, "
            f"{m.xte_rms_m:.6g} m in metrics.csv"
        )
    if args.ensemble:
        written += ensemble_figure(cfg, args.ensemble, args.run_dir, args.every)
    print("\n".join(map(str, written)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
