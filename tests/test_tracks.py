"""Projection onto tracks against brute force; frame quantities against closed forms."""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from shipmc.control.tracks import SERIES_MAX, Circle, FigureEight, Multisine, Sinusoid, Track, _rotate


def brute_force(track, x, y, lo, hi):
    grid = np.linspace(lo, hi, 200001)
    cx, cy = track.curve(grid)[:2]
    j = np.argmin((cx - x) ** 2 + (cy - y) ** 2)
    res = minimize_scalar(
        lambda s: float(np.sum((np.array(track.curve(np.array([s]))[:2]).ravel() - (x, y)) ** 2)),
        bounds=(grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]),
        method="bounded",
        options={"xatol": 1e-10},
    )
    return res.x


def test_sinusoid_projection_matches_brute_force():
    tr = Sinusoid(300, 5000)
    rng = np.random.default_rng(0)
    x = rng.uniform(1000, 10000, 40)  # away from the start point, where the nearest point is the end
    y = 300 * np.sin(2 * np.pi * x / 5000) + rng.uniform(-400, 400, 40)
    sigma = tr.initial_sigma(x, y)
    for i in range(len(x)):
        ref = brute_force(tr, x[i], y[i], 0, 12000)
        assert sigma[i] == pytest.approx(ref, abs=1e-4)
        cx, cy = tr.curve(np.array([ref]))[:2]
        dist = np.hypot(x[i] - cx[0], y[i] - cy[0])
        fr = tr.frame(x[i : i + 1], y[i : i + 1], sigma[i : i + 1])
        assert abs(fr.dy[0]) == pytest.approx(dist, abs=1e-6)


def test_warm_started_projection_follows_a_moving_point():
    tr = Sinusoid(300, 5000)
    x, y = np.array([0.0]), np.array([50.0])
    sigma = tr.initial_sigma(x, y)
    for _ in range(500):
        x = x + 7.0
        y = 300 * np.sin(2 * np.pi * x / 5000) + 50
        sigma = tr.project(x, y, sigma).sigma
    assert sigma[0] == pytest.approx(brute_force(tr, x[0], y[0], 3000, 4000), abs=1e-6)


def test_sinusoid_frame_closed_forms():
    A, lam = 300.0, 5000.0
    tr = Sinusoid(A, lam)
    k = 2 * np.pi / lam
    s = np.linspace(0, lam, 11)
    cx, cy = tr.curve(s)[:2]
    fr = tr.frame(cx, cy, s)
    np.testing.assert_allclose(fr.psi_p, np.arctan(A * k * np.cos(k * s)), atol=1e-12)
    kappa = -A * k**2 * np.sin(k * s) / (1 + (A * k * np.cos(k * s)) ** 2) ** 1.5
    np.testing.assert_allclose(fr.kappa, kappa, atol=1e-15)
    np.testing.assert_allclose(fr.dy, 0, atol=1e-9)
    # max tangent angle 20.7 deg and min radius ~2110 m (docs/model.md, Guidance)
    assert np.rad2deg(np.max(fr.psi_p)) == pytest.approx(20.65, abs=0.05)
    assert 1 / (A * k**2) == pytest.approx(2111, abs=1)


def test_cross_track_sign_is_starboard_positive():
    tr = Sinusoid(300, 5000)
    # at x = 0 the path heads north-east-ish; a point to its east is to starboard
    fr = tr.frame(np.array([0.0]), np.array([10.0]), np.array([0.0]))
    assert fr.dy[0] > 0


def test_arclength_of_one_period():
    A, lam = 300.0, 5000.0
    tr = Sinusoid(A, lam, length_x=lam)
    from scipy.integrate import quad

    k = 2 * np.pi / lam
    ref = quad(lambda x: np.sqrt(1 + (A * k * np.cos(k * x)) ** 2), 0, lam)[0]
    assert tr.length == pytest.approx(ref, rel=1e-9)


def test_route_projection_looks_only_near_the_previous_point_and_finds_the_nearest(monkeypatch):
    from shipmc.control.tracks import WaypointRoute as Route

    # a long zig-zag route: 2000 waypoints, 1 km legs, fillets of 200 m
    P = [[1000.0 * i, 300.0 * (i % 2)] for i in range(2000)]
    route = Route(P, turn_radius=200.0, window=1000.0)
    rng = np.random.default_rng(0)
    sigma0 = route.sigma_end / 2 + rng.uniform(-300, 300, 64)  # a batch near one place on the route
    x, y = route.curve(sigma0)[:2]
    x, y = x + rng.normal(0, 30, 64), y + rng.normal(0, 30, 64)
    calls = []
    nearest = Route._nearest_on
    monkeypatch.setattr(Route, "_nearest_on", lambda self, j, x, y: calls.append(j) or nearest(self, j, x, y))
    got = route._project_sigma(x, y, sigma0)
    assert len(calls) < 12  # the segments within the window, not all ~4000
    # the same as the brute-force search over every segment within each replicate's window
    for i in range(64):
        best = (np.inf, None)
        for j in range(len(route.seg_L)):
            lo, hi = route.seg_s0[j], route.seg_s0[j] + route.seg_L[j]
            if lo - route.window < sigma0[i] < hi + route.window:
                s, d = nearest(route, j, x[i : i + 1], y[i : i + 1])
                best = min(best, (d[0], s[0]))
        assert got[i] == best[1]


@pytest.mark.parametrize(
    "track",
    [Sinusoid(300, 5000), Multisine((300, 100), (5000, 1800), (0, 1)), Circle(2000, -1, 2), FigureEight(3000, 2)],
    ids=["sinusoid", "multisine", "circle", "figure_eight"],
)
def test_phase_track_projection_equals_the_plain_newton_projection(track):
    """The projection with rotated sines and cosines against Track.project's, which evaluates the
    curve at every Newton iterate: warm starts a stage away and far ones (the np.sin fallback)."""
    rng = np.random.default_rng(3)
    n = 400
    sigma_true = rng.uniform(0.1, 0.9, n) * (track.sigma_end if np.isfinite(track.sigma_end) else 20000)
    cx, cy, dx, dy = track.curve(sigma_true)[:4]
    off = rng.uniform(-50, 50, n) / np.hypot(dx, dy)
    x, y = cx - off * dy, cy + off * dx
    speed = np.hypot(dx, dy)
    for step in (0.4, 5.0, 300.0):  # [m] along the track between warm start and pose
        sigma0 = sigma_true - rng.uniform(-1, 1, n) * step / speed
        got, ref = track.project(x, y, sigma0), Track.project(track, x, y, sigma0)
        np.testing.assert_allclose(got.sigma, ref.sigma, rtol=1e-13, atol=1e-9)
        np.testing.assert_allclose(got.dy, ref.dy, rtol=1e-11, atol=1e-9)
        np.testing.assert_allclose(got.psi_p, ref.psi_p, rtol=0, atol=1e-13)
        np.testing.assert_allclose(got.kappa, ref.kappa, rtol=1e-11, atol=1e-15)


def test_rotated_sine_and_cosine_are_within_an_ulp_of_extended_precision():
    rng = np.random.default_rng(4)
    th = rng.uniform(-20, 20, 20000)
    d = rng.uniform(-SERIES_MAX, SERIES_MAX, 20000)
    s, c = _rotate(np.sin(th), np.cos(th), d)
    exact = th.astype(np.longdouble) + d.astype(np.longdouble)
    assert np.max(np.abs(s - np.sin(exact))) < 4.5e-16
    assert np.max(np.abs(c - np.cos(exact))) < 4.5e-16
