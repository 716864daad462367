"""The local launcher (the default ``hydra/launcher=local``): Hydra's joblib launcher, one job per
core, that finishes a sweep whatever happens to one of its jobs; and the report of the jobs a
sweep lost, which the Slurm launcher (``shipmc.running.slurm``) shares.

Hydra's joblib launcher gives up the whole sweep when one job fails: a job that exits with an
error (``sys.exit`` from its one-line message) ends the multirun there, and a worker killed from
outside (the out-of-memory killer, a ``kill -9``) raises loky's ``TerminatedWorkerError``, which
also stops the jobs running beside it.  Here, instead:

- a job that exits non-zero has said why in its own line; the others run on;
- when a worker dies, the jobs that were running then (the one killed, and those loky stopped
  with it) end without results, and the jobs not yet started run in a fresh pool;
- at the end the finished jobs are aggregated, ``missing.csv`` in the sweep folder lists the
  others (job number, state, reason, overrides), one line says so and the sweep exits with code 3;
  ``resume=true`` into the same folder runs only those.

``hydra_plugins/shipmc_local`` registers the class where Hydra takes launchers from.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
from pathlib import Path

import pandas as pd
from hydra.core.singleton import Singleton
from hydra.core.utils import configure_log, filter_overrides, setup_globals
from hydra_plugins.hydra_joblib_launcher._core import execute_job, process_joblib_cfg
from hydra_plugins.hydra_joblib_launcher.joblib_launcher import JoblibLauncher
from joblib import Parallel, delayed
from joblib.externals.loky.process_executor import TerminatedWorkerError

from shipmc.reporting import aggregation
from shipmc.storage import files

log = logging.getLogger("shipmc")

#: where a running job leaves a mark (removed when it returns), inside the sweep folder
RUNNING = ".running"
KILLED = "its worker process died (killed: out of memory, or a signal), or was stopped with one that did"


def _job(i, idx, overrides, hydra_context, config, task_function, singleton_state, marks):
    """One job in a worker: marked as running while it runs; a job that exits (its one line said
    why) returns its exit code instead of ending the sweep."""
    mark = Path(marks) / str(idx)
    try:
        mark.write_text(f"pid {os.getpid()}\n")
        return i, execute_job(idx, overrides, hydra_context, config, task_function, singleton_state), 0
    except SystemExit as e:
        return i, None, e.code if isinstance(e.code, int) else 1
    except OSError as e:  # Hydra's own folder and files, before the job: a disk gone read-only or full
        where = e.filename or marks.parent
        print(
            f"error: {where}: cannot write the job's folder ({e.strerror or e}); finished jobs are kept",
            file=sys.stderr,
        )
        return i, None, 1
    finally:
        with contextlib.suppress(OSError):
            mark.unlink(missing_ok=True)


class LocalLauncher(JoblibLauncher):
    """hydra-joblib-launcher's launcher that finishes the sweep when a job fails or a worker dies
    (module docstring)."""

    def launch(self, job_overrides, initial_job_idx):
        # as hydra_joblib_launcher._core.launch, with the jobs' results taken as they come
        setup_globals()
        configure_log(self.config.hydra.hydra_logging, self.config.hydra.verbose)
        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        cfg = dict(self.joblib, backend="loky")
        process_joblib_cfg(cfg)
        log.info("launching %d jobs on %s local workers into %s", len(job_overrides), cfg.get("n_jobs"), sweep_dir)
        for i, overrides in enumerate(job_overrides):
            log.info("\t#%d : %s", initial_job_idx + i, " ".join(filter_overrides(overrides)))
        marks = sweep_dir.resolve() / RUNNING
        marks.mkdir(exist_ok=True)
        state = Singleton.get_state()
        todo, results, missing = dict(enumerate(job_overrides)), {}, []
        while todo:
            calls = [
                delayed(_job)(
                    i, initial_job_idx + i, ov, self.hydra_context, self.config, self.task_function, state, str(marks)
                )
                for i, ov in todo.items()
            ]
            try:
                for i, ret, code in Parallel(**cfg, return_as="generator_unordered")(calls):
                    ov = todo.pop(i)
                    if code:
                        missing.append(_missing(initial_job_idx + i, f"exit {code}", "its error is above", ov))
                    else:
                        results[i] = ret
            except TerminatedWorkerError:
                dead = [i for i in todo if (marks / str(initial_job_idx + i)).exists()]
                if not dead:  # no job to blame: the pool itself failed
                    raise
                for i in dead:
                    (marks / str(initial_job_idx + i)).unlink()
                    missing.append(_missing(initial_job_idx + i, "KILLED", KILLED, todo.pop(i)))
        with contextlib.suppress(OSError):  # a folder gone read-only keeps it; it marks nothing now
            marks.rmdir()
        report_missing(sweep_dir, sorted(missing, key=lambda m: m["job"]), len(job_overrides))
        return [results[i] for i in sorted(results)]


def _missing(job: int, state: str, reason: str, overrides) -> dict:
    return dict(job=job, state=state, reason=reason, overrides=" ".join(overrides))


def report_missing(sweep_dir: Path, missing: list[dict], n: int) -> None:
    """The end of a sweep that lost jobs: ``missing.csv`` lists them (``job``, ``state``,
    ``reason``, ``overrides`` and what else a launcher knows), the finished jobs are aggregated,
    one line says so, exit code 3.  Without lost jobs an old ``missing.csv`` is removed."""
    path = sweep_dir / files.MISSING
    if not missing:
        path.unlink(missing_ok=True)
        return
    try:
        files.write_csv(pd.DataFrame(missing), path)
        listed = "missing.csv lists the others"
    except OSError as e:  # the sweep's folder can no longer be written: the line says what it holds
        listed = f"missing.csv could not be written ({e.strerror or e})"
    for m in missing:
        log.error("job #%d ended %s (%s) without results", m["job"], m["state"], m["reason"])
    finished = n - len(missing)
    kept = f"{finished} finished jobs aggregated into {sweep_dir}" if finished else f"none finished in {sweep_dir}"
    if finished:
        try:
            aggregation.aggregate(sweep_dir)
        except OSError as e:
            kept = (
                f"{finished} finished jobs kept in {sweep_dir}, their tables not written ({e.strerror or e}; "
                f"finish with: python -m pipelines.aggregate {sweep_dir})"
            )
    which = ", ".join(f"#{m['job']} {m['state']}" for m in missing)
    print(
        f"error: {len(missing)} of {n} jobs ended without results ({which}); {kept}; {listed}; rerun with "
        "resume=true to run only them",
        file=sys.stderr,
    )
    raise SystemExit(3)
