r"""Wave filters: the autopilot's feedback without the wave-frequency motion.

A real autopilot does not fight the first-order wave yaw (a fraction of a degree at ~0.5-1 rad/s
that the rudder cannot cancel): it filters it out of its feedback (Fossen 2011, §11.3).  Every
filter takes the measured heading and yaw rate at each autopilot sample and returns the
low-frequency estimates the guidance, the ESO and the controller use.

``kalman``: the Kalman wave filter on the linear wave-response + Nomoto + bias model::

    xi_1' = xi_2,   xi_2' = -w0^2 xi_1 - 2 lam w0 xi_2 + s_w w_w       (WF yaw xi_1 [rad], rate xi_2)
    psi'  = r,      r' = -r / T + (K / T)(delta + b) + s_r w_r          (Nomoto, the design model)
    b'    = s_b w_b                                                     (rudder bias: slow loads)
    y     = (psi + xi_1 + v_psi,  r + xi_2 + v_r)                        (compass, rate gyro)

discretised exactly at the sample time (zero-order hold on delta, Van Loan for the process
noise) with the steady-state gain of the discrete Riccati equation.  w0 [rad/s] is the peak
encounter frequency of the sea on the nominal course, lam = 0.1, s_w is set so that the model's
WF yaw variance s_w^2 / (4 lam w0^3) equals the sea's (``sea`` transfer at the nominal
direction); s_r = 1e-5 rad/s^2/sqrt(Hz) and s_b = 2e-3 rad/sqrt(s) [choices]: the bias has to
follow the slowly varying wave drift (periods of minutes, a few degrees of rudder), and with
s_b = 1e-5 the filter learns it so slowly that its heading estimate lags by degrees (measured:
heading error RMS 3.7 deg instead of 0.6 deg at Hs = 3 m).  The measurement noises are the
sensors' (floored at 0.01 deg, 0.001 deg/s).

``notch``: a notch at w0 (damping 0.1 of the zeros, 1 of the poles: 20 dB deep and wide, since
the encounter frequency moves with the heading) in series with a first-order low-pass at w0 / 3
on heading and rate, discretised by Tustin's rule with prewarping at w0.

``none`` (no filter object): the measurements as they are.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm, solve_discrete_are

from .batchmath import matvec

HEADING_FLOOR = np.deg2rad(0.01)  #: rad
RATE_FLOOR = np.deg2rad(0.001)  #: rad/s


def discretise(A, B, Qc, Ts):
    """(Phi, Gamma, Qd) of x' = A x + B u + w, E[w w'] = Qc delta(t), over Ts (Van Loan 1978)."""
    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n], M[:n, n:], M[n:, n:] = -A, Qc, A.T
    V = expm(M * Ts)
    Phi = V[n:, n:].T
    Qd = Phi @ V[:n, n:]
    W = np.zeros((n + 1, n + 1))
    W[:n, :n], W[:n, n] = A, B
    Gamma = expm(W * Ts)[:n, n]
    return Phi, Gamma, 0.5 * (Qd + Qd.T)


class KalmanWaveFilter:
    """Steady-state Kalman wave filter (module doc) for design ship gain K [1/s], time constant
    T [s], peak encounter frequency w0 [rad/s], WF yaw std psi_w_std [rad], sample time Ts [s] and
    the sensors' noise stds (heading [rad], rate [rad/s])."""

    lam, s_r, s_b = 0.1, 1e-5, 2e-3

    def __init__(self, K, T, w0, psi_w_std, Ts, heading_std, rate_std):
        lam = self.lam
        s_w = max(psi_w_std, 1e-6) * np.sqrt(4 * lam * w0**3)
        A = np.zeros((5, 5))
        A[0, 1] = 1.0
        A[1, 0], A[1, 1] = -(w0**2), -2 * lam * w0
        A[2, 3] = 1.0
        A[3, 3], A[3, 4] = -1 / T, K / T
        B = np.array([0.0, 0.0, 0.0, K / T, 0.0])
        Qc = np.diag([0.0, s_w**2, 0.0, self.s_r**2, self.s_b**2])
        self.Phi, self.Gamma, self.Qd = discretise(A, B, Qc, Ts)
        self.C = np.array([[1.0, 0, 1, 0, 0], [0, 1.0, 0, 1, 0]])
        self.R = np.diag([max(heading_std, HEADING_FLOOR) ** 2, max(rate_std, RATE_FLOOR) ** 2])
        P = solve_discrete_are(self.Phi.T, self.C.T, self.Qd, self.R)  # a-priori covariance
        self.P_prior = P
        self.S = self.C @ P @ self.C.T + self.R  # innovation covariance
        self.gain = P @ self.C.T @ np.linalg.inv(self.S)
        self.P_post = (np.eye(5) - self.gain @ self.C) @ P
        self.x = None
        self.innovation = None

    def update(self, psi_m, r_m):
        """Correct with the measurements of this sample; returns (psi_hat, r_hat) (LF)."""
        y = np.stack((psi_m, r_m))
        if self.x is None:  # start: all measured motion is low-frequency
            self.x = np.zeros((5, psi_m.shape[0]))
            self.x[2], self.x[3] = psi_m, r_m
        self.innovation = y - matvec(self.C, self.x)
        self.x = self.x + matvec(self.gain, self.innovation)
        return self.x[2], self.x[3]

    def predict(self, delta):
        """To the next sample, with the rudder angle delta [rad] held."""
        self.x = matvec(self.Phi, self.x) + self.Gamma[:, None] * delta


class Biquad:
    """y = (b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2) on batch rows (a0 = 1)."""

    def __init__(self, b, a):
        self.b, self.a = b, a
        self.mem = None

    def __call__(self, x):
        if self.mem is None:  # at rest at the first value (unit DC gain)
            g = sum(self.b) / (1 + self.a[0] + self.a[1])
            self.mem = [x.copy(), x.copy(), g * x, g * x]
        x1, x2, y1, y2 = self.mem
        y = self.b[0] * x + self.b[1] * x1 + self.b[2] * x2 - self.a[0] * y1 - self.a[1] * y2
        self.mem = [x, x1, y, y1]
        return y


def tustin(num, den, Ts, w_warp):
    """Second-order s-domain (num, den) coefficients of (s^2, s, 1) to a Biquad, prewarped at w_warp."""
    c = w_warp / np.tan(w_warp * Ts / 2)
    n0, n1, n2 = num
    d0, d1, d2 = den
    B = np.array([n0 * c * c + n1 * c + n2, 2 * (n2 - n0 * c * c), n0 * c * c - n1 * c + n2])
    A = np.array([d0 * c * c + d1 * c + d2, 2 * (d2 - d0 * c * c), d0 * c * c - d1 * c + d2])
    return Biquad(tuple(B / A[0]), tuple(A[1:] / A[0]))


def tustin_lowpass(wc, Ts, w_warp):
    """First-order low-pass wc / (s + wc) as a Biquad (its second-order terms zero)."""
    c = w_warp / np.tan(w_warp * Ts / 2)
    return Biquad((wc / (c + wc), wc / (c + wc), 0.0), ((wc - c) / (c + wc), 0.0))


class NotchWaveFilter:
    """Notch at w0 [rad/s] and a first-order low-pass at w0 / 3 on heading and rate (module doc)."""

    def __init__(self, w0, Ts):
        notch = ((1.0, 2 * 0.1 * w0, w0 * w0), (1.0, 2 * 1.0 * w0, w0 * w0))
        self.chains = [[tustin(*notch, Ts, w0), tustin_lowpass(w0 / 3, Ts, w0)] for _ in range(2)]

    def update(self, psi_m, r_m):
        out = []
        for v, chain in zip((psi_m, r_m), self.chains, strict=True):
            for f in chain:
                v = f(v)
            out.append(v)
        return tuple(out)

    def predict(self, delta):
        pass
