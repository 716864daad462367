"""The job's quick look: drawn from the traces the job integrated, never at the results' cost."""

import logging

import numpy as np
from conftest import make_cfg

from shipmc.assembly import montecarlo
from shipmc.reporting import quicklook
from shipmc.reporting.outputs import JobOutputs
from shipmc.running import api
from shipmc.running.app import run_job
from shipmc.storage import files


def test_the_quick_looks_data_are_the_jobs_own_replicates_whatever_the_batches(tmp_path):
    c = make_cfg("mc.runs=3", "sim.duration=30", "record.sink=none")
    out = JobOutputs(tmp_path)
    for idx in ([0, 1], [2]):  # two batches: two parts
        montecarlo.run_batch(c, idx, outputs=out)
    assert len(files.quicklook_parts(tmp_path)) == 2
    reps, a = quicklook._load(tmp_path)
    ref = api.trace(c, replicates=[0, 1, 2], every=10)  # one sample a second of the 10 Hz autopilot
    assert list(reps) == [0, 1, 2]
    for k in ("dy", "delta", "psi_hat"):
        want = ref.pivot(index="t", columns="replicate", values=k).to_numpy()
        np.testing.assert_array_equal(a[k], want)


def test_the_job_draws_its_quick_look_names_it_and_leaves_no_parts(cfg, tmp_path, capsys):
    df = run_job(cfg("mc.runs=3", "sim.duration=30", "mc.batch=2", "mc.workers=1", "record.sink=none"), tmp_path)
    assert (tmp_path / files.QUICKLOOK).stat().st_size > 20_000
    assert not files.quicklook_parts(tmp_path) and len(df) == 3
    assert f"quick look: {tmp_path / files.QUICKLOOK}" in capsys.readouterr().out
    run_job(cfg("mc.runs=2", "sim.duration=10", "record=none"), tmp_path / "none")
    assert not (tmp_path / "none" / files.QUICKLOOK).exists()  # record=none draws none


def test_a_quick_look_that_cannot_be_drawn_costs_one_warning_not_the_results(cfg, tmp_path, monkeypatch, caplog):
    def broken(*_a, **_k):
        raise OSError("no space left on device")

    monkeypatch.setattr(quicklook, "draw", broken)
    with caplog.at_level(logging.WARNING, logger="shipmc"):
        df = run_job(cfg("mc.runs=2", "sim.duration=10", "record.sink=none"), tmp_path)
    assert (tmp_path / files.METRICS).exists() and (tmp_path / files.MANIFEST).exists() and len(df) == 2
    warned = [r.getMessage() for r in caplog.records if "quick look" in r.getMessage()]
    assert warned == ["quick look: not drawn (OSError: no space left on device); the results are complete"]
