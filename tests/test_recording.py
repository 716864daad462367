"""Rerun recordings read back with the SDK: entities, timeline, and values equal to the simulation."""

import numpy as np
import pytest
from conftest import make_cfg

from shipmc.assembly import montecarlo
from shipmc.reporting.drawing import PATH_POINTS
from shipmc.reporting.outputs import JobOutputs
from shipmc.reporting.recording import SERIES, read_back
from shipmc.simulation.tracing import Trace

pytestmark = pytest.mark.xdist_group("recording")  # one worker: the module fixture runs once


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    out = tmp_path_factory.mktemp("rec")
    c = make_cfg("sim.duration=30", "mc.runs=3", "record.replicates=[0,2]", "record.chunk=64")
    df = montecarlo.run_batch(c, [0, 1, 2], outputs=JobOutputs(out))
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
    # the path so far, redrawn as the ship goes: its last strip starts at the start and ends at the
    # marker (the latest position), thinned to a bounded number of points
    tp, strips = data["/map/ship/path"]["LineStrips2D:strips"]
    last = np.array(strips[-1][0], float)
    assert tp[-1] == pytest.approx(a["t"][-1]) and len(last) <= PATH_POINTS + 1
    np.testing.assert_allclose(last[[0, -1]], pos[[0, -1]], rtol=1e-6)
    # the recording's own metrics are the job's
    text = data["/meta/metrics"]["TextDocument:text"][1][0][0]
    assert f"| max rudder [deg] | {df.rudder_max_deg.iloc[2]:.4g} |" in text  # the tables' names, rounded for people
    assert "controller:" in data["/meta/config"]["TextDocument:text"][1][0][0]
    assert data["/map/track"]["LineStrips2D:strips"][0] is None  # static


def test_the_heading_the_autopilot_sees_is_recorded_beside_the_true_one(recorded):
    """On the default (physical) sea: the compass reading, the wave-filtered heading the autopilot
    uses and the wave-frequency yaw, as traced; the filter does its job: it is nearer the true
    low-frequency heading (total minus wave-frequency) than the compass is."""
    out, _, a = recorded
    data = read_back(out / "replicate_002.rrd")
    got = {k: np.deg2rad(np.ravel(data[f"/plots/{k}"]["Scalars:scalars"][1])) for k in (
        "heading/psi_deg", "heading/psi_meas_deg", "heading/psi_hat_deg", "wave_yaw/psi_w_deg")}  # fmt: skip
    for k, sig in (
        ("heading/psi_meas_deg", "psi_meas"),
        ("heading/psi_hat_deg", "psi_hat"),
        ("wave_yaw/psi_w_deg", "psi_w"),
    ):
        np.testing.assert_allclose(got[k], a[sig][:, 0], rtol=1e-9, atol=1e-12)
    lf = got["heading/psi_deg"] - got["wave_yaw/psi_w_deg"]

    def rms(e):
        return np.sqrt(np.mean(np.angle(np.exp(1j * e)) ** 2))

    assert np.ptp(got["wave_yaw/psi_w_deg"]) > 0
    assert rms(got["heading/psi_hat_deg"] - lf) < 0.7 * rms(got["heading/psi_meas_deg"] - lf)


def test_a_command_beyond_the_gear_is_plotted_clipped_and_its_raw_value_told(tmp_path):
    """The paper's gains from a 50 m, 20 deg offset command far beyond 35 deg: the plot stays
    within the gear's limit, and an event gives the raw peak of each excursion."""
    c = make_cfg("scenario=paper", "sim.init.dy=50", "sim.init.dpsi_deg=20", "sim.duration=30", "mc.runs=1")
    df = montecarlo.run_batch(c, [0], outputs=JobOutputs(tmp_path))
    assert df.rudder_cmd_max_deg.iloc[0] > 1000  # the case this test is about
    data = read_back(tmp_path / "replicate_000.rrd")
    _, cmd = data["/plots/rudder/delta_E_deg"]["Scalars:scalars"]
    assert np.max(np.abs(np.ravel(cmd))) == pytest.approx(c.ship.delta_max_deg)
    events = [str(e[0]) for e in data["/events"]["TextLog:text"][1]]
    told = [e for e in events if e.startswith("rudder command beyond the gear's 35 deg")]
    assert told and len(told) <= 20
    peaks = [abs(float(e.split(": ")[1].split(" deg")[0])) for e in told]
    assert max(peaks) == pytest.approx(df.rudder_cmd_max_deg.iloc[0], rel=1e-3)


def test_no_recording_without_a_job_folder_or_with_sink_none(tmp_path):
    c = make_cfg("sim.duration=5", "mc.runs=2", "record=none")
    montecarlo.run_batch(c, [0, 1], outputs=JobOutputs(tmp_path))
    assert not list(tmp_path.glob("*.rrd"))


def _store(path):
    from rerun.chunk import RrdReader

    (entry,) = RrdReader(str(path)).recordings()
    return entry


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_recording_ids_are_unique_per_job_and_replicate(tmp_path):
    c = make_cfg("sim.duration=5", "mc.runs=2", "record.replicates=[0,1]")
    for job in ("a", "b"):
        (tmp_path / job).mkdir()
        montecarlo.run_batch(c, [0, 1], outputs=JobOutputs(tmp_path / job))
    ids = {(job, r): _store(tmp_path / job / f"replicate_00{r}.rrd").recording_id for job in "ab" for r in (0, 1)}
    assert len(set(ids.values())) == 4
    assert all(i.endswith(f"replicate_00{r}") for (_, r), i in ids.items())
    assert _store(tmp_path / "a" / "replicate_000.rrd").application_id == "shipmc"


@pytest.mark.slow  # fast tier under a minute; runs in the full suite
def test_a_diverged_replicate_stops_being_recorded_and_says_why(tmp_path):
    c = make_cfg("scenario=paper", "sim.init.dpsi_deg=30", "sim.duration=400", "mc.runs=1")
    df = montecarlo.run_batch(c, [0], outputs=JobOutputs(tmp_path))
    assert df.status[0] == "diverged"
    t_div = df.t_diverged_s[0]
    data = read_back(tmp_path / "replicate_000.rrd")
    t, _ = data["/plots/cross_track/xte_m"]["Scalars:scalars"]
    assert t.max() == pytest.approx(t_div) and t.max() < 400
    te, text = data["/events"]["TextLog:text"]
    _, level = data["/events"]["TextLog:level"]
    # the one error; the warnings before it tell the command's excursions beyond the gear
    (t_err, msg), *more = [(t, x[0]) for t, x, lv in zip(te, text, level, strict=True) if lv[0] == "ERROR"]
    assert not more and t_err == pytest.approx(t_div) and df.diverged_reason[0] in msg and "diverged" in msg


def test_a_metric_cell_says_never_reached_and_no_such_quantity_apart():
    from shipmc.reporting.drawing import metric_cell

    ok = {"status": "ok", "s_conv_time_s": float("nan"), "xte_rms_m": 4.51234}
    assert metric_cell(ok, "s_conv_time_s") == "never reached" and metric_cell(ok, "xte_rms_m") == "4.512"
    assert metric_cell(ok, "eso_err_rms") == "—"  # no column: not this controller's
    assert metric_cell({**ok, "status": "diverged"}, "s_conv_time_s") == "—"


def test_series_have_short_readable_names_and_a_key_in_words_not_a_legend(recorded):
    """A series name of one or two words (the view's title has the quantity and unit); the plots
    show no legend, which at 1600 x 900 hides lines in its corner: the recording's ``meta/key``
    says each line of the plots with several (all but recording.ONE_LINE) by its colour."""
    from shipmc.reporting.recording import COLOUR_NAMES, ONE_LINE, blueprint

    out, _, _ = recorded
    data = read_back(out / "replicate_000.rrd")
    assert data["/plots/heading/psi_hat_deg"]["SeriesLines:names"][1][0] == ["filtered"]
    assert all(len(name) <= 16 and "[" not in name for _, _, name, _ in SERIES.values())
    assert {e.split("/")[1] for e in SERIES} >= ONE_LINE
    key = str(data["/meta/key"]["TextDocument:text"][1][0])
    for entity, (_, _, name, colour) in SERIES.items():
        assert (f"{COLOUR_NAMES[colour]} {name}" in key) == (entity.split("/")[1] not in ONE_LINE), entity
    assert "orange filtered" in key and "blue true h" in key
    assert blueprint() is not None  # the views' settings are valid blueprint components


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_spawn_without_a_display_and_connect_without_a_viewer_are_refused(monkeypatch):
    import socket

    import shipmc
    from shipmc.base.errors import ConfigError

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(ConfigError, match="record.sink=spawn: no display"):
        shipmc.compose(["record=spawn"])
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # a port nobody listens on
    with pytest.raises(ConfigError, match="record.url=.*no Rerun viewer listening"):
        shipmc.compose(["record=connect", f"record.url=rerun+http://127.0.0.1:{port}/proxy"])


def test_the_follow_view_is_ship_centred_and_the_path_is_not_drawn_ahead(recorded):
    out, _, a = recorded
    data = read_back(out / "replicate_002.rrd")
    t, hulls = data["/follow/hull"]["LineStrips2D:strips"]
    np.testing.assert_allclose(t, a["t"], atol=1e-9)  # one hull per sample instant, time-indexed
    hull = np.array(hulls[-1][0], float)
    L = 126.0
    assert np.abs(hull).max() < L  # relative to the ship: the bow half a length from the origin
    # the cross-track segment runs from the ship to its nearest track point, |dy| long
    seg = np.array(data["/follow/cross_track"]["LineStrips2D:strips"][1][-1][0], float)
    assert np.allclose(seg[0], 0) and np.hypot(*seg[1]) == pytest.approx(abs(a["dy"][-1, 0]), rel=1e-6, abs=1e-9)
    # no static whole-path entity: the map shows the positions up to the time cursor instead
    assert "/map/path" not in data


@pytest.mark.slow  # fast tier under a minute; runs in the full suite
def test_a_comparison_recording_puts_each_controller_on_one_map_and_one_set_of_plots(tmp_path):
    import shipmc
    from shipmc.base.labels import COLOURS
    from shipmc.reporting.comparison import compare

    over = ["sim.duration=30", "mc.runs=2"]
    # the paper's gains with a 30 deg heading error diverge on the paper's sea: an error event
    cfgs = {
        "eso_bftsm": make_cfg("scenario=paper", "sim.init.dpsi_deg=30", "sim.duration=400", "mc.runs=2"),
        "pid": make_cfg("scenario=paper", "sim.init.dpsi_deg=30", "controller=pid", *over),
    }
    path = compare(cfgs, tmp_path / "compare.rrd", replicate=1)
    data = read_back(path)
    # each run's entities numbered in the given order, which the viewer's legends keep
    assert {e.split("/")[2] for e in data if e.startswith("/map/") and e.count("/") == 3} == {"00_eso_bftsm", "01_pid"}
    cfgs = {f"{i:02d}_{c}": v for i, (c, v) in enumerate(cfgs.items())}
    for c in cfgs:
        for g in ("cross_track", "heading_error", "rudder", "rudder_rate"):
            assert f"/plots/{g}/{c}" in data, (g, c)
        assert f"/map/{c}/position" in data and f"/follow/{c}/hull" in data
    assert "/plots/eso/01_pid" not in data and "/plots/eso/00_eso_bftsm" in data  # PID estimates nothing
    # the values are replicate 1's, computed independently through the public trace API
    tr = shipmc.trace(["controller=pid", "scenario=paper", "sim.init.dpsi_deg=30", *over], replicates=[1])
    _, dy = data["/plots/cross_track/01_pid"]["Scalars:scalars"]
    np.testing.assert_array_equal(np.ravel(dy), tr.dy.to_numpy())
    # each controller its own colour, from the one colour table, and its label in the legend
    col = data["/plots/rudder/01_pid"]["SeriesLines:colors"][1][0][0]
    assert f"#{col:08x}"[:7] == COLOURS["pid"]
    assert data["/plots/rudder/01_pid"]["SeriesLines:names"][1][0] == ["PID"]  # the unit in the view's title
    # every path visible where they overlap: the first widest and lowest, the next narrower on top
    widths = [data[f"/map/{c}/path"]["LineStrips2D:radii"][1][0][0] for c in cfgs]
    orders = [data[f"/map/{c}/path"]["LineStrips2D:draw_order"][1][0][0] for c in cfgs]
    assert widths[0] < widths[1] < 0 and orders[0] < orders[1]  # negative radii: ui points
    # the metrics table says whose they are, under the catalogue's names
    (doc,) = data["/meta/metrics"]["TextDocument:text"][1][0]
    assert doc.startswith("Metrics of replicate 1 ") and "| cross-track RMS [m] |" in doc
    # the diverged run stops where it diverged, with an event naming it
    te, text = data["/events"]["TextLog:text"]
    assert "ESO-BFTSM diverged" in text[0][0]
    t_bftsm, _ = data["/plots/cross_track/00_eso_bftsm"]["Scalars:scalars"]
    assert t_bftsm.max() == pytest.approx(te[0]) and t_bftsm.max() < 400
    # the follow view is centred on a ship that did not diverge (PID, though ESO-BFTSM is listed
    # first): its hull within a length of the origin from the start to the end
    _, hulls = data["/follow/01_pid/hull"]["LineStrips2D:strips"]
    assert max(np.abs(np.array(h[0], float)).max() for h in (hulls[0], hulls[-1])) < 126.0
    (entry,) = __import__("rerun.chunk", fromlist=["RrdReader"]).RrdReader(str(path)).recordings()
    assert entry.recording_id.endswith("-compare")


def test_the_comparisons_legend_sits_above_the_lines_of_its_plot():
    """comparison.legend_room: the legend's plot shows its data's range below the share of the plot
    the legend's rows take at 1600 x 900, so that the legend, drawn over the upper left corner,
    covers no line."""
    from shipmc.reporting.comparison import LEGEND_ROW_PX, PLOT_PX, legend_room

    for lo, hi, n in ((-3.0, 3.0, 5), (0.0, 1e-4, 2), (-30.0, 2.0, 8)):
        bottom, top = legend_room(lo, hi, n).range.as_arrow_array().to_pylist()[0]
        rows = min(0.8 * PLOT_PX, LEGEND_ROW_PX * n + 12.0)
        assert bottom < lo and (top - hi) / (top - bottom) >= rows / PLOT_PX - 1e-9, (lo, hi, n)
        assert (hi - lo) / (top - bottom) > 0.15  # the lines keep a fifth of the plot or more
