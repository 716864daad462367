"""Recording: stream selected replicates to Rerun while the integration runs.

One recording per replicate (``replicate_000.rrd`` beside the job's metrics with ``sink=save``;
``spawn`` opens a viewer, ``connect`` streams to a running one at ``url``).  Samples arrive from a
:class:`~shipmc.simulation.tracing.Trace` in chunks and go out with Rerun's columnar ``send_columns``, one call
per entity and chunk, never one log call per sample.  Timeline ``time``: simulated seconds.

Entities (units in the names):

=====================================  ==================================================
``map/track``                          desired track (static), east right, north up [m]
``map/ship/position``                  ship position [m]: the marker at the time cursor
``map/ship/path``                      the path so far, a line strip every PATH_EVERY samples [m]
``map/ship/hull``                      hull outline (L x B), oriented by psi [m]
``map/ship/desired_heading``           arrow along psi_d, one ship length [m]
``map/ship/cross_track``               segment from the ship to its nearest track point [m]
``follow/hull``, ``desired_heading``,  the same relative to the ship (ship-centred view, 5 L wide),
``cross_track``, ``track_tangent``     with the track's tangent at the nearest point, +-3 L [m]
``plots/cross_track/xte_m``            dy [m]
``plots/heading/psi_deg``, ``psi_d_deg``  heading and desired heading [deg]
``plots/rudder/delta_deg``, ``delta_E_deg``  rudder angle and command [deg]
``plots/rudder_rate/delta_dot_deg_s``  rudder rate [deg/s]
``plots/sliding/s``                    sliding variable s [rad]
``plots/eso/z3_rad_s2``, ``h_rad_s2``  ESO estimate z3 and the true total disturbance h [rad/s^2]
``plots/waves/eta_m``                  wave elevation at the ship [m]
``meta/config``, ``meta/metrics``      the run's config (YAML) and final metrics (Markdown)
``meta/key``                           the plots' line colours in words (Markdown; no legend in a plot)
=====================================  ==================================================

Comparison recordings (several runs of one replicate in one recording) are ``shipmc.reporting.comparison``'s;
both draw with ``shipmc.reporting.drawing``'s primitives and share its :func:`~shipmc.reporting.drawing.layout`.
"""

from __future__ import annotations

import hashlib
import logging
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from omegaconf import OmegaConf

from shipmc.base.errors import held_signals
from shipmc.reporting.drawing import (
    MARKER_RADIUS,
    layout,
    log_divergence,
    log_track,
    metric_cell,
    rgb,
    scale_bar,
    send_path,
    send_ship,
    send_tangent,
    whole_run,
)
from shipmc.simulation.metrics import label
from shipmc.simulation.tracing import Trace
from shipmc.storage import files

log = logging.getLogger("shipmc")
DEG = np.rad2deg(1.0)
#: plot entity -> (trace signal, scale to the unit in the name, legend label, colour): within a
#: plot, colours of matplotlib's tab10 that tell the lines apart; the labels short (the view's
#: title has the quantity and unit) so that a legend covers little of the plot
SERIES = {
    "plots/cross_track/xte_m": ("dy", 1.0, "dy", "#1f77b4"),
    "plots/heading/psi_deg": ("psi", DEG, "true psi", "#1f77b4"),
    "plots/heading/psi_meas_deg": ("psi_meas", DEG, "compass", "#7f7f7f"),
    "plots/heading/psi_hat_deg": ("psi_hat", DEG, "filtered", "#ff7f0e"),
    "plots/heading/psi_d_deg": ("psi_d", DEG, "desired psi_d", "#2ca02c"),
    "plots/rudder/delta_deg": ("delta", DEG, "rudder delta", "#1f77b4"),
    "plots/rudder/delta_E_deg": ("delta_E", DEG, "command delta_E", "#ff7f0e"),
    "plots/rudder_rate/delta_dot_deg_s": ("delta_dot", DEG, "delta'", "#1f77b4"),
    "plots/sliding/s": ("s", 1.0, "s", "#1f77b4"),
    "plots/eso/z3_rad_s2": ("h_hat", 1.0, "ESO z3", "#ff7f0e"),
    "plots/eso/h_rad_s2": ("h", 1.0, "true h", "#1f77b4"),
    "plots/waves/eta_m": ("eta", 1.0, "eta", "#1f77b4"),
    "plots/wave_yaw/psi_w_deg": ("psi_w", DEG, "psi_w", "#9467bd"),
}
#: the plots with one line: their title names it
ONE_LINE = {"cross_track", "rudder_rate", "sliding", "waves", "wave_yaw"}
#: the lines' colours in words, for the key that replaces the plots' legends (a legend in a plot's
#: corner hides its lines there at 1600 x 900, wherever the lines of a run happen to be)
COLOUR_NAMES = {"#1f77b4": "blue", "#7f7f7f": "grey", "#ff7f0e": "orange", "#2ca02c": "green", "#9467bd": "purple"}


def line_key() -> str:
    """The key of the plots with several lines, in Markdown: each plot's lines by colour."""
    groups: dict[str, list[str]] = {}
    for entity, (_, _, name, colour) in SERIES.items():
        groups.setdefault(entity.split("/")[1], []).append(f"{COLOUR_NAMES[colour]} {name}")
    title = {"eso": "ESO"}
    return "\n".join(f"- **{title.get(g, g)}**: {', '.join(v)}" for g, v in groups.items() if g not in ONE_LINE)


#: a rudder command beyond the gear's limit is plotted clipped and its raw value told in an
#: event at the start of each excursion, up to this many per replicate
EXCURSION_EVENTS = 20


def blueprint(ship_length: float = 100.0, duration: float = 600.0):
    """Map of the whole track with the path so far and a marker at the ship, a
    view that follows the ship (a ship-centred frame 5 ship lengths wide: hull, desired heading,
    cross-track segment and the track's tangent), events, metrics, config,
    and the time series, each showing the whole run."""
    plots = [
        rrb.TimeSeriesView(
            origin=f"/plots/{g}",
            name=name,
            axis_x=whole_run(duration),
            plot_legend=rrb.PlotLegend(visible=False),  # the key (line_key) says which line is which
        )
        for g, name in (
            ("cross_track", "cross-track error dy [m]"),
            ("heading", "heading: true, compass, filtered, desired [deg]"),
            ("rudder", "rudder delta, command delta_E [deg]"),
            ("rudder_rate", "rudder rate delta' [deg/s]"),
            ("sliding", "sliding variable s [rad]"),
            ("eso", "ESO z3, true h [rad/s^2]"),
            ("waves", "wave elevation at the ship eta [m]"),
            ("wave_yaw", "wave-frequency yaw psi_w [deg]"),
        )
    ] + [rrb.TextDocumentView(origin="/meta/key", name="line colours")]
    return layout(
        ship_length,
        (
            "track and path so far (east right, north up) [m]",
            ["/map/track", "/map/scale", "/map/ship/path", "/map/ship/position"],
        ),
        "following the ship (ship-centred, north up) [m]",
        [
            rrb.TextLogView(origin="/events", name="events"),
            rrb.TextDocumentView(origin="/meta/metrics", name="metrics"),
            rrb.TextDocumentView(origin="/meta/config", name="config"),
        ],
        plots,
    )


class Recorder:
    """Streams the replicates at batch positions ``positions`` (global numbers ``replicates``)."""

    def __init__(
        self,
        positions,
        replicates,
        ship,
        track,
        config_yaml: str,
        sink: str = "save",
        out: Path | None = None,
        url: str = "",
        every: int = 1,
        chunk: int = 1000,
        extent: float = 10000.0,
        run_id: str = "",
        duration: float = 600.0,
    ):
        self.ship, self.streams, self.paths, self.failed = ship, [], [], None
        for rep in replicates:
            # unique per job and replicate, so that recordings of different jobs open side by side
            rec = rr.RecordingStream("shipmc", recording_id=f"{run_id}-replicate_{rep:03d}")
            if sink == "save":
                path = files.recording(out, rep)
                rec.save(path, default_blueprint=blueprint(ship.L, duration))
                self.paths.append(path)
            elif sink == "spawn":
                rec.spawn(default_blueprint=blueprint(ship.L, duration))
            else:  # connect (config.Sink: the schema admits no other)
                rec.connect_grpc(url, default_blueprint=blueprint(ship.L, duration))
            rec.log("meta/config", rr.TextDocument(config_yaml, media_type="text/plain"), static=True)
            rec.log("meta/key", rr.TextDocument(line_key(), media_type="text/markdown"), static=True)
            for entity, (_, _, name, colour) in SERIES.items():
                rec.log(entity, rr.SeriesLines(names=name, colors=[rgb(colour)]), static=True)
            log_track(rec, track, extent)
            scale_bar(rec, track, extent)
            # colours that tell the overlays apart: track grey, desired heading green, cross-track red
            for entity, colour in (
                ("follow/track_tangent", (120, 120, 120)),
                ("follow/cross_track", (230, 60, 60)),
                ("map/ship/cross_track", (230, 60, 60)),
            ):
                rec.log(entity, rr.LineStrips2D.from_fields(colors=[colour]), static=True)
            rec.log("map/ship/path", rr.LineStrips2D.from_fields(colors=[(0, 170, 170)], radii=[-1.5]), static=True)
            rec.log(
                "map/ship/position", rr.Points2D.from_fields(colors=[(255, 190, 0)], radii=[MARKER_RADIUS]), static=True
            )
            for entity in ("follow/desired_heading", "map/ship/desired_heading"):
                rec.log(entity, rr.Arrows2D.from_fields(colors=[(60, 200, 90)]), static=True)
            self.streams.append(rec)
        self.trace = Trace(positions, every=every, chunk=chunk, on_chunk=self._send)
        self.paths_so_far = [None] * len(self.streams)  # every position recorded, per replicate
        self.beyond = [False] * len(self.streams)  # the command is beyond the gear's limit
        self.excursions = [0] * len(self.streams)

    def _guard(self, what, fn):
        """Run a recording step; a failure (a full disk, a viewer gone) ends the recording with one
        warning and never the simulation: the metrics do not depend on it."""
        if self.failed:
            return
        try:
            fn()
        except (OSError, RuntimeError) as e:
            self.failed = f"{type(e).__name__}: {e}"
            log.warning(
                "recording failed while %s (%s): not recorded after this; the metrics are unaffected%s",
                what,
                self.failed,
                f" ({', '.join(map(str, self.paths))} may be incomplete)" if self.paths else "",
            )

    def _send(self, a):
        def send():
            for j, rec in enumerate(self.streams):
                # a replicate stops being recorded when it is frozen (diverged or done)
                keep = a["live"][:, j] > 0
                if keep.any():
                    self._send_one(rec, j, {k: v[keep] if k == "t" else v[keep, j] for k, v in a.items()})

        with held_signals():  # a stop lands between sends, never inside the SDK's (its file stays whole)
            self._guard(f"sending t = {a['t'][0]:g} to {a['t'][-1]:g} s", send)

    def _send_one(self, rec, j, a):
        times = [rr.TimeColumn("time", duration=a["t"])]
        pos = send_ship(rec, times, "map/ship", a, self.ship)
        self.paths_so_far[j] = send_path(rec, "map/ship/path", a["t"], pos, self.paths_so_far[j])
        # the ship-centred view: everything relative to the ship's position, so the view stays on it
        # at a scale where the hull and the cross-track segment are visible
        send_ship(rec, times, "follow", a, self.ship, origin=pos)
        send_tangent(rec, times, "follow/track_tangent", a, self.ship.L, origin=pos)
        limit = self.ship.delta_max
        for entity, (name, scale, _, _) in SERIES.items():
            v = np.clip(a[name], -limit, limit) if name == "delta_E" else a[name]
            rec.send_columns(entity, indexes=times, columns=rr.Scalars.columns(scalars=v * scale))
        self._excursions(rec, j, a["t"], a["delta_E"], limit)

    def _excursions(self, rec, j, t, cmd, limit):
        """An event at the start of each excursion of the command beyond the gear's limit, with its
        raw peak (the plot shows it clipped: a diverging run's -1e7 deg would flatten it)."""
        out = np.abs(cmd) > limit * (1 + 1e-9)
        starts = np.flatnonzero(out & ~np.concatenate([[self.beyond[j]], out[:-1]]))
        ends = np.flatnonzero(out & ~np.concatenate([out[1:], [False]]))  # the chunk's own ends
        for i in starts:
            self.excursions[j] += 1
            if self.excursions[j] > EXCURSION_EVENTS:
                break
            stop = ends[ends >= i][0] + 1
            peak = cmd[i + np.argmax(np.abs(cmd[i:stop]))] * DEG
            more = "; further excursions not told" if self.excursions[j] == EXCURSION_EVENTS else ""
            rec.set_time("time", duration=t[i])
            text = f"rudder command beyond the gear's {limit * DEG:g} deg: {peak:.4g} deg (plotted clipped){more}"
            rec.log("events", rr.TextLog(text, level="WARN"))
        self.beyond[j] = bool(out[-1]) if out.size else self.beyond[j]

    def interrupted(self, why: str):
        """Close the streams valid after an interruption, with a warning event saying so."""

        def close():
            for rec in self.streams:
                rec.log("events", rr.TextLog(f"interrupted ({why}): not recorded after", level="WARN"))
                rec.flush()
                rec.disconnect()

        self._guard("closing after an interruption", close)

    def finish(self, metrics_rows):
        """Flush, then log each replicate's path and final metrics (dicts) as static data, and its
        end as an event: diverged (with the reason, an error) or track completed."""
        self.trace.flush()
        self._guard("writing the final metrics", lambda: self._finish(metrics_rows))

    def _finish(self, metrics_rows):
        for j, rec in enumerate(self.streams):
            row = metrics_rows[j]
            if row["status"] == "diverged":
                log_divergence(rec, row, suffix="; not recorded after")
            elif row["status"] == "done":
                rec.set_time("time", duration=row["duration_s"])
                rec.log("events", rr.TextLog(f"track completed at t = {row['duration_s']:g} s", level="INFO"))
            table = "\n".join(
                ["| metric | value |", "|---|---|"] + [f"| {label(k)} | {metric_cell(row, k)} |" for k in row]
            )
            rec.log("meta/metrics", rr.TextDocument(table, media_type="text/markdown"), static=True)
            rec.flush()
            rec.disconnect()


def finish_files() -> None:
    """Finish every recording of this process: what the SDK's own exit hook (atexit) does at a
    normal exit, for a process that leaves by ``os._exit`` (a pool's worker that is stopped)."""
    rr.rerun_shutdown()


def for_batch(cfg, loop, indices, out) -> Recorder | None:
    """A Rerun recorder for the replicates of ``cfg.record.replicates`` in this batch, or None
    (no sink, none of them here, or ``save`` without a job folder)."""
    rc = cfg.get("record")
    if rc is None or rc.sink == "none" or (rc.sink == "save" and out is None):
        return None
    indices = list(np.asarray(indices))
    wanted = [r for r in rc.replicates if r in indices]
    if not wanted:
        return None
    text = OmegaConf.to_yaml(cfg, resolve=True)
    # the job's folder and config: the same in every worker of a job, different between jobs
    run_id = hashlib.sha1(f"{Path(out).resolve() if out else ''}\n{text}".encode()).hexdigest()[:12]
    return Recorder(
        [indices.index(r) for r in wanted],
        wanted,
        loop.ship,
        loop.track,
        text,
        sink=rc.sink,
        out=out,
        url=rc.url,
        every=rc.every,
        chunk=rc.chunk,
        extent=1.2 * loop.ship.U * cfg.sim.duration,
        duration=cfg.sim.duration,
        run_id=run_id,
    )


def read_back(path) -> dict:
    """{entity: {component: (times [s] or None, values)}} from an .rrd, for tests and scripts."""
    from rerun.chunk import RrdReader

    out: dict = {}
    for ch in RrdReader(str(path)).stream():
        rb = ch.to_record_batch()
        names = rb.schema.names
        t = (np.asarray(rb.column(names.index("time")).cast("int64")) / 1e9) if "time" in names else None
        for n in names:
            if n in ("time", "rerun.controls.RowId") or n.startswith("rerun."):
                continue
            vals = rb.column(names.index(n)).to_pylist()
            ent = out.setdefault(ch.entity_path, {})
            if n in ent and t is not None:
                t0, v0 = ent[n]
                ent[n] = (np.concatenate([t0, t]), v0 + vals)
            else:
                ent[n] = (t, vals)
    return out
