"""The quick look: a figure of the job, drawn from what the job integrated (no second simulation).

Each batch keeps a trace of its replicates below :data:`ENSEMBLE` (the first 64), one sample a
second (:func:`trace_for`), and saves it into the job folder (``files.quicklook_part``); once the
metrics are written the job draws ``quicklook.png`` from the parts (:func:`draw`) and removes them.
``record.quicklook=false`` (and ``record=none``) draws none.  Its four panels, each with the run-in
the metrics do not score shaded grey (``metrics.run_in``):

- the track and the path of the job's first recorded replicate (``record.replicates[0]``, else 0),
  east stretched so that a few metres off the track show;
- its cross-track error over the ensemble's 5-95 % band and median; a replicate that diverged is
  marked with a red x where it did, and counted in the panel's title;
- its heading: the true heading (on the physical sea with its wave-frequency yaw, docs/model.md), the
  compass (``psi_meas``: that plus the sensor's error), the autopilot's filtered heading
  (``psi_hat``) and the desired one;
- its rudder angle and the command clipped to the gear's limit, over the ensemble's band.

``pipelines.plot`` draws the same panels (:func:`panels`) from a full-rate rerun of one replicate.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from shipmc.assembly.build import make_track
from shipmc.simulation.metrics import run_in
from shipmc.simulation.tracing import Trace
from shipmc.storage import files

#: replicates 0 .. ENSEMBLE-1 are kept for the quick look's bands (memory: 64 x 750 samples)
ENSEMBLE = 64
EVERY_S = 1.0  #: the quick look's sample interval [s]
PAGE = 7.16  #: figure width [in] (an IEEE page)
#: the signals the panels draw (a part holds only these: 4.6 MB for the default job's 64 x 751)
DRAWN = ("x", "y", "dy", "sigma", "psi", "psi_meas", "psi_hat", "psi_d", "delta", "delta_E", "live")


def trace_for(cfg, indices) -> Trace | None:
    """The quick look's trace of a batch of replicates ``indices``: those below ENSEMBLE, a
    sample every EVERY_S (None when the batch has none or the job draws no quick look)."""
    rc = cfg.get("record")
    if rc is None or not rc.get("quicklook", False):
        return None
    pos = [i for i, r in enumerate(np.asarray(indices)) if r < ENSEMBLE]
    if not pos:
        return None
    step = cfg.sim.Ts if cfg.sim.mode == "sampled" else cfg.sim.dt
    return Trace(pos, every=max(1, round(EVERY_S / step)))


def save_part(out: Path, indices, trace: Trace) -> None:
    """A batch's part of the quick look, into the job folder."""
    reps = np.asarray(indices)[trace.idx]
    path = files.quicklook_part(out, int(reps[0]))
    path.parent.mkdir(exist_ok=True)
    a = trace.arrays()
    files.write_atomic(path, lambda tmp: np.savez(tmp, replicate=reps, t=a["t"], **{k: a[k] for k in DRAWN}))


def _load(out: Path) -> tuple[np.ndarray, dict]:
    """(replicates, {signal: (T, n)} and 't' (T,)) from the parts, in replicate order."""
    parts = [np.load(p) for p in files.quicklook_parts(out)]
    reps = np.concatenate([p["replicate"] for p in parts])
    order = np.argsort(reps)
    keys = [k for k in parts[0].files if k not in ("replicate", "t")]
    a = {k: np.concatenate([p[k] for p in parts], axis=1)[:, order] for k in keys}
    a["t"] = parts[0]["t"]
    return reps[order], a


def bands(axis, t, wide, scale=1.0, labelled=True):
    """The 5-95 % band and the median of ``wide`` (T, n; NaN where a replicate is not counted)."""
    with np.errstate(all="ignore"):
        q = np.nanpercentile(wide * scale, (5, 50, 95), axis=1)
    axis.fill_between(t, q[0], q[2], color="0.55", alpha=0.25, lw=0, label="5-95 % band" if labelled else None)
    axis.plot(t, q[1], color="0.45", ls=":", lw=0.8, label="median" if labelled else None)


def shade_run_in(cfg, *axes) -> None:
    """The run-in shaded on each axis, labelled on the first."""
    t0 = run_in(cfg.metrics.get("run_in", 0.0), cfg.sim.duration)
    for i, axis in enumerate(axes):
        if t0 > 0:
            axis.axvspan(0.0, t0, color="0.92", lw=0, zorder=0, label=None if i else "run-in, not scored")


def panels(axes, cfg, a: dict, track) -> None:
    """The four panels of one replicate's trace ``a`` ({signal: (T,)}, up to its divergence);
    ``axes`` = (path, xte, heading, rudder); ``track`` the job's track."""
    path, xte, head, rud = axes
    deg = np.rad2deg
    tx, ty = track.curve(np.linspace(np.nanmin(a["sigma"]), np.nanmax(a["sigma"]), 1000))[:2]
    path.plot(ty, tx, "k--", lw=0.8, label="track")
    path.plot(a["y"], a["x"], color="C0", lw=0.9, label="ship")
    # not to scale: on an equal-aspect map of a track kilometres long a 25 m error is a line's width
    path.set(xlabel="east y [m] (stretched: not to scale)", ylabel="north x [m]")
    path.legend(loc="best", fontsize=7)
    xte.plot(a["t"], a["dy"], color="C0", label="cross-track error")
    xte.set(xlabel="t [s]", ylabel="cross-track error [m]")
    for name, style, lab in (  # the compass over the true heading: its WF yaw and error show
        ("psi", dict(color="C0", lw=1.4), "true"),  # on the physical sea with its wave-frequency yaw
        ("psi_meas", dict(color="0.35", lw=0.4), "compass"),
        ("psi_hat", dict(color="C1", lw=0.8), "filtered"),
        ("psi_d", dict(color="k", ls="--", lw=0.8), "desired"),
    ):
        if np.isfinite(a[name]).any():
            head.plot(a["t"], deg(a[name]), label=lab, **style)
    head.set(xlabel="t [s]", ylabel="heading [deg]")
    lim = cfg.ship.delta_max_deg
    rud.plot(a["t"], np.clip(deg(a["delta_E"]), -lim, lim), color="C2", lw=0.5, label="command (clipped)")
    rud.plot(a["t"], deg(a["delta"]), color="C0", label="rudder")
    rud.set(xlabel="t [s]", ylabel="rudder [deg]", ylim=(-1.1 * lim, 1.1 * lim))
    shade_run_in(cfg, xte, head, rud)
    for axis in (xte, head, rud):
        axis.grid(True, lw=0.4, alpha=0.5)
        axis.legend(loc="best", fontsize=6, framealpha=0.7)


def draw(cfg, out: Path, df, title: str) -> Path | None:
    """``quicklook.png`` in the job folder ``out`` from the batches' parts and the job's metrics
    ``df``; the parts are removed.  None when there are none."""
    if not files.quicklook_parts(out):
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    reps, a = _load(out)
    rc = cfg.record
    shown = rc.replicates[0] if rc.replicates and rc.replicates[0] in reps else int(reps[0])
    j = int(np.flatnonzero(reps == shown)[0])
    live = a["live"] > 0
    one = {k: v[:, j][live[:, j]] for k, v in a.items() if k != "t"}
    one["t"] = a["t"][live[:, j]]
    fig, ax = plt.subplots(2, 2, figsize=(PAGE, 5.0))
    (path, xte), (head, rud) = ax
    bands(xte, a["t"], np.where(live, a["dy"], np.nan))
    bands(rud, a["t"], np.where(live, a["delta"], np.nan), np.rad2deg(1), labelled=False)
    panels((path, xte, head, rud), cfg, one, make_track(cfg.track))
    div = df.set_index("replicate").reindex(reps)
    hit = (div.status == "diverged").to_numpy()
    if hit.any():
        # where each diverged replicate was last integrated
        last = np.array([np.flatnonzero(live[:, i])[-1] if live[:, i].any() else 0 for i in np.flatnonzero(hit)])
        xte.plot(a["t"][last], a["dy"][last, np.flatnonzero(hit)], "rx", ms=5, label="diverged")
        xte.legend(loc="best", fontsize=6, framealpha=0.7)
    xte.set_title(f"replicate {shown}; band of 0-{len(reps) - 1} ({int(hit.sum())} diverged)", fontsize=7)
    n_div = int((df.status == "diverged").sum())
    fig.suptitle(f"quick look: {title}; {n_div}/{len(df)} replicates diverged", fontsize=8)
    fig.tight_layout()
    target = out / files.QUICKLOOK
    files.write_atomic(target, lambda tmp: fig.savefig(tmp, dpi=150))
    plt.close(fig)
    shutil.rmtree(files.quicklook_part(out, 0).parent, ignore_errors=True)
    return target
