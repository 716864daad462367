"""Rerun recordings read back with the SDK: entities, timeline, and values equal to the simulation."""

import numpy as np
import pytest
from conftest import make_cfg

from shipmc import montecarlo
from shipmc.recording import SERIES, read_back
from shipmc.trace import Trace


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    out = tmp_path_factory.mktemp("rec")
    c = make_cfg("sim.duration=30", "mc.runs=3", "record.replicates=[0,2]", "record.chunk=64")
    df = montecarlo.run_batch(c, [0, 1, 2], out=out)
    tr = Trace([2])
    montecarlo.run_batch(c, [0, 1, 2], trace=tr)  # the same replicates again, kept in memory
    return out, df, tr.arrays()


def test_one_recording_per_selected_replicate(recorded):
    out, _, _ = recorded
    assert sorted(p.name for p in out.glob("*.rrd")) == ["replicate_000.rrd", "replicate_002.rrd"]


def test_entities_timeline_and_values(recorded):
    out, df, a = recorded
    data = read_back(out / "replicate_002.rrd")
    for entity in list(SERIES) + [
        "map/ship/position",
        "map/ship/hull",
        "map/ship/desired_heading",
        "map/ship/cross_track",
    ]:
        assert "/" + entity in data, entity
    t, xte = data["/plots/cross_track/xte_m"]["Scalars:scalars"]
    # the timeline is the simulated time in seconds, one row per sample instant
    np.testing.assert_allclose(t, a["t"], atol=1e-9)
    np.testing.assert_array_equal(np.ravel(xte), a["dy"][:, 0])
    _, rud = data["/plots/rudder/delta_deg"]["Scalars:scalars"]
    np.testing.assert_allclose(np.ravel(rud), np.rad2deg(a["delta"][:, 0]), rtol=1e-12)
    _, pos = data["/map/ship/position"]["Points2D:positions"]
    pos = np.array(pos).reshape(-1, 2)
    np.testing.assert_allclose(pos[:, 0], a["y"][:, 0], rtol=1e-6)  # east to the right
    np.testing.assert_allclose(pos[:, 1], -a["x"][:, 0], rtol=1e-6)  # north up
    # the recording's own metrics are the job's
    text = data["/meta/metrics"]["TextDocument:text"][1][0][0]
    assert f"| rudder_max_deg | {df.rudder_max_deg.iloc[2]} |" in text
    assert "controller:" in data["/meta/config"]["TextDocument:text"][1][0][0]
    assert data["/map/track"]["LineStrips2D:strips"][0] is None  # static


def test_no_recording_without_a_job_folder_or_with_sink_none(tmp_path):
    c = make_cfg("sim.duration=5", "mc.runs=2", "record=none")
    montecarlo.run_batch(c, [0, 1], out=tmp_path)
    assert not list(tmp_path.glob("*.rrd"))
