"""Every variant of issue 3: tracks, controllers, ships, disturbances."""

import numpy as np
import pytest
from conftest import make_cfg
from hydra.utils import instantiate
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from shipmc.assembly import build, montecarlo
from shipmc.control.tracks import Circle, FigureEight, Multisine, WaypointRoute

TRACKS = ["sinusoid", "multisine", "straight", "circle", "figure_eight", "route", "route_csv"]


def brute_nearest(track, x, y):
    """Nearest point by dense sampling of the curve plus a bounded 1-D refinement."""
    hi = track.sigma_end if np.isfinite(track.sigma_end) else 20000.0
    grid = np.linspace(track.sigma_start, hi, 400001)
    cx, cy = track.curve(grid)[:2]
    j = int(np.argmin((cx - x) ** 2 + (cy - y) ** 2))
    lo, up = grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]
    f = lambda s: float(np.sum((np.ravel(track.curve(np.array([s]))[:2]) - (x, y)) ** 2))  # noqa: E731
    s = minimize_scalar(f, bounds=(lo, up), method="bounded", options={"xatol": 1e-9}).x
    return s, np.sqrt(f(s))


@pytest.mark.slow
@pytest.mark.parametrize("name", TRACKS)
def test_projection_matches_brute_force(name):
    tr = instantiate(make_cfg(f"track={name}").track)
    rng = np.random.default_rng(1)
    hi = tr.sigma_end if np.isfinite(tr.sigma_end) else 10000.0
    s_true = rng.uniform(0.1 * hi, 0.9 * hi, 25)
    cx, cy, dx, dy = tr.curve(s_true)[:4]
    n = np.hypot(dx, dy)
    off = rng.uniform(-150, 150, 25)  # within the smallest turn radius of every shipped track
    x, y = cx - off * dy / n, cy + off * dx / n
    # warm start near the true point, as the integrator has it
    fr = tr.project(x, y, tr.project(x, y, s_true + 0.001 * hi).sigma)
    for i in range(len(x)):
        _, dist = brute_nearest(tr, x[i], y[i])
        assert abs(fr.dy[i]) == pytest.approx(dist, abs=1e-5)
    np.testing.assert_allclose(fr.dy, off, atol=1e-5)


@pytest.mark.parametrize("name", TRACKS)
def test_curvature_is_the_rate_of_the_tangent_angle(name):
    """kappa = d psi_p / ds, checked by finite differences along the arc length."""
    tr = instantiate(make_cfg(f"track={name}").track)
    hi = tr.sigma_end if np.isfinite(tr.sigma_end) else 10000.0
    s = np.linspace(0.05 * hi, 0.95 * hi, 2001)
    cx, cy = tr.curve(s)[:2]
    fr = tr.frame(cx, cy, s)
    arc = tr.arclength(s)
    psi = np.unwrap(fr.psi_p)
    fd = np.gradient(psi, arc)
    interior = slice(2, -2)
    # routes have curvature jumps at the fillet ends: compare away from them
    smooth = np.abs(np.gradient(fr.kappa, arc)) * (arc[1] - arc[0]) < 1e-7
    m = np.zeros_like(smooth)
    m[interior] = smooth[interior]
    np.testing.assert_allclose(fd[m], fr.kappa[m], atol=2e-7)


def test_circle_closed_forms():
    tr = Circle(radius=1500.0, direction=-1)
    s = np.linspace(0, tr.sigma_end, 50)
    cx, cy = tr.curve(s)[:2]
    centre = (0.0, -1500.0)  # port turn from the origin heading north
    np.testing.assert_allclose(np.hypot(cx - centre[0], cy - centre[1]), 1500.0, rtol=1e-12)
    fr = tr.frame(cx, cy, s)
    np.testing.assert_allclose(fr.kappa, -1 / 1500.0)
    assert tr.length == pytest.approx(2 * np.pi * 1500.0, rel=1e-9)
    # a point 100 m outside the circle is 100 m away, to starboard when turning to port
    x, y = np.array([0.0]), np.array([100.0])
    assert tr.project(x, y, np.array([0.0])).dy[0] == pytest.approx(100.0, abs=1e-9)


def test_route_geometry():
    R = 500.0
    tr = WaypointRoute([[0, 0], [2000, 0], [2000, 2000]], turn_radius=R)
    # a 90 deg turn: two legs shortened by R, plus a quarter circle
    assert tr.length == pytest.approx(4000 - 2 * R + np.pi * R / 2, rel=1e-12)
    assert set(np.round(tr.seg_k * R, 12)) == {0.0, 1.0}
    x, y = tr.curve(np.array([tr.length]))[:2]
    assert (x[0], y[0]) == pytest.approx((2000, 2000))


@pytest.mark.parametrize(
    "wps, radius, msg",
    [
        ([[0, 0]], 100, "at least 2"),
        ([[0, 0], [0, 0], [10, 0]], 100, "repeat"),
        ([[0, 0], [100, 0], [100, 100]], 500, "do not fit"),
    ],
)
def test_route_validation(wps, radius, msg):
    with pytest.raises(ValueError, match=msg):
        WaypointRoute(wps, turn_radius=radius)


@pytest.mark.parametrize(
    "text, msg",
    [
        ("x_m,y_m\n0,0\n", "at least 2"),
        ("x,y\n0,0\n1,1\n", "columns"),
        ("x_m,y_m\n0,0\nfoo,1\n", "row 2"),
        ("x_m,y_m\n0,0\n0,0\n", "repeat"),
    ],
)
def test_route_csv_validation(tmp_path, text, msg):
    p = tmp_path / "r.csv"
    p.write_text(text)
    with pytest.raises(Exception, match=msg):
        instantiate(make_cfg("track=route_csv", f"track.path={p}").track)


@pytest.mark.slow  # fast tier under a minute; runs in the full suite
def test_track_completion_ends_the_run():
    c = make_cfg("track=straight", "track.waypoints=[[0,0],[1000,0]]", "sim.duration=400", "waves.Hs=0", "mc.runs=2")
    df = montecarlo.run_batch(c, [0, 1])
    assert list(df.status) == ["done", "done"]
    # completion is detected at the first sample instant past the end: within one step
    assert 0 <= df.duration_s.iloc[0] - 1000 / 7.2 <= c.sim.dt + 1e-9
    assert df.progress_m.iloc[0] == pytest.approx(1000, abs=0.1)


def test_figure_eight_keeps_its_branch_through_the_crossing():
    tr = FigureEight(size=3000.0)
    s = np.linspace(np.pi - 0.3, np.pi + 0.3, 301)  # through the crossing at the origin
    cx, cy = tr.curve(s)[:2]
    sigma = np.array([s[0]])
    for k in range(1, len(s)):
        sigma = tr.project(cx[k : k + 1], cy[k : k + 1], sigma).sigma
    assert sigma[0] == pytest.approx(s[-1], abs=1e-9)


def test_multisine_reduces_to_the_sinusoid():
    a = Multisine([300.0], [5000.0])
    b = instantiate(make_cfg().track)
    s = np.linspace(0, 8000, 17)
    for u, v in zip(a.curve(s), b.curve(s)):
        np.testing.assert_allclose(u, v)


# -- controllers -------------------------------------------------------------------------------
CALM = ("waves.Hs=0", "mc.runs=2")


@pytest.mark.slow
@pytest.mark.parametrize("name", ["eso_bftsm", "eso_bntsm", "backstepping", "backstepping_noeso"])
def test_paper_style_controllers_converge_on_the_nominal_plant(name):
    """Continuous-time, 10 deg/s servo, calm sea, 2 m off the track: back onto it at least as fast
    as the guidance law's own linear rate, dy' = -l0 l1 dy (time constant 111 s), allows."""
    c = make_cfg(
        "scenario=paper",
        f"controller={name}",
        *CALM,
        "sim.init.dy=2",
        "sim.duration=300",
        "metrics.steady_after=250",
        "metrics.xte_band=0.5",
    )
    df = montecarlo.run_batch(c, [0, 1])
    bound = 1.5 * 2.0 * np.exp(-c.guidance.l0 * c.guidance.l1 * 250)
    assert (df.status == "ok").all()
    assert (df.xte_max_steady_m < bound).all()
    assert (df.settling_time_s < 250).all()


@pytest.mark.slow
@pytest.mark.parametrize("name", ["eso_bftsm_robust", "pid"])
def test_robust_controllers_converge_from_20deg_100m_with_a_slow_gear(name):
    """T_E = 2.5 s, 3 deg/s gear, Hs = 3 m (the paper's calibrated sea), 10 Hz sampled autopilot,
    20 deg and 100 m off."""
    c = make_cfg(
        "scenario=paper",
        f"controller={name}",
        "ship.rate_max_deg_s=3",
        "sim.init.dy=100",
        "sim.init.dpsi_deg=20",
        "sim.duration=1500",
        "sim.mode=sampled",
        "sim.dt=0.1",
        "metrics.steady_after=1000",
    )
    df = montecarlo.run_batch(c, [0, 1, 2])
    assert (df.status == "ok").all()
    assert (df.xte_max_steady_m < 5).all()
    assert (df.rudder_max_deg <= 35).all()


@pytest.mark.slow
def test_paper_gains_do_not_survive_the_slow_gear():
    """The known fragility (docs/model.md, The paper's gains and their limits): the same start
    diverges with the paper's gains."""
    c = make_cfg(
        "scenario=paper",
        "ship.rate_max_deg_s=3",
        "sim.init.dy=100",
        "sim.init.dpsi_deg=20",
        "sim.duration=400",
        "mc.runs=2",
    )
    assert (montecarlo.run_batch(c, [0]).status == "diverged").all()


@pytest.mark.slow
# -- ships ---------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "name, speed", [("yulong", None), ("yulong", 5.0), ("mariner", None), ("frigate", 7.5), ("frigate", 12.0)]
)
def test_ship_step_response(name, speed):
    """Open-loop 2 deg step through the simulator vs an independent solve of the Norrbin ODE
    T r' + r + n3 r^3 = K delta with the ship's published (or interpolated) K, T, n3."""
    over = [f"ship={name}"] + ([f"ship.speed={speed}"] if speed else [])
    c = make_cfg(*over)
    ship = build.make_ship(c.ship)
    sh = c.ship
    if sh.table_U:
        K, T, n3 = (np.interp(speed or sh.U, sh.table_U, sh[f"table_{k}"]) for k in ("K", "T", "n3"))
    else:
        ratio = (speed or sh.U) / sh.U
        K, T, n3 = sh.K * ratio, sh.T / ratio, sh.alpha * sh.K / ratio**2
    assert (ship.K, ship.T, ship.alpha * ship.K) == pytest.approx((K, T, n3), rel=1e-12)
    assert ship.K * ship.L / ship.U == pytest.approx(K * sh.L / (speed or sh.U), rel=1e-12)
    # the simulator's plant, open loop, ideal servo
    import dataclasses

    from tests_support import Constant, Recorder, calm_loop, run, sim_settings

    ideal = dataclasses.replace(ship, T_E=0.0)
    d = np.deg2rad(2.0)
    rec = Recorder(["t", "r"])
    run(calm_loop(ideal, Constant(d)), sim_settings(3 * T, 0.25), rec)
    ref = solve_ivp(
        lambda t, r: (K * d - r - n3 * r**3) / T, (0, rec["t"][-1]), [0.0], t_eval=rec["t"], rtol=1e-10, atol=1e-14
    ).y[0]
    np.testing.assert_allclose(rec["r"][:, 0], ref, rtol=1e-6, atol=1e-12)


# -- disturbances ---------------------------------------------------------------------------------
def test_gust_variance_matches_the_harris_integral():
    from scipy.integrate import quad

    from shipmc.environment.wind import gusts, harris

    f, amp, phi = gusts(12.0, 400, [np.random.default_rng([0, i]) for i in range(3)])
    ref = quad(harris, 0.001, 0.5, args=(12.0,))[0]
    np.testing.assert_allclose(np.sum(amp**2, axis=1) / 2, ref, rtol=0.01)
    # and the time-domain variance of one long realisation
    t = np.arange(0, 20000, 0.5)
    v = np.sum(amp[0] * np.cos(2 * np.pi * f[0] * t[:, None] + phi[0]), axis=1)
    assert v.var() == pytest.approx(ref, rel=0.1)


def test_wind_moment_vanishes_along_the_ship_and_is_odd_across():
    from shipmc.environment.wind import yaw_moment

    args = (7.2, 1600.0, 126.0, 0.1)
    assert yaw_moment(10.0, 0.0, *args) == pytest.approx(0.0, abs=1e-6)
    assert yaw_moment(10.0, np.pi, *args) == pytest.approx(0.0, abs=1e-6)
    assert yaw_moment(10.0, 1.0, *args) == pytest.approx(-yaw_moment(10.0, -1.0, *args))


@pytest.mark.slow
def test_current_is_held_with_the_crab_angle():
    """Across-track current on a straight leg: the track is held with heading -asin(Vc/U), the set
    estimated by the position filter from white GNSS position noise (no velocity output, no slow
    GNSS error, which the ship would follow, and no deadbands, which would let it settle off the
    track)."""
    from tests_support import Recorder, measured, metric_settings

    from shipmc.simulation.integrator import simulate

    c = make_cfg(
        "track=straight",
        "current=uniform",
        "waves=calm",
        "sensors.position_gm_std=0",
        "sensors.velocity=false",  # the position filter of the fixes alone: its set from them
        "sensors.velocity_std=0",
        "sensors.velocity_gm_std=0",
        "autopilot.yaw_deadband_deg=0",
        "autopilot.rudder_deadband_deg=0",
        "controller=eso_bftsm_robust",
        "sim.mode=sampled",
        "sim.dt=0.1",
        "sim.duration=600",  # settled by 300 s (heading within 5e-4 rad, offset 0.02 m)
    )
    loop = build.build_loop(c, [0])
    st = build.settings(c)
    rec = Recorder(["t", "psi", "dy"])
    simulate(loop, st, *measured(loop, metric_settings(c, diverge_xte=1e9, diverge_r=1.0)), trace=rec)
    assert rec["psi"][-1, 0] == pytest.approx(-np.arcsin(0.5 / 7.2), abs=2e-3)
    assert abs(rec["dy"][-1, 0]) < 0.5


OPTIONS = (
    [f"track={t}" for t in TRACKS]
    + [
        f"controller={c}"
        for c in ("eso_bftsm", "eso_bftsm_robust", "eso_bntsm", "backstepping", "backstepping_noeso", "pid")
    ]
    + [f"ship={s}" for s in ("yulong", "mariner", "frigate")]
    + ["guidance=los", "guidance=tanh"]
    + [f"waves={w}" for w in ("equivalent_rudder", "froude_krylov", "mean_drift", "calm")]
    + ["wind=gusty", "current=uniform"]
)


@pytest.mark.parametrize("option", OPTIONS)
@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_every_option_gives_finite_metrics(option):
    df = montecarlo.run_batch(
        make_cfg(option, "sim.duration=20", "controller.w0=20" if "pid" not in option else "sim.dt=0.05"), [0, 1]
    )
    assert (df.status == "ok").all()
    assert np.isfinite(df[["xte_rms_m", "rudder_max_deg", "rudder_travel_deg", "heading_err_rms_deg"]]).all().all()
