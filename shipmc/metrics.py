r"""Metrics accumulated while integrating (no trajectories kept).

Every sample instant t_k (each step in continuous mode, each autopilot sample in sampled
mode) adds to running sums; RMS values are means over the instants, IAE = sum |dy| dt.

==========================  =======  ==========================================================
column                      unit     definition
==========================  =======  ==========================================================
xte_rms_m, xte_max_m        m        RMS and max |dy| over the run
xte_iae_m_s                 m s      integral of |dy|
xte_rms_steady_m, _max_     m        the same over t >= metrics.steady_after
settling_time_s             s        last time |dy| > metrics.xte_band (NaN: still outside at the end)
heading_err_rms_deg         deg      RMS of e1 = psi - psi_d
rudder_max_deg, _rms_       deg      max and RMS of the rudder angle delta
rudder_cmd_max_deg          deg      max |delta_E| (commanded, before the limits)
rudder_travel_deg           deg      integral of |delta'| (total variation of delta)
rudder_reversals            -        direction changes of delta by more than the deadband
frac_angle_limit            -        fraction of time with |delta| >= 99% of delta_max
frac_rate_limit             -        fraction of time with |delta'| >= 99% of the rate limit
s_conv_time_s               s        last time |s| > s_band (sliding-mode controllers)
eso_err_rms                 rad/s^2  RMS of z3 - h, h = r' - b0 delta the true total disturbance
drift_rms_deg, _max_        deg      RMS and max |beta| of the drift angle beta = atan2(-v, u)   (3-DOF plants)
speed_loss_max_pct          %        max of 1 - sqrt(u^2 + v^2) / U, U the approach speed      (3-DOF plants)
progress_m                  m        along-track distance reached
duration_s                  s        time simulated (to completion or divergence)
status                      -        ok, done (track completed), diverged
diverged_reason             -        nonfinite, xte, yaw_rate, circling
t_diverged_s                s        time the divergence was detected
==========================  =======  ==========================================================

A diverged replicate keeps only its status columns; its performance columns are NaN so that it
can never be averaged in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .batchmath import wrap

REASONS = ("", "nonfinite", "xte", "yaw_rate", "circling")

#: every metric of :meth:`Metrics.result`, in its column order: name (unit in it) -> (label with
#: the unit, for tables and figures; whether a job's printed summary shows it).  The one list of
#: metric names: tables, figures and the summary take their labels and selections from here.
CATALOGUE = {
    "xte_rms_m": ("cross-track RMS [m]", True),
    "xte_max_m": ("max cross-track error [m]", True),
    "xte_iae_m_s": ("cross-track IAE [m s]", False),
    "xte_rms_steady_m": ("steady cross-track RMS [m]", True),
    "xte_max_steady_m": ("steady max cross-track error [m]", False),
    "settling_time_s": ("settling time [s]", True),
    "heading_err_rms_deg": ("heading-error RMS [deg]", True),
    "rudder_max_deg": ("max rudder [deg]", True),
    "rudder_rms_deg": ("rudder RMS [deg]", False),
    "rudder_cmd_max_deg": ("max rudder command [deg]", False),
    "rudder_travel_deg": ("rudder travel [deg]", True),
    "rudder_reversals": ("rudder reversals [-]", True),
    "frac_angle_limit": ("time at the angle limit [-]", False),
    "frac_rate_limit": ("time at the rate limit [-]", False),
    "s_conv_time_s": ("sliding-surface convergence [s]", True),  # controllers with a sliding variable
    "eso_err_rms": ("ESO error RMS [rad/s^2]", False),  # controllers with an ESO
    "drift_rms_deg": ("drift angle RMS [deg]", False),  # 3-DOF plants only
    "drift_max_deg": ("max drift angle [deg]", False),
    "speed_loss_max_pct": ("max speed loss [%]", False),
    "progress_m": ("progress along the track [m]", False),
}


def label(metric: str) -> str:
    """The metric's label with its unit (the name itself for a column not in the catalogue)."""
    return CATALOGUE[metric][0] if metric in CATALOGUE else metric


def _max_into(acc, v, a):
    """acc = max(acc, v) where a (a mask, or True for all), in place."""
    if a is True:
        np.maximum(acc, v, out=acc)
    else:
        np.copyto(acc, np.maximum(acc, v), where=a)


@dataclass
class MetricSettings:
    """Thresholds of the metrics and of divergence (from ``metrics`` and ``sim``)."""

    xte_band: float  #: settling band on |dy| [m]
    s_band: float  #: convergence band on |s| [rad]
    steady_after: float  #: start of the steady-state window [s]
    reversal_deadband: float  #: [rad]
    diverge_xte: float  #: |dy| beyond which a replicate has diverged [m]
    diverge_r: float  #: |r| beyond which a replicate has diverged [rad/s]


class Metrics:
    """Running metrics of a batch of N replicates."""

    def __init__(self, N, ship, track, ms: MetricSettings, uses_eso: bool, sway: bool = False):
        self.N, self.ship, self.track, self.ms, self.sway = N, ship, track, ms, sway
        self.diverge_xte, self.diverge_r, self.uses_eso = ms.diverge_xte, ms.diverge_r, uses_eso
        z = lambda: np.zeros(N)  # noqa: E731
        self.alive = np.ones(N, bool)
        self.reason = np.zeros(N, int)
        self.done = np.zeros(N, bool)
        self.t_done = np.full(N, np.nan)
        self.t_div = np.full(N, np.nan)
        self.T, self.T_st = z(), z()
        self.dy2, self.dymax, self.iae, self.dy2_st, self.dymax_st = z(), z(), z(), z(), z()
        self.t_out, self.last_out = z(), np.zeros(N, bool)
        self.e12, self.dmax, self.d2, self.cmax, self.travel = z(), z(), z(), z(), z()
        self.rev, self.dir, self.ext = z(), z(), None
        self.t_angle, self.t_rate = z(), z()
        self.s_out, self.s_last_out, self.has_s = z(), np.zeros(N, bool), False
        self.eso2 = z()
        self.beta2, self.beta_max, self.loss_max = z(), z(), z()
        self.prev_delta, self.prev_dpsi, self.turns = None, None, z()
        self.sigma = np.zeros(N)
        self.t = 0.0

    def update(self, sig, dt):
        """Add the instant t = sig.t; returns the replicates to freeze (newly diverged or done)."""
        a = self.alive
        t = sig.t
        self.t = t
        dy, delta, e1 = sig.dy, sig.delta, sig.e1
        dpsi = sig.psi - sig.psi_p
        # -- divergence -------------------------------------------------------------------
        if self.prev_dpsi is None:
            self.prev_dpsi, self.prev_delta, self.ext = dpsi, delta.copy(), delta.copy()
        self.turns += wrap(dpsi - self.prev_dpsi)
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
            self.t_div[new] = t
            self.alive = a & ~new
        if self.alive.all():
            a, wgt = True, dt  # the common case: a scalar mask and weight
        else:
            a = self.alive
            wgt = np.where(a, dt, 0.0)
        self.T += wgt
        # -- tracking ---------------------------------------------------------------------
        dy2 = dy * dy
        self.dy2 += wgt * dy2
        self.iae += wgt * ady
        _max_into(self.dymax, ady, a)
        if t >= self.ms.steady_after:
            self.T_st += wgt
            self.dy2_st += wgt * dy2
            _max_into(self.dymax_st, ady, a)
        out = a & (ady > self.ms.xte_band)
        np.copyto(self.t_out, t, where=out)
        np.copyto(self.last_out, out, where=a)
        self.e12 += wgt * e1 * e1
        # -- rudder -----------------------------------------------------------------------
        sh = self.ship
        ad = np.abs(delta)
        _max_into(self.dmax, ad, a)
        _max_into(self.cmax, np.abs(sig.delta_E), a)
        self.d2 += wgt * delta * delta
        step = np.abs(delta - self.prev_delta)
        self.travel += step if a is True else step * a
        self.t_angle += wgt * (ad >= 0.99 * sh.delta_max)
        if sh.T_E > 0:
            self.t_rate += wgt * (np.abs(sig.delta_dot) >= 0.99 * sh.rate_max)
        db = self.ms.reversal_deadband
        up = delta > self.ext + db
        down = delta < self.ext - db
        flip = a & (((self.dir > 0) & down) | ((self.dir < 0) & up))
        self.rev += flip
        newdir = np.where(a & up & (self.dir <= 0), 1.0, np.where(a & down & (self.dir >= 0), -1.0, self.dir))
        extend = ((newdir > 0) & (delta > self.ext)) | ((newdir < 0) & (delta < self.ext))
        self.ext = np.where(a & ((newdir != self.dir) | extend), delta, self.ext)
        self.dir = newdir
        # -- sliding variable and observer ------------------------------------------------
        s = sig.extras.get("s")
        if s is not None:
            self.has_s = True
            sout = a & (np.abs(s) > self.ms.s_band)
            np.copyto(self.s_out, t, where=sout)
            np.copyto(self.s_last_out, sout, where=a)
        if self.uses_eso:
            err = sig.h_hat - (sig.r_dot - self.ship.b * delta)
            self.eso2 += wgt * err * err
        if self.sway:
            beta = np.arctan2(-sig.v, sig.u)
            self.beta2 += wgt * beta * beta
            _max_into(self.beta_max, np.abs(beta), a)
            _max_into(self.loss_max, 1 - np.hypot(sig.u, sig.v) / self.ship.U, a)
        np.copyto(self.prev_delta, delta)
        self.prev_dpsi = dpsi
        np.copyto(self.sigma, sig.frame.sigma, where=a)
        # -- track completed ----------------------------------------------------------------
        freeze = new
        if np.isfinite(self.track.sigma_end):
            done = a & (sig.frame.sigma >= self.track.sigma_end)
            if done.any():
                self.done |= done
                self.t_done[done] = t
                self.alive = self.alive & ~done
                freeze = freeze | done
        return freeze

    def result(self) -> dict:
        """Per-replicate metrics (arrays (N,)), units in the names."""
        T = np.where(self.T > 0, self.T, np.nan)
        Tst = np.where(self.T_st > 0, self.T_st, np.nan)
        deg = np.rad2deg
        nan = np.full(self.N, np.nan)
        r = {
            "xte_rms_m": np.sqrt(self.dy2 / T),
            "xte_max_m": self.dymax,
            "xte_iae_m_s": self.iae,
            "xte_rms_steady_m": np.sqrt(self.dy2_st / Tst),
            "xte_max_steady_m": np.where(self.T_st > 0, self.dymax_st, np.nan),
            "settling_time_s": np.where(self.last_out, np.nan, self.t_out),
            "heading_err_rms_deg": deg(np.sqrt(self.e12 / T)),
            "rudder_max_deg": deg(self.dmax),
            "rudder_rms_deg": deg(np.sqrt(self.d2 / T)),
            "rudder_cmd_max_deg": deg(self.cmax),
            "rudder_travel_deg": deg(self.travel),
            "rudder_reversals": self.rev.copy(),
            "frac_angle_limit": self.t_angle / T,
            "frac_rate_limit": self.t_rate / T if self.ship.T_E > 0 else nan,
            "s_conv_time_s": np.where(self.s_last_out, np.nan, self.s_out) if self.has_s else nan,
            "eso_err_rms": np.sqrt(self.eso2 / T) if self.uses_eso else nan,
            **(
                {
                    "drift_rms_deg": deg(np.sqrt(self.beta2 / T)),
                    "drift_max_deg": deg(self.beta_max),
                    "speed_loss_max_pct": 100 * self.loss_max,
                }
                if self.sway
                else {}
            ),
            "progress_m": self.track.arclength(self.sigma),
            "duration_s": np.where(self.reason > 0, self.t_div, np.where(self.done, self.t_done, self.t)),
        }
        div = self.reason > 0
        for key, v in r.items():
            if key != "duration_s":
                r[key] = np.where(div, np.nan, v)
        r["status"] = np.where(div, "diverged", np.where(self.done, "done", "ok"))
        r["diverged_reason"] = np.array(REASONS, dtype=object)[self.reason]
        r["t_diverged_s"] = self.t_div.copy()
        return r
