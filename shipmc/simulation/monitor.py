"""The fate of each replicate while integrating: diverged, done (track completed) or running.

At every sample instant :meth:`Monitor.update` looks at the signals and returns a
:class:`Verdict`: the replicates that diverged or completed the track now (the integrator freezes
them, so they cannot disturb the batch) and those the metrics count at this instant.  The metric
accumulators (``shipmc.simulation.metrics``) only measure; the monitor alone decides.

A replicate has diverged when its state stops being finite, |dy| > ``sim.diverge_xte`` [m],
|r| > ``sim.diverge_r_deg_s``, or it circles: its heading relative to the path has turned by
more than 360 deg (``reason``: nonfinite, xte, yaw_rate, circling).  It is done when its track
parameter reaches a finite track's end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipmc.base.batchmath import wrap

REASONS = ("", "nonfinite", "xte", "yaw_rate", "circling")


@dataclass
class Verdict:
    """One sample instant's decisions, boolean masks (N,)."""

    diverged: np.ndarray  #: diverged at this instant
    done: np.ndarray  #: completed the track at this instant
    counted: np.ndarray | bool  #: counted by the metrics at this instant (True: every replicate)
    freeze: np.ndarray  #: to freeze now: diverged or done


class Monitor:
    """Divergence and completion of N replicates on ``track``; thresholds diverge_xte [m] and
    diverge_r [rad/s]."""

    def __init__(self, N: int, track, diverge_xte: float, diverge_r: float):
        self.track, self.diverge_xte, self.diverge_r = track, diverge_xte, diverge_r
        self.alive = np.ones(N, bool)  #: neither diverged nor done
        self.reason = np.zeros(N, int)  #: index into REASONS (0: not diverged)
        self.t_diverged = np.full(N, np.nan)  #: [s]
        self.done = np.zeros(N, bool)
        self.t_done = np.full(N, np.nan)  #: [s]
        self.turns = np.zeros(N)  #: heading relative to the path, unwrapped since the start [rad]
        self.prev_dpsi = None
        self.t = 0.0  #: the last instant seen [s]
        self.none = np.zeros(N, bool)  #: nobody (read only)

    def update(self, sig) -> Verdict:
        t = self.t = sig.t
        a = self.alive
        dy, delta = sig.dy, sig.delta
        dpsi = sig.psi - sig.psi_p
        if self.prev_dpsi is None:
            self.prev_dpsi = dpsi
        self.turns += wrap(dpsi - self.prev_dpsi)
        self.prev_dpsi = dpsi
        ady, ar = np.abs(dy), np.abs(sig.r)
        bad = ~np.isfinite(sig.psi + sig.r + dy + delta + sig.delta_E + sig.frame.sigma)
        bad |= (ady > self.diverge_xte) | (ar > self.diverge_r) | (np.abs(self.turns) > 2 * np.pi)
        new = a & bad
        if new.any():
            reason = np.select(
                [~np.isfinite(sig.psi + sig.r + dy + delta + sig.delta_E), ady > self.diverge_xte, ar > self.diverge_r],
                [1, 2, 3],
                4,
            )
            self.reason[new] = reason[new]
            self.t_diverged[new] = t
            self.alive = a & ~new
        counted = True if self.alive.all() else self.alive  # the common case: a scalar mask
        if np.isfinite(self.track.sigma_end):
            done = counted & (sig.frame.sigma >= self.track.sigma_end)
            if done.any():
                self.done |= done
                self.t_done[done] = t
                self.alive = self.alive & ~done
                return Verdict(diverged=new, done=done, counted=counted, freeze=new | done)
        return Verdict(diverged=new, done=self.none, counted=counted, freeze=new)

    def result(self) -> dict:
        """The status columns of each replicate (arrays (N,)), and which have diverged."""
        div = self.reason > 0
        return {
            "status": np.where(div, "diverged", np.where(self.done, "done", "ok")),
            "diverged_reason": np.array(REASONS, dtype=object)[self.reason],
            "t_diverged_s": self.t_diverged.copy(),
        }
