r"""Measured trials: the trial file format, a reader for the FRT-DS-ESSO files, where a trial's
orders are.

Trial file (shipmc's format, CSV with a header row naming the columns, any order, SI units, one
row per sample on a uniform time step; a unit in brackets after a name, ``psi [deg]``, is
converted where :data:`UNITS` lists it and refused where not; a file that is not a regular file
or larger than :data:`MAX_BYTES`, a non-finite value, a track that contradicts the heading and
velocities, or a rudder whose sign contradicts the turn is refused with one line)::

    t         s      time
    x, y      m      position of midship, x north, y east (any fixed origin)
    psi       rad    heading, clockwise from north (x)
    u, v      m/s    surge and sway velocity at midship
    r         rad/s  yaw rate, > 0 turning to starboard
    delta     rad    rudder angle, > 0 turns the ship to starboard
    n         1/s    propeller rate (optional)
    wind_speed, wind_dir   m/s, rad   relative (apparent) wind at midship, speed and the direction
              it comes from, clockwise from the bow (optional)
    wind_true_speed, wind_true_dir   m/s, rad   true wind, speed and the direction it comes from,
              clockwise from north (optional; where absent, made from the relative wind and the
              measured ship velocity)

The FRT-DS-ESSO files (Osaka University's free-running tests of the Esso Osaka model, columns
``t [s]``, ``x_position_mid [m]``, ``u_velo [m/s]``, ``y_position_mid [m]``, ``vm_velo [m/s]``,
``psi_hat [rad]``, ``r_angvelo [rad/s]``, ``n_prop [rps]``, ``delta_rudder [rad]``,
``wind_velo_relative_mid [m/s]``, ``wind_dir_relative_mid [rad]``, ...) use the same axes and
signs (checked: dx/dt = u cos psi - v sin psi, and a positive rudder turns psi positive); their
rows with no values (a file's padding) are dropped.

Where a trial starts and ends [choices]: the rudder is *held* where its range over 3 s stays
below 0.5 deg beyond 2 deg from zero (a trial's orders, not a helmsman steering the pond's ship
straight before it); the trial's rudder amplitude A is the median |delta| where held; each order
is the sample half-way (|delta - hold| < A/2, looked for up to 3 s back) to a hold at >= 0.8 A of
a new sign, the first one the execute, the others the reversals; a replay starts ``LEAD`` = 2 s
before the execute from the measured state there and ends where the record does, or where the
propeller is stopped (its rate below half the trial's, the end of a pond run).  The execute's
position and heading are the origin and the original course of the trial's indices.

The replay of a trial through a plant and the measured-against-simulated figures:
``shipmc.manoeuvring.openloop``.
"""

from __future__ import annotations

import os
import stat
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import pandas as pd

from shipmc.base.errors import ConfigError

#: shipmc's columns, in order; the optional ones after ``delta``
COLUMNS = ("t", "x", "y", "psi", "u", "v", "r", "delta")
OPTIONAL = ("n", "wind_speed", "wind_dir", "wind_true_speed", "wind_true_dir")
#: FRT-DS-ESSO's column names (units stripped) for shipmc's
ESSO = {
    "t": "t",
    "x_position_mid": "x",
    "y_position_mid": "y",
    "psi_hat": "psi",
    "u_velo": "u",
    "vm_velo": "v",
    "r_angvelo": "r",
    "delta_rudder": "delta",
    "n_prop": "n",
    "wind_velo_relative_mid": "wind_speed",
    "wind_dir_relative_mid": "wind_dir",
    "wind_velo_true": "wind_true_speed",
    "wind_dir_true": "wind_true_dir",
}
LEAD = 2.0  #: s: a replay starts this long before the execute


def data_dir() -> Path:
    """The measured data: ``SHIPMC_DATA`` if set, else ``../shared/data`` beside the project
    (the FRT-DS-ESSO files are CC BY-NC-SA: read from there, never copied into the project)."""
    return Path(os.environ.get("SHIPMC_DATA", Path(__file__).resolve().parents[3] / "shared" / "data"))


@dataclass
class Trial:
    """One measured (or simulated) free-running trial: arrays (n,) in the file format's units."""

    name: str
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    u: np.ndarray
    v: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    n: np.ndarray | None = None
    wind_speed: np.ndarray | None = None
    wind_dir: np.ndarray | None = None
    wind_true_speed: np.ndarray | None = None
    wind_true_dir: np.ndarray | None = None

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])

    @cached_property
    def held(self) -> np.ndarray:
        """Samples where the rudder is held (its range over 3 s below 0.5 deg) away from zero
        (beyond 2 deg): a trial's orders, not a helmsman's steering."""
        w = max(int(round(3.0 / self.dt)), 2)
        d = pd.Series(self.delta)
        span = d.rolling(w, center=True, min_periods=1).max() - d.rolling(w, center=True, min_periods=1).min()
        return ((span < np.deg2rad(0.5)) & (d.abs() > np.deg2rad(2.0))).to_numpy()

    @property
    def amplitude(self) -> float:
        """The rudder amplitude A [rad]: the median |delta| where the rudder is held."""
        h = self.held
        if not h.any():
            raise ConfigError(f"trial {self.name}: the rudder is never held beyond 2 deg; allowed: a turn or a zig-zag")
        return float(np.median(np.abs(self.delta[h])))

    @cached_property
    def _orders(self) -> list[int]:
        """Index of each order: the rudder half-way to a hold at >= 0.8 A of a new sign (looked for
        up to 3 s before the hold).  Found once per trial (the kind, execute, end and reversals all
        read it; a trial's rudder record is not changed after it is made: ``window`` makes a new one)."""
        A, d = self.amplitude, self.delta
        big = np.nonzero(self.held & (np.abs(d) >= 0.8 * A))[0]
        starts = [big[0]] + [b for a, b in zip(big[:-1], big[1:]) if np.sign(d[a]) != np.sign(d[b])]
        back = int(round(3.0 / self.dt))
        out = []
        for h in starts:
            j = h
            while j > max(h - back, 0) and abs(d[j - 1] - d[h]) < 0.5 * A:
                j -= 1
            out.append(int(j))
        return out

    @property
    def execute(self) -> int:
        """Index of the execute: the first order (the module docstring)."""
        return self._orders[0]

    @property
    def end(self) -> int:
        """One past the last sample of the manoeuvre: where the propeller stops, or the record ends."""
        if self.n is None:
            return len(self.t)
        i = self.execute if self.held.any() else 0  # a record without a rudder order: from its start
        stopped = np.nonzero(self.n[i:] < 0.5 * np.median(self.n[i:]))[0]
        return i + int(stopped[0]) if stopped.size else len(self.t)

    @property
    def reversals(self) -> list[int]:
        """Indices of the rudder's reversals after the execute, up to the end (a zig-zag's; none for a turn)."""
        end = self.end
        return [i for i in self._orders[1:] if i < end]

    @property
    def kind(self) -> str:
        """``zigzag`` (two or more rudder reversals), ``turn`` (none) or ``other``."""
        n = len(self.reversals)
        return "zigzag" if n >= 2 else "turn" if n == 0 else "other"

    @property
    def side(self) -> float:
        """The first turn's side: +1 starboard, -1 port."""
        return float(np.sign(self.delta[self.execute]))

    def air_velocity(self):
        """(north, east) [m/s] arrays: the air's velocity over ground (where it blows to), from the
        true wind, else from the relative wind plus the measured ship velocity; None without wind."""
        if self.wind_true_speed is not None and self.wind_true_dir is not None:
            V, g = self.wind_true_speed, self.wind_true_dir
            return -V * np.cos(g), -V * np.sin(g)
        if self.wind_speed is None or self.wind_dir is None:
            return None
        c, s = np.cos(self.psi), np.sin(self.psi)
        ax, ay = -self.wind_speed * np.cos(self.wind_dir), -self.wind_speed * np.sin(self.wind_dir)  # ship axes
        return ax * c - ay * s + self.u * c - self.v * s, ax * s + ay * c + self.u * s + self.v * c

    def window(self, i0: int, i1: int) -> Trial:
        """The samples [i0, i1), time kept."""
        cut = {k: (None if a is None else a[i0:i1]) for k, a in self._arrays().items()}
        return Trial(self.name, **cut)

    def _arrays(self) -> dict:
        return {k: getattr(self, k) for k in COLUMNS + OPTIONAL}


_DEG, _KN = {"rad": 1.0, "deg": np.pi / 180}, {"m/s": 1.0, "kn": 1852 / 3600}
#: units a header may name (``name [unit]``), each with its factor to the SI unit (none: SI)
UNITS = {
    **dict.fromkeys(("x", "y"), {"m": 1.0}),
    **dict.fromkeys(("psi", "delta", "wind_dir", "wind_true_dir"), _DEG),
    **dict.fromkeys(("u", "v", "wind_speed", "wind_true_speed"), _KN),
    "t": {"s": 1.0, "ms": 1e-3},
    "r": {"rad/s": 1.0, "deg/s": np.pi / 180},
    "n": {"1/s": 1.0, "rps": 1.0, "rpm": 1 / 60},
}
MAX_BYTES = 256 * 2**20  #: the largest trial file read [bytes]: 256 MiB, some 3 million samples


def _file(path: Path) -> None:
    """Refuse a FIFO (it would block), a link to /dev/zero (never ends) or a huge file, unread."""
    try:
        st = path.stat()  # follows a link to what it names
    except OSError as e:
        raise ConfigError(f"trial {path}: cannot be read ({e.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ConfigError(f"trial {path}: not a regular file; allowed: a CSV file")
    if st.st_size > MAX_BYTES:
        raise ConfigError(f"trial {path}: {st.st_size / 2**20:.0f} MiB; allowed: at most {MAX_BYTES // 2**20} MiB")


def _split_header(header: str) -> tuple[str, str | None]:
    name, _, rest = header.partition("[")  # name [unit]
    return name.strip(), (rest.split("]")[0].strip() or None) if rest else None


def _kinematics(path: Path, t, x, y, psi, u, v) -> None:
    """Refuse a track that contradicts its heading and velocities, d(x, y)/dt = R(psi) (u, v) (a
    heading in degrees, swapped axes or signs): a residual over half the speed's RMS."""
    if len(t) < 5:
        return
    dt = np.gradient(t)
    vx, vy = np.gradient(x) / dt, np.gradient(y) / dt
    ex, ey = u * np.cos(psi) - v * np.sin(psi), u * np.sin(psi) + v * np.cos(psi)
    speed = np.sqrt(np.mean(ex**2 + ey**2))
    resid = np.sqrt(np.mean((vx - ex) ** 2 + (vy - ey) ** 2))
    if speed > 0.05 and resid > 0.5 * speed:
        raise ConfigError(
            f"trial {path}: the track does not follow its heading and velocities (d(x, y)/dt differs from "
            f"R(psi) (u, v) by {resid:.3g} m/s RMS at {speed:.3g} m/s); allowed: psi in rad clockwise from x "
            "north, u, v in m/s at midship (a header's unit converts: psi [deg])"
        )


def _rudder_sign(path: Path, t, r, delta) -> None:
    """Refuse a rudder whose sign contradicts the turn: the least-squares fit r' = a delta + b r + c
    (a Nomoto model's K/T as a) with a below zero by more than three standard errors.  Every
    measured Esso Osaka trial gives a = +0.009 to +0.024 1/s^2, and -a with its rudder flipped."""
    if len(t) < 20 or np.std(delta) < np.deg2rad(1.0):  # a rudder that does not move says nothing
        return
    A = np.column_stack([delta, r, np.ones_like(delta)])
    y = np.gradient(r, t)
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    resid = y - A @ coef
    cov = np.linalg.pinv(A.T @ A) * (resid @ resid) / max(len(t) - 3, 1)
    if coef[0] + 3 * np.sqrt(cov[0, 0]) < 0:
        raise ConfigError(
            f"trial {path}: a positive rudder turns the ship to port here (yaw acceleration against delta: "
            f"{coef[0]:.3g} 1/s^2); allowed: delta > 0 turning the ship to starboard (flip the rudder column's sign)"
        )


def read(path) -> Trial:
    """A trial from a CSV in shipmc's format or FRT-DS-ESSO's (told apart by the column names), in
    SI units, checked as the module doc says."""
    path = Path(path)
    _file(path)
    try:
        df = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
        raise ConfigError(f"trial {path}: not a readable CSV ({e})") from None
    heads = [_split_header(c) for c in df.columns]
    df.columns = [n for n, _ in heads]
    if "x_position_mid" in df.columns:
        df = df.rename(columns=ESSO)
        heads = [(ESSO.get(n, n), u) for n, u in heads]
    missing = [c for c in COLUMNS if c not in df.columns]
    if missing:
        raise ConfigError(
            f"trial {path}: no column {', '.join(missing)}; allowed: shipmc's trial format "
            f"({', '.join(COLUMNS)}[, {', '.join(OPTIONAL)}]) or FRT-DS-ESSO's"
        )
    factor = {}
    for name, unit in heads:
        if name not in UNITS:
            continue
        if unit is not None and unit not in UNITS[name]:
            raise ConfigError(f"trial {path}: column {name} in [{unit}]; allowed: {', '.join(UNITS[name])}")
        factor[name] = UNITS[name][unit] if unit is not None else 1.0
    keep = [c for c in COLUMNS + OPTIONAL if c in df.columns]
    df = df[keep].apply(pd.to_numeric, errors="coerce").dropna(how="all")
    bad = df[list(COLUMNS)].isna().any(axis=1)
    if bad.any():
        row = int(np.argmax(bad.to_numpy())) + 2  # the file's line: header and 1-based
        raise ConfigError(
            f"trial {path}: line {row} has no number in a required column; allowed: numbers in {', '.join(COLUMNS)}"
        )
    inf = np.isinf(df.to_numpy(float)).any(axis=1)
    if inf.any():
        row = int(np.argmax(inf)) + 2
        raise ConfigError(f"trial {path}: line {row} has an infinite value; allowed: finite numbers")
    arr = {c: df[c].to_numpy(float) * factor.get(c, 1.0) if c in df.columns else None for c in COLUMNS + OPTIONAL}
    t = arr["t"]
    if len(t) < 3 or not np.allclose(np.diff(t), t[1] - t[0], rtol=1e-3, atol=1e-9) or t[1] <= t[0]:
        raise ConfigError(f"trial {path}: t must rise on a uniform step (>= 3 samples); allowed: a uniform time grid")
    arr["psi"] = np.unwrap(arr["psi"])
    _kinematics(path, t, arr["x"], arr["y"], arr["psi"], arr["u"], arr["v"])
    _rudder_sign(path, t, arr["r"], arr["delta"])
    return Trial(path.stem, **arr)


def write(trial: Trial, path) -> Path:
    """The trial in shipmc's format (the columns it has)."""
    cols = {k: a for k, a in trial._arrays().items() if a is not None}
    path = Path(path)
    pd.DataFrame(cols).to_csv(path, index=False, float_format="%.10g")
    return path


def from_trace(name: str, tr: dict, j: int = 0, n=None) -> Trial:
    """A trial from a :func:`shipmc.manoeuvring.manoeuvres.run` trace (replicate ``j``), e.g. to test the replay."""
    arr = {k: tr[k][:, j].copy() for k in COLUMNS}
    return Trial(name, **arr, n=None if n is None else np.broadcast_to(n, arr["t"].shape).astype(float))
