"""Comparison recordings: the same replicate of several runs (one per controller, on common random
numbers: the same sea and start) in one Rerun recording.

:func:`compare` simulates them (``shipmc.compare`` in the API); :func:`compare_sweep` reads the
traces the jobs of a sweep with ``record.compare=true`` kept (``compare_NNN.npz``), so nothing is
simulated twice.  Entities: ``map/<key>/`` (every path so far), ``follow/<key>/`` (relative to the
first run's ship that did not diverge), ``plots/<quantity>/<key>``, coloured by
``shipmc.base.labels.COLOURS``; the drawing primitives and the layout are ``shipmc.reporting.drawing``'s.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from omegaconf import OmegaConf

from shipmc.assembly.build import make_ship, make_track
from shipmc.assembly.montecarlo import run_batch
from shipmc.base import labels
from shipmc.base.batchmath import wrap
from shipmc.reporting import drawing
from shipmc.reporting.aggregation import HEADLINE, job_overrides
from shipmc.reporting.recording import DEG
from shipmc.simulation.metrics import label
from shipmc.simulation.tracing import Trace
from shipmc.storage import files

#: comparison plot group -> (trace signal or a function of the arrays, scale, unit, view name)
COMPARED = {
    "cross_track": ("dy", 1.0, "m", "cross-track error dy [m]"),
    "heading_error": (lambda a: wrap(a["psi"] - a["psi_d"]), DEG, "deg", "heading error psi - psi_d [deg]"),
    "rudder": ("delta", DEG, "deg", "rudder delta [deg]"),
    "rudder_rate": ("delta_dot", DEG, "deg/s", "rudder rate [deg/s]"),
    "sliding": ("s", 1.0, "rad", "sliding variable s [rad]"),
    "eso": ("h_hat", 1.0, "rad/s^2", "ESO estimate z3 [rad/s^2]"),
}


def compared(g: str, a: dict) -> np.ndarray:
    """Plot group ``g``'s quantity of a run's arrays ``a`` ({signal: (T,)}), in the plot's unit."""
    sig, scale = COMPARED[g][:2]
    return (sig(a) if callable(sig) else a[sig]) * scale


def entity_name(key: str) -> str:
    """A compared run's key (``eso_bftsm``, ``waves.Hs=3``) as one entity-path part."""
    return re.sub(r"[^A-Za-z0-9_]+", "_", key).strip("_") or "run"


#: the plot that carries the one legend, its lines pushed down to leave the legend's corner empty
LEGEND_PLOT = "rudder_rate"
LEGEND_ROW_PX, PLOT_PX = 21.0, 210.0  #: a legend row and a plot's height at 1600 x 900 [px]


def legend_room(lo: float, hi: float, n: int):
    """The y-axis of the legend's plot: the data's range [lo, hi] in its lower part, the legend's
    n rows (the viewer draws them over the plot, in its upper left corner) above it."""
    share = min(0.8, (LEGEND_ROW_PX * n + 12.0) / PLOT_PX)  # of the plot's height, at 1600 x 900
    span = max(hi - lo, 1e-9)
    below = lo - 0.05 * span  # a margin under the lines
    return rrb.ScalarAxis(range=(below, hi + (hi - below) * share / (1.0 - share)), zoom_lock=False)


def comparison_blueprint(ship_length: float, names, first_label: str, duration: float = 600.0, legend_y=None):
    """The map with every compared ship's path so far, a view centred on the first ship with every
    hull and cross-track segment relative to it, the metrics side by side and events, and one time
    series view per quantity with a line per compared run; the one legend on :data:`LEGEND_PLOT`,
    whose y-axis is ``legend_y`` (:func:`legend_room`) where given."""
    return drawing.layout(
        ship_length,
        (
            "track and paths so far (east right, north up) [m]",
            ["/map/track", "/map/scale"] + [f"/map/{n}/{e}" for n in names for e in ("path", "position")],
        ),
        f"centred on {first_label}: every hull and cross-track segment [m]",
        [
            rrb.TextDocumentView(origin="/meta/metrics", name="metrics side by side"),
            rrb.TextLogView(origin="/events", name="events"),
            rrb.TextDocumentView(origin="/meta/config", name="config"),
        ],
        [
            rrb.TimeSeriesView(
                origin=f"/plots/{g}",
                name=v[3],
                axis_x=drawing.whole_run(duration),
                axis_y=legend_y if g == LEGEND_PLOT else None,
                # one legend for all (the runs' colours are the same in every view), over no line
                plot_legend=rrb.PlotLegend(corner=rrb.Corner2D.LeftTop, visible=g == LEGEND_PLOT),
            )
            for g, v in COMPARED.items()
        ],
        tab_share=2,  # the metrics side by side need the room to be read whole
    )


def write_comparison(
    path,
    runs,
    ship,
    track,
    extent: float = 10000.0,
    config_yaml: str = "",
    duration: float = 600.0,
    replicate: int | None = None,
) -> Path:
    """One recording of several runs of the same replicate (common random numbers: the same sea and
    start) on one map and one set of time-series views, each run its own colour.

    ``runs``: dicts with ``key`` (e.g. the controller option), ``label`` (legend), ``colour`` (hex),
    ``arrays`` (a one-replicate :class:`~shipmc.simulation.tracing.Trace`'s arrays) and ``row`` (its metrics).
    A run that diverged is drawn up to its divergence, with an error event saying when and why.
    The metrics table names the ``replicate`` it is of (one replicate's, not the tables' means).
    On the map the paths, which lie metres apart on a track kilometres long, are drawn widest
    first and each narrower on top, so that every run's colour shows beside the others'."""
    path = Path(path)
    if len({entity_name(r["key"]) for r in runs}) != len(runs):
        raise ValueError(f"compared runs need distinct keys, got {[r['key'] for r in runs]}")
    # numbered in the runs' order, which the viewer's legends (sorted by entity path) then keep
    names = [f"{i:02d}_{entity_name(r['key'])}" for i, r in enumerate(runs)]
    # the follow view centres on the first run that did not diverge, where there is one
    centre = next((i for i, r in enumerate(runs) if r["row"]["status"] != "diverged"), 0)
    rid = hashlib.sha1(f"{path.resolve()}\n{config_yaml}\n{names}".encode()).hexdigest()[:12]
    rec = rr.RecordingStream("shipmc", recording_id=f"{rid}-compare")
    live = [{k: v if k == "t" else v[:, 0] for k, v in r["arrays"].items()} for r in runs]
    keyed = np.concatenate([compared(LEGEND_PLOT, a)[a["live"] > 0] for a in live])
    keyed = keyed[np.isfinite(keyed)]
    room = legend_room(keyed.min(), keyed.max(), len(runs)) if keyed.size else None
    rec.save(path, default_blueprint=comparison_blueprint(ship.L, names, runs[centre]["label"], duration, room))
    drawing.log_track(rec, track, extent)
    drawing.scale_bar(rec, track, extent)
    rec.log("meta/config", rr.TextDocument(config_yaml, media_type="text/plain"), static=True)
    ref = None
    for j in [centre, *(i for i in range(len(runs)) if i != centre)]:
        r, n = runs[j], names[j]
        rgb = drawing.rgb(r["colour"])
        a = {k: v if k == "t" else v[:, 0] for k, v in r["arrays"].items()}
        keep = a["live"] > 0
        a = {k: v[keep] for k, v in a.items()}
        rec.log(f"map/{n}/position", rr.Points2D.from_fields(colors=[rgb], radii=[drawing.MARKER_RADIUS]), static=True)
        width = -1.0 - 1.5 * (len(runs) - 1 - j)  # [ui points]: the first run widest, drawn lowest
        path_style = rr.LineStrips2D.from_fields(colors=[rgb], radii=[width], draw_order=10.0 + j)
        rec.log(f"map/{n}/path", path_style, static=True)
        for e in ("hull", "cross_track"):
            rec.log(f"follow/{n}/{e}", rr.LineStrips2D.from_fields(colors=[rgb]), static=True)
        times = [rr.TimeColumn("time", duration=a["t"])]
        pos = drawing.to_map(a["x"], a["y"])  # the map shows paths; the hulls are in the follow view
        rec.send_columns(f"map/{n}/position", indexes=times, columns=rr.Points2D.columns(positions=pos))
        drawing.send_path(rec, f"map/{n}/path", a["t"], pos)
        if ref is None:  # the centre run's ship is the centre of the follow view
            ref = dict(zip(a["t"], pos))
            drawing.send_tangent(rec, times, "follow/track_tangent", a, ship.L, origin=pos)
        # relative to the centre ship at the same instant (absolute where it has stopped)
        origin = np.array([ref.get(t, p) for t, p in zip(a["t"], pos)])
        drawing.send_ship(rec, times, f"follow/{n}", a, ship, origin=origin, arrow=False)
        for g in COMPARED:
            v = compared(g, a)
            if not np.isfinite(v).any():
                continue  # not this controller's (no ESO estimate for PID, no s for backstepping)
            rec.log(f"plots/{g}/{n}", rr.SeriesLines(colors=[rgb], names=r["label"]), static=True)
            rec.send_columns(f"plots/{g}/{n}", indexes=times, columns=rr.Scalars.columns(scalars=v))
        row = r["row"]
        if row["status"] == "diverged":
            drawing.log_divergence(rec, row, prefix=f"{r['label']} ", colour=rgb)
    rec.log("follow/track_tangent", rr.LineStrips2D.from_fields(colors=[(120, 120, 120)]), static=True)
    # the headline metrics and how each run ended, in the given order: a table the tab shows whole
    keys = [k for k in HEADLINE if k in runs[0]["row"]]
    which = "one replicate" if replicate is None else f"replicate {replicate}"
    table = "\n".join(
        [
            f"Metrics of {which} (common random numbers), not the tables' means over all replicates; "
            "—: the controller has no such quantity.",
            "",
        ]
        + ["| metric | " + " | ".join(r["label"] for r in runs) + " |", "|---" * (len(runs) + 1) + "|"]
        + [f"| {label(k)} | " + " | ".join(drawing.metric_cell(r["row"], k) for r in runs) + " |" for k in keys]
        + ["| end | " + " | ".join(_end(r["row"]) for r in runs) + " |"]
    )
    rec.log("meta/metrics", rr.TextDocument(table, media_type="text/markdown"), static=True)
    rec.flush()
    rec.disconnect()
    return path


def _end(row) -> str:
    """How a run ended: ``ok``, ``done``, ``diverged (circling, t = 220 s)``."""
    if row["status"] != "diverged":
        return str(row["status"])
    return f"diverged ({row['diverged_reason']}, t = {row['t_diverged_s']:g} s)"


def _run(key, colour, arrays, row, target=None) -> dict:
    return dict(key=key, label=labels.label(key, target), colour=colour, arrays=arrays, row=row)


def _write(path, runs, cfg, replicate) -> Path:
    ship = make_ship(cfg.ship)
    text = f"# comparison of replicate {replicate}: {', '.join(r['key'] for r in runs)}; the first's config:\n"
    return write_comparison(
        path,
        runs,
        ship,
        make_track(cfg.track),
        extent=1.2 * ship.U * cfg.sim.duration,
        duration=cfg.sim.duration,
        config_yaml=text + OmegaConf.to_yaml(cfg, resolve=True),
        replicate=replicate,
    )


def compare(cfgs, path, replicate: int = 0) -> Path:
    """Simulate replicate ``replicate`` of each config in ``cfgs`` ({key: config}, e.g. one per
    controller, otherwise alike) and write their comparison recording to ``path``."""
    runs = []
    targets = {key: cfg.controller.get("_target_") for key, cfg in cfgs.items()}
    palette = labels.colours(cfgs, targets)
    for key, cfg in cfgs.items():
        tr = Trace([0], every=cfg.record.every)
        df = run_batch(cfg, [replicate], trace=tr)
        runs.append(_run(key, palette[key], tr.arrays(), df.iloc[0].to_dict(), targets[key]))
    return _write(path, runs, next(iter(cfgs.values())), replicate)


def compare_sweep(sweep_dir, replicate: int) -> list[Path]:
    """The comparison recordings of a sweep run with ``record.compare=true``, from the traces its
    jobs kept (``compare_NNN.npz``): one recording per combination of the swept keys other than
    the controller, comparing the controllers (or, if the controller is not swept, every job)."""
    d = Path(sweep_dir)
    jobs = files.jobs_with_kept_trace(d, replicate)
    over = {j: job_overrides(j) for j in jobs}
    keys = sorted({k for o in over.values() for k in o} - {"sweep", "resume"})
    swept = [k for k in keys if len({o.get(k) for o in over.values()}) > 1]
    by = [k for k in swept if k != "controller"] if "controller" in swept else []
    groups: dict = {}
    for j in jobs:
        o = over[j]
        key = o["controller"] if by or "controller" in swept else ", ".join(f"{k}={o.get(k)}" for k in swept)
        groups.setdefault(tuple(o.get(k) for k in by), []).append((key or j.name, j))
    written = []
    for values, members in groups.items():
        runs = []
        targets = {key: (files.read_config(j).controller or {}).get("_target_") for key, j in members}
        palette = labels.colours(targets, targets)  # in the one order (controllers), as in the tables
        folder = dict(members)
        for key, colour in palette.items():
            j = folder[key]
            with np.load(files.kept_trace(j, replicate)) as z:
                arrays = dict(z)
            metrics = files.read_metrics(j)
            row = metrics[metrics.replicate == replicate].iloc[0].to_dict()
            runs.append(_run(key, colour, arrays, row, targets[key]))
        name = "compare" + "".join(f"_{entity_name(k)}-{entity_name(str(v))}" for k, v in zip(by, values, strict=True))
        written.append(_write(files.comparison_recording(d, name), runs, files.read_config(members[0][1]), replicate))
    return written
