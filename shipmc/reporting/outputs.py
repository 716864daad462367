"""What a job streams out while its batches run, handed to the runner by its caller.

A job (``app.run_job``, ``api.simulate``) gives ``montecarlo.run`` a :class:`JobOutputs`; each batch
opens its :class:`BatchOutputs` once its replicates are built, feeds their traces from the time loop
and closes them with the batch's metrics.  The runner itself opens no file and no viewer.

- the Rerun recording of the replicates of ``record.replicates`` in the batch (``shipmc.reporting.recording``);
- with ``record.compare``, the kept trace of the job's first recorded replicate, saved as
  in the job folder (``files.kept_trace``) (``shipmc.reporting.comparison.compare_sweep`` makes the sweep's
  comparison recording of these, without rerunning anything);
- with ``record.quicklook``, the batch's part of the job's quick look (``shipmc.reporting.quicklook``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shipmc.reporting import quicklook, recording
from shipmc.simulation.tracing import Trace
from shipmc.storage.files import kept_trace, write_atomic


@dataclass(frozen=True)
class JobOutputs:
    """The outputs of the job whose folder is ``out`` (None: no folder, so no saved recording and no
    kept trace; a ``record.sink`` of spawn or connect still streams).  Picklable: the process pool's
    workers open their batches' outputs themselves."""

    out: Path | None = None

    def open(self, cfg, loop, indices) -> BatchOutputs:
        look = quicklook.trace_for(cfg, indices) if self.out is not None else None
        rec = recording.for_batch(cfg, loop, indices, self.out)
        return BatchOutputs(rec, _kept_trace(cfg, indices, self.out), self, look, indices)


class BatchOutputs:
    """One batch's recording, kept comparison trace and quick-look trace (each or None) of its
    replicates ``indices``."""

    def __init__(self, rec, kept, job: JobOutputs, look=None, indices=()):
        self.rec, self.kept, self.job, self.look, self.indices = rec, kept, job, look, indices

    @property
    def traces(self) -> list:
        """The traces the time loop feeds."""
        return [t for t in (self.rec.trace if self.rec else None, self.kept, self.look) if t is not None]

    def interrupted(self, why: str) -> None:
        """The batch stopped early: the recording says why and stays valid."""
        if self.rec:
            self.rec.interrupted(why)

    def before_exit(self) -> None:
        """The process ends now without Python's exit (``os._exit``, a pool's worker): the files are
        finished first, as the normal exit would."""
        if self.rec:
            recording.finish_files()

    def finish(self, cfg, df) -> None:
        """The batch ended with metrics ``df`` (one row per replicate, in batch order)."""
        if self.rec:
            self.rec.finish([df.iloc[p].to_dict() for p in self.rec.trace.idx])
        if self.kept:
            write_atomic(
                kept_trace(self.job.out, cfg.record.replicates[0]),
                lambda tmp: np.savez(tmp, **self.kept.arrays()),
            )
        if self.look:
            quicklook.save_part(self.job.out, self.indices, self.look)


def _kept_trace(cfg, indices, out):
    """With ``record.compare`` in a job folder, a trace of the job's first recorded replicate, if
    this batch holds it."""
    rc = cfg.get("record")
    if rc is None or not rc.get("compare") or out is None or not rc.replicates:
        return None
    indices = list(np.asarray(indices))
    rep = rc.replicates[0]
    return Trace([indices.index(rep)], every=rc.every) if rep in indices else None
