r"""Metrics accumulated while integrating (no trajectories kept).

Every sample instant t_k (each step in continuous mode, each autopilot sample in sampled
mode) adds to running sums; RMS values are means over the instants, IAE = sum |dy| dt.

The score starts after a run-in (``metrics.run_in`` [s], null: min(150 s, sim.duration / 4)): the
sea builds up over ``waves.ramp`` while every filter, observer and integrator starts from zero,
and the start-up transient that follows (on the default job the ensemble-mean error peaks near
90 s and is 5.6 m at 150 s, through zero by 180 s: ``api.ensemble``, docs/notes/autopilot-pass.md)
is the start's response, not the controller's steady tracking.  Every column below counts
instants t >= run_in only, except the start-up responses (settling and sliding-surface
convergence times, from t = 0), progress and the status columns.
The run-in is a modelling choice of the benchmark, documented rather than hidden: the start-up
response has its own cell (``start=offset``, which scores from t = 0, as ``scenario=paper`` does).

==========================  =======  ==========================================================
column                      unit     definition
==========================  =======  ==========================================================
xte_rms_m, xte_max_m        m        RMS and max |dy| over the scored run
xte_iae_m_s                 m s      integral of |dy|
xte_rms_steady_m, _max_     m        the same over t >= metrics.steady_after
xte_locked_m, xte_random_m  m        RMS of the track-locked part of dy (the job's ensemble mean at each instant)
                                     and of the rest (:func:`xte_split`, on a 1 s grid; job-level)
settling_time_s             s        last time |dy| > metrics.xte_band (NaN: still outside at the end; 0: never)
heading_err_rms_deg         deg      RMS of e1 = psi - psi_d
rudder_max_deg, _rms_       deg      max and RMS of the rudder angle delta
rudder_cmd_max_deg          deg      max |delta_E| (commanded, before the limits)
rudder_travel_deg           deg      integral of |delta'| (total variation of delta)
rudder_reversals            -        direction changes of delta by more than the deadband
frac_angle_limit            -        fraction of time with |delta| >= 99% of delta_max
frac_rate_limit             -        fraction of time with |delta'| >= 99% of the rate limit
s_conv_time_s               s        last time |s| > s_band          (controllers with a sliding variable)
eso_err_rms                 rad/s^2  RMS of z3 - h, h = r' - b0 delta the true total disturbance  (with an ESO)
drift_rms_deg, _max_        deg      RMS and max |beta| of the drift angle beta = atan2(-v, u)   (3-DOF plants)
speed_loss_max_pct          %        max of 1 - sqrt(u^2 + v^2) / U, U the approach speed      (3-DOF plants)
progress_m                  m        along-track distance reached
duration_s                  s        time simulated (to completion or divergence)
status                      -        ok, done (track completed), diverged
diverged_reason             -        nonfinite, xte, yaw_rate, circling
t_diverged_s                s        time the divergence was detected
==========================  =======  ==========================================================

A diverged replicate keeps only its status columns; its performance columns are NaN so that it
can never be averaged in.  A column marked with the plants or controllers it needs is left out of
a job where it does not apply (NaN in it means "not reached", never "not applicable").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: every metric of a job (:meth:`Metrics.result`, and the split of :func:`xte_split` over the
#: job's replicates), in its column order: name (unit in it) -> (label with
#: the unit, for tables and figures; whether a job's printed summary shows it).  The one list of
#: metric names: tables, figures and the summary take their labels and selections from here.
CATALOGUE = {
    "xte_rms_m": ("cross-track RMS [m]", True),
    "xte_max_m": ("max cross-track error [m]", True),
    "xte_iae_m_s": ("cross-track IAE [m s]", False),
    "xte_rms_steady_m": ("steady cross-track RMS [m]", True),
    "xte_max_steady_m": ("steady max cross-track error [m]", False),
    "xte_locked_m": ("track-locked cross-track RMS [m]", False),  # the job's, not one batch's
    "xte_random_m": ("random cross-track RMS [m]", False),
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


#: the catalogue's named selections: the tracking and rudder-wear metrics the tuning reports and
#: the comparison tables (pipelines.tune, compare); the metrics the integration step must not change
#: (pipelines.bench --accuracy, fused: counts and threshold times jump by whole units with any
#: change and are left out)
TRACKING_AND_WEAR = ("xte_rms_m", "rudder_travel_deg", "rudder_reversals", "frac_rate_limit", "heading_err_rms_deg")
STEP_INVARIANT = ("xte_rms_m", "xte_max_m", "heading_err_rms_deg", "rudder_max_deg", "rudder_travel_deg")


def label(metric: str) -> str:
    """The metric's label with its unit (the name itself for a column not in the catalogue)."""
    return CATALOGUE[metric][0] if metric in CATALOGUE else metric


#: the run-in when metrics.run_in is null: 150 s, or a quarter of a run shorter than 600 s
RUN_IN = 150.0


def run_in(setting, duration: float) -> float:
    """The run-in [s] not scored: ``metrics.run_in`` (``setting``) of a run of ``duration`` [s]."""
    return float(setting) if setting is not None else min(RUN_IN, duration / 4)


#: the steady-state window's start when metrics.steady_after is null: 300 s (the paper's
#: transient is over by then on its track), or half the run if the run is shorter than 600 s
STEADY_AFTER = 300.0


def steady_after(setting, duration: float) -> float:
    """The start [s] of the steady-state window: ``metrics.steady_after`` (``setting``) of a run
    of ``duration`` [s]."""
    return float(setting) if setting is not None else min(STEADY_AFTER, duration / 2)


def _max_into(acc, v, a):
    """acc = max(acc, v) where a (a mask, or True for all), in place."""
    if a is True:
        np.maximum(acc, v, out=acc)
    else:
        np.copyto(acc, np.maximum(acc, v), where=a)


#: the interval of the cross-track errors kept for the job's :func:`xte_split` [s] (8 bytes per
#: replicate and kept instant: 4.8 kB a replicate of the default job, 48 MB for 10,000)
SPLIT_EVERY_S = 1.0


def xte_split(dy: np.ndarray, live: np.ndarray, counted: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each replicate's cross-track error split into its track-locked part, the ensemble mean over
    the counted replicates at each instant m(t) (what every replicate of the cell does alike: the
    track's geometry, the sea's mean drift along it, the start-up), and its random part, dy_i(t) -
    m(t).  ``dy`` (n_t, n) [m] on a common time grid, ``live`` (n_t, n) 1 while a replicate was
    integrated, ``counted`` (n,) the replicates that did not diverge.  Returns per replicate the RMS
    over its live instants of m and of dy_i - m [m] (NaN where not counted).  Over the counted
    replicates, live throughout, the mean of the squares of the two parts is the mean square dy
    exactly (at each instant mean_i dy_i^2 = m^2 + mean_i (dy_i - m)^2).  m is estimated from the
    n replicates: its mean square exceeds the true locked part's by about random^2 / n (0.4 m^2 at
    5 m random and 64 replicates)."""
    use = (live > 0) & counted[None, :]
    n = use.sum(axis=1)
    m = np.where(n > 0, np.where(use, dy, 0.0).sum(axis=1) / np.maximum(n, 1), np.nan)
    k = use.sum(axis=0)

    def rms(e):
        return np.where(k > 0, np.sqrt(np.where(use, e * e, 0.0).sum(axis=0) / np.maximum(k, 1)), np.nan)

    return rms(np.broadcast_to(m[:, None], dy.shape)), rms(dy - m[:, None])


@dataclass
class MetricSettings:
    """Thresholds of the metrics and of divergence (from ``metrics`` and ``sim``)."""

    xte_band: float  #: settling band on |dy| [m]
    s_band: float  #: convergence band on |s| [rad]
    steady_after: float  #: start of the steady-state window [s]
    run_in: float  #: time not scored at the start [s]
    reversal_deadband: float  #: [rad]
    diverge_xte: float  #: |dy| beyond which a replicate has diverged [m]
    diverge_r: float  #: |r| beyond which a replicate has diverged [rad/s]


class Metrics:
    """Running metrics of a batch of N replicates: accumulators only (``shipmc.simulation.monitor`` decides
    which replicates are counted at each instant)."""

    def __init__(self, N, ship, track, ms: MetricSettings, uses_eso: bool, sway: bool = False):
        self.N, self.ship, self.track, self.ms, self.sway, self.uses_eso = N, ship, track, ms, sway, uses_eso
        z = lambda: np.zeros(N)  # noqa: E731
        self.t_counted, self.t_counted_steady = z(), z()  #: time counted, all and in the steady window [s]
        self.sum_dy2, self.sum_dy2_steady, self.sum_abs_dy = z(), z(), z()  #: integrals of dy^2, |dy| dt
        self.dy_max, self.dy_max_steady = z(), z()
        self.t_outside, self.last_outside = z(), np.zeros(N, bool)  #: settling: last time |dy| > band
        self.sum_e1_sq, self.sum_delta_sq = z(), z()
        self.delta_max, self.delta_E_max, self.travel = z(), z(), z()
        self.reversals, self.direction, self.extremum = z(), z(), None  #: rudder reversals, deadband
        self.t_at_angle_limit, self.t_at_rate_limit = z(), z()
        self.s_outside, self.s_last_outside, self.has_s = z(), np.zeros(N, bool), False
        self.sum_eso_err_sq = z()
        self.sum_beta_sq, self.beta_max, self.speed_loss_max = z(), z(), z()
        self.prev_delta = None
        self.sigma = np.zeros(N)  #: track parameter reached
        self.t = 0.0
        self.k = -1  #: the sample instant's number
        self.every = None  #: the sample instants between two kept errors (SPLIT_EVERY_S / dt)
        self.dy_kept = []  #: dy every SPLIT_EVERY_S in the scored run, NaN where not integrated

    def update(self, sig, dt, counted):
        """Add the instant t = sig.t over the replicates ``counted`` (a mask, or True for all);
        ``sig.live`` is 1 where a replicate is integrated (0: frozen, diverged or done before)."""
        t = self.t = sig.t
        self.k += 1
        dy, delta, e1 = sig.dy, sig.delta, sig.e1
        if self.prev_delta is None:
            self.prev_delta, self.extremum = delta.copy(), delta.copy()
        ady = np.abs(dy)
        # -- the start-up responses: from t = 0 -----------------------------------------------
        out = counted & (ady > self.ms.xte_band)
        np.copyto(self.t_outside, t, where=out)
        np.copyto(self.last_outside, out, where=counted)
        s = sig.extras.get("s")
        if s is not None:
            self.has_s = True
            sout = counted & (np.abs(s) > self.ms.s_band)
            np.copyto(self.s_outside, t, where=sout)
            np.copyto(self.s_last_outside, sout, where=counted)
        np.copyto(self.sigma, sig.frame.sigma, where=counted)
        if t < self.ms.run_in:  # not scored: only the rudder's direction is followed, for the reversals
            self._reversals(delta, counted, False)
            np.copyto(self.prev_delta, delta)
            return
        # -- the score: from the run-in on ----------------------------------------------------
        a = counted
        wgt = dt if a is True else np.where(a, dt, 0.0)
        self.t_counted += wgt
        # -- tracking ---------------------------------------------------------------------
        dy2 = dy * dy
        self.sum_dy2 += wgt * dy2
        self.sum_abs_dy += wgt * ady
        _max_into(self.dy_max, ady, a)
        if self.every is None:
            self.every = max(1, round(SPLIT_EVERY_S / dt))
        if self.k % self.every == 0:  # the instants a 1 s Trace keeps
            self.dy_kept.append(np.where(sig.live > 0, dy, np.nan))
        if t >= self.ms.steady_after:
            self.t_counted_steady += wgt
            self.sum_dy2_steady += wgt * dy2
            _max_into(self.dy_max_steady, ady, a)
        self.sum_e1_sq += wgt * e1 * e1
        # -- rudder -----------------------------------------------------------------------
        sh = self.ship
        ad = np.abs(delta)
        _max_into(self.delta_max, ad, a)
        _max_into(self.delta_E_max, np.abs(sig.delta_E), a)
        self.sum_delta_sq += wgt * delta * delta
        step = np.abs(delta - self.prev_delta)
        self.travel += step if a is True else step * a
        self.t_at_angle_limit += wgt * (ad >= 0.99 * sh.delta_max)
        if sh.T_E > 0:
            self.t_at_rate_limit += wgt * (np.abs(sig.delta_dot) >= 0.99 * sh.rate_max)
        self._reversals(delta, counted, a)
        # -- observer and drift -----------------------------------------------------------
        if self.uses_eso:
            err = sig.h_hat - (sig.r_dot - self.ship.b * delta)
            self.sum_eso_err_sq += wgt * err * err
        if self.sway:
            beta = np.arctan2(-sig.v, sig.u)
            self.sum_beta_sq += wgt * beta * beta
            _max_into(self.beta_max, np.abs(beta), a)
            _max_into(self.speed_loss_max, 1 - np.hypot(sig.u, sig.v) / self.ship.U, a)
        np.copyto(self.prev_delta, delta)

    def _reversals(self, delta, counted, scored):
        """Follow the rudder's direction over the replicates ``counted``; count a change of it beyond
        the deadband where ``scored`` (a mask, True or False)."""
        db = self.ms.reversal_deadband
        up = delta > self.extremum + db
        down = delta < self.extremum - db
        self.reversals += scored & (((self.direction > 0) & down) | ((self.direction < 0) & up))
        c = counted
        newdir = np.where(
            c & up & (self.direction <= 0), 1.0, np.where(c & down & (self.direction >= 0), -1.0, self.direction)
        )
        extend = ((newdir > 0) & (delta > self.extremum)) | ((newdir < 0) & (delta < self.extremum))
        self.extremum = np.where(c & ((newdir != self.direction) | extend), delta, self.extremum)
        self.direction = newdir

    def kept_dy(self) -> np.ndarray:
        """The kept cross-track errors, (n_t, N) [m], NaN where a replicate was not integrated."""
        return np.array(self.dy_kept).reshape(-1, self.N)

    def result(self, monitor) -> dict:
        """Per-replicate metrics (arrays (N,)), units in the names, with the status columns of
        ``monitor`` (``shipmc.simulation.monitor.Monitor``); a diverged replicate's metrics are NaN."""
        T = np.where(self.t_counted > 0, self.t_counted, np.nan)
        Tst = np.where(self.t_counted_steady > 0, self.t_counted_steady, np.nan)
        deg = np.rad2deg
        nan = np.full(self.N, np.nan)
        mon = monitor
        r = {
            "xte_rms_m": np.sqrt(self.sum_dy2 / T),
            "xte_max_m": self.dy_max,
            "xte_iae_m_s": self.sum_abs_dy,
            "xte_rms_steady_m": np.sqrt(self.sum_dy2_steady / Tst),
            "xte_max_steady_m": np.where(self.t_counted_steady > 0, self.dy_max_steady, np.nan),
            "settling_time_s": np.where(self.last_outside, np.nan, self.t_outside),
            "heading_err_rms_deg": deg(np.sqrt(self.sum_e1_sq / T)),
            "rudder_max_deg": deg(self.delta_max),
            "rudder_rms_deg": deg(np.sqrt(self.sum_delta_sq / T)),
            "rudder_cmd_max_deg": deg(self.delta_E_max),
            "rudder_travel_deg": deg(self.travel),
            "rudder_reversals": self.reversals.copy(),
            "frac_angle_limit": self.t_at_angle_limit / T,
            "frac_rate_limit": self.t_at_rate_limit / T if self.ship.T_E > 0 else nan,
            # a controller without a sliding variable or an ESO has no such column: "does not
            # apply" (a dash in the tables), not "never reached"
            **({"s_conv_time_s": np.where(self.s_last_outside, np.nan, self.s_outside)} if self.has_s else {}),
            **({"eso_err_rms": np.sqrt(self.sum_eso_err_sq / T)} if self.uses_eso else {}),
            **(
                {
                    "drift_rms_deg": deg(np.sqrt(self.sum_beta_sq / T)),
                    "drift_max_deg": deg(self.beta_max),
                    "speed_loss_max_pct": 100 * self.speed_loss_max,
                }
                if self.sway
                else {}
            ),
            "progress_m": self.track.arclength(self.sigma),
            "duration_s": np.where(mon.reason > 0, mon.t_diverged, np.where(mon.done, mon.t_done, mon.t)),
        }
        div = mon.reason > 0
        for key, v in r.items():
            if key != "duration_s":
                r[key] = np.where(div, np.nan, v)
        return {**r, **mon.result()}
