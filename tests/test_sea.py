"""The physical sea, the sensors and the wave filters, against independent computations."""

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.stats import chi2
from tests_support import yulong

import shipmc
from shipmc.assembly import build
from shipmc.base.batchmath import wrap
from shipmc.control.sensors import Sensors, SensorSpec
from shipmc.control.wavefilter import KalmanWaveFilter
from shipmc.environment.sea import PhysicalSea, drift_geometry, ursell_reflection, waterline
from shipmc.environment.waves import G, Realisation, fk_box_yaw_moment_rao, pm_peak_frequency, pm_spectrum
from shipmc.plants.vessel import RHO_WATER
from shipmc.running import api

SHIP = yulong()


def one_sea(omega, a, phi, theta_w):
    """A sea of given components (arrays (N, n)) travelling towards theta_w [rad]."""
    real = Realisation(omega, omega, a, phi)
    return PhysicalSea(real, SHIP, theta_w)


def straight(t, psi=0.0):
    X = np.zeros((5, 1))
    X[0], X[1], X[2] = SHIP.U * t * np.cos(psi), SHIP.U * t * np.sin(psi), psi
    return X


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_wf_yaw_of_a_regular_wave_solves_the_equation_of_motion():
    """psi_w, r_w of one component on a straight course, as the initial state of
    I psi'' + (I/T) psi' = a N_FK cos(Theta(t)) integrated independently, stay on its solution."""
    omega, a, phi, theta_w = 0.8, 1.0, 0.3, 3 * np.pi / 4
    sea = one_sea(np.array([[omega]]), np.array([[a]]), np.array([[phi]]), theta_w)
    k = omega**2 / G
    M = a * fk_box_yaw_moment_rao(omega, theta_w, SHIP)  # beta = theta_w on a northward course
    I, T = SHIP.yaw_inertia, SHIP.T

    def theta(t):
        return omega * t - k * (SHIP.U * t * np.cos(theta_w)) + phi

    def rhs(t, s):
        return [s[1], (M * np.cos(theta(t)) - I / T * s[1]) / I]

    ts = np.linspace(0, 300, 301)
    code = []
    for t in ts:
        sea.update(straight(t), t, 1.0)
        code.append((sea.psi_w[0], sea.r_w[0]))
    code = np.array(code)
    ref = solve_ivp(rhs, (0, 300), code[0], t_eval=ts, rtol=1e-10, atol=1e-14).y.T
    amp = np.abs(code[:, 0]).max()
    assert amp > np.deg2rad(0.05)  # a real response, a fraction of a degree
    np.testing.assert_allclose(code[:, 0], ref[:, 0], atol=1e-3 * amp)
    np.testing.assert_allclose(code[:, 1], ref[:, 1], atol=1e-3 * np.abs(code[:, 1]).max())


@pytest.mark.slow  # 3 s, too long for the fast tier
def test_encounter_frequency_on_a_circle_follows_the_heading():
    """Sailing a circle through a regular wave, the phase rate at the ship equals
    omega - k U cos(beta) at every heading."""
    omega, theta_w, R = 0.9, 0.4, 2000.0
    sea = one_sea(np.array([[omega]]), np.array([[1.0]]), np.array([[0.0]]), theta_w)
    k, U, dt = omega**2 / G, SHIP.U, 0.2
    ts = np.arange(0, 2 * np.pi * R / U, dt)
    psi = U * ts / R
    phase = []
    for t, p in zip(ts, psi, strict=True):
        X = np.zeros((5, 1))
        X[0], X[1], X[2] = R * np.sin(p), R * (1 - np.cos(p)), p
        sea.update(X, t, 1.0)
        phase.append(omega * t - k * (X[0, 0] * np.cos(theta_w) + X[1, 0] * np.sin(theta_w)))
        # the code's elevation at the ship is cos of that phase (single-precision cosine)
        assert sea.eta[0] == pytest.approx(np.cos(phase[-1]), abs=1e-6)
    rate = np.gradient(np.unwrap(phase), dt)
    expected = omega - k * U * np.cos(sea.beta(psi))
    np.testing.assert_allclose(rate[2:-2], expected[2:-2], atol=1e-4)
    assert expected.max() - expected.min() > 1.0  # the modulation is large: following to head seas


def test_drift_geometry_of_a_box_is_the_wall_formula():
    L, B = 126.0, 20.8
    xs = np.array([-L / 2, L / 2, L / 2, -L / 2, -L / 2])
    ys = np.array([B / 2, B / 2, -B / 2, -B / 2, B / 2])
    beta = np.linspace(-3, 3, 25)
    gx, gy, gn = drift_geometry(xs, ys, beta)
    np.testing.assert_allclose(gy, L * np.sin(beta) ** 2 * np.sign(np.sin(beta)), atol=1e-9)
    np.testing.assert_allclose(gx, B * np.cos(beta) ** 2 * np.sign(np.cos(beta)), atol=1e-9)
    np.testing.assert_allclose(gn, 0.0, atol=1e-6)


def test_ship_waterline_drift_pushes_away_from_the_waves_and_turns_the_bow_away():
    xs, ys = waterline(SHIP)
    _, gy, gn = drift_geometry(xs, ys, np.deg2rad([90.0, 135.0, 45.0]))
    assert 0.9 * SHIP.L < gy[0] <= SHIP.L  # beam seas: nearly the whole side is lit
    assert gn[1] > 0 > gn[2]  # waves from the port bow turn the bow to starboard, from the port quarter to port


def test_ursell_reflection_limits():
    assert ursell_reflection(20.0) == pytest.approx(1.0, abs=1e-9)
    kd = np.array([1e-3, 1e-2])
    np.testing.assert_allclose(ursell_reflection(kd), np.pi / 2 * kd**2, rtol=1e-2)
    r = ursell_reflection(np.linspace(0.01, 5, 200))
    assert np.all(np.diff(r) > 0)


@pytest.mark.slow  # fast tier under a minute; runs in the full suite
def test_mean_drift_is_the_coefficient_curve_and_grows_with_hs():
    """The time mean of the second-order yaw moment over a long record equals
    sum_i 1/2 rho g G_N(beta) R(k_i d)^2 a_i^2; and the PM mean drift grows with Hs."""
    rng = np.random.default_rng(1)
    n = 12
    omega = np.linspace(0.5, 1.6, n)[None] + 0.01 * rng.random((1, n))
    a = 0.3 + 0.2 * rng.random((1, n))
    sea = one_sea(omega, a, 2 * np.pi * rng.random((1, n)), 3 * np.pi / 4)
    ts = np.arange(0, 20000, 1.0)
    w = []
    for t in ts:
        sea.update(straight(t), t, 1.0)
        w.append(sea.w[0])
    gn = np.interp(3 * np.pi / 4, sea.hull.grid, sea.hull.GN)
    expected = (
        np.sum(0.5 * RHO_WATER * G * gn * ursell_reflection(omega**2 / G * SHIP.d) ** 2 * a**2) / SHIP.yaw_inertia
    )
    assert np.mean(w) == pytest.approx(expected, rel=0.02)
    means = [
        quad(
            lambda x, h=Hs: pm_spectrum(x, h) * ursell_reflection(x * x / G * SHIP.d) ** 2,
            0.5 * pm_peak_frequency(Hs),
            5 * pm_peak_frequency(Hs),
        )[0]
        for Hs in range(1, 7)
    ]
    assert np.all(np.diff(means) > 0)


def test_slowly_varying_drift_equals_the_double_sum_over_pairs():
    rng = np.random.default_rng(2)
    n = 5
    omega, a, phi = 0.5 + rng.random((1, n)), rng.random((1, n)), 2 * np.pi * rng.random((1, n))
    sea = one_sea(omega, a, phi, 2.0)
    k = omega[0] ** 2 / G
    R = ursell_reflection(k * SHIP.d)
    gy = np.interp(sea.beta(np.zeros(1)), sea.hull.grid, sea.hull.Gy)[0]
    for t in (0.0, 37.0, 512.0):
        X = straight(t)
        sea.update(X, t, 1.0)
        th = omega[0] * t - k * X[0, 0] * np.cos(2.0) - k * X[1, 0] * np.sin(2.0) + phi[0]
        pairs = sum(a[0, i] * a[0, j] * R[i] * R[j] * np.cos(th[i] - th[j]) for i in range(n) for j in range(n))
        # single-precision cos and sin in the sea (about 1e-7 relative); a wrong formula is O(1) off
        assert sea.v_drift[0] * sea.Yv == pytest.approx(0.5 * RHO_WATER * G * gy * pairs, rel=1e-5)


def test_sensor_noise_statistics_and_common_random_numbers():
    spec = SensorSpec(np.deg2rad(0.1), np.deg2rad(0.02), 1.5, np.deg2rad(0.5), 1)
    gens = lambda idx: [np.random.default_rng([7, i, 4]) for i in idx]  # noqa: E731
    s = Sensors(spec, gens(range(400)))
    z = np.zeros(400)
    m = np.array([s.measure(z, z, z, z) for _ in range(600)])  # (samples, 4, N)
    assert m[:, 3].std() == pytest.approx(np.deg2rad(0.02), rel=0.02)
    assert m[:, 0].std() == pytest.approx(1.5, rel=0.02)
    assert (m[:, 2] - s.bias).std() == pytest.approx(np.deg2rad(0.1), rel=0.02)
    assert s.bias.std() == pytest.approx(np.deg2rad(0.5), rel=0.15)
    assert abs(np.corrcoef(m[:, 0, 0], m[:, 0, 1])[0, 1]) < 0.15
    alone = Sensors(spec, gens([5]))
    np.testing.assert_array_equal(
        np.array([alone.measure(z[:1], z[:1], z[:1], z[:1]) for _ in range(600)])[:, :, 0], m[:, :, 5]
    )


def _sqrtm(P):
    w, V = np.linalg.eigh(P)
    return V * np.sqrt(np.clip(w, 0, None))


@pytest.mark.parametrize("form,s_psi", [("lowpass", None), ("bandpass", None), ("bandpass", 3e-4)])
def test_kalman_wave_filter_is_consistent_on_its_own_model(form, s_psi):
    """Data from the filter's own discrete model, 4000 independent replicates: at several steps
    the replicate-averaged normalised estimation error (NEES, n dof) and innovation (NIS, 2 dof)
    lie in their 99 % chi-square intervals (also with a heading random walk in the model)."""
    kf = KalmanWaveFilter(
        SHIP.K, SHIP.T, 0.8, np.deg2rad(0.3), 0.1, np.deg2rad(0.1), np.deg2rad(0.02), form=form, s_psi=s_psi
    )
    M, n = 4000, kf.Phi.shape[0]
    rng = np.random.default_rng(3)
    Lq, Lr = _sqrtm(kf.Qd), _sqrtm(kf.R)
    x = _sqrtm(kf.P_prior) @ rng.standard_normal((n, M))  # the steady prior: stationary from the start
    kf.x = np.zeros((n, M))
    # inverses through the correlation matrices: the states' scales span six decades
    d, ds = np.sqrt(np.diag(kf.P_post)), np.sqrt(np.diag(kf.S))
    Pi = np.linalg.inv(kf.P_post / np.outer(d, d)) / np.outer(d, d)
    Si = np.linalg.inv(kf.S / np.outer(ds, ds)) / np.outer(ds, ds)
    for step in range(1, 61):
        y = kf.C @ x + Lr @ rng.standard_normal((2, M))
        kf.update(y[0], y[1])
        if step % 20 == 0:
            e, v = x - kf.x, kf.innovation
            for value, dof in ((np.einsum("im,ij,jm->m", e, Pi, e), n), (np.einsum("im,ij,jm->m", v, Si, v), 2)):
                lo, hi = chi2.ppf([0.005, 0.995], dof * M) / M
                assert lo < value.mean() < hi, (step, dof, value.mean())
        delta = 0.01 * rng.standard_normal(M)
        kf.predict(delta)
        x = kf.Phi @ x + kf.Gamma[:, None] * delta + Lq @ rng.standard_normal((n, M))


def test_the_band_pass_wave_model_has_the_seas_variance_and_no_power_at_dc():
    """Fossen's band-pass WF model: its stationary psi_w std is the one asked for (an independent
    check: the integral of its spectrum), and its spectrum vanishes at DC where the low-pass form's
    does not."""
    from shipmc.control.wavefilter import wave_model

    w0, std = 0.8, np.deg2rad(0.3)
    for form in ("lowpass", "bandpass"):
        A, B, c_psi, _ = wave_model(form, w0, 0.1, std)

        def S(w, A=A, B=B, c=c_psi):  # one-sided spectrum of psi_w [rad^2 s]
            h = c @ np.linalg.solve(1j * w * np.eye(len(B)) - A, B)
            return abs(h) ** 2 / np.pi

        var = quad(S, 0, 50 * w0, points=[w0], limit=400)[0]
        assert np.sqrt(var) == pytest.approx(std, rel=1e-3)
        assert (S(1e-4 * w0) < 1e-6 * S(w0)) == (form == "bandpass")


def test_a_scheduled_wave_filter_reads_the_same_states_in_every_design():
    """Each replicate changes design as its heading turns: the designs' output rows (which states
    are psi_w, r_w, psi, r) are the same, so the estimate does not jump at a change."""
    betas = np.linspace(-np.pi, np.pi, 24, endpoint=False)
    kf = KalmanWaveFilter(
        SHIP.K, SHIP.T, 0.5 + 0.02 * np.arange(24), np.deg2rad(0.05 + 0.01 * np.arange(24)), 0.1,
        np.deg2rad(0.1), np.deg2rad(0.02), form="bandpass", beta_grid=betas,
    )  # fmt: skip
    assert all(np.array_equal(g["C"], kf.grid[0]["C"]) for g in kf.grid)
    # heading estimates on either side of a design boundary pick neighbouring designs
    kf.x = np.zeros((kf.Phi.shape[0], 2))
    kf.x[kf.n_w] = kf.theta_w - (betas[3] + np.array([-0.01, 0.01]) + np.pi / 24)
    j = kf.design_at(wrap(kf.theta_w - kf.x[kf.n_w]))
    assert list(j) == [3, 4]
    gains = kf._scheduled("gain", j)
    assert np.allclose(gains[..., 0], kf.grid[3]["gain"]) and np.allclose(gains[..., 1], kf.grid[4]["gain"])
    # the index computed from the even spacing is the nearest design, by a brute-force search
    beta = np.random.default_rng(0).uniform(-4 * np.pi, 4 * np.pi, 10_000)
    assert np.array_equal(kf.design_at(beta), np.abs(wrap(beta[:, None] - betas)).argmin(axis=1))


def test_the_band_pass_filter_removes_the_encounter_band_and_passes_slow_heading():
    """On the default job's sea and course, from the steady-state filter's own equations: the
    heading at the peak encounter frequency is removed (|psi_hat/psi| < 0.1), and at 3 rad/s (compass
    noise) mostly; a slow heading change (0.02 rad/s) passes."""
    from shipmc.control.wavefilter import heading_response

    c = shipmc.compose(["wave_filter.model=bandpass"])
    kf = build.build_loop(c, [0]).wave_filter
    psi0 = float(build.build_loop(c, [0]).x0[2][0])
    beta = np.angle(np.exp(1j * (kf.theta_w - psi0)))
    j = int(kf.design_at(beta))
    from shipmc.environment.waves import encounter_frequency

    wp = build.make_sea(c.waves).omega_p
    we = abs(float(encounter_frequency(wp, 7.2, kf.beta_grid[j])))
    r = heading_response(kf, [0.02, 0.7 * we, we, 1.3 * we, 3.0], c.sim.Ts, design=j)
    assert abs(r[0] - 1) < 0.05
    assert r[1:4].max() < 0.1 and r[4] < 0.3


def test_a_heading_random_walk_removes_the_filters_low_frequency_overshoot():
    """The default design's low-frequency part (Nomoto plus bias) overshoots a slow heading motion
    it cannot explain by the rudder; with a heading random walk beside the model (and the model's
    rate and bias trusted more, pipelines.seacheck's FLAT design) it passes it within 5 %, and
    still removes the encounter band (< 0.1) and 3 rad/s (< 0.3)."""
    from pipelines.seacheck import FLAT

    low, band = np.linspace(0.01, 0.3, 30), np.linspace(0.7, 1.3, 13)
    default = api.wave_filter_response([], low).max()
    flat = api.wave_filter_response(FLAT, [*low, 3.0])
    assert default > 1.3 and flat[:-1].max() < 1.05 and flat[-1] < 0.3
    assert api.wave_filter_response(FLAT, band, relative=True).max() < 0.1


@pytest.mark.slow  # over 2 s: six compositions
def test_the_filters_design_settings_trade_wave_removal_for_slow_heading():
    """wave_filter.rate_noise is the design's trust in the rate gyro: more of it lets the filter
    follow the measured heading, at low frequency (less overshoot at 0.1 rad/s) and in the
    encounter band alike (less of the waves removed); the configured defaults are the class's."""
    band = np.linspace(0.7, 1.3, 7)
    out = []
    for s_r in (1e-5, 1e-4, 1e-3):
        o = [f"wave_filter.rate_noise={s_r}"]
        out.append((api.wave_filter_response(o, [0.1])[0], api.wave_filter_response(o, band, True).max()))
    low, wave = np.array(out).T
    assert (np.diff(low) < 0).all() and (np.diff(wave) > 0).all()
    kf = build.build_loop(shipmc.compose([]), [0]).wave_filter
    assert (kf.lam, kf.s_r, kf.s_b, kf.s_psi) == (
        KalmanWaveFilter.lam, KalmanWaveFilter.s_r, KalmanWaveFilter.S_B["bandpass"], KalmanWaveFilter.s_psi
    )  # fmt: skip


#: ESO-BFTSM's gains tuned with the held rudder deadband (conf/tuned/physical/eso_bftsm.yaml at d3ce1fc)
HOLD_TUNED = dict(anti_windup=True, c1=0.07025290195409256, tau=8.707506928643388, w0=0.9333757312232802)
HOLD_TUNED.update(beta=181.93680615009833, mu=0.004747968094930606, eta=5.510726741428085e-07)


@pytest.mark.slow
def test_the_band_pass_filter_moves_the_rudder_less_than_the_low_pass_one():
    """In the loop on the default sea (the same replicates): Fossen's scheduled band-pass filter
    moves the rudder less than the low-pass form, at a comparable tracking error. How much less
    depends on the gains: 278 against 374 deg of travel per 600 s over 8 replicates on the gains
    tuned with the held rudder deadband, 309 against 327 deg (and 7.75 against 6.65 m) on those
    tuned with backlash, the default since 2026-12-24, whose ESO-BFTSM has a third of the bandwidth
    (w0 0.34 against 0.93 rad/s) and so takes less of the waves into its feedback either way."""
    over = ["mc.runs=4", "sim.duration=300"]
    lp, bp = shipmc.simulate([*over, "wave_filter.model=lowpass"]), shipmc.simulate(over)
    assert (bp.status == "ok").all()
    assert bp.rudder_travel_deg.mean() < lp.rudder_travel_deg.mean()
    assert bp.xte_rms_m.mean() < 1.5 * lp.xte_rms_m.mean()
    # on the gains tuned with the held deadband the margin was a quarter of the travel
    held = ["tuning=none", "controller=eso_bftsm", *(f"controller.{k}={v}" for k, v in HOLD_TUNED.items())]
    held += ["autopilot.rudder_deadband_kind=hold"]
    lp, bp = shipmc.simulate([*over, *held, "wave_filter.model=lowpass"]), shipmc.simulate([*over, *held])
    assert bp.rudder_travel_deg.mean() < 0.9 * lp.rudder_travel_deg.mean()


@pytest.mark.slow
def test_wave_filter_removes_the_wave_motion_from_the_feedback():
    """Physical sea, ideal sensors: with the Kalman filter the rudder moves several times less
    than without it, at a comparable tracking error (the controller no longer fights the waves)."""
    over = ["sensors=ideal", "mc.runs=4", "sim.duration=300"]
    kf, raw = shipmc.simulate(over), shipmc.simulate([*over, "wave_filter=none"])
    assert (kf.status == "ok").all() and (raw.status == "ok").all()
    assert kf.rudder_travel_deg.mean() < 0.6 * raw.rudder_travel_deg.mean()
    assert kf.xte_rms_m.mean() < 1.5 * raw.xte_rms_m.mean()


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_the_physical_sea_moves_the_heading_by_a_fraction_of_a_degree_at_wave_frequency():
    c = shipmc.compose(["mc.runs=8"])
    loop = build.build_loop(c, list(range(8)))
    ps = []
    for t in np.arange(0, 2000, 0.5):
        loop.sea.update(straight(t).repeat(8, axis=1), t, 1.0)
        ps.append(loop.sea.psi_w.copy())
    std = np.rad2deg(np.std(ps, axis=0))
    assert np.all((0.02 < std) & (std < 1.0))


def _drift_slow_shares(over, T=6000.0, dt=0.25, N=12, corner=0.05):
    """On a straight course at constant heading, the sway drift velocity (the hull's sway inertia
    and damping, ``clarke.DriftSway``, integrated exactly over each held step) from the sea's own
    Newman force: the share of its variance below ``corner`` [rad/s] from the record's periodogram,
    and the same share by hand from the force's pair terms, 2 M_ij cos(Theta_i - Theta_j) at the
    difference of the encounter frequencies, through |H_v|^2 = 1 / (m_v^2 Delta^2 + Y_v^2)."""
    from shipmc.plants.clarke import DriftSway

    cfg = shipmc.compose(["mc.runs=1", *over])
    ship = build.make_ship(cfg.ship)
    model = build.make_sea_model(cfg.waves)
    state = build.make_sea(cfg.waves)
    real = build.realise(state, ship.U, build.rngs(0, range(N), build.STREAM_WAVES))
    theta = np.deg2rad(cfg.waves.chi_deg)
    sea = model.bind(real, ship, theta, dt)
    sway = DriftSway().bind(ship.perturbed(np.ones(N), np.ones(N), np.ones(N)), ship)
    n = int(T / dt)
    F = np.empty((n, N))
    for k in range(n):  # heading north (psi = 0), moving at U
        t = k * dt
        F[k] = sea.update(np.stack([np.full(N, ship.U * t), np.zeros(N), np.zeros(N)]), t, 1.0).Y
    a = np.exp(-dt / sway.T_v)
    v = np.empty_like(F)
    v[0] = F[: int(200 / dt)].mean(axis=0) / -sway.Y_v
    for k in range(1, n):
        v[k] = a * v[k - 1] + (1 - a) * F[k - 1] / -sway.Y_v
    v = v[int(200 / dt) :]  # after the start's transient (T_v = 23 s)
    P = np.abs(np.fft.rfft(v - v.mean(axis=0), axis=0)) ** 2
    w = 2 * np.pi * np.fft.rfftfreq(len(v), dt)
    sim = (P[(w > 0) & (w < corner)].sum(axis=0) / P[w > 0].sum(axis=0)).mean()
    beta = np.array([theta])
    rows = sea.hull.drift_rows(np.full(N, theta))
    hand = []
    for i in range(N):
        if len(rows) == 1:  # the box: F = 1/2 rho g G_y |sum a R e^{i Theta}|^2
            Gy = np.interp(beta, sea.hull.grid, sea.hull.Gy)[0]
            M = 0.5 * RHO_WATER * G * Gy * np.outer(rows[0][i], rows[0][i])
        else:  # the data: |sum a sqrt(T+) e^{i Theta}|^2 - |sum a sqrt(T-) e^{i Theta}|^2 (sway rows)
            M = np.outer(rows[0][i], rows[0][i]) - np.outer(rows[1][i], rows[1][i])
        we = real.omega[i] - real.omega[i] ** 2 / G * ship.U * np.cos(theta)  # encounter, heading north
        iu = np.triu_indices(len(we), 1)
        d = np.abs(we[:, None] - we[None, :])[iu]
        var = (2 * M[iu]) ** 2 / 2 / (sway.m_v**2 * d**2 + sway.Y_v**2)
        hand.append(var[d < corner].sum() / var.sum())
    return sim, float(np.mean(hand))


@pytest.mark.slow
@pytest.mark.parametrize("hull", ["ship", "box"])
def test_the_drift_velocitys_slow_share_is_its_force_spectrum_through_the_sway_inertia(hull):
    """Simulated and by hand from the same Newman force agree (about 0.3 below 0.05 rad/s on a
    straight course: the sea check's 0.82 on the sinusoid adds the slow swing of the mean drift
    with the heading, which is locked to the track)."""
    sim, hand = _drift_slow_shares([f"waves.sea.hydro={hull}"])
    assert sim == pytest.approx(hand, abs=0.03)
