"""Closed-loop dynamics against closed forms and independent integrations."""

import numpy as np
import pandas as pd
import pytest
from conftest import make_cfg
from scipy.integrate import solve_ivp
from tests_support import SERVO, Constant, Recorder, calm_loop, measured, metric_settings, run, sim_settings, yulong

from shipmc.assembly import build, montecarlo
from shipmc.control.controllers import EsoBftsm
from shipmc.control.observer import LESO
from shipmc.plants.vessel import Ship
from shipmc.simulation.integrator import simulate


def nomoto_psi(t, K, T, T_E, dE):
    """Heading of the linear Nomoto ship behind a first-order servo, step command dE."""
    return K * dE * (t - (T**2 * (1 - np.exp(-t / T)) - T_E**2 * (1 - np.exp(-t / T_E))) / (T - T_E))


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_nomoto_step_response_and_rk4_order():
    ship = Ship("lin", 126, 20.8, 8, 0.68, 7.2, 0.478, 216, 0.0, **{**SERVO, "rate_max": np.deg2rad(10)})
    dE = np.deg2rad(5)
    errs = []
    for dt in (1.0, 0.5, 0.25):
        rec = Recorder(["t", "psi", "r", "delta"])
        loop = calm_loop(ship, Constant(dE))
        run(loop, sim_settings(100.0, dt), rec)
        t, psi = rec["t"], rec["psi"][:, 0] - loop.x0[2, 0]
        exact = nomoto_psi(t, ship.K, ship.T, ship.T_E, dE)
        errs.append(np.max(np.abs(psi - exact)))
        np.testing.assert_allclose(rec["delta"][:, 0], dE * (1 - np.exp(-t / ship.T_E)), atol=1e-5)
    assert errs[-1] < 1e-6 * np.max(np.abs(exact))
    # fourth order: halving the step divides the error by ~16
    for a, b in zip(errs, errs[1:]):
        assert 13 < a / b < 19


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_ideal_servo_step_response():
    ship = Ship("lin", 126, 20.8, 8, 0.68, 7.2, 0.478, 216, 0.0, **{**SERVO, "T_E": 0.0})
    rec = Recorder(["t", "r"])
    run(calm_loop(ship, Constant(np.deg2rad(2))), sim_settings(300.0, 0.5), rec)
    t = rec["t"]
    np.testing.assert_allclose(rec["r"][:, 0], ship.K * np.deg2rad(2) * (1 - np.exp(-t / ship.T)), rtol=1e-8)


# one mode in the fast tier would cost it 7 s: test_workers_and_chunking_do_not_change_the_numbers is
# the fast tier's check of the same property
SLOW = pytest.mark.slow


@SLOW
@pytest.mark.parametrize("mode", ["continuous", "sampled", "physical"])
def test_batch_equals_single_runs(cfg, mode):
    """Bit for bit; "physical": the physical sea with noisy sensors and the Kalman wave filter."""
    c = cfg(
        *(() if mode == "physical" else (f"sim.mode={mode}",)),
        "sim.duration=40",
        "mc.perturb.K_pct=10",
        "mc.perturb.T_pct=10",
        "mc.init_dy_std=1",
        "ship.rate_max_deg_s=3",
        "controller.w0=20",
    )
    batch = montecarlo.run_batch(c, np.arange(5))
    singles = pd.concat([montecarlo.run_batch(c, [i]) for i in range(5)], ignore_index=True)
    pd.testing.assert_frame_equal(batch, singles, check_exact=True)
    # and a replicate's numbers do not depend on which others share its batch
    pd.testing.assert_frame_equal(
        montecarlo.run_batch(c, [3, 1]).iloc[[1]].reset_index(drop=True),
        singles.iloc[[1]].reset_index(drop=True),
        check_exact=True,
    )


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_eso_estimates_an_injected_disturbance():
    """psi'' = h + b0 u with a known h(t): z3 converges to h (continuous and exact-ZOH forms)."""
    w0, b0 = 2.0, 0.01
    h = lambda t: 1e-3 + 2e-4 * np.sin(0.05 * t)  # noqa: E731
    u = lambda t: np.sin(0.1 * t)  # noqa: E731

    def plant(t, x):
        return [x[1], h(t) + b0 * u(t)]

    t_end = 60.0
    sol = solve_ivp(plant, (0, t_end), [0.0, 0.0], rtol=1e-11, atol=1e-13, dense_output=True)
    obs = LESO(w0, b0)

    def full(t, z):
        return obs.derivative(z[:, None], sol.sol(t)[0], u(t))[:, 0]

    z = solve_ivp(full, (0, t_end), [0.0, 0.0, 0.0], rtol=1e-10, atol=1e-13).y[:, -1]
    # the lag of a third-order filter of bandwidth w0 on a slowly varying h: far below its size
    assert z[2] == pytest.approx(h(t_end), abs=2e-5)
    assert z[1] == pytest.approx(sol.sol(t_end)[1], abs=1e-5)


@pytest.mark.parametrize("Ts", [pytest.param(0.01, marks=SLOW), 0.1, 1.0])
def test_discrete_eso(Ts):
    """Digital ESO on a plant with the input held over each sample (a real autopilot): its error
    poles sit at exp(-w0 Ts), it is exact for a constant h, and tracks a slowly varying one."""
    w0, b0 = 2.0, 0.01
    obs = LESO(w0, b0)
    Phi, Gamma, L = obs.discretise(Ts)
    C = np.array([[1.0, 0, 0]])
    poles = np.linalg.eigvals((np.eye(3) - np.outer(L, C)) @ Phi)
    np.testing.assert_allclose(np.poly(poles), np.poly([np.exp(-w0 * Ts)] * 3), atol=1e-9)
    for h, tol in ((lambda t: 1e-3 + 0 * t, 1e-12), (lambda t: 1e-3 + 2e-4 * np.sin(0.05 * t), 2e-5)):
        x = np.array([0.0, 0.0])
        zbar = np.zeros((3, 1))
        t_end = 80.0
        for k in range(int(round(t_end / Ts))):
            t = k * Ts
            z = obs.correct(zbar, x[0], L)
            uk = np.sin(0.1 * t)
            zbar = obs.predict(z, uk, Phi, Gamma)
            x = solve_ivp(lambda s, y: [y[1], h(s) + b0 * uk], (t, t + Ts), x, rtol=1e-12, atol=1e-15).y[:, -1]
        z = obs.correct(zbar, x[0], L)
        assert z[2, 0] == pytest.approx(h(t_end), abs=tol)


@pytest.mark.slow
def test_sliding_variable_follows_the_reaching_law():
    """Ideal plant (no servo, no limits) with an exact model term: s' equals the reaching law."""

    class Exact(EsoBftsm):
        uses_eso = False  # h_hat = the exact model term: no estimation error

    ship = yulong(T_E=0.0, delta_max=1e3)
    c = Exact()
    rec = Recorder(["t", "s", "e2"])
    run(calm_loop(ship, c, dpsi=np.deg2rad(2)), sim_settings(20.0, 0.002), rec)
    t, s, e2 = rec["t"], rec["s"][:, 0], rec["e2"][:, 0]
    rhs = -c.beta * c.lam * np.abs(e2) ** (c.lam - 1) * (c.mu * np.copysign(np.abs(s) ** c.m_over_n, s) + c.eta * s)
    assert np.max(np.abs(s)) > 1e-3  # the test starts off the sliding surface
    # s(t) - s(0) against the integral of the reaching law (trapezoid), on 1-s windows
    integral = np.concatenate([[0], np.cumsum(0.5 * (rhs[1:] + rhs[:-1]) * np.diff(t))])
    np.testing.assert_allclose(s - s[0], integral, atol=2e-3 * np.max(np.abs(s)))


@pytest.mark.slow
def test_etdrk4_matches_rk4_on_the_paper_preset(cfg):
    """The paper's stiff ESO (w0 = 100): ETD-RK4 at the default dt = 0.1 s against classical RK4
    at dt = 0.01 s (within RK4's stability limit), over 120 s of waves."""
    over = ("scenario=paper", "sim.duration=120", "mc.runs=2")
    ref = montecarlo.run_batch(cfg(*over, "sim.scheme=rk4", "sim.dt=0.01"), [0, 1])
    etd = montecarlo.run_batch(cfg(*over), [0, 1])
    for m in ("xte_rms_m", "rudder_travel_deg", "rudder_max_deg", "eso_err_rms"):
        np.testing.assert_allclose(etd[m], ref[m], rtol=1e-2)
    # and the same ODE: at a small step the two schemes agree to many digits
    a = montecarlo.run_batch(cfg("scenario=paper", "sim.duration=5", "sim.scheme=rk4", "sim.dt=0.002"), [0])
    b = montecarlo.run_batch(cfg("scenario=paper", "sim.duration=5", "sim.dt=0.002"), [0])
    np.testing.assert_allclose(a.rudder_travel_deg, b.rudder_travel_deg, rtol=1e-7)


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_workers_and_chunking_do_not_change_the_numbers(cfg):
    c = cfg("sim.duration=30", "mc.runs=7", "mc.batch=3")
    one = montecarlo.run(c, workers=1)
    two = montecarlo.run(c, workers=2)
    whole = montecarlo.run_batch(c, np.arange(7))
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    pd.testing.assert_frame_equal(one[whole.columns], whole, check_exact=True)  # whole: no job-level split
    single = montecarlo.run(cfg("sim.duration=30", "mc.runs=7", "mc.batch=7"))
    pd.testing.assert_frame_equal(one, single, check_exact=True)
    assert [len(p) for p in montecarlo.chunks(7, 3, 2)] == [2, 2, 2, 1]
    assert [len(p) for p in montecarlo.chunks(64, 1024, 2)] == [32, 32]
    assert [len(p) for p in montecarlo.chunks(10000, 2048, 2)] == [1667] * 5 + [1665]
    assert [len(p) for p in montecarlo.chunks(3, 1024, 8)] == [1, 1, 1]
    for n, batch, w in ((1, 1, 1), (97, 10, 3), (1000, 1024, 1)):
        parts = montecarlo.chunks(n, batch, w)
        assert np.array_equal(np.concatenate(parts), np.arange(n)) and max(map(len, parts)) <= batch


def _final_state(dt, scheme):
    """Heading, yaw rate, cross-track error and rudder at t = 60 s of a smooth case: straight
    track, calm sea, ESO-backstepping with the ESO's r_hat in the loop, 1 deg initial error."""
    from shipmc.simulation.tracing import Trace

    c = make_cfg(
        "scenario=paper",
        "track=straight",
        "waves=calm",
        "controller=backstepping",
        "controller.w0=2",
        "controller.use_r_hat=true",
        "sim.init.dpsi_deg=1",
        "sim.duration=60",
        f"sim.dt={dt}",
        f"sim.scheme={scheme}",
        "record=none",
    )
    loop = build.build_loop(c, [0])
    tr = Trace([0])
    simulate(
        loop,
        build.settings(c),
        *measured(loop, metric_settings(c, diverge_xte=1e9)),
        trace=tr,
    )
    a = tr.arrays()
    return np.array([a[k][-1, 0] for k in ("psi", "r", "dy", "delta")])


@pytest.mark.slow
def test_etdrk4_converges_at_its_order():
    """ETD-RK4 against an RK4 reference at dt = 0.02 s (within 0.03 % of one at 0.005 s, relative
    to ETD-RK4's error at 0.15 s): the observed order between dt = 0.3 and 0.15 s is about 3
    (Cox-Matthews' stiff order at w0 dt = 0.3-0.6); a wrong stage combination (e.g. stage c with
    P2 N_b instead of P2 (2 N_b - N_u)) drops it below 2."""
    ref = _final_state(0.02, "rk4")
    e1, e2 = (np.abs(_final_state(h, "etdrk4") - ref) for h in (0.3, 0.15))
    order = np.log2(e1 / e2)
    assert np.all(order > 2.5), order


@pytest.mark.slow  # fast tier under a minute; runs in the full suite
def test_norrbin_beta_sets_the_linear_damping():
    """ship.norrbin_beta: a1 = K beta / T; with beta = 1 the linear ship settles at r = delta / beta
    (instead of K delta with the default beta = 1/K)."""
    ship = Ship("lin", 126, 20.8, 8, 0.68, 7.2, 0.478, 216, 0.0, **{**SERVO, "T_E": 0.0}, beta=1.0)
    assert ship.a1 == pytest.approx(0.478 / 216) and Ship("d", 1, 1, 1, 1, 1, 2.0, 5.0, 0, **SERVO).a1 == 0.2
    d = np.deg2rad(0.05)  # small: the ship turns 130 deg in the run, short of the circling detector
    rec = Recorder(["t", "r"])
    run(calm_loop(ship, Constant(d)), sim_settings(3000.0, 1.0), rec)
    assert rec["r"][-1, 0] == pytest.approx(d / 1.0 * (1 - np.exp(-3000 * ship.a1)), rel=1e-6)


def test_wrap_lands_in_one_turn_and_keeps_small_angles_exact():
    from shipmc.base.batchmath import wrap

    a = np.random.default_rng(5).uniform(-100, 100, 100000)
    w = wrap(a)
    ulp = np.spacing(np.pi)
    assert w.min() >= -np.pi - ulp and w.max() < np.pi
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-13)
    np.testing.assert_allclose(np.sin(w), np.sin(a), atol=1e-13)
    np.testing.assert_allclose(np.rint((a - w) / (2 * np.pi)), (a - w) / (2 * np.pi), atol=1e-12)
    small = a[np.abs(a) < np.pi]
    np.testing.assert_array_equal(wrap(small), small)  # no rounding where nothing wraps


def test_replicate_generators_are_numpys_default_streams():
    from shipmc.assembly.build import rngs

    for g, i in zip(rngs(7, [0, 5, 123456], 2), [0, 5, 123456]):
        np.testing.assert_array_equal(g.random(4), np.random.default_rng([7, i, 2]).random(4))
