"""MMG coefficients fitted to manoeuvre indices (shipmc.manoeuvring.indexfit): the batched
manoeuvres against one-at-a-time runs, the residuals' units, a fit that recovers coefficients
it generated, and the leave-one-manoeuvre-out grouping of the SIMMAN trials."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from shipmc.assembly import build
from shipmc.manoeuvring import indexfit, manoeuvres, trials
from shipmc.plants.mmg import MMG
from shipmc.plants.vessel import Truth
from shipmc.running import api

SIMMAN = trials.data_dir() / "kvlcc2_freerunning.csv"


@pytest.fixture(scope="module")
def kvlcc2():
    truth = build.make_truth(api.compose(["ship=kvlcc2"]).ship)
    return truth.ship, truth.plant.p


@pytest.fixture
def coarse(monkeypatch):
    """The fit's steps at 1 s: the tests' time (what they check holds at any step)."""
    monkeypatch.setattr(indexfit, "DT_ZIGZAG", 1.0)
    monkeypatch.setattr(indexfit, "DT_TURNING", 1.0)


def _truth(ship, params):
    ones = np.ones(1)
    return Truth(ship, MMG(params).bind(ship.perturbed(ones, ones, ones)))


def test_batched_manoeuvres_equal_one_coefficient_set_at_a_time(kvlcc2):
    ship, p = kvlcc2
    scales = [0.8, 1.0, 1.3]
    theta = replace(p, N_r=p.N_r * np.array(scales))
    ones = np.ones(3)
    batch = Truth(ship, MMG(theta).bind(ship.perturbed(ones, ones, ones)))
    o = manoeuvres.zigzag_overshoots(batch, np.deg2rad(10), np.deg2rad(10), dt=1.0, reversals=2, side=-1, N=3)
    tcs = manoeuvres.turning_circles(batch, np.deg2rad(35), dt=1.0, duration=600, side=1, N=3)
    for j, k in enumerate(scales):
        one = _truth(ship, replace(p, N_r=p.N_r * k))
        zz = manoeuvres.zigzag(one, np.deg2rad(10), np.deg2rad(10), dt=1.0, reversals=2, side=-1)
        np.testing.assert_allclose(o[j], zz["overshoots_deg"], rtol=1e-12)
        tc = manoeuvres.turning_circle(one, np.deg2rad(35), dt=1.0, duration=600, side=1)
        assert tcs[j]["tactical_diameter_m"] == pytest.approx(tc["tactical_diameter_m"], rel=1e-12)
    assert o[0, 0] > o[1, 0] > o[2, 0], "less yaw damping (|N_r| smaller) must overshoot more"


def test_residuals_are_in_tolerances_and_a_missing_index_is_a_penalty(kvlcc2, coarse):
    ship, p = kvlcc2
    names = ["N_r"]
    theta = np.array([[p.N_r]])
    sim = indexfit.indices(
        indexfit.Manoeuvre("zz", "zigzag", ship, p, np.deg2rad(10), 1.0, psi_switch=np.deg2rad(10)), names, theta
    )[0]
    measured = {"overshoot1_deg": sim["overshoot1_deg"] + 2.0, "overshoot2_deg": sim["overshoot2_deg"] - 1.0}
    zz = indexfit.Manoeuvre("zz", "zigzag", ship, p, np.deg2rad(10), 1.0, measured, np.deg2rad(10))
    np.testing.assert_allclose(indexfit.residuals([zz], names, theta)[:, 0], [-1.0, 0.5], atol=1e-12)
    tc_sim = indexfit.indices(indexfit.Manoeuvre("tc", "turning", ship, p, np.deg2rad(35), 1.0), names, theta)[0]
    tc = indexfit.Manoeuvre("tc", "turning", ship, p, np.deg2rad(35), 1.0, {"advance_L": tc_sim["advance_L"] * 1.07})
    assert indexfit.residuals([tc], names, theta)[0, 0] == pytest.approx((1 / 1.07 - 1) / 0.07, rel=1e-12)
    # a 1 deg rudder does not turn KVLCC2 through 150 deg in the zig-zag's time: no overshoot, a penalty
    slow = indexfit.Manoeuvre("zz", "zigzag", ship, p, np.deg2rad(1), 1.0, {"overshoot1_deg": 5.0}, np.deg2rad(150))
    assert indexfit.residuals([slow], names, theta)[0, 0] == indexfit.PENALTY


@pytest.mark.slow
def test_a_fit_recovers_the_coefficients_that_made_its_indices(kvlcc2, monkeypatch):
    """Indices simulated with N_v and N_r moved by +20 % and -25 %: the fit from the published
    values finds them again (the indices identify the two)."""
    monkeypatch.setattr(indexfit, "DT_ZIGZAG", 0.5)  # the fit's own steps, coarser: the test's time
    ship, p = kvlcc2
    names = ["N_v", "N_r"]
    true = np.array([[p.N_v * 1.2], [p.N_r * 0.75]])
    ms = []
    for kind, a, b, side in [("zigzag", 10, 10, 1), ("zigzag", 20, 20, -1), ("turning", 35, 0, 1)]:
        m = indexfit.Manoeuvre(kind, kind, ship, p, np.deg2rad(a), side, psi_switch=np.deg2rad(b))
        sim = indexfit.indices(m, names, true)[0]
        ms.append(replace(m, measured=sim))
    f = indexfit.fit(ms, p, names)
    # the indices are piecewise constant at the step's scale (indexfit.STEP): near, not exact
    assert f["cost"] < 1e-3 * f["cost_start"]
    np.testing.assert_allclose([f["values"][n] for n in names], true[:, 0], rtol=0.03)


@pytest.mark.slow
@pytest.mark.skipif(not SIMMAN.is_file(), reason=f"the SIMMAN 2008 KVLCC2 indices are not at {SIMMAN}")
def test_leave_one_out_holds_out_a_manoeuvre_at_both_facilities():
    from pipelines import simman

    groups = {}
    for g, m in simman.manoeuvres(pd.read_csv(SIMMAN)):
        groups.setdefault(g, []).append(m.name)
    assert groups["10/10 port"] == ["MARIN zz_10", "HSVA Z_10_10_P"]
    assert groups["10/10 starboard"] == ["MARIN zz_-10", "HSVA Z_10_10_S"]
    assert groups["tc port"] == ["MARIN tc_35"] and len(groups) == 8


def test_the_kvlcc2_simman_config_holds_the_fit_to_every_manoeuvre():
    """conf/ship/kvlcc2_simman.yaml's mmg_fit is results/manoeuvres/simman_fit_coefficients.csv's
    fit to all the manoeuvres (to the four digits the config keeps), the yaw coefficients the fit
    frees and nothing else; the rest of the ship is kvlcc2's."""
    from pathlib import Path

    cfg, base = api.compose(["ship=kvlcc2_simman"]).ship, api.compose(["ship=kvlcc2"]).ship
    csv = Path(__file__).parents[1] / "results/manoeuvres/simman_fit_coefficients.csv"
    row = pd.read_csv(csv).query("held_out == 'none (all)'").iloc[0]
    assert set(cfg.mmg_fit) == set(indexfit.YAW)
    assert dict(cfg.mmg_fit) == pytest.approx({k: row[k] for k in indexfit.YAW}, rel=1e-3)
    assert cfg.mmg == base.mmg and (cfg.L, cfg.U, cfg.rate_max_deg_s) == (base.L, base.U, base.rate_max_deg_s)


_ESSO = trials.data_dir() / "esso_osaka"
_needs_esso = pytest.mark.skipif(not _ESSO.is_dir(), reason=f"the measured Esso Osaka trials are not at {_ESSO}")


@pytest.mark.parametrize(
    "experiment, ship, model, rate, route",
    [
        ("kvlcc2_simman", "kvlcc2_simman", "mmg", 2.32, "route_kvlcc2"),
        pytest.param("esso_osaka", "esso_osaka_full", "mmg", 2.32, "route_esso", marks=_needs_esso),
    ],
)
def test_another_ships_problem_is_the_default_one_in_ship_lengths_and_times(experiment, ship, model, rate, route):
    """experiment=kvlcc2_simman and esso_osaka scale the default problem to their ship: the
    sinusoid, the route and the tanh guidance gains, the run and its run-in, made dimensionless with
    each ship's own L and L / U, equal the default's on YULONG (to the four digits the configs keep)."""
    y, k = api.compose([]), api.compose([f"experiment={experiment}"])
    yr, kr = api.compose(["track=route"]), api.compose([f"experiment={experiment}", f"track={route}"])
    assert (k.ship.name, k.ship.model, k.ship.rate_max_deg_s) == (ship, model, rate)

    def groups(c, route):
        L, t = c.ship.L, c.ship.L / c.ship.U  # [m], [s]
        return {
            "amplitude / L": c.track.amplitude / L,
            "wavelength / L": c.track.wavelength / L,
            "l0 L": c.guidance.l0 * L,
            "l1 t / L": c.guidance.l1 * t / L,
            "l2 t": c.guidance.l2 * t,
            "duration / t": c.sim.duration / t,
            "run-in / t": (c.metrics.run_in if c.metrics.run_in is not None else min(150.0, c.sim.duration / 4)) / t,
            "turn radius / L": route.track.turn_radius / L,
            "window / L": route.track.window / L,
            **{f"waypoint {i} / L": (x / L, yy / L) for i, (x, yy) in enumerate(route.track.waypoints)},
        }

    gy, gk = groups(y, yr), groups(k, kr)
    assert gk.keys() == gy.keys()
    for name in gy:
        assert gk[name] == pytest.approx(gy[name], rel=2e-4, abs=1e-6), name
