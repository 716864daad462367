r"""Wave filters: the autopilot's feedback without the wave-frequency motion.

A real autopilot does not fight the first-order wave yaw (a fraction of a degree at ~0.5-1 rad/s
that the rudder cannot cancel): it filters it out of its feedback (Fossen 2011, §11.3).  Every
filter takes the measured heading and yaw rate at each autopilot sample and returns the
low-frequency estimates the guidance, the ESO and the controller use.

``kalman``: the Kalman wave filter on the linear wave-response + Nomoto + bias model::

    xi_1' = xi_2,   xi_2' = -omega_e^2 xi_1 - 2 lam omega_e xi_2 + s_w w_w       (WF yaw xi_1 [rad], rate xi_2)
    psi'  = r,      r' = -r / T + (K / T)(delta + b) + s_r w_r          (Nomoto, the design model)
    b'    = s_b w_b                                                     (rudder bias: slow loads)
    y     = (psi + xi_1 + v_psi,  r + xi_2 + v_r)                        (compass, rate gyro)

discretised exactly at the sample time (zero-order hold on delta, Van Loan for the process
noise) with the steady-state gain of the discrete Riccati equation.  omega_e [rad/s] is the peak
encounter frequency of the sea on the nominal course, lam = 0.1, s_w is set so that the model's
WF yaw variance s_w^2 / (4 lam omega_e^3) equals the sea's (``sea`` transfer at the nominal
direction); s_r = 1e-5 rad/s^2/sqrt(Hz) and s_b = 2e-3 rad/sqrt(s) [choices]: the bias has to
follow the slowly varying wave drift (periods of minutes, a few degrees of rudder), and with
s_b = 1e-5 the filter learns it so slowly that its heading estimate lags by degrees (measured:
heading error RMS 3.7 deg instead of 0.6 deg at Hs = 3 m).  The measurement noises are the
sensors' (floored at 0.01 deg, 0.001 deg/s).  This is ``wave_filter.model=lowpass`` (the first pass's):
its WF yaw xi_1 is the low-pass form, DC gain s_w / omega_e^2, so the model claims WF power at low
frequency too (|psi_hat/psi| = 1.50 at 0.1 rad/s, 0.71 at 3 rad/s on the default job's course).

``wave_filter.model=bandpass`` (the default): Fossen's band-pass WF yaw (Fossen 2011, ch. 8, the linear wave
response approximation K_w s / (s^2 + 2 lam omega_e s + omega_e^2)), with a first-order roll-off at
w_c = 3 omega_e [choice] so that the WF yaw rate is a state too, consistent with the rate gyro (third
order)::

    psi_w = k s / ((s^2 + 2 lam omega_e s + omega_e^2)(1 + s / w_c)) w_w,   states (int psi_w dt, psi_w, r_w)
    y     = (psi + psi_w + v_psi,  r + r_w + v_r)

k from the stationary variance (continuous Lyapunov equation) so that std(psi_w) is the sea's.  No
WF power at DC: the bias can be slow, s_b = 2e-4 rad/sqrt(s) [choice].  Gain-scheduled: a design
for each of 24 relative wave directions beta (15 deg apart; omega_e the encounter frequency of the peak at beta, at
least 0.1 rad/s, and the sea's WF yaw std at beta), and each replicate at each sample uses the
design nearest to wrap(theta_w - psi_hat) of its own heading estimate; the states are the same
physical quantities in every design, so a change of design does not jump the estimate.  On the
default job's course: |psi_hat/psi| = 0.013 at omega_e, 0.074 at 3 rad/s, but 1.72 at 0.1 rad/s (the
LF part of the filter, Nomoto plus bias, overshoots; ``python -m pipelines.seacheck``).

``wave_filter.heading_noise`` s_psi [rad/sqrt(s)] (0 by default, either form) adds a heading random
walk beside the Nomoto model, psi' = r + s_psi w_psi.  With the model's rate and bias trusted more
it removes that overshoot (1.02 below 0.3 rad/s), but the bias then learns the mean drift moment
too slowly: the heading estimate is biased by degrees in waves (``pipelines.seacheck``, ``FLAT``).

``notch``: a notch at omega_e (damping 0.1 of the zeros, 1 of the poles: 20 dB deep and wide, since
the encounter frequency moves with the heading) in series with a first-order low-pass at 1.2 omega_e
(``NOTCH_LOWPASS``) on heading and rate, discretised by Tustin's rule with prewarping at omega_e.

``none`` (no filter object): the measurements as they are.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm, solve_continuous_lyapunov, solve_discrete_are

from shipmc.base.batchmath import matvec, wrap

HEADING_FLOOR = np.deg2rad(0.01)  #: rad
RATE_FLOOR = np.deg2rad(0.001)  #: rad/s
BANDPASS_WC = 3.0  #: the band-pass model's roll-off corner, x omega_e
BANDPASS_S_B = 2e-4  #: its rudder-bias noise [rad/sqrt(s)]
#: the notch's low-pass corner, x omega_e: above the notch, so that it adds little phase lag in the
#: autopilot's band (at omega_e / 3, the old value, PID tracked 2.8x worse with the notch than with the
#: Kalman filter); issue #26 asks for at least 1.2 omega_e
NOTCH_LOWPASS = 1.2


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


def wave_model(form: str, omega_e: float, lam: float, psi_w_std: float):
    """The WF yaw model of the Kalman filter: (A_w, B_w, c_psi, c_r), with xi' = A_w xi + B_w w
    (w unit white noise), psi_w = c_psi xi [rad] and r_w = c_r xi [rad/s] (module doc).  Its
    intensity is set so that the model's stationary psi_w variance is psi_w_std^2."""
    if form == "lowpass":
        A = np.array([[0.0, 1.0], [-(omega_e**2), -2 * lam * omega_e]])
        s_w = max(psi_w_std, 1e-6) * np.sqrt(4 * lam * omega_e**3)
        return A, np.array([0.0, s_w]), np.array([1.0, 0.0]), np.array([0.0, 1.0])
    # band-pass: psi_w = s / ((s^2 + 2 lam omega_e s + omega_e^2)(1 + s / wc)) w, in companion form
    wc = BANDPASS_WC * omega_e
    a2, a1, a0 = 2 * lam * omega_e + wc, omega_e**2 + 2 * lam * omega_e * wc, omega_e**2 * wc
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-a0, -a1, -a2]])
    B = np.array([0.0, 0.0, 1.0])
    P = solve_continuous_lyapunov(A, -np.outer(B, B))
    k = max(psi_w_std, 1e-6) / np.sqrt(P[1, 1])
    # states scaled by k: (int psi_w dt, psi_w, r_w), the same physical quantities in every design
    # of a schedule, so that a replicate can change design without a jump in its estimate
    return A, k * B, np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])


class KalmanWaveFilter:
    """Steady-state Kalman wave filter (module doc) for design ship gain K [1/s], time constant
    T [s], peak encounter frequency omega_e [rad/s], WF yaw std psi_w_std [rad], sample time Ts [s] and
    the sensors' noise stds (heading [rad], rate [rad/s]); ``form``: the WF model, ``lowpass`` or
    ``bandpass`` (Fossen's); ``lam``, ``s_r``, ``s_b``: the design's WF damping and noise
    intensities (None: the class's, module doc).  ``omega_e`` and ``psi_w_std`` may be arrays over a
    grid of relative wave directions ``beta_grid`` [rad]: the filter is then gain-scheduled, each replicate using the
    grid point nearest to the relative direction wrap(theta_w - psi_hat) of its own heading
    estimate (``theta_w`` [rad], the direction the waves travel towards)."""

    lam, s_r, s_psi = 0.1, 1e-5, 0.0
    S_B = {"lowpass": 2e-3, "bandpass": BANDPASS_S_B}

    def __init__(
        self,
        K,
        T,
        omega_e,
        psi_w_std,
        Ts,
        heading_std,
        rate_std,
        form="lowpass",
        beta_grid=None,
        theta_w=0.0,
        lam=None,
        s_r=None,
        s_b=None,
        s_psi=None,
    ):
        omega_e, psi_w_std = np.atleast_1d(omega_e), np.atleast_1d(psi_w_std)
        self.lam = self.lam if lam is None else lam
        self.s_r = self.s_r if s_r is None else s_r
        self.s_b = self.S_B[form] if s_b is None else s_b
        self.s_psi = self.s_psi if s_psi is None else s_psi
        self.R = np.diag([max(heading_std, HEADING_FLOOR) ** 2, max(rate_std, RATE_FLOOR) ** 2])
        grid = [self._design(K, T, w, sd, Ts, form) for w, sd in zip(omega_e, psi_w_std, strict=True)]
        self.n_w = grid[0]["C"].shape[1] - 3  # WF states before psi, r, b
        for name in ("Phi", "Gamma", "Qd", "C", "P_prior", "S", "gain", "P_post"):
            setattr(self, name, grid[0][name])  # the design at the first grid point (the only one unscheduled)
        self.grid = grid if len(grid) > 1 else None
        self.beta_grid, self.theta_w = beta_grid, theta_w
        if self.grid is not None:  # each design's matrices stacked once, designs last: (rows, cols, designs)
            self._stacked = {k: np.stack([g[k] for g in grid], axis=-1) for k in ("gain", "Phi", "Gamma")}
            step = float(beta_grid[1] - beta_grid[0])
            if not np.allclose(np.diff(beta_grid), step) or not np.isclose(len(beta_grid) * step, 2 * np.pi):
                raise ValueError("beta_grid: the schedule's directions must be evenly spaced over the circle")
        self.x = None
        self.innovation = None
        # the scheduled replicates' (gain, Phi, Gamma), (rows, cols, N), and the designs they are of:
        # held from update to predict, and from sample to sample while no replicate changes design
        self._j = self._gain = self._Phi = self._Gamma = None

    def _design(self, K, T, omega_e, psi_w_std, Ts, form):
        Aw, Bw, c_psi, c_r = wave_model(form, omega_e, self.lam, psi_w_std)
        nw = Aw.shape[0]
        n = nw + 3
        A = np.zeros((n, n))
        A[:nw, :nw] = Aw
        i = nw  # psi, r, b
        A[i, i + 1] = 1.0
        A[i + 1, i + 1], A[i + 1, i + 2] = -1 / T, K / T
        B = np.zeros(n)
        B[i + 1] = K / T
        G = np.zeros((n, 4))  # noise inputs: WF, yaw rate, bias, heading
        G[:nw, 0], G[i + 1, 1], G[i + 2, 2], G[i, 3] = Bw, self.s_r, self.s_b, self.s_psi
        Phi, Gamma, Qd = discretise(A, B, G @ G.T, Ts)
        C = np.zeros((2, n))
        C[0, :nw], C[0, i] = c_psi, 1.0
        C[1, :nw], C[1, i + 1] = c_r, 1.0
        P = solve_discrete_are(Phi.T, C.T, Qd, self.R)  # a-priori covariance
        S = C @ P @ C.T + self.R  # innovation covariance
        gain = P @ C.T @ np.linalg.inv(S)
        return dict(Phi=Phi, Gamma=Gamma, Qd=Qd, C=C, P_prior=P, S=S, gain=gain, P_post=(np.eye(n) - gain @ C) @ P)

    def design_at(self, beta):
        """Index of the design nearest to each relative wave direction of ``beta`` [rad] (the
        grid's directions are evenly spaced over the circle)."""
        g = self.beta_grid
        steps = np.rint((np.asarray(beta, float) - g[0]) / (g[1] - g[0]))
        # a diverged replicate (non-finite heading) takes the first design
        return np.where(np.isfinite(steps), steps, 0).astype(int) % len(g)

    def _scheduled(self, name, j):
        """Design ``name`` of each replicate's design index ``j``, (rows, cols, N), contiguous."""
        return self._stacked[name][..., j]

    def update(self, psi_m, r_m):
        """Correct with the measurements of this sample; returns (psi_hat, r_hat) (LF)."""
        y = np.stack((psi_m, r_m))
        n, i = self.Phi.shape[0], self.n_w
        if self.x is None:  # start: all measured motion is low-frequency
            self.x = np.zeros((n, psi_m.shape[0]))
            self.x[i], self.x[i + 1] = psi_m, r_m
        gain = self.gain
        if self.grid is not None:
            j = self.design_at(wrap(self.theta_w - self.x[i]))  # from the heading estimate
            if self._j is None or not np.array_equal(j, self._j):
                self._j = j
                self._gain, self._Phi, self._Gamma = (self._scheduled(k, j) for k in ("gain", "Phi", "Gamma"))
            gain = self._gain
        self.innovation = y - matvec(self.C, self.x)
        self.x = self.x + matvec(gain, self.innovation)
        return self.x[i], self.x[i + 1]

    def predict(self, delta):
        """To the next sample, with the rudder angle delta [rad] held."""
        if self.grid is None:
            self.x = matvec(self.Phi, self.x) + self.Gamma[:, None] * delta
        else:
            self.x = matvec(self._Phi, self.x) + self._Gamma * delta


def heading_response(kf: KalmanWaveFilter, omegas, Ts: float, design: int = 0) -> np.ndarray:
    """|psi_hat / psi| of the steady-state filter (design ``design`` of a schedule) at the
    frequencies ``omegas`` [rad/s]: the estimate's answer to a heading sinusoid measured by both
    the compass and, consistently, the rate gyro (psi = e^{i omega t}, r = i omega psi), rudder held;
    1 passes the motion to the autopilot, 0 removes it."""
    d = kf.grid[design] if kf.grid is not None else {"Phi": kf.Phi, "gain": kf.gain, "C": kf.C}
    Phi, L, C = d["Phi"], d["gain"], d["C"]
    n = Phi.shape[0]
    ImLC = np.eye(n) - L @ C
    out = []
    for w in np.atleast_1d(omegas):
        z, y = np.exp(1j * w * Ts), np.array([1.0, 1j * w])
        prior = np.linalg.solve(z * np.eye(n) - Phi @ ImLC, Phi @ L @ y)  # x_k|k-1 = Phi x_k-1|k-1
        out.append((ImLC @ prior + L @ y)[kf.n_w])
    return np.abs(np.array(out))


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
    """Notch at omega_e [rad/s] and a first-order low-pass at NOTCH_LOWPASS omega_e on heading and rate
    (module doc)."""

    def __init__(self, omega_e, Ts):
        notch = ((1.0, 2 * 0.1 * omega_e, omega_e * omega_e), (1.0, 2 * 1.0 * omega_e, omega_e * omega_e))
        chain = lambda: [tustin(*notch, Ts, omega_e), tustin_lowpass(NOTCH_LOWPASS * omega_e, Ts, omega_e)]  # noqa: E731
        self.chains = [chain() for _ in range(2)]  # heading and rate

    def update(self, psi_m, r_m):
        out = []
        for v, chain in zip((psi_m, r_m), self.chains, strict=True):
            for f in chain:
                v = f(v)
            out.append(v)
        return tuple(out)

    def predict(self, delta):
        pass
