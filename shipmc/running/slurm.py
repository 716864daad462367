"""Slurm launcher: Hydra's submitit launcher with what a sweep on a cluster needs.

``hydra/launcher=slurm`` (conf/hydra/launcher/slurm.yaml) selects
``hydra_plugins.shipmc_slurm.launcher.SlurmLauncher`` (Hydra takes launchers only from the
``hydra_plugins`` package; :func:`prepare`, called by ``shipmc.running.callbacks.SlurmCallback``,
registers it, since Hydra's plugin scan does not see editable installs), which is
:class:`SlurmLauncher` here.  This module needs Hydra's submitit launcher (the ``[slurm]`` extra)
and is imported only when ``hydra/launcher=slurm`` is chosen.  It submits the sweep as one Slurm
job array like hydra-submitit-launcher's, and in addition:

- before submitting (:func:`prepare`), checks that some node of the partition can meet the request
  (``hydra.launcher.cpus_per_task``, ``mem_gb``): a request no node can meet pends forever, so
  it is refused with one line naming the setting (exit 2);
- while the array runs, prints one line whenever the count of pending, running, finished and
  failed tasks changes (``squeue``/``scontrol``, no accounting database needed);
- a task that ends without a result (``scancel``, time limit, node failure, a killed process) is
  reported with its Slurm state and reason instead of waiting forever: the finished jobs are
  aggregated, ``missing.csv`` in the sweep folder lists the others (job number, Slurm job id,
  state, reason, overrides), and the sweep exits with code 3; ``resume=true`` into the same
  folder runs only those;
- submitit's "Bypassing sacct error" warning (clusters without accounting storage) is shown once.

A requeued task (``scontrol requeue``, preemption) is pending again and is waited for; it reruns
its whole job, and ``resume=true`` semantics make a job that had already written its results skip.
"""

from __future__ import annotations

import logging
import subprocess
import sys
import time
from pathlib import Path

from hydra.core.singleton import Singleton
from hydra.core.utils import filter_overrides
from hydra_plugins.hydra_submitit_launcher.config import BaseQueueConf
from hydra_plugins.hydra_submitit_launcher.submitit_launcher import SlurmLauncher as _SubmititSlurm
from omegaconf import OmegaConf

from shipmc.base.errors import ConfigError
from shipmc.running.launching import report_missing

log = logging.getLogger(__name__)
POLL_S = 3.0  #: seconds between state polls
ACTIVE = {"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "REQUEUED", "RESIZING", "SUSPENDED", "REQUEUE_HOLD"}


class _Once(logging.Filter):
    """Let the first "Bypassing sacct error" warning through, drop the rest."""

    seen = False

    def filter(self, record):
        if "Bypassing sacct error" not in record.getMessage():
            return True
        if _Once.seen:
            return False
        _Once.seen = True
        record.msg = "sacct is not available (no accounting storage): job states come from squeue and scontrol"
        record.args = ()
        return True


def _run(cmd) -> str:
    return subprocess.run(cmd, capture_output=True, text=True, check=False).stdout


def node_limits(partition: str | None) -> tuple[int, int]:
    """(most CPUs, most memory [MB]) of any node in the partition (or the whole cluster)."""
    cmd = ["sinfo", "-h", "-N", "-o", "%c %m"] + (["-p", partition] if partition else [])
    rows = [r.split() for r in _run(cmd).splitlines() if r.strip()]
    if not rows:
        raise ConfigError(
            f"hydra.launcher.partition={partition!r}: no such partition or no node in it "
            f"(sinfo lists: {_run(['sinfo', '-h', '-o', '%P']).split() or 'nothing'})"
        )
    return max(int(c.rstrip("+")) for c, _ in rows), max(int(m.rstrip("+")) for _, m in rows)


def check_request(params: dict) -> None:
    """Refuse a request that no node can meet (it would pend forever)."""
    cpus, mem = node_limits(params.get("partition"))
    c = int(params.get("cpus_per_task") or 1) * int(params.get("tasks_per_node") or 1)
    if c > cpus:
        raise ConfigError(
            f"hydra.launcher.cpus_per_task={params.get('cpus_per_task')} is out of range: allowed <= {cpus} "
            f"(the most CPUs of a node in partition {params.get('partition') or '(default)'})"
        )
    gb = params.get("mem_gb")
    if gb is not None and gb * 1024 > mem:
        raise ConfigError(
            f"hydra.launcher.mem_gb={gb} is out of range: allowed <= {mem / 1024:.1f} "
            f"(the most memory of a node in partition {params.get('partition') or '(default)'})"
        )


def _task_ids(spec: str) -> list[str]:
    """Array task ids of an ``ArrayTaskId`` field: "4", "2-5", "1,3,5-7:2", with "%N" limits."""
    ids = []
    for part in spec.split("%")[0].split(","):
        rng, _, step = part.partition(":")
        lo, _, hi = rng.partition("-")
        ids += [str(i) for i in range(int(lo), int(hi or lo) + 1, int(step or 1))]
    return ids


def task_states(job_ids) -> dict:
    """{job id: (state, reason)} from scontrol: pending tasks share one record with a range of
    ids; finished ones stay listed for MinJobAge. A task absent from both was cancelled while
    pending or purged: it is not in the result."""
    out = {}
    for a in sorted({j.split("_")[0] for j in job_ids}):
        for line in _run(["scontrol", "show", "job", "-o", a]).splitlines():
            f = dict(kv.split("=", 1) for kv in line.split() if "=" in kv)
            state = (f.get("JobState", "UNKNOWN"), f.get("Reason", "None"))
            if "ArrayTaskId" in f:
                for t in _task_ids(f["ArrayTaskId"]):
                    out[f"{f['ArrayJobId']}_{t}"] = state
            elif "JobId" in f:
                out[f["JobId"]] = state
    return out


def _from_log(job, state: str, reason: str) -> tuple[str, str]:
    """Refine a task's end from its log: submitit's time-limit handler exits with an error, so Slurm
    says FAILED for what was a timeout; otherwise the job's own last line says what happened (its
    one-line ``error:`` or ``interrupted``, not srun's "task 0: Exited with exit code 2" after it)."""
    try:
        lines = [ln for ln in Path(job.paths.stderr).read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return state, reason
    if any("timed-out" in ln for ln in lines[-5:]):
        return "TIMEOUT", "time limit (hydra.launcher.timeout_min; not requeued: hydra.launcher.max_num_timeout)"
    own = [ln for ln in lines if ln.startswith(("error: ", "interrupted ("))]
    said = own or [ln for ln in lines if not ln.startswith("srun: ")] or lines
    if state == "FAILED" and said:
        return state, f"{reason}: {said[-1].strip()[:200]}"
    return state, reason


class SlurmLauncher(_SubmititSlurm):
    """hydra-submitit-launcher's SlurmLauncher with a resource check, progress lines and a
    report, instead of a hang, of tasks that end without a result (module docstring)."""

    def launch(self, job_overrides, initial_job_idx):
        import submitit

        logging.getLogger("submitit").addFilter(_Once())
        params = dict(self.params)
        # the executor, as hydra-submitit-launcher builds it
        init = {"folder": params.pop("submitit_folder")}
        if "max_num_timeout" in params:
            init["slurm_max_num_timeout"] = params.pop("max_num_timeout")
        executor = submitit.AutoExecutor(cluster="slurm", **init)
        base = set(OmegaConf.structured(BaseQueueConf).keys())
        executor.update_parameters(**{k if k in base else f"slurm_{k}": v for k, v in params.items()})
        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        args = []
        for i, overrides in enumerate(job_overrides):
            idx = initial_job_idx + i
            log.info(f"\t#{idx} : {' '.join(filter_overrides(overrides))}")
            args.append((list(overrides), "hydra.sweep.dir", idx, f"job_id_for_{idx}", Singleton.get_state()))
        jobs = executor.map_array(self, *zip(*args))
        log.info("submitted %d jobs as Slurm array %s", len(jobs), jobs[0].job_id.split("_")[0] if jobs else "-")
        states = self._wait(jobs)
        results, missing = [], []
        for (overrides, _, idx, _, _), job in zip(args, jobs):
            if job.paths.result_pickle.exists():
                results.append(job.results()[0])  # a job that raised re-raises here, with its traceback
                continue
            state, reason = states.get(job.job_id, ("GONE", "unknown to Slurm: cancelled while pending, or purged"))
            state, reason = _from_log(job, state, reason)
            missing.append(
                dict(job=idx, slurm_job=job.job_id, state=state, reason=reason, overrides=" ".join(overrides))
            )
        report_missing(sweep_dir, missing, len(jobs))
        return results

    def _wait(self, jobs) -> dict:
        """Poll until no task is active; print the counts whenever they change."""
        ids = [j.job_id for j in jobs]
        last = None
        while True:
            states = task_states(ids)
            done = {j.job_id for j in jobs if j.paths.result_pickle.exists()}
            counts = {"pending": 0, "running": 0, "done": 0, "failed": 0}
            active = False
            for jid in ids:
                state = states.get(jid, ("GONE", ""))[0]
                if state in ACTIVE:
                    active = True
                    counts["pending" if state in ("PENDING", "REQUEUED", "REQUEUE_HOLD") else "running"] += 1
                else:
                    counts["done" if jid in done else "failed"] += 1
            line = ", ".join(f"{v} {k}" for k, v in counts.items())
            if line != last:
                log.info("slurm array %s: %s", ids[0].split("_")[0], line)
                last = line
            if not active:
                return states
            time.sleep(POLL_S)


def prepare(config) -> None:
    """Before a multirun on this launcher: register it with Hydra and refuse a resource request
    that no node can meet (one line, exit 2), before anything is submitted."""
    from hydra.core.plugins import Plugins

    from hydra_plugins.shipmc_slurm.launcher import SlurmLauncher as Registered

    Plugins.instance().register(Registered)
    try:
        check_request(OmegaConf.to_container(config.hydra.launcher, resolve=False))
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        raise SystemExit(2) from None
