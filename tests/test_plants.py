"""3-DOF truth plants (MMG, Clarke linear): peers, independent formulas, closed forms, batch."""

import numpy as np
import pandas as pd
import pytest

from shipmc.assembly import build, montecarlo
from shipmc.base.errors import ConfigError
from shipmc.manoeuvring import manoeuvres
from shipmc.plants.clarke import ClarkeLinear
from shipmc.plants.vessel import RHO_WATER
from shipmc.running import api


def _truth(*overrides, N=1):
    return build.make_truth(api.compose(list(overrides)).ship, N)


def _shipmmg_run(truth, t, delta):
    """The same KVLCC2 manoeuvre in shipmmg (solve_ivp), fed our recorded rudder angle."""
    mmg3 = pytest.importorskip("shipmmg.mmg_3dof")
    P, p, s = truth.plant, truth.plant.p, truth.ship
    L = s.L
    basic = mmg3.Mmg3DofBasicParams(
        L_pp=L, B=s.B, d=s.d, x_G=p.x_G, D_p=p.D_P, m=P.m, I_zG=P.m * (p.k_zz * L) ** 2, A_R=p.A_R,
        η=p.D_P / p.H_R, m_x=P.mx, m_y=P.my, J_z=P.Jz, f_α=p.f_alpha, ϵ=p.epsilon, t_R=p.t_R, x_R=p.x_R * L,
        a_H=p.a_H, x_H=p.x_H * L, γ_R_minus=p.gamma_R_minus, γ_R_plus=p.gamma_R_plus, l_R=p.l_R, κ=p.kappa,
        t_P=p.t_P, w_P0=p.w_P0, x_P=p.x_P,
    )  # fmt: skip
    names = ["R_0", "X_vv", "X_vr", "X_rr", "X_vvvv", "Y_v", "Y_r", "Y_vvv", "Y_vvr", "Y_vrr", "Y_rrr"]
    names += ["N_v", "N_r", "N_vvv", "N_vvr", "N_vrr", "N_rrr"]
    man = mmg3.Mmg3DofManeuveringParams(
        k_0=p.k0, k_1=p.k1, k_2=p.k2, **{f"{n}_dash": getattr(p, n) for n in names}
    )  # fmt: skip
    sol = mmg3.simulate_mmg_3dof(
        basic, man, list(t), list(delta), [P.n] * len(t), u0=s.U, t_eval=t, rtol=1e-9, atol=1e-9
    )  # fmt: skip
    return sol.y


@pytest.mark.slow
@pytest.mark.parametrize(
    "overrides, tol_L, tol_deg",
    [
        # the two formulations agree term by term here: the implementations must agree to the integrator
        (["ship.mmg.wake=exp", "ship.mmg.x_G=0.0"], 1e-4, 0.01),
        # shipmmg takes the drift angle from v - r x_G (we take midship v, Yasukawa and Yoshimura eq. 4):
        # with KVLCC2's x_G = 11.2 m the 35 deg turn separates by about 1.4 % of L
        (["ship.mmg.wake=exp"], 0.03, 1.5),
    ],
)
def test_mmg_turning_circle_matches_shipmmg(overrides, tol_L, tol_deg):
    tr = _truth("ship=kvlcc2", *overrides)
    ours = manoeuvres.run(tr, lambda t, X: np.full(1, np.deg2rad(35)), 1200.0, 0.5)
    t = ours["t"][:, 0]
    u, v, r, x, y, psi = _shipmmg_run(tr, t, ours["delta"][:, 0])[:6]
    assert np.hypot(x - ours["x"][:, 0], y - ours["y"][:, 0]).max() / tr.ship.L < tol_L
    assert np.rad2deg(np.abs(psi - ours["psi"][:, 0]).max()) < tol_deg
    assert psi[-1] > 2 * np.pi  # a full circle was compared


@pytest.mark.slow
def test_mmg_zigzag_matches_shipmmg():
    tr = _truth("ship=kvlcc2", "ship.mmg.wake=exp", "ship.mmg.x_G=0.0")
    zz = manoeuvres.zigzag(tr, np.deg2rad(20), np.deg2rad(20), dt=0.5)
    ours = zz["trace"]
    t = ours["t"][:, 0]
    psi = _shipmmg_run(tr, t, ours["delta"][:, 0])[5]
    assert len(zz["overshoots_deg"]) == 4
    assert np.rad2deg(np.abs(psi - ours["psi"][:, 0]).max()) < 0.01


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_mmg_goes_straight_at_its_approach_speed():
    """The propeller rate is solved for surge equilibrium: no acceleration at U, rudder amidships."""
    tr = _truth("ship=kvlcc2")
    qd, rd = tr.plant.rates(tr.plant.init(1), np.zeros(1), np.zeros(1), 0.0, None)
    assert abs(qd[0, 0]) < 1e-9 and abs(qd[1, 0]) < 1e-12 and abs(rd[0]) < 1e-15
    # and at another speed
    tr = _truth("ship=kvlcc2", "ship.speed=5.0")
    assert abs(tr.plant.rates(tr.plant.init(1), np.zeros(1), np.zeros(1), 0.0, None)[0][0, 0]) < 1e-9


def _mss_clarke83(U, L, B, T, Cb, R66):
    """Fossen's MSS clarke83 (3 x 3, x_G = 0) written from its published form: M = M_RB + M_A and
    N from the nondimensional matrices with T = diag(1, 1, 1/L) (Fossen 2021, Appendix D)."""
    m = RHO_WATER * Cb * L * B * T
    MRB = np.diag([m, m, m * R66**2])
    S = np.pi * (T / L) ** 2
    Yvd = -S * (1 + 0.16 * Cb * B / T - 5.1 * (B / L) ** 2)
    Yrd = -S * (0.67 * B / L - 0.0033 * (B / T) ** 2)
    Nvd = -S * (1.1 * B / L - 0.041 * (B / T))
    Nrd = -S * (1 / 12 + 0.017 * Cb * (B / T) - 0.33 * (B / L))
    Yv = -S * (1 + 0.4 * Cb * (B / T))
    Yr = -S * (-1 / 2 + 2.2 * (B / L) - 0.08 * (B / T))
    Nv = -S * (1 / 2 + 2.4 * (T / L))
    Nr = -S * (1 / 4 + 0.039 * (B / T) - 0.56 * (B / L))
    MA_p = np.array([[0, 0, 0], [0, -Yvd, -Yrd], [0, -Nvd, -Nrd]])
    N_p = np.array([[0, 0, 0], [0, -Yv, -Yr], [0, -Nv, -Nr]])
    Tm, Ti = np.diag([1, 1, 1 / L]), np.diag([1, 1, L])
    MA = 0.5 * RHO_WATER * L**3 * Ti @ Ti @ Tm @ MA_p @ Ti
    N = 0.5 * RHO_WATER * L**2 * U * Ti @ Ti @ Tm @ N_p @ Ti
    return (MRB + MA)[1:, 1:], N[1:, 1:]


@pytest.mark.parametrize("ship", ["yulong", "mariner", "frigate"])
def test_clarke_matrices_equal_the_mss_formulas(ship):
    """Our dimensional sway-yaw matrices against MSS's route through the nondimensional ones; we add
    the rigid-body centripetal term m U r that MSS leaves out of N."""
    s = build.make_ship(api.compose([f"ship={ship}"]).ship)
    M, D, b = ClarkeLinear().matrices(s)
    M_mss, N_mss = _mss_clarke83(s.U, s.L, s.B, s.d, s.Cb, 0.25 * s.L)
    np.testing.assert_allclose(M, M_mss, rtol=1e-12)
    np.testing.assert_allclose(D - np.array([[0, s.mass * s.U], [0, 0]]), N_mss, rtol=1e-12)
    assert b[0] < 0 < b[1]  # rudder to starboard: sway force to port, yaw to starboard


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_clarke_steady_turn_is_the_linear_solution():
    """Small rudder, stable hull (Mariner): the trial's steady (v, r) solves D [v, r] = b sin d cos d."""
    tr = _truth("ship=mariner", "ship.model=clarke", "ship.T_E=0")
    d = np.deg2rad(1.0)
    out = manoeuvres.run(tr, lambda t, X: np.full(1, d), 6000.0, 2.0)  # RK4's fixed point is the exact one
    M, D, b = ClarkeLinear().matrices(tr.ship)
    v, r = np.linalg.solve(D, b * np.sin(d) * np.cos(d))
    assert out["r"][-1, 0] == pytest.approx(r, rel=1e-6)
    assert out["v"][-1, 0] == pytest.approx(v, rel=1e-6)
    assert tr.plant.nomoto()["K"] == pytest.approx(r / (np.sin(d) * np.cos(d)), rel=1e-9)
    assert tr.plant.nomoto()["stable"]


@pytest.mark.slow  # fast tier under a minute; runs in the full suite
def test_turning_circle_of_a_nomoto_ship_is_2U_over_K_delta():
    """Linear Nomoto plant, ideal servo: steady r = K delta, diameter 2 U / r (closed form)."""
    tr = _truth("ship=mariner", "ship.T_E=0")
    d = np.deg2rad(10)
    tc = manoeuvres.turning_circle(tr, d, dt=0.25, duration=3000.0)
    assert tc["steady_r_deg_s"] == pytest.approx(np.rad2deg(tr.ship.K * d), rel=1e-6)
    assert tc["steady_diameter_m"] == pytest.approx(2 * tr.ship.U / (tr.ship.K * d), rel=2e-3)
    # advance and transfer of a first-order turn: x = int U cos psi, y = int U sin psi (independent quadrature)
    t = np.linspace(0, tc["time_90_s"], 20001)
    psi = tr.ship.K * d * (t - tr.ship.T * (1 - np.exp(-t / tr.ship.T)))
    assert tc["advance_m"] == pytest.approx(np.trapezoid(tr.ship.U * np.cos(psi), t), rel=1e-4)
    assert tc["transfer_m"] == pytest.approx(np.trapezoid(tr.ship.U * np.sin(psi), t), rel=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize("K, T", [(0.185, 107.3), (0.3, 80.0)])
def test_nomoto_fit_recovers_a_first_order_ship(K, T):
    tr = _truth("ship=mariner", "ship.T_E=0.5", f"ship.K={K}", f"ship.T={T}")
    f = manoeuvres.nomoto_from_zigzag(tr)
    assert (f["K"], f["T"]) == pytest.approx((K, T), rel=5e-3) and abs(f["delta_0"]) < 1e-4
    # from a guess far off: the same fit
    trace = manoeuvres.zigzag(tr, np.deg2rad(10), np.deg2rad(10), dt=0.5)["trace"]
    t, d, psi, r = (trace[k][:, 0] for k in ("t", "delta", "psi", "r"))
    f = manoeuvres.fit_nomoto(t, d, psi, r, K / 4, 3 * T)
    assert (f["K"], f["T"]) == pytest.approx((K, T), rel=5e-3)


@pytest.mark.slow
@pytest.mark.parametrize("ship", ["kvlcc2", "kvlcc2_simman"])
def test_the_stored_kvlcc2_nomoto_indices_are_the_fit(ship):
    """conf/ship/kvlcc2.yaml's and kvlcc2_simman.yaml's K, T are what the documented procedure
    gives on each plant (1 %)."""
    tr = _truth(f"ship={ship}")
    f = manoeuvres.nomoto_from_zigzag(tr)
    assert f["K"] == pytest.approx(tr.ship.K, rel=0.01) and f["T"] == pytest.approx(tr.ship.T, rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("model", ["mmg", "clarke"])
def test_batch_equals_single_runs_on_a_3dof_plant(cfg, model):
    c = cfg(
        "ship=kvlcc2" if model == "mmg" else "ship.model=clarke",
        "sim.duration=40",
        "mc.init_dy_std=5",
        "mc.init_dpsi_std_deg=2",
    )
    batch = montecarlo.run_batch(c, np.arange(4))
    singles = pd.concat([montecarlo.run_batch(c, [i]) for i in range(4)], ignore_index=True)
    pd.testing.assert_frame_equal(batch, singles, check_exact=True)
    assert {"drift_rms_deg", "drift_max_deg", "speed_loss_max_pct"} <= set(batch.columns)
    assert (batch.status == "ok").all()


@pytest.mark.parametrize(
    "overrides, message",
    [
        (["ship.model=mmg"], "ship.model='mmg' is out of range: allowed mmg only for a ship with mmg parameters"),
        (
            ["ship.model=bogus"],
            "ship.model='bogus': allowed norrbin, clarke, clarke_fin, mmg or a node with a _target_",
        ),
        (
            ["ship=kvlcc2", "mc.perturb.K_pct=10"],
            "mc.perturb.K_pct=10.0 is out of range: allowed 0 with ship.model=mmg",
        ),
        (["ship=kvlcc2", "ship.mmg.wake=linear"], "ship.mmg.wake='linear': allowed yasukawa, exp"),
    ],
)
def test_bad_plant_settings_are_refused(overrides, message):
    with pytest.raises(ConfigError) as e:
        api.simulate(overrides + ["mc.runs=1", "sim.duration=1"])
    assert message in str(e.value)
