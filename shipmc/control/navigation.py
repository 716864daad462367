r"""Position filter: the autopilot's position and ground velocity, from GNSS fixes and dead reckoning.

An autopilot does not know the ship's true ground velocity; a track-control system estimates it.
This filter dead-reckons with the (wave-filtered) heading and the nominal speed and corrects with
each GNSS fix, estimating the set c: the slowly varying ground velocity the heading does not
explain (current, wave drift, sideslip).  Per axis (north, east), vectorised over the batch::

    predict, every autopilot sample Ts    p^ <- p^ + Ts (U (cos psi^, sin psi^) + c^)        [m]
    correct, at each GNSS fix z           nu = z - p^,   p^ <- p^ + k_p nu,   c^ <- c^ + k_c nu / dt_p
    what the guidance is given            position p^ [m], ground velocity U (cos psi^, sin psi^) + c^ [m/s]

with k_p = 2 zeta omega_n dt_p and k_c = (omega_n dt_p)^2 (an alpha-beta filter whose estimation
error has the critically damped (zeta = 1) second-order dynamics of natural frequency omega_n =
``sensors.position_filter_wn``; dt_p the GNSS update period).  Fix noise faster than omega_n is
smoothed; the slow (Gauss-Markov) GNSS error is not: it moves the estimate as it moves the fix.
Modelling choices: the speed through the water is the nominal U (a speed log); the estimate
starts at the first fix with c^ = 0, so a current or drift is learnt over about 2/omega_n.

With a receiver that outputs its Doppler ground velocity (``sensors.velocity_std`` > 0,
:class:`VelocityAidedFilter`), the set is measured at every fix, z_v - U (cos psi^, sin psi^), and
the filter is a steady-state Kalman filter per axis on the state (p, c) with both measurements::

    p(t + dt_p) = p + dt_p (U (cos psi^, sin psi^) + c) + w_p,   c(t + dt_p) = c + w_c
    z_p = p + n_p,   z_v - U (cos psi^, sin psi^) = c + n_v

Q = dt_p diag(q_p^2, q_c^2), R = diag(sigma_p^2, sigma_v^2) with sigma_p^2, sigma_v^2 the fixes'
white and slow variances summed; q_c = 0.005 m/s/sqrt(s) [choice: the set's change along the
paper's track, the wave drift's 0.1 -> 0.43 m/s over about 350 s] and q_p = 0.1 m/sqrt(s) [choice:
what the dead reckoning misses between fixes, the speed log's error and the WF sway]; the gain is
the discrete Riccati equation's at dt_p.  With the default sensors the set's estimate lags by
about 10 s (sigma_v sqrt(dt_p) / q_c), against 2/omega_n = 40 s without the velocity.  The
estimate starts at the first fix, with c^ from the first velocity.

=========  ======  ==========================================
name       unit    meaning
=========  ======  ==========================================
U          m/s     nominal speed through the water
omega_n    rad/s   filter bandwidth (``sensors.position_filter_wn``)
dt_p       s       GNSS update period (``sensors.position_period``)
Ts         s       autopilot sample time (``sim.Ts``)
sigma_p    m       the fix's position error, white and slow (``sensors.position_std``, ``position_gm_std``)
sigma_v    m/s     the fix's velocity error, white and slow (``sensors.velocity_std``, ``velocity_gm_std``)
q_p, q_c           the model's position and set random walks [m/sqrt(s), m/s/sqrt(s)]
=========  ======  ==========================================
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_discrete_are

#: the velocity-aided filter's model: random walks of the position [m/sqrt(s)] and the set [m/s/sqrt(s)]
Q_POSITION, Q_SET = 0.1, 0.005


class PositionFilter:
    def __init__(self, U: float, Ts: float, dt_p: float, omega_n: float, zeta: float = 1.0):
        self.U, self.Ts = U, Ts
        self.k_p = min(2 * zeta * omega_n * dt_p, 1.0)
        self.k_c = (omega_n * dt_p) ** 2
        self.dt_p = dt_p
        self.p = self.c = None  #: estimated position and set, (2, N) [m], [m/s]

    def update(self, x_m, y_m, psi_hat, fresh: bool):
        """(x^, y^, vx^, vy^) at this autopilot sample from the held fix (x_m, y_m) [m], ``fresh``
        if it arrived at this sample, and the autopilot's heading psi_hat [rad]."""
        dr = self.U * np.stack([np.cos(psi_hat), np.sin(psi_hat)])
        if self.p is None:
            self.p, self.c = np.stack([x_m, y_m]), np.zeros_like(dr)
        else:
            self.p = self.p + self.Ts * (dr + self.c)
            if fresh:
                nu = np.stack([x_m, y_m]) - self.p
                self.p = self.p + self.k_p * nu
                self.c = self.c + (self.k_c / self.dt_p) * nu
        v = dr + self.c
        return self.p[0], self.p[1], v[0], v[1]


class VelocityAidedFilter:
    """The position filter with the receiver's ground velocity (module doc): a steady-state Kalman
    filter per axis on position and set, from the position fix and the velocity fix."""

    def __init__(self, U: float, Ts: float, dt_p: float, sigma_p: float, sigma_v: float):
        self.U, self.Ts = U, Ts
        Phi = np.array([[1.0, dt_p], [0.0, 1.0]])
        Q = dt_p * np.diag([Q_POSITION**2, Q_SET**2])
        R = np.diag([max(sigma_p, 1e-3) ** 2, max(sigma_v, 1e-4) ** 2])
        P = solve_discrete_are(Phi.T, np.eye(2), Q, R)  # the prior's steady covariance
        self.K = P @ np.linalg.inv(P + R)  #: gain on the innovations (position, set)
        self.p = self.c = None  #: estimated position and set, (2, N) [m], [m/s]

    def update(self, x_m, y_m, psi_hat, fresh: bool, v_m):
        """(x^, y^, vx^, vy^) at this autopilot sample from the held fix (x_m, y_m) [m] and its
        ground velocity ``v_m`` (vx_m, vy_m) [m/s], ``fresh`` if they arrived at this sample, and
        the autopilot's heading psi_hat [rad]."""
        dr = self.U * np.stack([np.cos(psi_hat), np.sin(psi_hat)])
        if self.p is None:
            self.p, self.c = np.stack([x_m, y_m]), np.stack(v_m) - dr
        else:
            self.p = self.p + self.Ts * (dr + self.c)
            if fresh:
                nu_p, nu_c = np.stack([x_m, y_m]) - self.p, np.stack(v_m) - dr - self.c
                K = self.K
                self.p = self.p + K[0, 0] * nu_p + K[0, 1] * nu_c
                self.c = self.c + K[1, 0] * nu_p + K[1, 1] * nu_c
        v = dr + self.c
        return self.p[0], self.p[1], v[0], v[1]
