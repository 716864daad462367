"""Recording: stream selected replicates to Rerun while the integration runs.

One recording per replicate (``replicate_000.rrd`` beside the job's metrics with ``sink=save``;
``spawn`` opens a viewer, ``connect`` streams to a running one at ``url``).  Samples arrive from a
:class:`~shipmc.trace.Trace` in chunks and go out with Rerun's columnar ``send_columns``, one call
per entity and chunk, never one log call per sample.  Timeline ``time``: simulated seconds.

Entities (units in the names):

=====================================  ==================================================
``map/track``                          desired track (static), east right, north up [m]
``map/ship/position``                  ship position [m]; the map view shows all of them up to
                                       the time cursor: the path so far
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
=====================================  ==================================================
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from .trace import Trace

DEG = np.rad2deg(1.0)
#: plot entity -> (trace signal, scale to the unit in the name, legend label)
SERIES = {
    "plots/cross_track/xte_m": ("dy", 1.0, "cross-track error dy [m]"),
    "plots/heading/psi_deg": ("psi", DEG, "heading psi [deg]"),
    "plots/heading/psi_d_deg": ("psi_d", DEG, "desired heading psi_d [deg]"),
    "plots/rudder/delta_deg": ("delta", DEG, "rudder delta [deg]"),
    "plots/rudder/delta_E_deg": ("delta_E", DEG, "command delta_E [deg]"),
    "plots/rudder_rate/delta_dot_deg_s": ("delta_dot", DEG, "rudder rate [deg/s]"),
    "plots/sliding/s": ("s", 1.0, "sliding variable s [rad]"),
    "plots/eso/z3_rad_s2": ("h_hat", 1.0, "ESO estimate z3 [rad/s^2]"),
    "plots/eso/h_rad_s2": ("h", 1.0, "true disturbance h [rad/s^2]"),
    "plots/waves/eta_m": ("eta", 1.0, "wave elevation at the ship [m]"),
}


def to_map(x, y):
    """NED (x north, y east) to the viewer's 2-D frame (u right, v down): east right, north up."""
    return np.stack([y, -x], axis=-1)


def blueprint(ship_length: float = 100.0):
    """Map of the whole track with the path so far (the ship's positions up to the time cursor), a
    view that follows the ship (a ship-centred frame 5 ship lengths wide: hull, desired heading,
    cross-track segment and the track's tangent), events, metrics, config,
    and the time series, each showing the whole run."""
    plots = [
        rrb.TimeSeriesView(origin=f"/plots/{g}", name=name)
        for g, name in (
            ("cross_track", "cross-track error [m]"),
            ("heading", "heading psi, psi_d [deg]"),
            ("rudder", "rudder delta, command [deg]"),
            ("rudder_rate", "rudder rate [deg/s]"),
            ("sliding", "sliding variable s"),
            ("eso", "ESO z3 vs true h [rad/s^2]"),
            ("waves", "wave elevation [m]"),
        )
    ]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Horizontal(
                    rrb.Spatial2DView(
                        origin="/map",
                        name="track and path so far (east right, north up) [m]",
                        contents=["/map/track", "/map/ship/position"],
                        time_ranges=rrb.VisibleTimeRange(
                            "time",
                            start=rrb.TimeRangeBoundary.infinite(),
                            end=rrb.TimeRangeBoundary.cursor_relative(),
                        ),
                    ),
                    rrb.Spatial2DView(
                        origin="/follow",
                        name="following the ship (ship-centred, north up) [m]",
                        visual_bounds=rrb.VisualBounds2D(
                            x_range=[-2.5 * ship_length, 2.5 * ship_length],
                            y_range=[-2.5 * ship_length, 2.5 * ship_length],
                        ),
                    ),
                ),
                rrb.Tabs(
                    rrb.TextLogView(origin="/events", name="events"),
                    rrb.TextDocumentView(origin="/meta/metrics", name="metrics"),
                    rrb.TextDocumentView(origin="/meta/config", name="config"),
                ),
                row_shares=[3, 1],
            ),
            rrb.Grid(*plots),
            column_shares=[2, 3],
        ),
        collapse_panels=True,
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
    ):
        self.ship, self.streams, self.paths = ship, [], []
        for rep in replicates:
            # unique per job and replicate, so that recordings of different jobs open side by side
            rec = rr.RecordingStream("shipmc", recording_id=f"{run_id}-replicate_{rep:03d}")
            if sink == "save":
                path = Path(out) / f"replicate_{rep:03d}.rrd"
                rec.save(path, default_blueprint=blueprint(ship.L))
                self.paths.append(path)
            elif sink == "spawn":
                rec.spawn(default_blueprint=blueprint(ship.L))
            elif sink == "connect":
                rec.connect_grpc(url, default_blueprint=blueprint(ship.L))
            else:
                raise ValueError(f"record.sink={sink!r}: allowed save, spawn, connect, none")
            rec.log("meta/config", rr.TextDocument(config_yaml, media_type="text/plain"), static=True)
            for entity, (_, _, label) in SERIES.items():
                rec.log(entity, rr.SeriesLines(names=label), static=True)
            self._log_track(rec, track, extent)
            # colours that tell the overlays apart: track grey, desired heading green, cross-track red
            for entity, colour in (
                ("follow/track_tangent", (120, 120, 120)),
                ("follow/cross_track", (230, 60, 60)),
                ("map/ship/cross_track", (230, 60, 60)),
            ):
                rec.log(entity, rr.LineStrips2D.from_fields(colors=[colour]), static=True)
            for entity in ("follow/desired_heading", "map/ship/desired_heading"):
                rec.log(entity, rr.Arrows2D.from_fields(colors=[(60, 200, 90)]), static=True)
            self.streams.append(rec)
        self.trace = Trace(positions, every=every, chunk=chunk, on_chunk=self._send)

    @staticmethod
    def _log_track(rec, track, extent):
        hi = track.sigma_end if np.isfinite(track.sigma_end) else None
        s = np.linspace(track.sigma_start, hi if hi is not None else track.sigma_start + extent, 4000)
        x, y = track.curve(s)[:2]
        rec.log("map/track", rr.LineStrips2D([to_map(x, y)], colors=[(120, 120, 120)], radii=[2.0]), static=True)

    def _hull(self, x, y, psi):
        L, B = self.ship.L, self.ship.B
        shape = np.array([[L / 2, 0], [L / 4, B / 2], [-L / 2, B / 2], [-L / 2, -B / 2], [L / 4, -B / 2], [L / 2, 0]])
        c, s = np.cos(psi)[:, None], np.sin(psi)[:, None]
        hx = x[:, None] + c * shape[:, 0] - s * shape[:, 1]
        hy = y[:, None] + s * shape[:, 0] + c * shape[:, 1]
        return to_map(hx, hy)  # (T, 6, 2)

    def _send(self, a):
        for j, rec in enumerate(self.streams):
            # a replicate stops being recorded when it is frozen (diverged or done)
            keep = a["live"][:, j] > 0
            if keep.any():
                self._send_one(rec, j, {k: v[keep] if k == "t" else v[keep, j] for k, v in a.items()})

    def _send_one(self, rec, j, a):
        times = [rr.TimeColumn("time", duration=a["t"])]
        T = len(a["t"])
        x, y, psi = a["x"], a["y"], a["psi"]
        pos = to_map(x, y)
        rec.send_columns("map/ship/position", indexes=times, columns=rr.Points2D.columns(positions=pos))
        rec.send_columns(
            "map/ship/hull",
            indexes=times,
            columns=rr.LineStrips2D.columns(strips=list(self._hull(x, y, psi))).partition([1] * T),
        )
        psi_d = a["psi_d"]
        arrow = to_map(self.ship.L * np.cos(psi_d), self.ship.L * np.sin(psi_d))
        rec.send_columns(
            "map/ship/desired_heading", indexes=times, columns=rr.Arrows2D.columns(origins=pos, vectors=arrow)
        )
        # the nearest track point: back along the normal by dy
        psi_p, dy = a["psi_p"], a["dy"]
        foot = to_map(x + dy * np.sin(psi_p), y - dy * np.cos(psi_p))
        rec.send_columns(
            "map/ship/cross_track",
            indexes=times,
            columns=rr.LineStrips2D.columns(strips=list(np.stack([pos, foot], 1))).partition([1] * T),
        )
        self._send_follow(rec, times, a, pos, foot, arrow)
        for entity, (name, scale, _) in SERIES.items():
            rec.send_columns(entity, indexes=times, columns=rr.Scalars.columns(scalars=a[name] * scale))

    def _send_follow(self, rec, times, a, pos, foot, arrow):
        """The ship-centred view: everything relative to the ship's position, so the view stays on it
        at a scale where the hull and the cross-track segment are visible."""
        T, L = len(a["t"]), self.ship.L
        origin = pos[:, None, :]
        rec.send_columns(
            "follow/hull",
            indexes=times,
            columns=rr.LineStrips2D.columns(strips=list(self._hull(a["x"], a["y"], a["psi"]) - origin)).partition(
                [1] * T
            ),
        )
        rec.send_columns(
            "follow/desired_heading",
            indexes=times,
            columns=rr.Arrows2D.columns(origins=np.zeros((T, 2)), vectors=arrow),
        )
        rec.send_columns(
            "follow/cross_track",
            indexes=times,
            columns=rr.LineStrips2D.columns(strips=list(np.stack([0 * foot, foot - pos], 1))).partition([1] * T),
        )
        # the track near the ship: its tangent at the nearest point, 3 ship lengths either way
        psi_p = a["psi_p"]
        t = to_map(3 * L * np.cos(psi_p), 3 * L * np.sin(psi_p))
        rec.send_columns(
            "follow/track_tangent",
            indexes=times,
            columns=rr.LineStrips2D.columns(strips=list(np.stack([foot - pos - t, foot - pos + t], 1))).partition(
                [1] * T
            ),
        )

    def interrupted(self, why: str):
        """Close the streams valid after an interruption, with a warning event saying so."""
        for rec in self.streams:
            rec.log("events", rr.TextLog(f"interrupted ({why}): not recorded after", level="WARN"))
            rec.flush()
            rec.disconnect()

    def finish(self, metrics_rows):
        """Flush, then log each replicate's path and final metrics (dicts) as static data, and its
        end as an event: diverged (with the reason, an error) or track completed."""
        self.trace.flush()
        for j, rec in enumerate(self.streams):
            row = metrics_rows[j]
            if row["status"] == "diverged":
                rec.set_time("time", duration=row["t_diverged_s"])
                rec.log(
                    "events",
                    rr.TextLog(
                        f"diverged ({row['diverged_reason']}) at t = {row['t_diverged_s']:g} s; not recorded after",
                        level="ERROR",
                    ),
                )
            elif row["status"] == "done":
                rec.set_time("time", duration=row["duration_s"])
                rec.log("events", rr.TextLog(f"track completed at t = {row['duration_s']:g} s", level="INFO"))
            table = "\n".join(
                ["| metric | value |", "|---|---|"] + [f"| {k} | {v} |" for k, v in metrics_rows[j].items()]
            )
            rec.log("meta/metrics", rr.TextDocument(table, media_type="text/markdown"), static=True)
            rec.flush()
            rec.disconnect()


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
