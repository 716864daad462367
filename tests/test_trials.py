"""Measured trials: the reader, the open-loop replay, the identification, both sides of the standard
trials, the MMG propeller at rest; and, where ../shared/data is present, the measured Esso Osaka
trials (the tests that need them skip with the reason elsewhere)."""

import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

import shipmc
from shipmc.assembly import build
from shipmc.base.errors import ConfigError
from shipmc.manoeuvring import manoeuvres, openloop, trials
from shipmc.running import api

ESSO = trials.data_dir() / "esso_osaka"
needs_data = pytest.mark.skipif(
    not ESSO.is_dir(), reason=f"the measured Esso Osaka trials are not at {ESSO} (set SHIPMC_DATA to their folder)"
)


def _truth(*overrides):
    return build.make_truth(api.compose(list(overrides)).ship)


def _recorded_zigzag(ship):
    tr = _truth(f"ship={ship}")
    zz = manoeuvres.zigzag(tr, np.deg2rad(10), np.deg2rad(10), dt=0.5)
    return trials.from_trace("zz", zz["trace"], n=getattr(tr.plant, "n", None))


@pytest.mark.parametrize("ship", [pytest.param("kvlcc2", marks=pytest.mark.slow), "mariner"])
def test_a_simulated_zigzag_written_read_and_replayed_gives_itself_back(tmp_path, ship):
    rec = trials.read(trials.write(_recorded_zigzag(ship), tmp_path / "zz.csv"))
    assert rec.kind == "zigzag" and len(rec.reversals) >= 4
    errors = {}
    for lag in (0, 1):  # a negative control: the rudder one sample late must show
        given = rec.window(0, len(rec.t))
        given.delta = np.concatenate([rec.delta[:1]] * lag + [rec.delta[: len(rec.delta) - lag]])
        sim = openloop.replay(_truth(f"ship={ship}"), given, start=0)
        errors[lag] = openloop.compare(rec, sim, 0)
    over = [k for k in errors[0] if k.startswith("overshoot") and k.endswith("_error")]
    assert len(over) >= 4
    assert errors[0]["heading_rms_deg"] < 0.02 and max(abs(errors[0][k]) for k in over) < 0.02
    assert errors[1]["heading_rms_deg"] > 0.05 and max(abs(errors[1][k]) for k in over) > 0.05


@pytest.mark.slow
def test_the_api_replays_a_trial_file_through_the_configured_plant(tmp_path):
    path = trials.write(_recorded_zigzag("kvlcc2"), tmp_path / "zz.csv")
    df = shipmc.replay(path, ["ship=kvlcc2"], start=0)
    assert list(df.columns) == ["t", "x", "y", "psi", "r", "delta", "u", "v"]
    assert df.attrs["comparison"]["heading_rms_deg"] < 0.02
    # the propeller rate of the record drives the plant: a stopped propeller slows the ship
    rec = trials.read(path)
    rec.n = np.zeros_like(rec.t)
    slow = shipmc.replay(rec, ["ship=kvlcc2"], start=0)
    assert np.all(np.isfinite(slow.u)) and slow.u.iloc[-1] < 0.5 * df.u.iloc[-1]


@pytest.mark.slow  # 13 s: a KVLCC2 zig-zag; the fast tier stays under a minute
def test_a_replay_says_what_it_takes_from_the_config_not_the_record(tmp_path, caplog):
    rec = _recorded_zigzag("mariner")  # a yaw-only plant: its kinematics run at the ship's U
    with caplog.at_level("WARNING", logger="shipmc"):
        df = shipmc.replay(rec, ["ship=mariner"], start=0)
    said = df.attrs["filled_in"]
    assert len(said) == 1 and said[0].startswith("speed: the config's U = ") and "yaw-only plant" in said[0]
    assert [r.getMessage() for r in caplog.records] == [f"replay of zz: {said[0]}"]
    kvlcc2 = _truth("ship=kvlcc2")  # a plant with a propeller, a record without its rate
    kv = trials.from_trace("kv", manoeuvres.zigzag(kvlcc2, 0.17, 0.17, dt=0.5, reversals=2)["trace"])
    assert openloop.filled_in(kvlcc2, kv, 0) == [
        f"propeller rate: the plant's n = {kvlcc2.plant.n:g} rps (the record has none)"
    ]


def test_the_frt_ds_esso_format_is_read_and_its_padding_dropped(tmp_path):
    rec = _recorded_zigzag("mariner")
    rec.n = np.full_like(rec.t, 1.75)
    names = {v: k for k, v in trials.ESSO.items()}
    units = {
        "t": "s",
        "x": "m",
        "y": "m",
        "psi": "rad",
        "u": "m/s",
        "v": "m/s",
        "r": "rad/s",
        "delta": "rad",
        "n": "rps",
    }
    cols = {f"{names[k]} [{units[k]}]": getattr(rec, k) for k in units}
    df = pd.DataFrame(cols)
    df = pd.concat([df, pd.DataFrame([[np.nan] * len(cols)] * 3, columns=df.columns)])  # the files' empty rows
    df.to_csv(tmp_path / "esso.csv", index=False)
    back = trials.read(tmp_path / "esso.csv")
    assert len(back.t) == len(rec.t)
    for k in units:
        assert np.allclose(getattr(back, k), getattr(rec, k), rtol=1e-9, atol=1e-12), k


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d.drop(columns="psi"), r"no column psi; allowed: shipmc's trial format"),
        (lambda d: d.assign(delta=d.delta.where(d.index != 5)), r"line 7 has no number in a required column"),
        (lambda d: d.assign(t=d.t**1.5), r"t must rise on a uniform step"),
    ],
)
def test_a_bad_trial_file_gets_one_line_naming_what_is_wrong(tmp_path, edit, message):
    path = trials.write(_recorded_zigzag("mariner"), tmp_path / "zz.csv")
    edit(pd.read_csv(path)).to_csv(path, index=False)
    with pytest.raises(ConfigError, match=message) as e:
        trials.read(path)
    assert "\n" not in str(e.value)


def test_the_mmg_propeller_is_the_textbook_under_way_and_finite_at_rest():
    P = _truth("ship=kvlcc2").plant
    p, n = P.p, P.n
    u, zero, d = np.array([7.9, 3.0]), np.zeros(2), np.full(2, 0.3)
    # going straight (beta = 0: 1 - w_P = 1 - w_P0), Yasukawa and Yoshimura's J-form (eq. 17, 28),
    # independent of the code's n^2 K_T form
    uP = u * (1 - p.w_P0)
    J = uP / (n * p.D_P)
    KT = p.k0 + p.k1 * J + p.k2 * J**2
    uR = p.epsilon * uP * np.sqrt(P.eta * (1 + p.kappa * (np.sqrt(1 + 8 * KT / (np.pi * J**2)) - 1)) ** 2 + 1 - P.eta)
    # rudder amidships: X less X with the propeller locked is the thrust less the locked drag k2 u_P^2
    Xa = P.forces(u, zero, zero, zero)[0]
    P.n = 0.0
    Xb = P.forces(u, zero, zero, zero)[0]
    at_rest = P.forces(zero, zero, np.array([0.0, 0.01]), d)
    P.n = n
    thrust = (1 - p.t_P) * P.rho * p.D_P**4 * (n**2 * KT - p.k2 * (uP / p.D_P) ** 2)
    assert Xa - Xb == pytest.approx(thrust, rel=1e-12)
    # a rudder angle without sway or yaw: Y is the rudder's alone, -(1 + a_H) F_N cos(delta), F_N from u_R
    Y = P.forces(u, zero, zero, d)[1]
    F_N = 0.5 * P.rho * p.A_R * uR**2 * p.f_alpha * np.sin(d)
    assert Y == pytest.approx(-(1 + p.a_H) * F_N * np.cos(d), rel=1e-12)
    assert np.all(np.isfinite(Xb)) and np.all(np.isfinite(at_rest))  # J infinite, and U = 0


def test_the_fit_finds_a_course_unstable_ship_and_names_a_bound_that_holds():
    t = np.arange(0, 400, 0.5)
    delta = np.deg2rad(10) * np.sign(np.sin(2 * np.pi * t / 80))
    a1, b = -0.01, 0.002  # course-unstable: T = -100 s, K = -0.2 1/s
    r = manoeuvres.nomoto_response(t, delta, a1, b)
    psi = manoeuvres.heading(t, r)
    f = manoeuvres.fit_nomoto(t, delta, psi, r, 0.1, 50.0)
    assert not f["stable"] and f["a1"] == pytest.approx(a1, rel=1e-3) and f["b"] == pytest.approx(b, rel=1e-3)
    assert f["T"] == pytest.approx(-100, rel=1e-3) and f["at_bound"] == []
    held = manoeuvres.fit_nomoto(t, delta, psi, r, 0.1, 50.0, bounds={"a1": (0.0, 1.0)})
    # the damping held at zero, the neutral rudder runs to its bound trying to make up for it
    assert held["at_bound"] == ["a1", "delta_0"] and held["psi_rms"] > 10 * f["psi_rms"]


def test_the_fit_recovers_a_norrbin_cubic_and_a_speed_scheduled_model():
    t = np.arange(0, 600, 0.5)
    delta = np.deg2rad(20) * np.sign(np.sin(2 * np.pi * t / 150))
    r = manoeuvres.nomoto_response(t, delta, 0.02, 0.004, a2=30.0)
    f = manoeuvres.fit_nomoto(t, delta, manoeuvres.heading(t, r), r, 0.1, 30.0, cubic=True)
    assert (f["a1"], f["b"], f["a2"]) == pytest.approx((0.02, 0.004, 30.0), rel=1e-3)
    L, U = 100.0, np.linspace(4.0, 8.0, t.size)  # an accelerating ship, K' = 2, T' = 1.5
    Us = 0.5 * (U[1:] + U[:-1])
    r = manoeuvres.nomoto_response(t, delta, Us / L / 1.5, (Us / L) ** 2 * 2 / 1.5)
    f = manoeuvres.fit_nomoto(t, delta, manoeuvres.heading(t, r), r, 0.1, 30.0, U=U, L=L)
    assert f["K"] * L / f["U"] == pytest.approx(2.0, rel=1e-3) and f["T"] * f["U"] / L == pytest.approx(1.5, rel=1e-3)


@pytest.mark.parametrize("ship", ["mariner", pytest.param("kvlcc2", marks=pytest.mark.slow)])
def test_a_trial_to_port_mirrors_one_to_starboard_on_a_symmetric_plant(ship):
    tr = _truth(f"ship={ship}", "ship.model=norrbin")
    a = manoeuvres.turning_circle(tr, np.deg2rad(35), side=1)
    b = manoeuvres.turning_circle(tr, np.deg2rad(35), side=-1)
    assert a["tactical_diameter_m"] > 0 and b == pytest.approx(a, rel=1e-12, abs=1e-9)
    za = manoeuvres.zigzag(tr, np.deg2rad(10), np.deg2rad(10), side=1)["overshoots_deg"]
    zb = manoeuvres.zigzag(tr, np.deg2rad(10), np.deg2rad(10), side=-1)["overshoots_deg"]
    assert za == pytest.approx(zb, abs=1e-9) and len(za) == 4


@needs_data
def test_the_measured_trials_are_read_and_told_apart():
    found = {t.name: t for t in map(trials.read, sorted(ESSO.glob("[tz]*/*.csv")))}
    kinds = sorted(t.kind for t in found.values())
    assert kinds == ["turn"] * 4 + ["zigzag"] * 4
    for t in found.values():
        # the execute is where the rudder goes to its order: the trial's amplitude within 2 s
        i, k = t.execute, int(round(2.0 / t.dt))
        assert np.abs(t.delta[i : i + k]).max() > 0.8 * t.amplitude
        assert np.hypot(t.u[i], t.v[i]) > 0.1  # under way
        assert 0.1 < np.rad2deg(t.amplitude) / 35 <= 1.02


@needs_data
def test_the_esso_osaka_config_holds_the_identified_design_model():
    """conf/ship/esso_osaka.yaml's K, T at its U are the median K', T' of the zig-zags' fits (0.5 %)."""
    ship = api.compose(["ship=esso_osaka"]).ship
    fits = [api.identify(p, ship.L) for p in sorted(ESSO.glob("zigzag/*.csv"))]
    K = np.median([f["K_nd"] for f in fits]) * ship.U / ship.L
    T = np.median([f["T_nd"] for f in fits]) * ship.L / ship.U
    assert (ship.K, ship.T) == pytest.approx((K, T), rel=5e-3)
    assert all(f["stable"] and f["at_bound"] == [] for f in fits)


SIMMAN = trials.data_dir() / "kvlcc2_freerunning.csv"


@pytest.mark.slow
@pytest.mark.skipif(not SIMMAN.is_file(), reason=f"the SIMMAN 2008 KVLCC2 indices are not at {SIMMAN}")
@pytest.mark.parametrize("side", ["starboard", "port"])
def test_kvlccs_turning_circle_is_within_ten_percent_of_marins(side):
    """The MMG plant against the measured ship (ITTC's usual acceptance for turning indices, 10 %);
    its zig-zag overshoots are not: 30-45 % low at 10/10 (docs/model.md, Measured trials)."""
    from pipelines import simman

    row = pd.read_csv(SIMMAN).query("facility == 'MARIN' and trial.str.startswith('tc') and side == @side").iloc[0]
    got = simman.indices(row, simman.variants(row)["config"])
    for k in ("advance_L", "tactical_diameter_L", "time_90_nd"):
        assert got[k] == pytest.approx(row[k], rel=0.10), k


@pytest.mark.parametrize(
    "a, b", [(0.1, 0.05), (0.1, 0.5), (-0.2, 1.0), (0.0, 0.3), (0.05, -0.9), (0.3, 0.0), (0.0, 0.0)]
)
def test_the_crossflow_integrals_are_the_quadrature(a, b):
    from scipy.integrate import quad

    from shipmc.plants.mmg import crossflow_integral

    kink = [-a / b] if b and abs(a / b) < 0.5 else None
    for k in (0, 1):
        ref = quad(lambda x: abs(a + b * x) * (a + b * x) * x**k, -0.5, 0.5, points=kink)[0]
        assert float(crossflow_integral(a, b, k)) == pytest.approx(ref, rel=1e-12, abs=1e-15)


def _osaka_folder(tmp_path):
    """A made-up coefficient set in Osaka University's file format (not the real one)."""
    pp = {"lpp": 3.0, "breadth": 0.49, "draft": 0.201, "mass_nd": 0.27, "x_lcg": 0.03, "rho_fresh": 998.0}
    pp |= {"dia_prop": 0.084, "area_rudder": 0.0106, "lambda_rudder": 1.5, "x_location_rudder": -1.5}
    c = {"massx_nd": 0.05, "massy_nd": 0.26, "IzzJzz_nd": 0.03, "xvr_nd": -0.01, "yv_nd": -0.37, "yr_nd": 0.1}
    c |= {"nv_nd": -0.15, "nr_nd": -0.05, "coeff_drag_sway": 1.0, "cry_cross_flow": 2.0, "crn_cross_flow": 0.8}
    c |= {"coeff_drag_fore": -0.02, "coeff_drag_aft": -0.03, "kt_coeff0": 0.33, "kt_coeff1": -0.33}
    c |= {"kt_coeff2": -0.16, "t_prop": 0.2, "w_prop_zero": 0.6, "tau_prop": 0.9, "coeff_cp_prop": -0.4}
    c |= {"xp_prop_nd": -0.5, "t_rudder": 0.2, "ah_rudder": 0.4, "xh_rudder_nd": -0.45, "lr_rudder_nd": -1.0}
    c |= {"kx_rudder": 0.3, "epsilon_rudder": 1.4, "gammaN_rudder": 0.44, "gammaP_rudder": 0.35}
    pd.DataFrame({"parameter": list(pp), "value": list(pp.values())}).to_csv(
        tmp_path / "principal_particulars.csv", index=False
    )
    pd.DataFrame({"parameter": list(c), "params_init": list(c.values())}).to_csv(
        tmp_path / "MMG_params.csv", index=False
    )
    return tmp_path


def test_an_osaka_coefficient_set_becomes_a_crossflow_mmg_plant(tmp_path):
    folder = _osaka_folder(tmp_path)
    ship = ["ship=esso_osaka", "ship.model=mmg", f"ship.mmg_data={folder}", "ship.mmg_fit=null"]
    P = build.make_truth(api.compose(ship).ship).plant
    # their total yaw inertia about midship, (I_zz + J_z)' 1/2 rho L^4 d + x_G^2 m, is the plant's
    L, d = 3.0, 0.201
    assert P.Iz == pytest.approx(0.03 * 0.5 * 998 * L**4 * d + (0.03 * L) ** 2 * P.m, rel=1e-12)
    assert P.m == pytest.approx(0.27 * 0.5 * 998 * L**2 * d, rel=1e-12) and P.n > 0
    # pure sway, rudder amidships: Y_H = 1/2 rho L d (Y_v v |u| - C_D v |v|), the rudder's v_R share beside it
    u, v = np.array([0.3]), np.array([0.05])
    X_H, Y_H, N_H = P._crossflow(u, v, np.zeros(1), np.hypot(u, v), None, None, None)
    assert Y_H == pytest.approx(0.5 * 998 * L * d * (-0.37 * v * u - 1.0 * v * np.abs(v)), rel=1e-12)
    missing = ["ship=esso_osaka", "ship.model=mmg", f"ship.mmg_data={tmp_path / 'nowhere'}"]
    with pytest.raises(ConfigError, match=r"ship.mmg_data: .*nowhere/MMG_params.csv not found"):
        api.compose(missing)
    with pytest.raises(ConfigError, match=r"lpp / draft 14.93 is not ship.L / ship.d = 17.41; allowed: within 1 %"):
        api.compose([*ship, "ship.L=3.5"])


@pytest.mark.slow  # 5 s: two zig-zags
def test_an_osaka_set_at_full_scale_keeps_froude_similarity(tmp_path):
    """The files' model and the same hull 100 times larger at sqrt(100) times the speed, each with
    its gear at the same rate in its own time unit (L / U), steer the same 10/10 zig-zag: the heading
    against t U / L and the overshoots agree (only the water's density and the scale differ, and
    both cancel in the dimensionless equations); the propeller rate falls by sqrt(100)."""
    folder = _osaka_folder(tmp_path)
    ship = ["ship=esso_osaka", "ship.model=mmg", f"ship.mmg_data={folder}", "ship.mmg_fit=null", "ship.T_E=0"]
    lam = 100.0
    model = _truth(*ship, "ship.U=0.4", "ship.rate_max_deg_s=100")
    full = _truth(*ship, "ship.L=300", "ship.B=49", "ship.d=20.1", "ship.U=4", "ship.rate_max_deg_s=10")
    assert (model.plant.rho, full.plant.rho) == (998.0, 1025.0)
    assert full.plant.n == pytest.approx(model.plant.n / np.sqrt(lam), rel=1e-9)
    a = manoeuvres.zigzag(model, np.deg2rad(10), np.deg2rad(10), dt=0.075, reversals=2)
    b = manoeuvres.zigzag(full, np.deg2rad(10), np.deg2rad(10), dt=0.75, reversals=2)
    np.testing.assert_allclose(a["overshoots_deg"], b["overshoots_deg"], rtol=1e-6)
    np.testing.assert_allclose(np.array(b["t_reversals_s"]) / np.array(a["t_reversals_s"]), np.sqrt(lam))
    n = min(len(a["trace"]["t"]), len(b["trace"]["t"]))
    np.testing.assert_allclose(a["trace"]["psi"][:n], b["trace"]["psi"][:n], atol=1e-7)


@needs_data
@pytest.mark.slow
def test_the_esso_osaka_mmg_follows_a_measured_20_20_zigzag():
    """The authors' starting coefficient set on its own cross-flow hull, replayed open loop with
    the measured wind: 8.5 deg heading RMS on this 20/20 zig-zag (docs/model.md, Measured trials;
    the outside check's refit to the polynomial hull gave 7-8 deg without wind)."""
    zz = ESSO / "zigzag" / "zigzag_31-Jul-2020_13_04_24.csv"
    df = shipmc.replay(zz, ["ship=esso_osaka", "ship.model=mmg", "ship.mmg_fit=null"])
    assert df.attrs["comparison"]["heading_rms_deg"] < 10.0


@needs_data
@pytest.mark.slow  # a 10/10 zig-zag of a VLCC with a 2.32 deg/s gear
def test_the_full_scale_esso_osaka_is_the_models_plant_with_its_own_design_model():
    """conf/ship/esso_osaka_full.yaml is esso_osaka.yaml's fitted MMG at Froude scale 325 / 3 (its
    L / d, U / sqrt(L) and mmg_fit the model's), and its K, T are what the documented procedure
    (manoeuvres.nomoto_from_zigzag) gives on that plant (1 %)."""
    model, full = (shipmc.compose([f"ship={s}"]).ship for s in ("esso_osaka", "esso_osaka_full"))
    lam = full.L / model.L
    assert full.d / model.d == pytest.approx(lam, rel=1e-3) and full.B / model.B == pytest.approx(lam, rel=1e-3)
    assert full.U / model.U == pytest.approx(np.sqrt(lam), rel=1e-4) and full.mmg_fit == model.mmg_fit
    tr = _truth("ship=esso_osaka_full")
    f = manoeuvres.nomoto_from_zigzag(tr)
    assert f["K"] == pytest.approx(tr.ship.K, rel=0.01) and f["T"] == pytest.approx(tr.ship.T, rel=0.01)


def test_the_esso_osaka_config_holds_the_mmg_fit_to_all_the_trials():
    """conf/ship/esso_osaka.yaml's mmg_fit is results/trials/mmg_fit.csv's fit to all eight trials
    (to the four digits the config keeps), and every coefficient it names is one the fit frees."""
    from shipmc.manoeuvring import mmgfit

    held = api.compose(["ship=esso_osaka"]).ship.mmg_fit
    row = pd.read_csv(Path(__file__).parents[1] / "results/trials/mmg_fit.csv").query("fit == 'all'").iloc[0]
    assert set(held) == set(mmgfit.FREE) and row.trials == 8
    assert {k: held[k] for k in held} == pytest.approx({k: row[k] for k in held}, rel=1e-3)


@needs_data
@pytest.mark.slow
def test_the_fitted_esso_osaka_mmg_turns_like_the_measured_ship():
    """A measured 35 deg turn replayed with the config's fitted hull coefficients: tactical
    diameter within 10 % and steady drift angle within 30 % of the measured (-6 % and +21 %; the
    fit had this turn, its leave-one-out prediction gives -6 % and +20 %); the authors' starting
    set, the negative control, turns 53 % wide at less than half the drift."""
    turn = ESSO / "turning" / "turn_14-Sep-2020_13_39_32.csv"
    got = {}
    for name, extra in (("fit", []), ("start", ["ship.mmg_fit=null"])):
        c = shipmc.replay(turn, ["ship=esso_osaka", "ship.model=mmg", *extra]).attrs["comparison"]
        got[name] = (
            c["tactical_diameter_m_simulated"] / c["tactical_diameter_m_measured"] - 1,
            c["steady_drift_deg_simulated"] / c["steady_drift_deg_measured"] - 1,
        )
    assert abs(got["fit"][0]) < 0.10 and abs(got["fit"][1]) < 0.30
    assert got["start"][0] > 0.3 and got["start"][1] < -0.5


def test_blendermanns_wind_loads_point_the_way_the_air_moves():
    from shipmc.environment import windload

    args = dict(kind="tanker_loaded", A_F=100.0, A_L=400.0, x_L=5.0, L=100.0)
    q = 0.5 * windload.RHO_AIR * 10.0**2
    X, Y, N = windload.loads(10.0, 0.0, **args)  # going ahead into still air: drag only
    assert X == pytest.approx(-q * 100.0 * 0.90) and Y == 0 and N == 0
    X, Y, N = windload.loads(0.0, 10.0, **args)  # wind from starboard: pushed to port, at the centroid
    assert abs(X) < 1e-9 and Y == pytest.approx(-q * 400.0 * 0.70) and N == pytest.approx(Y * 5.0)
    for u, v in ((8.0, 3.0), (-2.0, 6.0), (5.0, -0.5)):  # the mirror image: the same surge, opposite sway and yaw
        a, b = np.array(windload.loads(u, v, **args)), np.array(windload.loads(u, -v, **args))
        assert b == pytest.approx(a * [1, -1, -1])


def test_a_replay_feels_the_measured_wind_and_the_true_wind_is_rebuilt_from_the_relative():
    tr = _truth("ship=kvlcc2")
    rec = trials.from_trace("straight", manoeuvres.run(tr, lambda t, X: np.zeros(1), 300.0, 1.0), n=tr.plant.n)
    # a 20 m/s wind from the east (from 90 deg), blowing the ship (heading north) to port
    rec.wind_true_speed, rec.wind_true_dir = np.full_like(rec.t, 20.0), np.full_like(rec.t, np.pi / 2)
    air = rec.air_velocity()
    assert air[0] == pytest.approx(0.0, abs=1e-12) and air[1] == pytest.approx(-20.0)
    # the same wind as an anemometer on board sees it: the ship's own speed against it
    rel = rec.window(0, len(rec.t))
    ax, ay = air[0] - rec.u, air[1] - 0.0  # the air against the ship, heading north (ship axes = earth axes)
    rel.wind_true_speed = rel.wind_true_dir = None
    rel.wind_speed, rel.wind_dir = np.hypot(ax, ay), np.arctan2(-ay, -ax)
    assert np.allclose(np.array(rel.air_velocity()), np.array(air), atol=1e-9)
    still = openloop.replay(_truth("ship=kvlcc2"), rec, start=0)
    blown = openloop.replay(
        _truth("ship=kvlcc2"), rec, start=0, windage=build.windage(api.compose(["ship=kvlcc2"]).ship)
    )
    # set to leeward (west) at first; later the hull's sway moment turns it (no helmsman here)
    assert np.abs(still["v"]).max() < 1e-9 and blown["v"][50, 0] < -0.1 and blown["y"][50, 0] < -1.0


def _zigzag_folder(tmp_path, dt: float) -> Path:
    """A folder of two 20/20 zig-zags of the esso_osaka Nomoto ship (at 0.3 and 0.45 m/s) as trial files."""
    folder = tmp_path / "trials"
    folder.mkdir()
    for U in (0.3, 0.45):
        tr = _truth("ship=esso_osaka", f"ship.speed={U}")
        zz = manoeuvres.zigzag(tr, np.deg2rad(20), np.deg2rad(20), dt=dt)
        trials.write(trials.from_trace(f"zz_{U}", zz["trace"]), folder / f"zz_{U}.csv")
    return folder


@pytest.mark.slow
def test_the_trials_pipeline_identifies_a_known_ship_from_its_zigzags(tmp_path):
    """Zig-zags of the esso_osaka Nomoto ship at two speeds, written as trial files: the pipeline
    finds its K', T' (Nomoto scaling makes them one model) and each leave-one-out replay gives the
    trial back; a file that is no trial is passed over with its reason."""
    from pipelines import trials as pipeline

    folder = _zigzag_folder(tmp_path, dt=0.05)
    (folder / "notes.csv").write_text("a,b\n1,2\n")
    pipeline.main([str(folder), "--plants", "clarke_fin", "--out", str(tmp_path / "out")])
    ident = pd.read_csv(tmp_path / "out" / "identified.csv")
    ship = api.compose(["ship=esso_osaka"]).ship
    design = ident[ident.model == "design"].iloc[0]
    # 1 %: the records hold the ideal rudder over each 0.05 s step, the fit takes a step's mean
    # (right for a measured, continuous rudder): each reversal's step is half off, a bias of
    # 0.25 % in K' and 0.45 % in T' here that shrinks with the step (0.09 and 0.18 % at 0.02 s)
    assert design.K_nd == pytest.approx(ship.K * ship.L / ship.U, rel=0.01)
    assert design.T_nd == pytest.approx(ship.T * ship.U / ship.L, rel=0.01)
    df = pd.read_csv(tmp_path / "out" / "trials.csv")
    assert set(df.trial) == {"zz_0.3", "zz_0.45"}
    assert (df[df.plant == "identified"].heading_rms_deg < 0.2).all()


@pytest.mark.parametrize("ship", ["yulong", "mariner", "frigate", "kvlcc2", "s175", "esso_osaka"])
def test_the_rudder_as_a_fin_makes_clarkes_hulls_course_stable(ship):
    """Clarke's regressions leave YULONG, KVLCC2 and the Esso Osaka model course-unstable; the
    rudder's fin damping (``clarke_fin``) makes every hull stable, with K' and T' of a ship (the
    Esso Osaka model's: 1.85x and 2.1x those identified from its measured zig-zags; the bounds
    keep it from drifting further, they are no claim of accuracy)."""
    tr = _truth(f"ship={ship}", "ship.model=clarke_fin")
    n, s = tr.plant.nomoto(), tr.ship
    K, T = n["K"] * s.L / s.U, n["T"] * s.U / s.L
    assert n["stable"] and 0.5 < K < 5 and 0.5 < T < 5
    if ship == "esso_osaka":
        assert 0.5 < K / (s.K * s.L / s.U) < 2 and 0.5 < T / (s.T * s.U / s.L) < 2.5


@pytest.mark.slow
def test_the_wind_group_blows_on_a_3dof_hull_and_not_twice():
    """On a 3-DOF plant the wind's loads come from the ship's own motion (windload.HullWind); its
    yaw moment is then not also in the yaw forcing; a yaw-only plant keeps the yaw moment."""
    three = build.build_loop(api.compose(["ship=kvlcc2", "wind=gusty"]), [0, 1])
    assert three.hull_wind is not None and np.all(three.forcing.mean == 0)
    one = build.build_loop(api.compose(["wind=gusty"]), [0, 1])
    assert one.hull_wind is None and np.all(one.forcing.mean != 0)
    run = ["ship=kvlcc2", "mc.runs=2", "sim.duration=150", "waves=calm", "sensors=ideal"]
    calm, windy = shipmc.simulate([*run, "wind=none"]), shipmc.simulate([*run, "wind=gusty", "wind.gusts=false"])
    assert (calm.status == "ok").all() and (windy.status == "ok").all()
    assert (windy.drift_rms_deg > calm.drift_rms_deg + 0.1).all()  # a beam wind sets the hull sideways


def test_an_unknown_windage_type_is_refused_before_anything_runs():
    with pytest.raises(ConfigError, match=r"ship.windage='tankr'.*allowed.*tanker_loaded") as e:
        api.compose(["ship.windage=tankr"])
    assert "\n" not in str(e.value)


def _osaka_records(c, dt=0.25):
    """A 20/20 zig-zag and a 35 deg turn to starboard of the ship config c, as trials; the rudder
    through a 1 s servo, continuous as a measured one is (a replay takes each step's mean: an
    ideal servo's jumps would be half a step off, 0.6 deg of heading here)."""
    tr = build.make_truth(OmegaConf.merge(c, {"T_E": 1.0}))
    zz = manoeuvres.zigzag(tr, np.deg2rad(20), np.deg2rad(20), dt=dt, reversals=2)["trace"]
    turn = manoeuvres.run(tr, lambda t, X: np.full(X.shape[1], np.deg2rad(35) * (t >= 5.0)), 120.0, dt)
    return [trials.from_trace(k, v, n=tr.plant.n) for k, v in (("zz", zz), ("turn", turn))]


@pytest.mark.slow
def test_the_mmg_fit_recovers_hull_coefficients_from_simulated_trials(tmp_path):
    """Trials of a made-up cross-flow hull whose N_r and Y_v differ from the set's: the fit from
    the set's values finds them; with a bound that excludes the true N_r it stops on that bound
    and says so."""
    from shipmc.manoeuvring import mmgfit

    c = api.compose(["ship=esso_osaka", "ship.model=mmg", f"ship.mmg_data={_osaka_folder(tmp_path)}"]).ship
    c = OmegaConf.create(OmegaConf.to_container(c) | {"mmg_fit": None})
    true = {"N_r": -0.03, "Y_v": -0.30}  # the set's: -0.05, -0.37
    records = _osaka_records(OmegaConf.merge(c, {"mmg_fit": true}))
    assert [r.kind for r in records] == ["zigzag", "turn"]
    ship, start = build.make_ship(c), build.mmg_params(c)
    f = mmgfit.fit(ship, start, records, {"N_r": (-1.0, 0.0), "Y_v": (-1.0, 0.0)})
    assert f["values"] == pytest.approx(true, rel=1e-3) and f["at_bound"] == []
    assert f["cost"] < 1e-6 * f["cost_start"]
    held = mmgfit.fit(ship, start, records, {"N_r": (-1.0, -0.04), "Y_v": (-1.0, 0.0)})
    assert held["at_bound"] == ["N_r"] and held["values"]["N_r"] == pytest.approx(-0.04, abs=1e-4)
    assert held["cost"] > 10 * f["cost"]


@pytest.mark.parametrize(
    "override, message",
    [
        ("+ship.mmg_fit.Nr=0.1", "ship.mmg_fit.Nr: no such key; did you mean ship.mmg_fit.N_r?"),
        ("ship.mmg_fit.N_r=20", "ship.mmg_fit.N_r=20.0 is out of range: allowed [-10, 10]"),
    ],
)
def test_a_fitted_coefficient_the_plant_lacks_or_out_of_range_is_refused(override, message):
    with pytest.raises(ConfigError) as e:
        api.compose(["ship=esso_osaka", override])
    assert str(e.value) == message


def test_a_trial_files_units_are_converted_or_refused(tmp_path):
    rec = _recorded_zigzag("mariner")
    path = trials.write(rec, tmp_path / "zz.csv")
    si = pd.read_csv(path)
    other = si.assign(t=si.t * 1e3, psi=np.rad2deg(si.psi), delta=np.rad2deg(si.delta), r=np.rad2deg(si.r))
    other = other.rename(columns={"t": "t [ms]", "psi": "psi [deg]", "delta": "delta [deg]", "r": "r [deg/s]"})
    other.to_csv(tmp_path / "deg.csv", index=False)
    back = trials.read(tmp_path / "deg.csv")
    for k in ("t", "psi", "delta", "r"):
        assert np.allclose(getattr(back, k), getattr(rec, k), rtol=1e-9, atol=1e-9), k
    si.rename(columns={"psi": "psi [grad]"}).to_csv(tmp_path / "grad.csv", index=False)
    with pytest.raises(ConfigError, match=r"column psi in \[grad\]; allowed: rad, deg"):
        trials.read(tmp_path / "grad.csv")
    # degrees without their unit: the track then contradicts the heading
    si.assign(psi=np.rad2deg(si.psi)).to_csv(tmp_path / "bare.csv", index=False)
    with pytest.raises(ConfigError, match=r"the track does not follow its heading and velocities"):
        trials.read(tmp_path / "bare.csv")
    # the rudder's sign flipped (port positive): the turn contradicts it
    si.assign(delta=-si.delta).to_csv(tmp_path / "flipped.csv", index=False)
    with pytest.raises(ConfigError, match=r"a positive rudder turns the ship to port here .*flip the rudder"):
        trials.read(tmp_path / "flipped.csv")


def test_a_trial_file_with_an_infinite_value_or_of_the_wrong_kind_is_refused(tmp_path):
    path = trials.write(_recorded_zigzag("mariner"), tmp_path / "zz.csv")
    df = pd.read_csv(path)
    df.loc[4, "delta"] = np.inf
    df.to_csv(tmp_path / "inf.csv", index=False)
    with pytest.raises(ConfigError, match=r"line 6 has an infinite value"):
        trials.read(tmp_path / "inf.csv")
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match=r"not a regular file"):
        trials.read(fifo)  # refused without opening it: reading would block
    (tmp_path / "zero.csv").symlink_to("/dev/zero")
    with pytest.raises(ConfigError, match=r"not a regular file"):
        trials.read(tmp_path / "zero.csv")
    (tmp_path / "empty.csv").write_text("")
    with pytest.raises(ConfigError, match=r"not a readable CSV"):
        trials.read(tmp_path / "empty.csv")


@pytest.mark.slow
def test_the_trials_pipeline_on_ordinary_folders_says_what_is_wrong(tmp_path, capsys):
    from pipelines import trials as pipeline

    folder = _zigzag_folder(tmp_path, dt=0.1)
    (folder / "empty.csv").write_text("")
    (tmp_path / "a_file").write_text("")
    with pytest.raises(SystemExit) as e:
        pipeline.main([str(folder), "--out", str(tmp_path / "a_file")])
    err = capsys.readouterr().err
    assert e.value.code == 2 and err.startswith("error: --out") and "a file, not a folder" in err
    # a plant that cannot be built: the tables of what ran are written, and the exit says not all did
    assert pipeline.main([str(folder), "--plants", "bogus", "--out", str(tmp_path / "out")]) == 3
    err = capsys.readouterr().err
    assert "passed over: trial" in err and "empty.csv" in err and "2 replays could not run (bogus" in err
    assert (tmp_path / "out" / "trials.csv").exists()
    (folder / "zz_0.45.csv").unlink()  # one zig-zag: no other to design its model from
    with pytest.raises(SystemExit) as e:
        pipeline.main([str(folder), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    last = err.splitlines()[-1]
    assert e.value.code == 2 and last.startswith("error: ") and "1 zig-zag among 1 trials; allowed: two or more" in last


def test_a_long_zigzag_has_every_reversal_found_once_each():
    """A 10/10 zig-zag of 200 reversals over 1e5 samples (at 0.1 s): every order found, once (the
    orders are looked for once per trial, not again for each reversal: that was quadratic)."""
    n = 100_000
    t = np.arange(n) * 0.1
    delta = np.deg2rad(10.0) * np.where(np.sin(2 * np.pi * t / 100.0) >= 0, 1.0, -1.0)
    z = np.zeros(n)
    tr = trials.Trial("synthetic", t, z, z, z, z + 5.0, z, z, delta)
    assert tr.kind == "zigzag" and tr.execute == 0 and tr.side == 1.0
    flips = np.flatnonzero(np.diff(np.sign(delta)) != 0) + 1
    assert tr.reversals == list(flips)  # the step itself: half-way to the new hold
