"""docs/extending.md as a new user would follow it: its shell blocks, run in a fresh directory
outside the repository on a copy of the example."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

pytestmark = pytest.mark.slow  # end-to-end: subprocesses and whole pipelines

ROOT = Path(__file__).resolve().parents[1]


def test_the_walk_through(tmp_path):
    example = tmp_path / "example"
    shutil.copytree(ROOT / "docs" / "extending_example", example)
    work = tmp_path / "work"
    work.mkdir()
    blocks = re.findall(r"```sh\n(.*?)```", (ROOT / "docs" / "extending.md").read_text(), re.S)
    assert len(blocks) == 2
    # "python" in the blocks is the interpreter running the tests (with shipmc installed)
    env = {
        **os.environ,
        "EXAMPLE": str(example),
        "SHIPMC": str(ROOT),
        "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
    }
    # one shell session, as a user types them one after the other
    p = subprocess.run(
        ["bash", "-euc", "\n".join(blocks)], cwd=work, env=env, capture_output=True, text=True, timeout=600
    )
    assert p.returncode == 0, p.stderr[-3000:]
    m = pd.read_csv(work / "runs" / "spiral" / "metrics.csv")
    assert len(m) == 16 and (m.status == "ok").all()
    assert (work / "runs" / "spiral" / "replicate_000.rrd").exists()
    t = pd.read_csv(work / "sweeps" / "mine" / "tables" / "rudder_travel_deg.csv")
    assert set(t.controller) == {"eso_bftsm_robust", "los_pd"} and sorted(t["waves.Hs"].unique()) == [2, 4]
    md = (work / "sweeps" / "mine" / "tables" / "rudder_travel_deg.md").read_text()
    assert "| ESO-BFTSM (robust) " in md and "| LOS-PD " in md  # the plug-in's own label
    names = pd.read_csv(work / "sweeps" / "mine" / "controllers.csv")
    assert list(names.label) == ["ESO-BFTSM (robust)", "LOS-PD"] and names.colour.iloc[1] == "#17becf"
    paired = pd.read_csv(work / "sweeps" / "mine" / "paired.csv")
    assert set(paired.A) | set(paired.B) == {"eso_bftsm_robust", "los_pd"}
    figs = work / "sweeps" / "mine" / "figures"
    assert (figs / "rudder_travel_deg.png").exists() and (figs / "tradeoff.pdf").exists()


EXAMPLE = ROOT / "docs" / "extending_example"


def _cfg(*over):
    sys.path.insert(0, str(EXAMPLE))
    from conftest import make_cfg

    return make_cfg("sim.duration=200", "mc.runs=2", *over)


def _steady_rudder(*over):
    """Mean rudder [rad] over the last 50 s, straight leg, a steady yaw moment of 2e-4 rad/s^2."""
    from tests_support import Recorder, measured, metric_settings

    from shipmc.assembly import build
    from shipmc.simulation.integrator import simulate

    # the hand-tuned ESO-BFTSM (w0 = 1 rad/s) settles within the window; the tuned default's slower
    # loop (docs/compare.md) does not in 300 s
    c = _cfg(
        "waves.sea=null",  # the waves as a yaw forcing, not through the hull
        "waves.yaw_model={_target_:mylab.SteadyMoment,w:2e-4}",
        "sim.duration=300",
        "track=straight",
        "controller=eso_bftsm_robust",
        # no deadbands (a 1 deg hysteresis on the order leaves the rudder anywhere within 1 deg) and
        # no slow GNSS error (the ship follows it for minutes: the rudder's 50 s mean would too)
        "autopilot.yaw_deadband_deg=0",
        "autopilot.rudder_deadband_deg=0",
        "sensors.position_gm_std=0",
        "sensors.velocity_std=0",  # nor the velocity's noise, which the 50 s mean would keep a little of
        "sensors.velocity_gm_std=0",
        *over,
    )
    loop = build.build_loop(c, [0])
    rec = Recorder(["delta"])
    simulate(
        loop,
        build.settings(c),
        *measured(loop, metric_settings(c, diverge_xte=1e9, diverge_r=1.0)),
        trace=rec,
    )
    return rec["delta"][-500:, 0].mean(), loop.ship.b


def test_a_user_yaw_disturbance_model():
    # on a straight leg a constant moment is held by a constant rudder: delta = -w / b
    delta, b = _steady_rudder()
    assert delta == pytest.approx(-2e-4 / b, rel=0.01)


def test_a_plant_model_replaces_the_truth_and_keeps_the_design_model():
    from shipmc.assembly import montecarlo

    base = montecarlo.run_batch(_cfg(), [0, 1])
    same = montecarlo.run_batch(_cfg("ship.model={_target_:mylab.WeakRudder,factor:1.0}"), [0, 1])
    pd.testing.assert_frame_equal(base, same, check_exact=True)
    # the controller designs with b, the truth has 0.7 b: the ESO absorbs the mismatch, and the
    # rudder settles where the weaker rudder balances the moment, delta = -w / (0.7 b)
    delta, b = _steady_rudder("ship.model={_target_:mylab.WeakRudder,factor:0.7}")
    assert delta == pytest.approx(-2e-4 / (0.7 * b), rel=0.01)


def test_a_user_sea_acting_through_the_hull():
    # a steady sway force on the yaw-only plant's sway state: (m - Y_vdot) v' = Y_v v + Y settles
    # at v = Y / |Y_v| (Clarke's damping), whatever the controller does with the heading
    import shipmc
    from shipmc.assembly.build import make_ship
    from shipmc.plants.clarke import sway_damping

    sea = ["waves.sea=null", "waves.sea={_target_:mylab.SteadySway,Y:2e5}"]  # null first: not the hull's node
    c = _cfg(*sea, "sim.duration=400", "track=straight", "sensors=ideal")
    tr = shipmc.trace(c, replicates=[0])
    v_end = tr.v.to_numpy()[-1]
    assert v_end == pytest.approx(2e5 / sway_damping(make_ship(c.ship)), rel=1e-3)
    with pytest.raises(shipmc.ConfigError, match=r"waves.sea .*SteadyMoment: missing bind, wf_yaw_std"):
        shipmc.compose(["waves.sea=null", "waves.sea={_target_:mylab.SteadyMoment}"])


def test_a_users_controller_is_tuned_alike_and_compared_beside_the_baselines(tmp_path):
    """docs/extending.md's tuning and comparison of LOS-PD (quick): tuned on the baselines' settings
    it joins the comparison under its label; tuned on another problem it is refused in one line."""
    env = {**os.environ, "PYTHONPATH": str(EXAMPLE)}
    path = f"hydra.searchpath=[file://{EXAMPLE}/myconf]"

    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600
        )

    quick = ["--quick", "--workers", "1"]
    base, mine, other = tmp_path / "base", tmp_path / "mine", tmp_path / "other"
    for out, extra in ((base, ["pid"]), (mine, ["los_pd", path])):  # overrides after --controllers' names
        p = run("pipelines.tune", *quick, "--out", str(out), "--presets", str(out / "presets"), "--controllers", *extra)
        assert p.returncode == 0, p.stderr[-2000:]
    # a tuning of another problem: what --add reads of it is its settings.json (guidance=los added)
    shutil.copytree(mine, other)
    settings = json.loads((other / "settings.json").read_text())
    (other / "settings.json").write_text(
        json.dumps({**settings, "overrides": [*settings["overrides"], "guidance=los"]})
    )
    fronts = ["--quick", "--fronts", str(base / "fronts.csv"), path]
    p = run("pipelines.compare", *fronts, "--add", str(mine), "--out", str(tmp_path / "cmp"))
    assert p.returncode == 0, p.stderr[-2000:]
    cells = pd.read_csv(tmp_path / "cmp" / "cells.csv")
    assert "los_pd" in set(cells.controller) and "pid" in set(cells.controller)
    assert "| LOS-PD |" in (tmp_path / "cmp" / "table.md").read_text()
    p = run("pipelines.compare", *fronts, "--add", str(other), "--out", str(tmp_path / "cmp2"))
    assert p.returncode == 2 and "tuned otherwise than the baselines (overrides" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and not (tmp_path / "cmp2").exists()
    p = run("pipelines.compare", *fronts, "--add", str(base), "--out", str(tmp_path / "cmp3"))  # PID again
    assert p.returncode == 2 and "pid is a baseline here" in p.stderr
    (tmp_path / "plain.py").write_text("from mylab import LosPd\n\n\nclass Plain(LosPd):\n    SEARCH = {}\n")
    (tmp_path / "conf" / "controller").mkdir(parents=True)
    (tmp_path / "conf" / "controller" / "plain.yaml").write_text("_target_: plain.Plain\n")
    env["PYTHONPATH"] += os.pathsep + str(tmp_path)
    p = run(
        "pipelines.tune",
        *quick,
        "--out",
        str(tmp_path / "x"),
        "--controllers",
        "plain",
        f"hydra.searchpath=[file://{tmp_path}/conf]",
    )
    assert p.returncode == 2 and "controller=plain (plain.Plain) declares no SEARCH" in p.stderr
