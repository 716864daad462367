"""Paper tables (shipmc/reporting/tables.py, typeset.py): they fit an IEEE two-column page, by count and, where LaTeX is
installed, typeset (no overfull line); the comparison is one metrics x controllers table."""

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from shipmc.base import labels
from shipmc.reporting import tables, typeset

HAS_TEX = shutil.which("pdflatex") is not None
NO_TEX = "pdflatex not installed (apt-get install texlive-latex-base texlive-latex-recommended): width counted only"
#: IEEEtran's page: 10 pt, two columns of 252 pt with 12.24 pt between (7.16 in of text)
PAGE = r"""\documentclass[10pt,twocolumn]{article}
\usepackage{booktabs}
\setlength{\textwidth}{516pt}\setlength{\columnsep}{12.24pt}\setlength{\oddsidemargin}{-0.4in}
\begin{document}
%s
Text.
\end{document}
"""


def summary(controllers, metrics=tuple(tables.TABLE_METRICS), rows=None, seed=0):
    """A synthetic summary.csv: one row per cell and metric; every third cell with failures."""
    rng = np.random.default_rng(seed)
    rows = rows or {}
    keys = list(rows)
    cells = pd.MultiIndex.from_product([controllers, *rows.values()], names=["controller", *keys]).to_frame(index=False)
    out = []
    for i, c in enumerate(cells.to_dict("records")):
        for m in metrics:
            mean = 10 ** rng.uniform(-1, 3)
            w = mean * rng.uniform(0.01, 0.3)
            out.append(
                {
                    **c,
                    "metric": m,
                    "n": 60,
                    "n_diverged": 4 * (i % 3 == 0),
                    "n_undefined": 3 * (i % 5 == 0),
                    "mean": mean,
                    "ci_lo": mean - w,
                    "ci_hi": mean + 1.3 * w,
                    "p50": mean,
                }
            )
    return pd.DataFrame(out), ["controller", *keys]


CASES = {
    "two controllers": summary(["eso_bftsm", "pid"]),
    "the comparison preset": summary(["eso_bftsm", "eso_bntsm", "backstepping", "backstepping_noeso", "pid"]),
    "ten controllers": summary([*labels.CONTROLLERS, "mine_a", "mine_b", "mine_c", "my_very_long_controller_name"]),
    "waves x directions x six": summary(
        list(labels.CONTROLLERS), rows={"waves.Hs": [1, 3, 6], "waves.chi_deg": [45, 135]}
    ),
}


def paired_of(s, swept, seed=1):
    """A synthetic paired.csv for ``s``: every pair of controllers in every cell and metric, the
    mean difference of the means', a p-value in [0, 0.1] (some marked, some not)."""
    rng = np.random.default_rng(seed)
    keys = [k for k in swept if k != "controller"]
    rows = []
    for key, g in s.groupby([*keys, "metric"] if keys else ["metric"]):
        key = key if isinstance(key, tuple) else (key,)
        m = dict(zip(g.controller, g["mean"]))
        names = list(m)
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                rows.append({**dict(zip([*keys, "metric"], key)), "A": a, "B": b, "mean_diff": m[a] - m[b]})
    out = pd.DataFrame(rows)
    return out.assign(p_fdr_bh=rng.uniform(0, 0.1, len(out)))


def latex_of(case):
    s, swept = CASES[case]
    out = tables.paper_tables(s, swept, paired=paired_of(s, swept))
    return {
        name: typeset.to_latex(t, f"{name} of {case}, with 95 % CI_lo & hi", f"tab:{name}")
        for name, (_, t) in out.items()
    }


@pytest.mark.parametrize("case", CASES)
def test_every_tabular_fits_its_environment_by_count(case):
    s, swept = CASES[case]
    for _, t in tables.paper_tables(s, swept).values():
        env, compact, groups = typeset.layout(t)
        limit = typeset.COLUMN_PT if env == "table" else typeset.PAGE_PT
        for cols in groups:
            sub = t[cols]
            assert sum(typeset.column_widths(sub, compact)) <= limit
        assert sum(groups, []) == list(t.columns)  # every column once, in order


def test_a_comparison_is_one_metrics_by_controllers_table_in_the_one_order_with_dashes():
    keys = ["pid", "backstepping", "eso_bftsm"]
    s, swept = summary(keys)
    s = s[~((s.controller != "eso_bftsm") & (s.metric == "s_conv_time_s"))]  # no sliding variable
    out = tables.paper_tables(s, swept)
    assert list(out) == ["comparison"]
    _, t = out["comparison"]
    assert list(t.columns) == [labels.LABELS[k] for k in ("eso_bftsm", "backstepping", "pid")]
    assert list(t.index) == list(tables.TABLE_METRICS.values())
    row = t.loc[tables.TABLE_METRICS["s_conv_time_s"]]
    assert row["PID"] == row["ESO-backstepping"] == tables.DASH and row["ESO-BFTSM"] != tables.DASH


def test_each_controller_has_its_paper_style_table_of_the_headline_metrics():
    """The paper's Table 1 layout: per controller, rows the swept values, columns the metrics, the
    cells those of the per-metric tables."""
    s, swept = summary(["eso_bftsm", "pid"], rows={"waves.Hs": [1, 3, 6]})
    out = tables.paper_tables(s, swept)
    _, t = out["paper_pid"]
    assert list(t.index) == [1, 3, 6] and t.index.name == "Hs [m]"
    assert list(t.columns) == list(tables.TABLE_METRICS.values())
    _, by_metric = out["rudder_travel_deg"]
    assert t[tables.TABLE_METRICS["rudder_travel_deg"]].tolist() == by_metric["PID"].tolist()
    assert "paper_eso_bftsm" in out and "paper" not in out
    one, swept_one = summary(["eso_bftsm"], rows={"waves.Hs": [1, 3]})
    assert "paper" in tables.paper_tables(one, [k for k in swept_one if k != "controller"])
    assert not any(k.startswith("paper") for k in tables.paper_tables(*summary(["eso_bftsm", "pid"])))


def test_labels_name_their_own_keys_only():
    """One name per controller: labels distinct, and none is another controller's key (as the
    label "backstepping" once named backstepping_noeso)."""
    lab = [v.lower() for v in labels.LABELS.values()]
    assert len(set(lab)) == len(lab)
    for key, name in labels.LABELS.items():
        assert all(name.lower() != other for other in labels.CONTROLLERS if other != key)


def test_every_built_in_ship_and_plant_has_one_display_name_in_captions_and_summaries():
    from omegaconf import OmegaConf

    import shipmc
    from shipmc.assembly.build import PLANTS
    from shipmc.assembly.config import conf_dir

    ships = [OmegaConf.load(f) for f in sorted((Path(conf_dir()) / "ship").glob("*.yaml"))]
    names = [c.name for c in ships if "name" in c]  # yulong_paper is yulong with other data
    assert sorted(labels.SHIPS) == sorted(set(names))  # a new ship gets its name here
    assert set(PLANTS) <= set(labels.PLANTS)
    cfg = OmegaConf.to_container(shipmc.compose(["ship=kvlcc2_simman"]), resolve=True)  # a job's config
    words = tables.setting_in_words(cfg)
    assert "KVLCC2 (SIMMAN fit) (MMG plant)" in words and "kvlcc2_simman" not in words


def test_latex_special_characters_are_escaped():
    tex = latex_of("two controllers")["comparison"]
    body = "\n".join(x for x in tex.splitlines() if not x.startswith(r"\label"))
    assert re.search(r"(?<!\\)[%&_#](?![^{]*\})", body.split(r"\caption")[1].split("\n")[0]) is None
    assert r"95 \% CI\_lo \& hi" in tex
    # OT1 fonts print "<" as an inverted exclamation mark
    assert typeset.esc("FDR < 0.05, x > 1, x²") == r"FDR $<$ 0.05, x $>$ 1, x$^2$"


def pdflatex(tmp_path, tex: str) -> str:
    (tmp_path / "page.tex").write_text(PAGE % tex)
    p = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "page.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    log = (tmp_path / "page.log").read_text(errors="replace")
    assert p.returncode == 0, log[-3000:]
    return log


@pytest.mark.skipif(not HAS_TEX, reason=NO_TEX)
@pytest.mark.parametrize("case", CASES)
def test_the_tables_typeset_on_a_two_column_page_without_an_overfull_line(tmp_path, case):
    log = pdflatex(tmp_path, "\n".join(latex_of(case).values()))
    assert "Overfull" not in log, re.findall(r"Overfull.*", log)


@pytest.mark.skipif(not HAS_TEX, reason=NO_TEX)
def test_the_overfull_check_sees_a_table_too_wide(tmp_path):
    """The negative control: the comparison with every cell on one line is wider than the page."""
    tex = latex_of("the comparison preset")["comparison"].replace(r"\\{}", " ")
    assert "Overfull" in pdflatex(tmp_path, tex)


def test_the_marks_are_the_rows_least_mean_and_who_is_worse_than_it_paired():
    """significance: per cell and metric, bold on the least mean; an asterisk on another only where
    its paired difference from the best is positive at FDR < ALPHA, matched by cell and pair."""
    long = pd.DataFrame(
        {
            "Hs": [3, 3, 3, 3, 3, 3, 6, 6, 1],
            "controller": ["a", "b", "d", "a", "b", "d", "a", "b", "a"],
            "metric": ["xte"] * 3 + ["travel"] * 3 + ["xte"] * 3,
            "mean": [1.0, 2.0, 1.1, 3.0, 1.0, 2.0, 5.0, np.nan, 2.0],
        }
    )
    paired = pd.DataFrame(
        {
            "Hs": [3, 3, 3, 3, 3, 3, 6],
            "metric": ["xte"] * 3 + ["travel"] * 3 + ["xte"],
            "A": ["a", "a", "b", "a", "a", "b", "a"],
            "B": ["b", "d", "d", "b", "d", "d", "b"],
            "mean_diff": [-1.0, -0.1, 0.9, 2.0, -0.5, -1.0, 0.3],
            "p_fdr_bh": [0.001, 0.3, 0.01, 0.001, 0.02, 0.2, 0.001],
        }
    )
    marks = tables.significance(long, paired, ["Hs"])
    # Hs 3 xte: a best, b worse (p 0.001), d not told apart (p 0.3)
    # Hs 3 travel: b best; a worse (a - b = 2.0 at p 0.001); d: b - d = -1.0 but p 0.2
    # Hs 6: b has no value, so a is alone; Hs 1: one controller
    assert marks.tolist() == ["**", "*", "", "*", "**", "", "", "", ""]
    # a difference the pairs say runs the other way is no mark, whatever its p-value
    flipped = paired.assign(mean_diff=-paired.mean_diff)
    assert tables.significance(long, flipped, ["Hs"]).tolist()[:3] == ["**", "", ""]
    # the p-value of another cell is not this cell's
    elsewhere = paired.assign(Hs=[6, 3, 3, 3, 3, 3, 3])
    assert tables.significance(long, elsewhere, ["Hs"]).tolist()[:3] == ["**", "", ""]


def test_a_sweeps_controller_tables_carry_the_marks_and_say_what_they_mean():
    s, swept = summary(["eso_bftsm", "pid", "backstepping"], rows={"waves.Hs": [1, 3]})
    paired = paired_of(s, swept).assign(p_fdr_bh=0.001)  # every difference significant
    out = tables.paper_tables(s, swept, paired=paired)
    _, t = out["xte_rms_m"]
    for hs, row in t.iterrows():
        means = s[(s["waves.Hs"] == hs) & (s.metric == "xte_rms_m")].set_index("controller")["mean"]
        best = labels.label(means.idxmin())
        assert row[best].startswith("**") and all(row[c].split(" (")[0].endswith("*") for c in row.index if c != best)
    tex = typeset.to_latex(t, "c", "tab:x")
    assert tex.count(r"\textbf{") == 2 and "**" not in tex
    # a cell stacked in a narrow table keeps its mark with it
    assert typeset._cell_lines("8.2 [7.6, 8.9]* (1/16 failed)", True) == (["8.2", "[7.6, 8.9]*"], "1/16 failed")
    assert typeset._cell_lines("**7.2 [6.6, 7.7]**", True) == (["**7.2**", "**[6.6, 7.7]**"], "")
    # the track-locked part is one ensemble mean per cell: never tested, so never marked
    assert not any("*" in v for v in out["xte_locked_m"][1].to_numpy().ravel())
    # a one-controller table has no one to be better than: no marks in the paper-style tables
    assert not any("*" in v for v in out["paper_pid"][1].to_numpy().ravel())
    assert "*" not in "".join(tables.paper_tables(s, swept)["xte_rms_m"][1].to_numpy().ravel())


def test_a_value_most_survivors_never_reached_is_no_cell():
    # a sliding surface that converged in 1 of 64 runs, near the 750 s run's end
    assert tables.cell(740.2, np.nan, np.nan, n_div=0, n=1, n_undef=63) == "n/a (63/64 never reached)"
    # most reached it: the mean of those that did, with the count of the others
    assert tables.cell(429.0, 360.0, 500.0, n_div=0, n=60, n_undef=4) == "429 [360, 500] (4/64 never reached)"
    # failures are counted beside the survivors' mean, as before
    assert tables.cell(4.5, 4.0, 5.0, n_div=15, n=1, n_undef=0).endswith("(15/16 failed)")
