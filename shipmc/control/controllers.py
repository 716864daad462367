r"""Heading controllers: delta_E from the desired heading and the measured or estimated state.

The contract every controller meets is ``shipmc.base.contracts.Controller``; the signals it reads are
``shipmc.base.contracts.Signals`` (e1 = wrap(psi - psi_d) [rad], psi_d_dot, r, r_hat [rad/s], h_hat
[rad/s^2], delta [rad]).

ESO-BFTSM (paper eq. 23-35, corrected law, docs/model.md, Controller)::

    rbar = -c1 e1 + psi_d',   tau r_d' + r_d = rbar,  r_d(0) = rbar(0)      (DSC filter)
    e2 = r - r_d,             E' = e2                   (E frozen while |delta_E| > delta_max
                                                          when anti_windup is on)
    s  = E + alpha sig(E)^gamma + beta sig(e2)^lambda
    delta_E = -(1/b) [ h_hat - r_d' + (1/(beta lambda)) (1 + alpha gamma |E|^(gamma-1)) sig(e2)^(2-lambda)
                       + mu sig(s)^(m/n) + eta s ]

sig(x)^a = sign(x) |x|^a. The printed eq. 35 has a spurious e2^(lambda-gamma) factor (singular at
e2 = 0); the law above follows from the paper's own s and reaching law
s' = -beta lambda |e2|^(lambda-1) (mu sig(s)^(m/n) + eta s).

Parameters (paper values are the defaults, docs/model.md, Controller):

=========  ===========================  =======================================================
name       unit                         meaning
=========  ===========================  =======================================================
c1         1/s                          heading-error gain of the virtual yaw rate (paper 1)
tau        s                            DSC filter time constant (paper 3)
gamma      -                            exponent of E in s (paper 7/5)
lam        -                            exponent lambda of e2 in s (paper 9/7)
alpha      rad^(1-gamma)                weight of sig(E)^gamma (paper 1)
beta       s^lam rad^(1-lam)            weight of sig(e2)^lambda (paper 125)
m_over_n   -                            reaching-law exponent m/n (paper 53/55)
mu         rad^(1-m/n) s^-2             reaching-law gain of sig(s)^(m/n) (paper 1); s is in rad
eta        s^-2                         linear reaching-law gain (paper 0.01)
w0         rad/s                        ESO bandwidth (paper 100)
=========  ===========================  =======================================================
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Annotated as A

import numpy as np

from shipmc.base.ranges import between, nonneg, positive


@dataclass(frozen=True)
class Tune:
    """A gain's search range for ``pipelines.tune`` (inside the parameter's declared range, in its
    unit), set for a ship whose L / U is ``SEARCH_L_OVER_U``; sampled log-uniformly unless ``log``
    is False.  ``time``: the power of seconds in the gain's unit (c1 [1/s]: -1, tau [s]: +1), by
    which :func:`search_space` carries the range to another ship's L / U."""

    lo: float
    hi: float
    log: bool = True
    time: float = 0.0


#: the ship-length time L / U [s] every ``SEARCH`` is set for: YULONG at 7.2 m/s (126 m / 7.2 m/s).
#: A slower or longer ship is searched over the same ranges in units of its own L / U.
SEARCH_L_OVER_U = 17.5


#: the ranges every ESO controller's shared gains are searched over: c1 from a 300 s to a 5 s
#: heading loop, the DSC filter from 0.5 to 20 s, the ESO bandwidth from 0.05 rad/s (below the
#: wave band: the ESO then estimates only the slow disturbance) to 20 rad/s (the 10 Hz autopilot's
#: Nyquist frequency is 31 rad/s; the paper's 100 rad/s is continuous-time).  A first tuning with
#: w0 >= 0.2 put the tuned ESO-BFTSM and ESO-backstepping on that bound: hence 0.05.
_DSC_SEARCH = {"c1": Tune(0.003, 0.2, time=-1), "tau": Tune(0.5, 20.0, time=1), "w0": Tune(0.05, 20.0, time=-1)}


#: the virtual yaw rate's heading gain c1 [1/s]: a heading loop at most as fast as a 0.1 s time
#: constant (a 10 Hz autopilot's sample); beyond it one sample's heading noise asks for any yaw rate
_C1 = between(0, 10, "1/s", lo_open=True)


def spow(x, a):
    """Signed power sig(x)^a = sign(x) |x|^a."""
    return np.copysign(np.abs(x) ** a, x)


class _DSC:
    """Shared first step: the DSC-filtered virtual yaw rate r_d (state 0)."""

    uses_eso = True

    def bind(self, ship):
        self.b, self.delta_max = ship.b, ship.delta_max
        return self

    def _rbar(self, sig):
        return -self.c1 * sig.e1 + sig.psi_d_dot

    def _first_step(self, sig, states):
        r_d = states[0]
        r_d_dot = (self._rbar(sig) - r_d) / self.tau
        r = sig.r_hat if self.use_r_hat else sig.r
        return r - r_d, r_d_dot


class _SlidingDSC(_DSC):
    """Shared by the terminal sliding modes: states r_d and E = int e2, E frozen while the command
    exceeds the rudder limit when ``anti_windup`` is on."""

    n_states = 2  # r_d, E

    def init(self, sig):
        return np.stack((self._rbar(sig), np.zeros_like(sig.e1)))

    def _output(self, delta_E, e2, r_d_dot, s):
        dE = np.where(np.abs(delta_E) > self.delta_max, 0.0, e2) if self.anti_windup else e2
        return delta_E, np.stack((r_d_dot, dE)), {"s": s, "e2": e2}


class EsoBftsm(_SlidingDSC):
    """ESO-based backstepping fast terminal sliding mode (the paper's controller).

    Tuned (``pipelines.tune``) over ``SEARCH`` with ``TUNING_FIXED``; the exponents gamma, lam and
    m/n and alpha keep the paper's values (they shape the surface, the gains set its speed)."""

    # beta [s^lam ...] at the paper's lam = 9/7, the exponent the tuning keeps
    SEARCH = {
        **_DSC_SEARCH,
        "beta": Tune(1.0, 1000.0, time=9 / 7),
        "mu": Tune(1e-7, 1e-1, time=-2),
        "eta": Tune(1e-7, 1e-1, time=-2),
    }
    TUNING_FIXED = {"anti_windup": True}  # E frozen while the rudder saturates, for every sliding mode

    def __init__(
        self,
        c1: A[float, _C1] = 1.0,
        tau: A[float, positive("s")] = 3.0,
        gamma: A[float, between(1, 2, lo_open=True, hi_open=True)] = 7 / 5,
        lam: A[float, between(1, 2, lo_open=True, hi_open=True)] = 9 / 7,
        alpha: A[float, positive()] = 1.0,
        beta: A[float, positive()] = 125.0,
        m_over_n: A[float, between(0, 1, lo_open=True, hi_open=True)] = 53 / 55,
        mu: A[float, positive()] = 1.0,
        eta: A[float, nonneg("1/s^2")] = 0.01,
        anti_windup: bool = False,
        use_r_hat: bool = False,
        w0: A[float, between(0, 1e4, "rad/s", lo_open=True)] = 100.0,
    ):
        self.w0 = w0
        self.c1, self.tau, self.gamma, self.lam = c1, tau, gamma, lam
        self.alpha, self.beta, self.m_over_n, self.mu, self.eta = alpha, beta, m_over_n, mu, eta
        self.anti_windup, self.use_r_hat = anti_windup, use_r_hat

    def __call__(self, sig, states):
        e2, r_d_dot = self._first_step(sig, states)
        E = states[1]
        absE = np.abs(E)
        s = E + self.alpha * spow(E, self.gamma) + self.beta * spow(e2, self.lam)
        gain = (1 + self.alpha * self.gamma * absE ** (self.gamma - 1)) / (self.beta * self.lam)
        delta_E = (
            -(sig.h_hat - r_d_dot + gain * spow(e2, 2 - self.lam) + self.mu * spow(s, self.m_over_n) + self.eta * s)
            / self.b
        )
        return self._output(delta_E, e2, r_d_dot, s)


class EsoBntsm(_SlidingDSC):
    r"""ESO-based backstepping nonsingular terminal sliding mode (Feng, Yu, Man 2002).

    On the same DSC step and ESO::

        s = E + (1/beta) sig(e2)^(p/q),   1 < p/q < 2
        delta_E = -(1/b) [ h_hat - r_d' + beta (q/p) sig(e2)^(2-p/q) + k sat(s / phi) ]

    The switching term k sgn(s) of Feng et al. is smoothed by a boundary layer phi [rad];
    k [rad/s^2].  Tuned over ``SEARCH`` (p/q keeps the paper's 9/7) with ``TUNING_FIXED``.
    """

    # beta [rad^(p/q-1) s^(-p/q)] at the paper's p/q = 9/7; phi [rad] has no time
    SEARCH = {
        **_DSC_SEARCH,
        "beta": Tune(1e-4, 1.0, time=-9 / 7),
        "k": Tune(1e-7, 1e-1, time=-2),
        "phi": Tune(1e-4, 1e-1),
    }
    TUNING_FIXED = {"anti_windup": True}

    def __init__(
        self,
        c1: A[float, _C1] = 1.0,
        tau: A[float, positive("s")] = 3.0,
        beta: A[float, positive()] = 1 / 125,
        p_over_q: A[float, between(1, 2, lo_open=True, hi_open=True)] = 9 / 7,
        k: A[float, nonneg()] = 1e-3,
        phi: A[float, positive("rad")] = 1e-3,
        anti_windup: bool = False,
        use_r_hat: bool = False,
        w0: A[float, between(0, 1e4, "rad/s", lo_open=True)] = 100.0,
    ):
        self.w0 = w0
        self.c1, self.tau, self.beta, self.pq, self.k, self.phi = c1, tau, beta, p_over_q, k, phi
        self.anti_windup, self.use_r_hat = anti_windup, use_r_hat

    def __call__(self, sig, states):
        e2, r_d_dot = self._first_step(sig, states)
        E = states[1]
        s = E + spow(e2, self.pq) / self.beta
        delta_E = (
            -(sig.h_hat - r_d_dot + self.beta / self.pq * spow(e2, 2 - self.pq) + self.k * np.clip(s / self.phi, -1, 1))
            / self.b
        )
        return self._output(delta_E, e2, r_d_dot, s)


class Backstepping(_DSC):
    r"""Backstepping with dynamic surface control, Lyapunov function V = k1 e1^2/2 + e2^2/2::

        delta_E = (1/b) (-c2 e2 - k1 e1 - h_hat + r_d')

    so that V' = -k1 c1 e1^2 - c2 e2^2 and the error poles solve
    lambda^2 + (c1 + c2) lambda + c1 c2 + k1 = 0.  The textbook form has k1 = 1 [1/s^2], which puts
    the poles at |lambda| >= 1 rad/s whatever c1, c2: far faster than YULONG's 2.5 s servo can
    follow.  h_hat = z3 with ``use_eso`` (ESO-backstepping), else the model term -a1 r - a2 r^3.
    c1, c2 [1/s], k1 [1/s^2].  Tuned over ``SEARCH`` (w0 only with the ESO).
    """

    # c2 down to 1e-3 1/s and k1 to 1e-9 1/s^2: a first tuning put both backsteppings near the
    # bounds 0.01 and 1e-6
    SEARCH = {**_DSC_SEARCH, "c2": Tune(1e-3, 2.0, time=-1), "k1": Tune(1e-9, 0.1, time=-2)}
    TUNING_FIXED: dict = {}

    n_states = 1  # r_d

    def __init__(
        self,
        c1: A[float, _C1] = 0.05,
        c2: A[float, positive("1/s")] = 0.2,
        k1: A[float, nonneg("1/s^2")] = 0.01,
        tau: A[float, positive("s")] = 3.0,
        use_eso: bool = True,
        use_r_hat: bool = False,
        w0: A[float, between(0, 1e4, "rad/s", lo_open=True)] = 100.0,
    ):
        self.w0, self.k1 = w0, k1
        self.c1, self.c2, self.tau, self.uses_eso, self.use_r_hat = c1, c2, tau, use_eso, use_r_hat

    def init(self, sig):
        return self._rbar(sig)[None]

    def __call__(self, sig, states):
        e2, r_d_dot = self._first_step(sig, states)
        delta_E = (-self.c2 * e2 - self.k1 * sig.e1 - sig.h_hat + r_d_dot) / self.b
        return delta_E, r_d_dot[None], {"e2": e2}


class PID:
    r"""PID heading autopilot with conditional-integration anti-windup (industry baseline)::

        delta_E = -(Kp e1 + Ki int e1 + Kd (r - psi_d'))

    Gains by pole placement on the nominal Nomoto model (Fossen 2011, §15.2):
    Kp = T wn^2 / K, Kd = (2 zeta wn T - 1) / K, Ki = wn Kp / 10; wn [rad/s].
    The integral is frozen while the command exceeds the rudder limit.  Tuned over ``SEARCH``:
    the natural frequency from a 600 s to a 20 s loop, the damping from 0.3 to 3.
    """

    SEARCH = {"wn": Tune(0.01, 0.3, time=-1), "zeta": Tune(0.3, 3.0)}
    TUNING_FIXED: dict = {}

    n_states = 1  # integral of e1
    uses_eso = False

    def __init__(self, wn: A[float, between(0, 10, "rad/s", lo_open=True)] = 0.05, zeta: A[float, positive()] = 1.0):
        self.wn, self.zeta = wn, zeta

    def bind(self, ship):
        K, T = ship.K, ship.T
        self.Kp = T * self.wn**2 / K
        self.Kd = (2 * self.zeta * self.wn * T - 1) / K
        self.Ki = self.wn * self.Kp / 10
        self.delta_max = ship.delta_max
        return self

    def init(self, sig):
        return np.zeros((1, sig.e1.shape[0]))

    def __call__(self, sig, states):
        delta_E = -(self.Kp * sig.e1 + self.Ki * states[0] + self.Kd * (sig.r - sig.psi_d_dot))
        d = np.where(np.abs(delta_E) > self.delta_max, 0.0, sig.e1)
        return delta_E, d[None], {}


def search_space(cls, params: dict, w0_max: float | None = None, l_over_u: float = SEARCH_L_OVER_U) -> dict:
    """The gains ``pipelines.tune`` searches for controller class ``cls`` configured with
    ``params``: its ``SEARCH``, without the ESO bandwidth where no ESO is used, each range carried
    to a ship whose L / U is ``l_over_u`` [s] (times (l_over_u / SEARCH_L_OVER_U)^time: the same
    ranges in that ship's own time unit), and the bandwidth then at most ``w0_max`` [rad/s] if
    given (``validation.eso_bandwidth_limit``)."""
    k = l_over_u / SEARCH_L_OVER_U
    space = {
        name: replace(t, lo=t.lo * k**t.time, hi=t.hi * k**t.time)  # k = 1: the ranges as declared
        for name, t in cls.SEARCH.items()
        if name != "w0" or params.get("use_eso", True)
    }
    if w0_max is not None and "w0" in space:
        space["w0"] = replace(space["w0"], hi=min(space["w0"].hi, w0_max))
    return space
