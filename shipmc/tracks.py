r"""Tracks: desired paths and the exact projection of the ship onto them.

A track is a curve c(sigma) = (x_p(sigma), y_p(sigma)) [m] with a parameter sigma (its own
unit, e.g. the x coordinate for the sinusoid).  From the projection sigma* of the ship's
position p onto the curve (the nearest point, found by Newton iteration on
g(sigma) = (c - p) . c' = 0, warm-started from the previous value) follow (model.md §2):

    psi_p = atan2(y_p', x_p')                       path tangent angle [rad]
    kappa = (x_p' y_p'' - y_p' x_p'') / |c'|^3      signed curvature [1/m], > 0 turning to starboard
    dy    = (p - c) . n,  n = (-sin psi_p, cos psi_p)   cross-track error [m], > 0 to starboard
    s     = int |c'| dsigma                         along-track progress [m]

Interface for other shapes: subclass :class:`Track` and give ``curve`` (point, first and second
derivative, vectorised) and the parameter range; or override ``project`` for piecewise shapes.

Paper track: y_d = 300 sin(0.0004 pi x): amplitude 300 m, wavelength 5000 m.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Frame:
    """Path frame at the projection of each replicate (arrays (N,))."""

    sigma: np.ndarray  #: curve parameter of the nearest point
    psi_p: np.ndarray  #: tangent angle [rad]
    kappa: np.ndarray  #: curvature [1/m]
    dy: np.ndarray  #: signed cross-track error [m]
    speed: np.ndarray  #: |c'(sigma)| [m per unit sigma]


class Track:
    """A parametrised planar curve. Subclasses give ``curve`` and the parameter range."""

    sigma_start: float = 0.0
    sigma_end: float = np.inf
    newton_iters: int = 3

    def curve(self, sigma):
        """(x, y, x', y', x'', y'') at sigma; derivatives with respect to sigma."""
        raise NotImplementedError

    # -- derived ------------------------------------------------------------------------
    def start_pose(self):
        """(x, y, psi_p) at the start of the track."""
        x, y, dx, dy, _, _ = self.curve(np.array([self.sigma_start]))
        return float(x[0]), float(y[0]), float(np.arctan2(dy[0], dx[0]))

    def initial_sigma(self, x, y, window=None, n=2001):
        """Global nearest-point search on a grid (first call only), refined by Newton."""
        lo = self.sigma_start
        hi = self.sigma_end if np.isfinite(self.sigma_end) else lo + (window or 1e4)
        grid = np.linspace(lo, hi, n)
        gx, gy = self.curve(grid)[:2]
        d2 = (gx[None, :] - np.asarray(x)[:, None]) ** 2 + (gy[None, :] - np.asarray(y)[:, None]) ** 2
        sigma = grid[np.argmin(d2, axis=1)]
        for _ in range(20):
            sigma = self._newton(x, y, sigma)
        return sigma

    def _newton(self, x, y, sigma):
        cx, cy, dx, dy, ddx, ddy = self.curve(sigma)
        ex, ey = cx - x, cy - y
        g = ex * dx + ey * dy
        gp = dx * dx + dy * dy + ex * ddx + ey * ddy
        # gp > 0 near the nearest point; guard the far field, where Newton would step to a maximum
        gp = np.where(gp > 0.1 * (dx * dx + dy * dy), gp, dx * dx + dy * dy)
        return np.clip(sigma - g / gp, self.sigma_start, self.sigma_end)

    def project(self, x, y, sigma0) -> Frame:
        """Frame at the nearest point, warm-started from sigma0 (a fixed number of iterations,
        so a replicate's numbers do not depend on the rest of the batch)."""
        sigma = sigma0
        for _ in range(self.newton_iters):
            sigma = self._newton(x, y, sigma)
        return self.frame(x, y, sigma)

    def frame(self, x, y, sigma) -> Frame:
        cx, cy, dx, dy, ddx, ddy = self.curve(sigma)
        speed = np.hypot(dx, dy)
        psi_p = np.arctan2(dy, dx)
        kappa = (dx * ddy - dy * ddx) / speed ** 3
        e = (-(x - cx) * dy + (y - cy) * dx) / speed
        return Frame(sigma, psi_p, kappa, e, speed)

    def arclength(self, sigma):
        """Along-track distance [m] from the start to sigma (Gauss-Legendre, 8 nodes per cell)."""
        sigma = np.asarray(sigma, float)
        if not hasattr(self, "_s_table"):
            hi = self.sigma_end if np.isfinite(self.sigma_end) else self.sigma_start + 1e6
            knots = np.linspace(self.sigma_start, hi, 4097)
            xg, wg = np.polynomial.legendre.leggauss(8)
            a, b = knots[:-1, None], knots[1:, None]
            nodes = 0.5 * (a + b) + 0.5 * (b - a) * xg
            dx, dy = self.curve(nodes.ravel())[2:4]
            seg = 0.5 * (knots[1:] - knots[:-1]) * (np.hypot(dx, dy).reshape(nodes.shape) @ wg)
            self._s_table = (knots, np.concatenate([[0.0], np.cumsum(seg)]))
        knots, s = self._s_table
        return np.interp(sigma, knots, s)

    @property
    def length(self) -> float:
        """Total length [m] (inf for an unbounded track)."""
        return float(self.arclength(self.sigma_end)) if np.isfinite(self.sigma_end) else np.inf


class Sinusoid(Track):
    """y = A sin(2 pi x / wavelength), parametrised by x [m]; the paper's track by default."""

    def __init__(self, amplitude: float = 300.0, wavelength: float = 5000.0,
                 length_x: float = np.inf):
        self.A = amplitude
        self.k = 2 * np.pi / wavelength
        self.sigma_end = length_x

    def curve(self, sigma):
        kx = self.k * sigma
        s, c = np.sin(kx), np.cos(kx)
        one = np.ones_like(sigma)
        return (sigma, self.A * s, one, self.A * self.k * c,
                0.0 * one, -self.A * self.k ** 2 * s)
