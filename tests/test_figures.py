"""A sweep's figures (pipelines/figures.py): every swept value coloured and named in the legend as the
tables name it."""

import numpy as np
import pandas as pd
import pytest

from pipelines import figures


@pytest.fixture
def drawn(monkeypatch):
    """The figures figures.tradeoff would save, kept instead of written."""
    kept = []
    monkeypatch.setattr(figures, "save", lambda fig, path: kept.append(fig) or [path])
    return kept


def replicates(key, values, n=4):
    rng = np.random.default_rng(0)
    v = np.repeat(np.asarray(values), n)  # as read from replicates.csv: numpy scalars
    return pd.DataFrame(
        {key: v, "xte_rms_m": rng.uniform(1, 8, v.size), "rudder_travel_deg": rng.uniform(100, 400, v.size)}
    )


def legend(fig):
    ax = fig.axes[0]
    return [t.get_text() for t in ax.get_legend().get_texts()], [tuple(c.get_facecolor()[0]) for c in ax.collections]


def test_the_tradeoff_colours_and_names_every_wave_height(drawn, tmp_path):
    figures.tradeoff(replicates("waves.Hs", [1, 3, 6]), ["waves.Hs"], "waves.Hs", {}, tmp_path)
    names, colours = legend(drawn[0])
    assert names == ["Hs = 1 m", "Hs = 3 m", "Hs = 6 m"]  # the unit after the value, as the tables
    assert len(set(colours)) == 3


def test_the_tradeoff_of_a_controller_sweep_names_the_controllers(drawn, tmp_path):
    reps = replicates("controller", ["pid", "eso_bftsm"]).assign(**{"waves.Hs": 3})
    figures.tradeoff(reps, ["controller", "waves.Hs"], "waves.Hs", {}, tmp_path)
    names, _ = legend(drawn[0])
    assert names == ["ESO-BFTSM", "PID"]  # the one order, the one label


def test_a_metric_every_cell_of_which_stands_on_few_replicates_gets_no_figure(tmp_path, capsys):
    cells = pd.DataFrame(
        {
            "waves.Hs": [1.0, 5.0, 6.0],
            "metric": "s_conv_time_s",
            "mean": [np.nan, 740.2, 737.9],
            "ci_lo": np.nan,
            "ci_hi": np.nan,
            "n": [0, 1, 2],
            "n_diverged": 0,
            "n_undefined": [64, 63, 62],
        }
    )
    d = tmp_path / "sweep"
    d.mkdir()
    cells.to_csv(d / "summary.csv", index=False)
    pd.DataFrame({"waves.Hs": [1.0], "status": "ok", "xte_rms_m": 2.0, "rudder_travel_deg": 300.0}).to_csv(
        d / "replicates.csv", index=False
    )
    figures.figures(d)
    assert "s_conv_time_s: most replicates failed or never reached it" in capsys.readouterr().out
    assert not (d / "figures" / "s_conv_time_s.png").exists()


def test_failure_notes_at_one_height_are_moved_apart():
    """Two cells' notes that would overlap (Hs 5 and 6 m, both mostly unsettled, both reading
    leftwards from points at nearly one height) end up one under the other, neither moved when
    they do not touch."""
    from pipelines.common import figure

    fig, ax = figure(3.5, 2.8)
    ax.plot([1, 5, 6], [0, 718, 728])
    g = pd.DataFrame({"mean": [0.0, 718.0, 728.0], "n": [16, 9, 7], "n_diverged": 0, "n_undefined": [0, 7, 9]})
    figures._failures(ax, np.array([1.0, 5.0, 6.0]), g, "C0")
    fig.tight_layout()
    before = [t.xyann for t in ax.texts]
    figures._apart(ax)
    r = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(r) for t in ax.texts]
    assert len(boxes) == 2 and not boxes[0].overlaps(boxes[1])
    assert ax.texts[0].xyann == before[0] and ax.texts[1].xyann[1] < before[1][1]  # the second moved down


def test_a_log_axis_is_labelled_in_plain_numbers():
    """A metric spanning more than a decade gets a log axis labelled 2, 5, 10, not 2 x 10^0."""
    from pipelines.common import figure

    s = pd.DataFrame(
        {
            "waves.Hs": [1.0, 3.0, 6.0],
            "metric": "xte_rms_m",
            "mean": [1.8, 4.6, 14.0],
            "ci_lo": [1.5, 4.3, 12.2],
            "ci_hi": [2.2, 5.0, 15.8],
            "n": 16,
            "n_diverged": 0,
            "n_undefined": 0,
        }
    )
    fig, ax = figure(3.5, 2.8)
    figures._plot(ax, s, "waves.Hs", None, None)
    fig.canvas.draw()
    assert ax.get_yscale() == "log"
    shown = [t.get_text() for t in ax.get_yticklabels() if t.get_text()]
    assert {"2", "5", "10"} <= set(shown) and not any("times" in x or "^" in x for x in shown), shown


def test_a_failure_panel_without_failures_says_its_bars_are_upper_bounds():
    from pipelines.common import figure, no_failures_said

    fig, ax = figure(3.5, 2.8)
    no_failures_said(ax, pd.DataFrame({"n": [64, 64], "n_diverged": [0, 0]}))
    assert ax.get_title().startswith("0/64 failed in every cell") and "upper bounds" in ax.get_title()
    fig, ax = figure(3.5, 2.8)
    no_failures_said(ax, pd.DataFrame({"n": [64, 64], "n_diverged": [0, 3]}))
    assert ax.get_title() == ""  # a failure somewhere: the bars are intervals around it
