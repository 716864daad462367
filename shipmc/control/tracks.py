r"""Tracks: desired paths and the exact projection of the ship onto them.

A track is a curve c(sigma) = (x_p(sigma), y_p(sigma)) [m] with a parameter sigma (its own
unit, e.g. the x coordinate for the sinusoid).  From the projection sigma* of the ship's
position p onto the curve (the nearest point, found by Newton iteration on
g(sigma) = (c - p) . c' = 0, warm-started from the previous value) follow (docs/model.md, Guidance):

    psi_p = atan2(y_p', x_p')                       path tangent angle [rad]
    kappa = (x_p' y_p'' - y_p' x_p'') / |c'|^3      signed curvature [1/m], > 0 turning to starboard
    dy    = (p - c) . n,  n = (-sin psi_p, cos psi_p)   cross-track error [m], > 0 to starboard
    s     = int |c'| dsigma                         along-track progress [m]

Interface for other shapes: subclass :class:`Track` and give ``curve`` (point, first and second
derivative, vectorised) and the parameter range; or :class:`PhaseTrack` for a curve built from
sines and cosines of phases linear in sigma (its projection reuses the trigonometry); or override
``project`` for piecewise shapes.

Paper track: y_d = 300 sin(0.0004 pi x): amplitude 300 m, wavelength 5000 m.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated as A

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from shipmc.base.batchmath import wrap
from shipmc.base.errors import ConfigError
from shipmc.base.ranges import at_least, between, finite, nonneg, positive


@dataclass
class Frame:
    """Path frame at the projection of each replicate (arrays (N,))."""

    sigma: np.ndarray  #: curve parameter of the nearest point
    psi_p: np.ndarray  #: tangent angle [rad]
    kappa: np.ndarray  #: curvature [1/m]
    dy: np.ndarray  #: signed cross-track error [m]
    speed: np.ndarray  #: |c'(sigma)| [m per unit sigma]
    tx: np.ndarray  #: unit tangent, north component [-]
    ty: np.ndarray  #: unit tangent, east component [-]


class Track:
    """A parametrised planar curve. Subclasses give ``curve`` and the parameter range."""

    sigma_start: float = 0.0
    sigma_end: float = np.inf
    #: Newton iterations per evaluation: warm-started from the previous RK stage, <= 1 m away,
    #: two quadratic steps reach machine precision
    newton_iters: int = 2

    def curve(self, sigma):
        """(x, y, x', y', x'', y'') at sigma; derivatives with respect to sigma."""
        raise NotImplementedError

    def initial_sigma(self, x, y):
        """Global nearest-point search on a grid of 2001 points (first call only; over the first
        10 km of parameter on an unbounded track), refined by Newton."""
        lo = self.sigma_start
        hi = self.sigma_end if np.isfinite(self.sigma_end) else lo + 1e4
        grid = np.linspace(lo, hi, 2001)
        gx, gy = self.curve(grid)[:2]
        x, y = np.asarray(x, float), np.asarray(y, float)
        sigma = np.empty_like(x)
        for i in range(0, x.size, 256):  # in chunks: the distance table stays a few MB
            d2 = (gx[None, :] - x[i : i + 256, None]) ** 2 + (gy[None, :] - y[i : i + 256, None]) ** 2
            sigma[i : i + 256] = grid[np.argmin(d2, axis=1)]
        for _ in range(20):
            sigma = self._newton(x, y, sigma)
        return sigma

    def _newton(self, x, y, sigma, curve=None):
        """One Newton step from sigma; ``curve``: the curve at sigma if the caller has it."""
        cx, cy, dx, dy, ddx, ddy = self.curve(sigma) if curve is None else curve
        ex, ey = cx - x, cy - y
        g = ex * dx + ey * dy
        gp = dx * dx + dy * dy + ex * ddx + ey * ddy
        # gp > 0 near the nearest point; guard the far field, where Newton would step to a maximum
        gp = np.maximum(gp, 0.1 * (dx * dx + dy * dy))
        return np.minimum(np.maximum(sigma - g / gp, self.sigma_start), self.sigma_end)

    def project(self, x, y, sigma0) -> Frame:
        """Frame at the nearest point, warm-started from sigma0 (a fixed number of iterations,
        so a replicate's numbers do not depend on the rest of the batch)."""
        sigma = sigma0
        for _ in range(self.newton_iters):
            sigma = self._newton(x, y, sigma)
        return self.frame(x, y, sigma)

    def frame(self, x, y, sigma, curve=None) -> Frame:
        cx, cy, dx, dy, ddx, ddy = self.curve(sigma) if curve is None else curve
        speed = np.sqrt(dx * dx + dy * dy)  # |c'| is O(1): no need for hypot's overflow guard (4x slower)
        psi_p = np.arctan2(dy, dx)
        kappa = (dx * ddy - dy * ddx) / (speed * speed * speed)
        tx, ty = dx / speed, dy / speed
        e = -(x - cx) * ty + (y - cy) * tx
        return Frame(sigma, psi_p, kappa, e, speed, tx, ty)

    def arclength(self, sigma):
        """Along-track distance [m] from the start to sigma: Gauss-Legendre quadrature (8 nodes)
        on 8192 cells, cubic Hermite interpolation with the exact ds/dsigma = |c'| between them.
        An unbounded track is tabulated over 2e5 units of sigma (200 km for the sinusoid)."""
        sigma = np.asarray(sigma, float)
        if not hasattr(self, "_s_table"):
            hi = self.sigma_end if np.isfinite(self.sigma_end) else self.sigma_start + 2e5
            knots = np.linspace(self.sigma_start, hi, 8193)
            xg, wg = np.polynomial.legendre.leggauss(8)
            a, b = knots[:-1, None], knots[1:, None]
            nodes = 0.5 * (a + b) + 0.5 * (b - a) * xg
            dx, dy = self.curve(nodes.ravel())[2:4]
            seg = 0.5 * (knots[1:] - knots[:-1]) * (np.hypot(dx, dy).reshape(nodes.shape) @ wg)
            kx, ky = self.curve(knots)[2:4]
            self._s_table = CubicHermiteSpline(knots, np.concatenate([[0.0], np.cumsum(seg)]), np.hypot(kx, ky))
        return self._s_table(sigma)

    @property
    def length(self) -> float:
        """Total length [m] (inf for an unbounded track)."""
        return float(self.arclength(self.sigma_end)) if np.isfinite(self.sigma_end) else np.inf


#: largest phase increment |k dsigma| [rad] whose sine and cosine come from their Taylor series
#: (sine to d^5, cosine to d^6: truncation below 3e-18); a larger one (a jump) gets np.sin and
#: np.cos.  Warm-started increments are about k U dt / 2: 1.1e-3 rad on the paper's track at dt 0.25 s
SERIES_MAX = 0.01


def _rotate(s, c, d):
    """sin and cos of (theta + d) from s = sin theta, c = cos theta and a small d (angle addition)."""
    d2 = d * d
    sd = d * (1 + d2 * (d2 * (1 / 120) - 1 / 6))
    cd = 1 + d2 * (d2 * (1 / 24 - d2 * (1 / 720)) - 0.5)
    return s * cd + c * sd, c * cd - s * sd


class PhaseTrack(Track):
    r"""A track whose curve is linear in sin theta_j and cos theta_j of phases
    theta_j = k_j sigma + phi_j (arrays (m, 1) ``k`` [rad per unit sigma], ``phi`` [rad]).

    The warm-started projection evaluates one sine-cosine pair per call instead of one per Newton
    iterate: each iterate's sines and cosines are rotated from the previous ones by the small
    increment k_j dsigma (:func:`_rotate`), which stays within a few ulp of np.sin and np.cos.
    Subclasses give ``curve_trig(sigma, s, c)`` with s, c of shape (m, N)."""

    k: np.ndarray
    phi: np.ndarray

    def curve_trig(self, sigma, s, c):
        """(x, y, x', y', x'', y'') at sigma from s = sin theta, c = cos theta."""
        raise NotImplementedError

    def curve(self, sigma):
        sigma = np.asarray(sigma, float)
        theta = self.k * sigma + self.phi
        return self.curve_trig(sigma, np.sin(theta), np.cos(theta))

    def project(self, x, y, sigma0) -> Frame:
        sigma = sigma0
        theta = self.k * sigma + self.phi
        s, c = np.sin(theta), np.cos(theta)
        for _ in range(self.newton_iters):
            new = self._newton(x, y, sigma, self.curve_trig(sigma, s, c))
            d = self.k * (new - sigma)
            s, c = _rotate(s, c, d)
            big = np.abs(d) > SERIES_MAX
            if big.any():
                theta = (self.k * new + self.phi)[big]
                s[big], c[big] = np.sin(theta), np.cos(theta)
            sigma = new
        return self.frame(x, y, sigma, self.curve_trig(sigma, s, c))


class Multisine(PhaseTrack):
    """y = sum_j A_j sin(2 pi x / lambda_j + phi_j), parametrised by x [m]: the paper's "complex
    curve" as a sum of sinusoids. amplitudes [m], wavelengths [m], phases [rad]."""

    def __init__(
        self,
        amplitudes: A[list[float], finite("m")] = (300.0,),
        wavelengths: A[list[float], at_least(10, "m")] = (5000.0,),
        phases: A[list[float] | None, finite("rad")] = None,
        length_x: A[float, positive("m", inf_ok=True)] = np.inf,
    ):
        self.A = np.asarray(amplitudes, float)[:, None]
        self.k = 2 * np.pi / np.asarray(wavelengths, float)[:, None]
        self.phi = np.zeros_like(self.A) if phases is None else np.asarray(phases, float)[:, None]
        if not (self.A.shape == self.k.shape == self.phi.shape):
            raise ConfigError("track: amplitudes, wavelengths and phases must have the same length")
        self.sigma_end = length_x

    def curve_trig(self, sigma, s, c):
        one = np.ones_like(sigma)
        if self.A.shape[0] == 1:  # one sinusoid: no sum over components (the paper's hot path)
            A, k = self.A[0, 0], self.k[0, 0]
            Ak = A * k
            return sigma, A * s[0], one, Ak * c[0], 0.0 * one, -(Ak * k) * s[0]
        return (
            sigma,
            (self.A * s).sum(0),
            one,
            (self.A * self.k * c).sum(0),
            0.0 * one,
            -(self.A * self.k**2 * s).sum(0),
        )


class Sinusoid(Multisine):
    """y = A sin(2 pi x / wavelength), parametrised by x [m]; the paper's track by default."""

    def __init__(
        self,
        amplitude: A[float, finite("m")] = 300.0,
        wavelength: A[float, at_least(10, "m")] = 5000.0,
        length_x: A[float, positive("m", inf_ok=True)] = np.inf,
    ):
        super().__init__((amplitude,), (wavelength,), None, length_x)


class Circle(PhaseTrack):
    """Circle of radius R [m] entered at the origin heading north (psi = 0), turning to starboard
    (direction +1, clockwise seen from above) or port (-1), for ``laps`` laps.
    Parametrised by arc length sigma [m]: heading psi_p = direction sigma / R."""

    def __init__(
        self,
        radius: A[float, positive("m")] = 2000.0,
        direction: A[int, between(-1, 1, note="+1 starboard, -1 port")] = 1,
        laps: A[float, positive()] = 1.0,
    ):
        if not radius > 0:
            raise ConfigError(f"track.radius={radius!r} is out of range: allowed > 0 m")
        if direction not in (1, -1):
            raise ConfigError(f"track.direction={direction!r} is out of range: allowed +1 (starboard), -1 (port)")
        self.R, self.dir = float(radius), int(direction)
        self.sigma_end = 2 * np.pi * self.R * laps
        self.k, self.phi = np.array([[self.dir / self.R]]), np.zeros((1, 1))  # phase: heading psi_p

    def curve_trig(self, sigma, s, c):
        s, c, k = s[0], c[0], self.k[0, 0]
        return (self.dir * self.R * s, self.dir * self.R * (1 - c), c, s, -k * s, k * c)


class FigureEight(PhaseTrack):
    """Lemniscate of Gerono x = a sin t, y = (a/2) sin 2t [m] (parameter t [rad]), ``laps`` times
    around; it crosses itself at the origin, where the warm-started projection keeps the branch."""

    def __init__(self, size: A[float, positive("m")] = 3000.0, laps: A[float, positive()] = 1.0):
        self.a = float(size)
        self.sigma_end = 2 * np.pi * laps
        self.k, self.phi = np.array([[1.0], [2.0]]), np.zeros((2, 1))  # phases t and 2t

    def curve_trig(self, t, s, c):
        a, (s, s2), (c, c2) = self.a, s, c
        return (a * s, 0.5 * a * s2, a * c, a * c2, -a * s, -2 * a * s2)


class WaypointRoute(Track):
    """Polyline through waypoints [m] with circular-arc fillets of radius ``turn_radius`` [m] at
    the inner waypoints, parametrised by arc length.  Projection is closed form per segment (line
    or arc); among the segments within ``window`` [m] of along-track distance of the previous
    projection the nearest wins, so a route that crosses itself keeps its branch."""

    def __init__(
        self, waypoints: list, turn_radius: A[float, nonneg("m")] = 500.0, window: A[float, positive("m")] = 1000.0
    ):
        try:
            P = np.asarray(waypoints, float)
        except (TypeError, ValueError):  # ragged, or not numbers
            P = np.empty(0)
        if P.ndim != 2 or P.shape[1] != 2 or not np.all(np.isfinite(P)):
            raise ConfigError("track.waypoints: need a list of [x, y] pairs in metres")
        if len(P) < 2:
            raise ConfigError(f"track.waypoints: {len(P)} waypoint(s); a route needs at least 2")
        legs = np.diff(P, axis=0)
        lengths = np.hypot(legs[:, 0], legs[:, 1])
        if np.any(lengths < 1e-6):
            j = int(np.argmax(lengths < 1e-6))
            raise ConfigError(f"track.waypoints: waypoints {j} and {j + 1} repeat the point {P[j].tolist()}")
        if turn_radius < 0:
            raise ConfigError(f"track.turn_radius={turn_radius}: must be >= 0 m")
        head = np.arctan2(legs[:, 1], legs[:, 0])
        turn = wrap(np.diff(head))  # signed turn at inner waypoints
        cut = turn_radius * np.tan(np.abs(turn) / 2)  # tangent length of each fillet
        room = lengths.copy()
        for j, c in enumerate(cut):  # fillet j sits at waypoint j + 1, between legs j and j + 1
            room[j] -= c
            room[j + 1] -= c
        if np.any(room < -1e-9):
            j = int(np.argmax(room < -1e-9))
            raise ConfigError(
                f"track.turn_radius={turn_radius}: fillets do not fit on leg {j} "
                f"({lengths[j]:.1f} m long); use a smaller radius or fewer sharp turns"
            )
        # segments: kind (0 line, 1 arc), start point, start heading, length, signed curvature
        segs = []
        start = P[0]
        for j in range(len(legs)):
            end = P[j + 1] - (cut[j] if j < len(cut) else 0.0) * np.array([np.cos(head[j]), np.sin(head[j])])
            L = float(np.hypot(*(end - start)))
            if L > 1e-9:
                segs.append((start, head[j], L, 0.0))
            if j < len(cut) and abs(turn[j]) > 1e-12:
                kappa = np.sign(turn[j]) / turn_radius
                segs.append((end, head[j], abs(turn[j]) * turn_radius, kappa))
                start = P[j + 1] + cut[j] * np.array([np.cos(head[j + 1]), np.sin(head[j + 1])])
            else:
                start = end
        self.seg_p = np.array([s[0] for s in segs])
        self.seg_h = np.array([s[1] for s in segs])
        self.seg_L = np.array([s[2] for s in segs])
        self.seg_k = np.array([s[3] for s in segs])
        self.seg_s0 = np.concatenate([[0.0], np.cumsum(self.seg_L)[:-1]])
        self.sigma_end = float(self.seg_L.sum())
        self.window = window

    def _seg_eval(self, j, u):
        """Point, unit tangent and curvature at distance u along segment j (arrays)."""
        (px, py), h, k = self.seg_p[j], self.seg_h[j], self.seg_k[j]
        if k == 0.0:
            c, s = np.cos(h), np.sin(h)
            return px + u * c, py + u * s, c + 0 * u, s + 0 * u
        psi = h + k * u
        return (px + (np.sin(psi) - np.sin(h)) / k, py - (np.cos(psi) - np.cos(h)) / k, np.cos(psi), np.sin(psi))

    def curve(self, sigma):
        sigma = np.asarray(sigma, float)
        j = np.clip(np.searchsorted(self.seg_s0, sigma, side="right") - 1, 0, len(self.seg_L) - 1)
        out = [np.empty_like(sigma) for _ in range(6)]
        for jj in np.unique(j):
            m = j == jj
            x, y, tx, ty = self._seg_eval(jj, sigma[m] - self.seg_s0[jj])
            k = self.seg_k[jj]
            for o, v in zip(out, (x, y, tx, ty, -k * ty, k * tx)):
                o[m] = v
        return tuple(out)

    def _nearest_on(self, j, x, y):
        """Arc length along segment j of the nearest point to (x, y), and its squared distance."""
        (px, py), h, L, k = self.seg_p[j], self.seg_h[j], self.seg_L[j], self.seg_k[j]
        if k == 0.0:
            u = np.clip((x - px) * np.cos(h) + (y - py) * np.sin(h), 0, L)
        else:
            cx, cy = px - np.sin(h) / k, py + np.cos(h) / k  # arc centre
            ang = np.arctan2(y - cy, x - cx)
            ang0 = np.arctan2(py - cy, px - cx)
            du = wrap((ang - ang0) * np.sign(k))
            u = np.clip(du / abs(k), 0, L)
            # a point beyond the arc's ends projects on the nearer end
        qx, qy = self._seg_eval(j, u)[:2]
        return self.seg_s0[j] + u, (qx - x) ** 2 + (qy - y) ** 2

    def _project_sigma(self, x, y, sigma0):
        best_s = np.zeros_like(x)
        best_d = np.full_like(x, np.inf)
        segments = range(len(self.seg_L))
        if sigma0 is not None:
            # only the segments some replicate's window reaches: the cost does not grow with the
            # route's length, and a segment outside a replicate's window never wins for it anyway
            lo = np.searchsorted(self.seg_s0 + self.seg_L, np.min(sigma0) - self.window, side="left")
            hi = np.searchsorted(self.seg_s0, np.max(sigma0) + self.window, side="right")
            segments = range(max(0, lo), min(len(self.seg_L), hi))
        for j in segments:
            s, d = self._nearest_on(j, x, y)
            if sigma0 is not None:
                lo, hi = self.seg_s0[j], self.seg_s0[j] + self.seg_L[j]
                near = (sigma0 > lo - self.window) & (sigma0 < hi + self.window)
                d = np.where(near, d, np.inf)
            better = d < best_d
            best_s = np.where(better, s, best_s)
            best_d = np.where(better, d, best_d)
        return best_s

    def initial_sigma(self, x, y):
        return self._project_sigma(np.asarray(x, float), np.asarray(y, float), None)

    def project(self, x, y, sigma0) -> Frame:
        return self.frame(x, y, self._project_sigma(x, y, sigma0))


def load_route_csv(path: str):
    """Waypoints from a CSV file with header columns x_m, y_m (one waypoint per row)."""
    import pandas as pd

    if Path(path).exists() and not Path(path).is_file():  # a FIFO or a device would block the read
        raise ConfigError(f"track.path={path!r}: not a regular file")
    try:
        df = pd.read_csv(path)
    except FileNotFoundError:
        raise ConfigError(f"track.path={path!r}: no such file") from None
    except Exception as e:  # pandas' parser errors
        raise ConfigError(f"track.path={path!r}: not a readable CSV ({e})") from None
    if not {"x_m", "y_m"} <= set(df.columns):
        raise ConfigError(f"track.path={path!r}: needs columns x_m, y_m; has {list(df.columns)}")
    P = df[["x_m", "y_m"]].apply(pd.to_numeric, errors="coerce").to_numpy()
    if not np.all(np.isfinite(P)):
        row = int(np.argmax(~np.all(np.isfinite(P), axis=1)))
        raise ConfigError(f"track.path={path!r}: row {row + 1} is not a pair of finite numbers")
    return P


class CsvRoute(WaypointRoute):
    """A :class:`WaypointRoute` whose waypoints come from a CSV file (columns x_m, y_m)."""

    def __init__(self, path: str, turn_radius: A[float, nonneg("m")] = 500.0, window: A[float, positive("m")] = 1000.0):
        super().__init__(load_route_csv(path), turn_radius, window)
