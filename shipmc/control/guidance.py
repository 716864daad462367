r"""Guidance: the desired heading psi_d and its rate psi_d' from the cross-track error.

Paper eq. 8 (tanh law, docs/model.md, Guidance), with a state dpsi_d [rad]::

    dpsi    = psi - psi_p
    dy'     = component of the ground velocity along the path normal   [m/s]
              (= u sin(dpsi) + v cos(dpsi) without current)
    dpsi_d' = -l2 tanh( dy' + l1 tanh(l0 dy) )                           [rad/s]
    psi_d   = dpsi_d + psi_p,    psi_d' = dpsi_d' + psi_p'

l0 [1/m], l1 [m/s], l2 [rad/s]; paper values l0 = 0.003, l1 = 3, l2 = 0.008; dpsi_d(0) = 0, i.e.
psi_d starts on the path tangent [choice: the paper's integral starts at 0].

Lookahead LOS (Fossen 2011, §10.3.2), stateless::

    psi_d  = psi_p + atan(-dy / Delta),   psi_d' = psi_p' - Delta dy' / (Delta^2 + dy^2)

Contract: ``shipmc.base.contracts.Guidance``.
"""

from __future__ import annotations

from typing import Annotated as A

import numpy as np

from shipmc.base.ranges import between, positive


class TanhGuidance:
    """The paper's integral tanh desired-heading law (eq. 8)."""

    n_states = 1  # dpsi_d

    def __init__(
        self,
        l0: A[float, positive("1/m")] = 0.003,
        l1: A[float, positive("m/s")] = 3.0,
        # the largest desired turn rate: beyond 1 rad/s (57 deg/s) no ship can be asked to follow
        l2: A[float, between(0, 1, "rad/s", lo_open=True)] = 0.008,
    ):
        self.l0, self.l1, self.l2 = l0, l1, l2

    def init(self, sig):
        return np.zeros((1, sig.dy.shape[0]))

    def __call__(self, sig, states):
        dpsi_d = states[0]
        rate = -self.l2 * np.tanh(sig.dy_dot + self.l1 * np.tanh(self.l0 * sig.dy))
        return dpsi_d + sig.psi_p, rate + sig.psi_p_dot, rate[None]


class LOSGuidance:
    """Lookahead-based line-of-sight guidance, lookahead distance Delta [m]."""

    n_states = 0

    def __init__(self, lookahead: A[float, between(1, 1e5, "m")] = 500.0):
        self.lookahead = lookahead

    def init(self, sig):
        return np.zeros((0, sig.dy.shape[0]))

    def __call__(self, sig, states):
        D = self.lookahead
        psi_d = sig.psi_p + np.arctan(-sig.dy / D)
        rate = sig.psi_p_dot - D * sig.dy_dot / (D * D + sig.dy * sig.dy)
        return psi_d, rate, states
