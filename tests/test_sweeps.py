"""Sweeps end to end on each launcher, and the statistics of the aggregation."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from shipmc.reporting import aggregation

# end-to-end: subprocesses and whole pipelines; on one worker, which runs the module fixture once
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("sweeps")]

ROOT = Path(__file__).resolve().parents[1]
TINY = ["mc.runs=3", "sim.duration=10"]


def sweep(tmp, name, *over, launcher="local"):
    out = tmp / f"{name}_{launcher}"
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "shipmc",
            f"+sweep={name}",
            *TINY,
            *over,
            f"hydra/launcher={launcher}",
            f"hydra.sweep.dir={out}",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    return out


@pytest.mark.parametrize(
    "name, n", [("waves", 6), ("speeds", 5), ("tracks", 6), ("controllers", 5), ("paper", 18), ("grid", 1080)]
)
def test_sweep_presets_compose_as_multiruns(name, n):
    from hydra import compose, initialize_config_dir
    from hydra.core.override_parser.overrides_parser import OverridesParser

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        c = compose("config", overrides=[f"+sweep={name}"], return_hydra_config=True)
    assert c.sweep_name == name
    assert str(c.hydra.mode) in ("MULTIRUN", "RunMode.MULTIRUN")
    params = c.hydra.sweeper.params
    parsed = OverridesParser.create().parse_overrides([f"{k}={v}" for k, v in params.items()])
    assert np.prod([len(list(o.sweep_iterator())) for o in parsed]) == n


@pytest.fixture(scope="module")
def launcher_sweeps(tmp_path_factory):
    """The waves preset's six jobs on the default launcher; its first and last on each other one
    (a command-line sweep narrows the preset): the launchers' numbers compared job for job."""
    tmp = tmp_path_factory.mktemp("sweeps")
    out = {"local": sweep(tmp, "waves")}
    return out | {L: sweep(tmp, "waves", "waves.Hs=1,6", launcher=L) for L in ("basic", "joblib", "submitit_local")}


def test_waves_sweep_writes_jobs_and_aggregates(launcher_sweeps):
    out = launcher_sweeps["local"]
    jobs = sorted(p.name for p in out.iterdir() if (p / "metrics.csv").exists())
    assert jobs == [f"{i}_waves.Hs={i + 1}" for i in range(6)]  # each folder says what it varies
    rep = pd.read_csv(out / "replicates.csv")
    assert len(rep) == 6 * 3 and "waves.Hs" in rep.columns
    assert sorted(rep["waves.Hs"].unique()) == [1, 2, 3, 4, 5, 6]
    summ = pd.read_csv(out / "summary.csv")
    columns = {"waves.Hs", "metric", "n", "n_diverged", "mean", "std", "ci_lo", "ci_hi", "p5", "p50", "p95"}
    assert columns <= set(summ.columns)
    assert len(summ[summ.metric == "xte_rms_m"]) == 6
    assert not summ.metric.isin(["job", "replicate"]).any()  # labels of a row, not metrics
    t = pd.read_csv(out / "tables" / "rudder_max_deg.csv", index_col=0)
    assert list(t.index) == [1, 2, 3, 4, 5, 6]
    tex = (out / "tables" / "rudder_max_deg.tex").read_text()
    assert r"\begin{tabular}" in tex and r"\end{table}" in tex and r"\centering" in tex and "±" not in tex
    # an unescaped % would comment out the rest of the LaTeX line, a bare _ would not compile
    body = "\n".join(line for line in tex.splitlines() if not line.startswith(r"\label"))  # labels may hold _
    assert re.search(r"(?<!\\)%", body) is None and re.search(r"(?<!\\)_", body) is None
    md = (out / "tables" / "rudder_max_deg.md").read_text()
    assert md.count("\n|") == 6 + 2 and "Hs [m]" in md.splitlines()[2]  # the row key in the header row
    # a settling time of 0 is explained, not a bare number: the error never left the band
    settle = (out / "tables" / "settling_time_s.tex").read_text()
    assert r"0: \textbar{}dy\textbar{} never left its band of 10 m" in settle


def test_the_launchers_give_identical_numbers(launcher_sweeps):
    reps = {L: pd.read_csv(d / "replicates.csv").drop(columns="job") for L, d in launcher_sweeps.items()}
    local = reps["local"][reps["local"]["waves.Hs"].isin([1, 6])].reset_index(drop=True)
    assert len(local) == 2 * 3
    for launcher in ("basic", "joblib", "submitit_local"):
        pd.testing.assert_frame_equal(local, reps[launcher], check_exact=True)


def test_paired_controller_comparison(tmp_path):
    # a command-line sweep of the same key narrows the preset (Hydra merges it over the params)
    out = sweep(
        tmp_path, "controllers", "controller=eso_bftsm,pid", "mc.runs=8", "record.compare=true", "record.replicates=[3]"
    )
    paired = pd.read_csv(out / "paired.csv")
    row = paired[(paired.metric == "rudder_travel_deg")].iloc[0]
    rep = pd.read_csv(out / "replicates.csv")
    a = rep[rep.controller == row.A].set_index("replicate").rudder_travel_deg
    b = rep[rep.controller == row.B].set_index("replicate").rudder_travel_deg
    assert row.mean_diff == pytest.approx((a - b).mean())
    assert row.n_pairs == 8
    # a comparison: one metrics x controllers table, its caption in words
    assert sorted(p.name for p in (out / "tables").iterdir()) == ["comparison.csv", "comparison.md", "comparison.tex"]
    tab = pd.read_csv(out / "tables" / "comparison.csv")
    tab = tab[tab.metric == "rudder_travel_deg"]
    assert list(tab.controller) == ["eso_bftsm", "pid"] and tab["mean"].dtype == float  # the one order
    assert (tab.ci_lo <= tab["mean"]).all() and (tab["mean"] <= tab.ci_hi).all() and (tab.n == 8).all()
    md = (out / "tables" / "comparison.md").read_text()
    assert "| ESO-BFTSM " in md and "| PID " in md and "8 replicates of 10 s" in md and "YULONG" in md
    # PID has no sliding variable: a dash, not "never reached"
    s_row = next(x for x in md.splitlines() if x.startswith("| sliding-surface"))
    assert s_row.rstrip(" |").endswith("—") and "never reached" not in s_row.split("|")[-2]
    names = pd.read_csv(out / "controllers.csv")
    assert list(names.label) == ["ESO-BFTSM", "PID"]
    assert "p_fdr_bh" in paired.columns and (paired.p_fdr_bh.dropna() >= paired.wilcoxon_p.dropna()).all()
    # record.compare: one recording of replicate 3 of both controllers, on the same sea
    from shipmc.reporting.recording import read_back

    data = read_back(out / "compare.rrd")
    assert {"/plots/cross_track/00_eso_bftsm", "/plots/cross_track/01_pid"} <= set(data)  # the one order
    text = data["/meta/metrics"]["TextDocument:text"][1][0][0]
    for c in ("eso_bftsm", "pid"):
        xte = rep[(rep.controller == c) & (rep.replicate == 3)].xte_rms_m.iloc[0]
        assert f"{xte:.4g}" in text
    # same start and same sea: the wave elevation at the two ships agrees while they are together
    a, b = (np.load(j / "compare_003.npz") for j in sorted(out.glob("[0-9]*")))
    assert all(a[k][0, 0] == b[k][0, 0] for k in ("x", "y", "psi"))
    assert np.ptp(a["eta"]) > 0 and np.allclose(a["eta"][:10], b["eta"][:10], rtol=0, atol=1e-6)


def test_partial_sweep_aggregates(tmp_path, launcher_sweeps):
    import shutil

    d = tmp_path / "partial"
    shutil.copytree(launcher_sweeps["local"], d)
    (d / "4_waves.Hs=5" / "metrics.csv").unlink()  # as if job 4 had been killed
    p = subprocess.run(
        [sys.executable, "-m", "pipelines.aggregate", str(d)], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert p.returncode == 0, p.stderr
    assert "5 jobs" in p.stdout
    assert sorted(pd.read_csv(d / "replicates.csv")["waves.Hs"].unique()) == [1, 2, 3, 4, 6]


def test_bootstrap_ci_covers_the_mean():
    rng = np.random.default_rng(3)
    hits = 0
    for k in range(300):
        v = rng.normal(5.0, 2.0, 40)
        lo, hi = aggregation.bootstrap_ci(v, seed=k)
        hits += lo <= 5.0 <= hi
    assert 0.90 <= hits / 300 <= 0.985


def test_paired_statistics_on_synthetic_replicates():
    rng = np.random.default_rng(0)
    base = rng.normal(10, 3, 30)
    rows = [
        dict(
            controller=c,
            replicate=i,
            status="ok",
            **{m: base[i] + shift + 0.01 * rng.normal() for m in aggregation.TABLE_METRICS},
        )
        for c, shift in (("a", 1.0), ("b", 0.0))
        for i in range(30)
    ]
    p = aggregation.paired_comparisons(pd.DataFrame(rows), ["controller"])
    r = p[p.metric == "xte_rms_m"].iloc[0]
    # the common base cancels in the pairs: the difference is known to within the small noise
    assert r.mean_diff == pytest.approx(1.0, abs=0.01) and r.ci_lo < 1.0 < r.ci_hi
    assert r.ci_hi - r.ci_lo < 0.02 and r.wilcoxon_p < 1e-6
    # the track-locked part, an ensemble mean, is not a sample to test
    assert "xte_random_m" in set(p.metric) and "xte_locked_m" not in set(p.metric)


def test_a_job_folder_names_what_its_job_varies():
    from shipmc.assembly import config
    from shipmc.running import cli

    jobs = [
        ["+sweep=waves", "mc.runs=3", f"waves.Hs={h}", f"waves/spectrum={s}"] for s in ("pm", "jonswap") for h in (1, 2)
    ]
    shared = cli.shared_keys(jobs)
    assert shared == ["mc.runs", "sweep"]  # set alike in every job: left out
    assert [cli.job_folder(i, j, shared) for i, j in enumerate(jobs)][:2] == [
        "0_waves.Hs=1,waves-spectrum=pm",  # a config group's / would make a subfolder
        "1_waves.Hs=2,waves-spectrum=pm",
    ]
    assert config.job_dir_name(7, "") == "7" and config.job_dir_name(7, "x=" + "y" * 300) == "7"  # over 255 bytes


def test_a_sweep_written_with_numbered_jobs_resumes_with_numbers(tmp_path):
    """A folder from before named jobs: resume finds its finished jobs under their numbers and runs
    only the others, so none runs, or is counted, twice."""
    import shutil

    first = sweep(tmp_path, "waves", "waves.Hs=1,2")
    old = tmp_path / "old"
    old.mkdir()
    for j in sorted(first.glob("[0-9]_*")):
        shutil.copytree(j, old / j.name.split("_")[0])
    shutil.rmtree(old / "1")
    args = ["+sweep=waves", *TINY, "waves.Hs=1,2", "resume=true", f"hydra.sweep.dir={old}"]
    p = subprocess.run([sys.executable, "-m", "shipmc", *args], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    assert sorted(d.name for d in old.iterdir() if d.is_dir() and (d / "metrics.csv").exists()) == ["0", "1"]
    assert (p.stdout + p.stderr).count("is complete, skipped") == 1
    assert len(pd.read_csv(old / "replicates.csv")) == 2 * 3


def test_jobs_of_two_runs_in_one_folder_aggregate_each_with_its_own_defaults(tmp_path):
    """Two separate runs into one folder, each overriding what the other does not: a swept key a job
    did not override is what it ran with (its group's choice, or its config's value), not a gap
    that empties the tables."""
    runs = {"0": ["controller=pid", "track=straight"], "1": ["waves.Hs=2"]}
    for name, over in runs.items():
        job = [sys.executable, "-m", "shipmc", *TINY, "record=none", *over, f"hydra.run.dir={tmp_path / name}"]
        assert subprocess.run(job, cwd=ROOT, capture_output=True, timeout=300).returncode == 0
    aggregate = [sys.executable, "-m", "pipelines.aggregate", str(tmp_path)]
    p = subprocess.run(aggregate, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    rep = pd.read_csv(tmp_path / "replicates.csv")
    got = rep.groupby("job")[["controller", "track", "waves.Hs"]].first()
    assert got.loc[0].tolist() == ["pid", "straight", 3.0] and got.loc[1].tolist() == ["eso_bftsm", "sinusoid", 2.0]
    # a job from before manifests recorded the groups' choices: which controller it ran is unknown
    m = json.loads((tmp_path / "1" / "manifest.json").read_text())
    del m["choices"]
    (tmp_path / "1" / "manifest.json").write_text(json.dumps(m))
    p = subprocess.run(aggregate, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr[-2000:]
    assert p.stderr.startswith(f"error: {tmp_path / '1'}: its manifest does not say which controller it ran")
    assert (tmp_path / "tables" / "xte_rms_m.tex").read_text().count("straight") == 1
