"""What the autopilot is given and how it answers: the slow GNSS error, the position filter, the
deadbands (shipmc/control/sensors.py, shipmc/control/navigation.py, the autopilot settings), and the drift sway
with inertia (shipmc/plants/clarke.py DriftSway).  Checked against their own equations solved by hand and
against statistics of many replicates, not against numbers the code printed."""

import numpy as np
import pytest

import shipmc
from shipmc.assembly.build import make_ship, rngs
from shipmc.control.navigation import Q_POSITION, Q_SET, PositionFilter, VelocityAidedFilter
from shipmc.control.sensors import Sensors, SensorSpec
from shipmc.plants.clarke import DriftSway, derivatives
from shipmc.plants.vessel import RHO_WATER


def _gnss(gm_std, phi, n_rep, n_fix, white=0.3):
    spec = SensorSpec(0.0, 0.0, white, 0.0, 1, position_gm_std=gm_std, position_gm_phi=phi)
    s = Sensors(spec, rngs(0, range(n_rep), 4), rngs(0, range(n_rep), 5) if gm_std > 0 else None)
    z = np.zeros(n_rep)
    return np.array([s.measure(z, z, z, z)[0] for _ in range(n_fix)])  # (fix, replicate) [m]


def test_the_slow_gnss_error_is_a_stationary_gauss_markov_process_over_its_own_stream():
    n_rep, tau, gm = 4000, 30.0, 1.4
    phi = np.exp(-1.0 / tau)
    with_gm, white = _gnss(gm, phi, n_rep, 61), _gnss(0.0, 0.0, n_rep, 61)
    b = with_gm - white  # the white part is the same draws with and without (a stream of its own)
    se = gm * np.sqrt(2 / n_rep)  # standard error of a std over n_rep independent replicates
    for k in (0, 30, 60):  # stationary from the start: the same spread at every fix
        assert abs(b[k].std() - gm) < 4 * se
    for lag in (10, 30, 60):
        rho = np.mean(b[0] * b[lag]) / gm**2
        assert rho == pytest.approx(phi**lag, abs=4 / np.sqrt(n_rep))
    assert abs(white[5].std() - 0.3) < 4 * 0.3 * np.sqrt(2 / n_rep)


def test_the_position_filter_learns_a_set_and_smooths_the_fix_noise():
    # a ship at U = 5 m/s heading north, set 0.3 m/s east; fixes at 1 Hz with 1.5 m white noise
    U, Ts, set_e, N = 5.0, 0.1, 0.3, 2000
    f = PositionFilter(U, Ts, 1.0, omega_n=0.05)
    g = np.random.default_rng(1)
    psi = np.zeros(N)
    for k in range(6000):  # 600 s: ten times the filter's settling 2/omega_n
        t = k * Ts
        x, y = U * t, set_e * t
        if k % 10 == 0:
            fix = (x + 1.5 * g.standard_normal(N), y + 1.5 * g.standard_normal(N))
        xh, yh, vx, vy = f.update(*fix, psi, k % 10 == 0)
    assert np.mean(vy) == pytest.approx(set_e, abs=0.01) and np.mean(vx) == pytest.approx(U, abs=0.01)
    assert np.mean(yh - y) == pytest.approx(0.0, abs=0.1)
    # noise above omega_n is smoothed: the estimate's error is a fraction of the fix's
    assert np.std(yh - y) < 0.5 * 1.5


def test_the_gnss_velocity_has_its_white_and_slow_errors_on_a_stream_of_its_own():
    n_rep, white, gm, tau = 4000, 0.05, 0.02, 60.0
    phi = np.exp(-1.0 / tau)
    spec = SensorSpec(0.0, 0.0, 0.3, 0.0, 1, velocity=True, velocity_std=white, velocity_gm_std=gm, velocity_gm_phi=phi)
    s = Sensors(spec, rngs(0, range(n_rep), 4), None, rngs(0, range(n_rep), 6))
    plain = Sensors(SensorSpec(0.0, 0.0, 0.3, 0.0, 1), rngs(0, range(n_rep), 4))
    z, v = np.zeros(n_rep), np.full(n_rep, 3.0)
    err, pos = [], []
    for _ in range(121):
        pos.append(s.measure(z, z, z, z, v, -v)[0] - plain.measure(z, z, z, z)[0])
        err.append(s.v[0] - 3.0)
    err = np.array(err)  # (fix, replicate) [m/s]
    assert np.abs(pos).max() == 0.0  # the position's noise is the same draws with and without the velocity
    total = np.hypot(white, gm)
    for k in (0, 60, 120):  # stationary from the start
        assert abs(err[k].std() - total) < 4 * total * np.sqrt(2 / n_rep)
    for lag in (10, 60):  # only the slow part is correlated over whole fixes
        rho = np.mean(err[0] * err[lag]) / total**2
        assert rho == pytest.approx(gm**2 / total**2 * phi**lag, abs=4 / np.sqrt(n_rep))


def test_the_compass_error_is_mostly_slow_and_on_a_stream_of_its_own():
    # the heading's Gauss-Markov error at every sample (Ts = 0.1 s, tau = 60 s) beside its white noise
    n_rep, white, gm, tau, Ts = 4000, 0.01, 0.1, 60.0, 0.1
    phi = np.exp(-Ts / tau)
    spec = SensorSpec(white, 0.002, 0.3, 0.0, 10, heading_gm_std=gm, heading_gm_phi=phi)
    s = Sensors(spec, rngs(0, range(n_rep), 4), None, None, rngs(0, range(n_rep), 7))
    plain = Sensors(SensorSpec(white, 0.002, 0.3, 0.0, 10), rngs(0, range(n_rep), 4))
    z = np.zeros(n_rep)
    err, rest = [], []
    for _ in range(1201):
        m, p = s.measure(z, z, z, z), plain.measure(z, z, z, z)
        err.append(m[2])
        rest.append([m[k] - p[k] for k in (0, 1, 3)])
    err = np.array(err)  # (sample, replicate) [rad]
    assert np.abs(rest).max() == 0.0  # the other noises are the same draws with and without it
    total = np.hypot(white, gm)
    for k in (0, 600, 1200):  # stationary from the start
        assert abs(err[k].std() - total) < 4 * total * np.sqrt(2 / n_rep)
    for lag in (1, 100, 600):  # only the slow part is correlated from one sample to the next
        rho = np.mean(err[0] * err[lag]) / total**2
        assert rho == pytest.approx(gm**2 / total**2 * phi**lag, abs=4 / np.sqrt(n_rep))


def test_the_velocity_aided_filter_is_the_kalman_filter_of_its_model():
    # its gain against the Kalman recursion of the same model iterated to convergence by hand
    dt_p, sp, sv = 1.0, 1.43, 0.054
    f = VelocityAidedFilter(5.0, 0.1, dt_p, sp, sv)
    Phi, Q, R = np.array([[1.0, dt_p], [0, 1]]), dt_p * np.diag([Q_POSITION**2, Q_SET**2]), np.diag([sp**2, sv**2])
    P = np.eye(2)
    for _ in range(5000):
        K = P @ np.linalg.inv(P + R)
        P = Phi @ (np.eye(2) - K) @ P @ Phi.T + Q
    np.testing.assert_allclose(f.K, P @ np.linalg.inv(P + R), rtol=1e-9)


def test_the_velocity_aided_filter_learns_a_set_within_seconds():
    # U = 5 m/s north, a set of 0.3 m/s east from the start; fixes at 1 Hz: 1.5 m and 0.05 m/s noise
    U, Ts, set_e, N = 5.0, 0.1, 0.3, 2000
    g = np.random.default_rng(1)
    aided, plain = VelocityAidedFilter(U, Ts, 1.0, 1.5, 0.05), PositionFilter(U, Ts, 1.0, omega_n=0.05)
    psi = np.zeros(N)
    for k in range(300):  # 30 s
        t = k * Ts
        if k % 10 == 0:
            fix = (U * t + 1.5 * g.standard_normal(N), set_e * t + 1.5 * g.standard_normal(N))
            vel = (U + 0.05 * g.standard_normal(N), set_e + 0.05 * g.standard_normal(N))
        _, _, _, vy = aided.update(*fix, psi, k % 10 == 0, vel)
        _, _, _, vy_plain = plain.update(*fix, psi, k % 10 == 0)
    assert np.mean(vy) == pytest.approx(set_e, abs=0.005) and np.std(vy) < 0.05
    assert np.mean(vy_plain) < 0.8 * set_e  # the position filter alone is still learning it (2/omega_n = 40 s)


def test_a_velocity_without_noise_is_exact_and_only_the_flag_removes_it():
    """``sensors.velocity`` says whether the receiver outputs its velocity; zero noise on it is an
    exact velocity (the study of the other errors), not a receiver of positions only: the filter
    keeps the velocity, and its set innovation then passes almost whole (R_v -> 0: K_cc -> 1)."""
    from conftest import make_cfg

    from shipmc.assembly.build import build_loop

    exact = build_loop(make_cfg("sensors.velocity_std=0", "sensors.velocity_gm_std=0"), [0]).navigation
    marine = build_loop(make_cfg(), [0]).navigation
    none = ("sensors.velocity=false", "sensors.velocity_std=0", "sensors.velocity_gm_std=0")
    positions = build_loop(make_cfg(*none), [0]).navigation
    assert isinstance(exact, VelocityAidedFilter) and isinstance(marine, VelocityAidedFilter)
    assert isinstance(positions, PositionFilter)
    assert exact.K[1, 1] > 0.99 > 0.5 > marine.K[1, 1]


def _reconstructed_order(tr, ship):
    """The order the steering gear followed, from its own law delta' = (K_E order - delta) / T_E
    where it was not rate-limited (NaN where it was)."""
    d, dd = tr.delta.to_numpy(), tr.delta_dot.to_numpy()
    order = (d + ship.T_E * dd) / ship.K_E
    order[np.abs(dd) >= ship.rate_max * (1 - 1e-9)] = np.nan
    return order


@pytest.mark.slow
def test_the_rudder_deadband_holds_the_order_until_the_controller_asks_for_more_than_it():
    db = 1.0
    over = ["waves.Hs=0", "sim.duration=300", f"autopilot.rudder_deadband_deg={db}"]
    over.append("autopilot.rudder_deadband_kind=hold")
    tr = shipmc.trace(over)
    ship = make_ship(shipmc.compose(over).ship)
    order = np.rad2deg(_reconstructed_order(tr, ship))
    cmd = np.rad2deg(tr.delta_E.to_numpy())
    ok = np.isfinite(order)
    assert np.all(np.abs(order[ok] - cmd[ok]) <= db + 1e-6)  # never further than the band from the controller
    jumps = np.abs(np.diff(order))
    moved = jumps[np.isfinite(jumps) & (jumps > 1e-6)]
    assert moved.size > 0 and np.all(moved > db)  # it changes only by steps beyond the band
    assert moved.size < 0.05 * ok.sum()  # and holds in between


@pytest.mark.slow
def test_a_backlash_deadband_moves_the_order_only_as_far_as_the_command_pushes_it():
    db = 1.0
    over = ["waves.Hs=0", "sim.duration=300", f"autopilot.rudder_deadband_deg={db}"]
    over.append("autopilot.rudder_deadband_kind=backlash")
    tr = shipmc.trace(over)
    order = np.rad2deg(_reconstructed_order(tr, make_ship(shipmc.compose(over).ship)))
    cmd = np.rad2deg(tr.delta_E.to_numpy())
    ok = np.isfinite(order)
    assert np.all(np.abs(order[ok] - cmd[ok]) <= db + 1e-6)
    step = np.diff(order)
    both = np.isfinite(step)
    moved = both & (np.abs(step) > 1e-6)
    assert moved.sum() > 10  # it moves, in steps no larger than the command's own
    assert np.all(np.abs(step[moved]) <= np.abs(np.diff(cmd))[moved] + 1e-6)
    assert np.allclose(np.abs(order[1:][moved] - cmd[1:][moved]), db, atol=1e-6)  # dragged at the band's edge


@pytest.mark.slow
def test_the_yaw_deadband_trades_tracking_for_rudder_activity():
    # ideal sensors: with the marine ones the GNSS's slow error sets the calm cross-track error
    base = ["waves.Hs=0", "mc.runs=4", "sim.duration=300", "sensors=ideal"]
    off = shipmc.simulate(base).mean(numeric_only=True)
    on = shipmc.simulate([*base, "autopilot.yaw_deadband_deg=2"]).mean(numeric_only=True)
    assert on.xte_rms_m > off.xte_rms_m  # the heading wanders inside the band
    assert on.heading_err_rms_deg > off.heading_err_rms_deg
    assert on.rudder_travel_deg < off.rudder_travel_deg  # for less rudder (0.47 m for 3.3 deg, 0.17 m for 5.7)


def test_drift_sway_has_clarkes_inertia_and_damping():
    ship = make_ship(shipmc.compose([]).ship)
    ones = np.ones(1)
    d = DriftSway().bind(ship.perturbed(ones, ones, ones))
    S = np.pi * (ship.d / ship.L) ** 2
    Yvdot = -S * (1 + 0.16 * ship.Cb * ship.B / ship.d - 5.1 * (ship.B / ship.L) ** 2)  # Clarke 1983
    Yv = -S * (1 + 0.4 * ship.Cb * ship.B / ship.d)
    assert derivatives(ship.L, ship.B, ship.d, ship.Cb)["Y_vdot"] == pytest.approx(Yvdot)
    m_v = RHO_WATER * ship.Cb * ship.L * ship.B * ship.d - Yvdot * 0.5 * RHO_WATER * ship.L**3
    T_v = m_v / (-Yv * 0.5 * RHO_WATER * ship.L**2 * ship.U)
    assert d.T_v == pytest.approx(T_v, rel=1e-12)
    # a constant force: v(t) = (Y/|Y_v|)(1 - exp(-t/T_v)), integrated by RK4 on the plant's own rates
    Y, h, q = 2e5, 0.05, d.init(1)
    r = np.zeros(1)
    for _ in range(int(round(T_v / h))):
        f = lambda q: d.rates(q, r, r, r, np.array([Y]))[0]  # noqa: E731
        k1 = f(q)
        k2 = f(q + 0.5 * h * k1)
        k3 = f(q + 0.5 * h * k2)
        k4 = f(q + h * k3)
        q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    t = int(round(T_v / h)) * h
    assert q[1, 0] == pytest.approx(Y / -d.Y_v * (1 - np.exp(-t / T_v)), rel=1e-6)
    assert q[0, 0] == ship.U


@pytest.mark.slow
def test_drift_with_inertia_keeps_the_mean_and_moves_the_variance_below_the_sway_corner():
    """The sway drift velocity's spectrum, with and without the sway inertia: the lag
    1/(1 + i omega T_v) divides the wave-frequency part (omega > 0.5 rad/s) by at least
    1 + (0.5 T_v)^2, and most of what is left is slow.  (Its DC gain, the mean drift velocity, is
    the step response's, checked above: 900 s means of a drift this slow scatter by 10-20 %.)"""
    # the box's drift (the test was measured on it; the lag does not depend on the hull)
    over = ["sim.duration=1200", "waves.Hs=4", "waves.chi_deg=90", "sensors=ideal", "waves.sea.hydro=box"]
    T_v = DriftSway().bind(make_ship(shipmc.compose(over).ship)).T_v
    low, wf = {}, {}
    for inertia in (False, True):
        tr = shipmc.trace([*over, f"waves.sea.sway_inertia={str(inertia).lower()}"], replicates=[0, 1, 2, 3])
        P_lo = P_wf = P_all = 0.0
        for _, g in tr.groupby("replicate"):
            t, v = g.t.to_numpy(), g.v.to_numpy()
            v = v[t > 300]  # after the sea's ramp and the lag's start
            P = np.abs(np.fft.rfft(v - v.mean())) ** 2
            w = 2 * np.pi * np.fft.rfftfreq(v.size, t[1] - t[0])
            P_lo, P_wf, P_all = P_lo + P[(w > 0) & (w < 0.05)].sum(), P_wf + P[w > 0.5].sum(), P_all + P.sum()
        low[inertia], wf[inertia] = P_lo / P_all, P_wf
    assert wf[True] < wf[False] / (1 + (0.5 * T_v) ** 2)
    # most of what is left is slow, and more of it than without the lag: measured 0.91 and 0.57 (the
    # quasi-static drift's slow share is the sinusoid's heading swing moving the mean drift, which
    # the tuned gains set: 0.35 with those of 2231687; 0.24 and 0.86 on a straight course)
    assert low[True] > 0.55 and low[True] > low[False] + 0.2


@pytest.mark.parametrize(
    "override, says",
    [
        ("autopilot.yaw_deadband_deg=12", "autopilot.yaw_deadband_deg=12.0 is out of range: allowed [0, 10] deg"),
        ("autopilot.rudder_deadband_deg=-1", "autopilot.rudder_deadband_deg=-1.0 is out of range: allowed [0, 5] deg"),
        ("sensors.position_filter_wn=2", "sensors.position_filter_wn=2.0 is out of range: allowed [0, 1] rad/s"),
        ("sensors.position_gm_tau=0", "sensors.position_gm_tau=0.0 is out of range"),
        (
            "sensors.velocity=false",  # marine's velocity errors without the velocity: refused, not ignored
            "sensors.velocity_std=0.05 is out of range: allowed 0 unless sensors.velocity=true",
        ),
        (
            "scenario=paper autopilot.rudder_deadband_deg=1",
            "sim.mode='continuous' is out of range: allowed sampled with",
        ),
    ],
)
def test_autopilot_and_navigation_settings_are_range_checked(override, says):
    with pytest.raises(shipmc.base.errors.ConfigError, match=says.replace("[", r"\[").replace("(", r"\(")):
        shipmc.compose(override.split())
