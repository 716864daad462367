"""Drawing: the primitives both kinds of recording draw with (``recording``: one replicate,
``comparison``: several), in the viewer's 2-D frame (east right, north up, metres), and the layout
they share.  Pure functions of the samples they are given, logged to a ``rerun.RecordingStream``.
"""

from __future__ import annotations

import numpy as np
import rerun as rr
import rerun.blueprint as rrb


def to_map(x, y):
    """NED (x north, y east) to the viewer's 2-D frame (u right, v down): east right, north up."""
    return np.stack([y, -x], axis=-1)


#: the map's path so far is redrawn every this many recorded samples, with at most PATH_POINTS
#: points (a path up to 2 s behind the marker at 10 Hz; the file grows by about 1 MB per hour)
PATH_EVERY, PATH_POINTS = 20, 400
#: the ship's marker on the map: a radius in the viewer's UI points (negative: not metres)
MARKER_RADIUS = -5.0


def send_path(rec, entity: str, t, pos, before=None):
    """The path so far on the map: at every PATH_EVERY-th instant of ``t`` a line strip of every
    position up to it (``before``: the positions of earlier chunks), thinned to PATH_POINTS; the
    map view shows the latest strip at the time cursor.  Returns every position so far."""
    path = pos if before is None else np.concatenate([before, pos])
    start = len(path) - len(pos)
    at = [i for i in range(len(pos)) if (start + i) % PATH_EVERY == 0 or i == len(pos) - 1]
    strips = []
    for i in at:
        upto = path[: start + i + 1]
        step = max(1, -(-len(upto) // PATH_POINTS))
        strips.append(np.concatenate([upto[::step], upto[-1:]]))
    rec.send_columns(
        entity,
        indexes=[rr.TimeColumn("time", duration=np.asarray(t)[at])],
        columns=rr.LineStrips2D.columns(strips=strips).partition([1] * len(strips)),
    )
    return path


def whole_run(duration: float):
    """A plot's time axis over the whole run, 0 to ``duration`` [s] (the viewer's default is a
    window around the cursor, with one tick on it)."""
    ends = (rrb.TimeRangeBoundary.absolute(seconds=0.0), rrb.TimeRangeBoundary.absolute(seconds=float(duration)))
    return rrb.TimeAxis(view_range=rrb.TimeRange(*ends))


def scale_bar(rec, track, extent: float) -> None:
    """A scale bar on the map: a round length near a fifth of the track's drawn width, labelled,
    inside the lower right corner of the track's box (east right, north up)."""
    hi = track.sigma_end if np.isfinite(track.sigma_end) else track.sigma_start + extent
    uv = to_map(*track.curve(np.linspace(track.sigma_start, hi, 400))[:2])
    (u0, v0), (u1, v1) = uv.min(axis=0), uv.max(axis=0)
    room = max(u1 - u0, 0.2 * (v1 - v0)) / 5
    length = 10 ** np.floor(np.log10(room))
    length *= 5 if 5 * length <= room else 2 if 2 * length <= room else 1
    text = f"{length / 1000:g} km" if length >= 1000 else f"{length:g} m"
    v = v1 - 0.08 * (v1 - v0)
    bar = [[u1 - length, v], [u1, v]]
    rec.log("map/scale", rr.LineStrips2D([bar], colors=[(230, 230, 230)], radii=[3.0], labels=[text]), static=True)


def layout(ship_length, track_map, follow_name, tabs, plots, tab_share: int = 1):
    """The layout both kinds of recording share: on the left the map of the whole track with the
    paths up to the time cursor (``track_map``: name, contents) and a view 5 ship lengths wide
    around ``/follow``'s origin, tabs below them (``tab_share`` of the height against the maps' 3);
    on the right the grid of time series."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Horizontal(
                    # the latest of each entity at the time cursor: the path so far and the marker
                    rrb.Spatial2DView(origin="/map", name=track_map[0], contents=track_map[1]),
                    rrb.Spatial2DView(
                        origin="/follow",
                        name=follow_name,
                        visual_bounds=rrb.VisualBounds2D(
                            x_range=[-2.5 * ship_length, 2.5 * ship_length],
                            y_range=[-2.5 * ship_length, 2.5 * ship_length],
                        ),
                    ),
                ),
                rrb.Tabs(*tabs),
                row_shares=[3, tab_share],
            ),
            rrb.Grid(*plots),
            column_shares=[2, 3],
        ),
        collapse_panels=True,
    )


def hull(ship, x, y, psi):
    """The hull outline (L x B, pointed bow) at each sample instant, in the map frame: (T, 6, 2)."""
    L, B = ship.L, ship.B
    shape = np.array([[L / 2, 0], [L / 4, B / 2], [-L / 2, B / 2], [-L / 2, -B / 2], [L / 4, -B / 2], [L / 2, 0]])
    c, s = np.cos(psi)[:, None], np.sin(psi)[:, None]
    hx = x[:, None] + c * shape[:, 0] - s * shape[:, 1]
    hy = y[:, None] + s * shape[:, 0] + c * shape[:, 1]
    return to_map(hx, hy)


def _strips(rec, entity, times, strips):
    """One line strip (or set of strips) per sample instant."""
    rec.send_columns(
        entity, indexes=times, columns=rr.LineStrips2D.columns(strips=list(strips)).partition([1] * len(strips))
    )


def send_ship(rec, times, base, a, ship, origin=None, arrow=True):
    """One ship's hull, desired-heading arrow (one ship length along psi_d) and cross-track segment
    (to its nearest track point) under ``base``, and its position when ``origin`` is None; with an
    ``origin`` (T, 2) everything relative to it (a view centred on that ship).  Returns the position."""
    x, y, psi = a["x"], a["y"], a["psi"]
    pos = to_map(x, y)
    o = np.zeros(2) if origin is None else origin
    o3 = np.asarray(o)[..., None, :]  # broadcast over the points of each strip
    if origin is None:
        rec.send_columns(f"{base}/position", indexes=times, columns=rr.Points2D.columns(positions=pos))
    _strips(rec, f"{base}/hull", times, hull(ship, x, y, psi) - o3)
    if arrow:
        psi_d = a["psi_d"]
        vec = to_map(ship.L * np.cos(psi_d), ship.L * np.sin(psi_d))
        rec.send_columns(
            f"{base}/desired_heading", indexes=times, columns=rr.Arrows2D.columns(origins=pos - o, vectors=vec)
        )
    # the nearest track point: back along the normal by dy
    psi_p, dy = a["psi_p"], a["dy"]
    foot = to_map(x + dy * np.sin(psi_p), y - dy * np.cos(psi_p))
    _strips(rec, f"{base}/cross_track", times, np.stack([pos, foot], 1) - o3)
    return pos


def send_tangent(rec, times, entity, a, L, origin):
    """The track near the ship: its tangent at the nearest point, 3 ship lengths either way."""
    x, y, psi_p, dy = a["x"], a["y"], a["psi_p"], a["dy"]
    foot = to_map(x + dy * np.sin(psi_p), y - dy * np.cos(psi_p)) - origin
    t = to_map(3 * L * np.cos(psi_p), 3 * L * np.sin(psi_p))
    _strips(rec, entity, times, np.stack([foot - t, foot + t], 1))


def log_divergence(rec, row, prefix: str = "", suffix: str = "", colour=None) -> None:
    """An error event at a diverged replicate's divergence time, with the reason (a metrics row)."""
    rec.set_time("time", duration=row["t_diverged_s"])
    text = f"{prefix}diverged ({row['diverged_reason']}) at t = {row['t_diverged_s']:g} s{suffix}"
    rec.log("events", rr.TextLog(text, level="ERROR", color=colour))


def log_track(rec, track, extent: float) -> None:
    """The desired track (static, grey), up to ``extent`` [m] of its parameter where it is unbounded."""
    hi = track.sigma_end if np.isfinite(track.sigma_end) else None
    s = np.linspace(track.sigma_start, hi if hi is not None else track.sigma_start + extent, 4000)
    x, y = track.curve(s)[:2]
    rec.log("map/track", rr.LineStrips2D([to_map(x, y)], colors=[(120, 120, 120)], radii=[2.0]), static=True)


def rounded(v) -> str:
    """A metric for people: four significant digits (a table of 16-digit floats reads as noise), a
    dash for none (not reached, or not this controller's)."""
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "—"
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def metric_cell(row, key: str) -> str:
    """One run's metric ``key`` of ``row`` (its metrics.csv row as a dict) for people, with the
    tables' meaning of a dash: "—" where the run has no such quantity (no column: not this
    controller's, or a diverged run's NaN), "never reached" for a start-up response (settling,
    sliding convergence) that never came in a run that did not diverge, else :func:`rounded`."""
    v = row.get(key)
    if isinstance(v, float) and not np.isfinite(v):
        return "—" if row.get("status") == "diverged" else "never reached"
    return rounded(v)


def rgb(hex_colour: str) -> tuple[int, int, int]:
    return tuple(int(hex_colour[k : k + 2], 16) for k in (1, 3, 5))
