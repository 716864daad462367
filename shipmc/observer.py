r"""Linear extended state observer (paper eq. 13-14, gains corrected; model.md §3).

Bandwidth parametrisation (Gao 2003), e = z1 - psi::

    z1' = z2 - 3 w0 e
    z2' = z3 - 3 w0^2 e + b0 delta
    z3' = -w0^3 e

z1, z2, z3 estimate psi [rad], r [rad/s] and the total disturbance h = f(r) + w [rad/s^2].
The paper prints the gains as l3/w0, l4/w0^2, l5/w0^3, which inverts them; its own proof
(eq. 15-18) needs l3 w0, l4 w0^2, l5 w0^3 with (s+1)^3 = s^3 + 3 s^2 + 3 s + 1.
It is fed the actual rudder angle delta (measured at the steering gear), not the command,
and the nominal b0 of the controller's model: any mismatch of b goes into h.

Continuous form: ``derivative``; explicit RK4 integrates it stably only for w0 dt <= 2.78
(eigenvalue -w0, triple).

Sampled form (a digital autopilot at sample time Ts): the discrete ESO of Miklosovic, Radke and
Gao (2006), current-estimator form.  The extended plant psi'' = h + b0 delta with h and delta held
over a sample is discretised exactly (Phi, Gamma); each sample corrects the prediction with the
new measurement, z_k = zbar_k + L (psi_k - zbar_1,k), and predicts zbar_{k+1} = Phi z_k + Gamma delta_k.
L puts the eigenvalues of (I - L C) Phi at beta = exp(-w0 Ts) (triple), the image of the
continuous poles, so it is stable at any Ts and exact for a constant h.  (Discretising the
observer itself with psi held would treat psi as a staircase, which biases z3 by O(Ts^2 r).)
"""
from __future__ import annotations

import numpy as np

RK4_STABILITY = 2.78  # RK4's stability bound on the negative real axis, |lambda| dt


class LESO:
    """Third-order linear ESO with bandwidth w0 [rad/s] and input gain b0 [1/s^2]."""

    def __init__(self, w0: float, b0: float):
        self.w0, self.b0 = float(w0), float(b0)
        self.l1, self.l2, self.l3 = 3 * w0, 3 * w0 ** 2, w0 ** 3

    def init(self, psi, r, h=None):
        z = np.zeros((3, np.shape(psi)[0]))
        z[0], z[1] = psi, r
        if h is not None:
            z[2] = h
        return z

    def derivative(self, z, psi, delta):
        e = z[0] - psi
        return np.stack((z[1] - self.l1 * e, z[2] - self.l2 * e + self.b0 * delta, -self.l3 * e))

    def discretise(self, Ts: float):
        """(Phi, Gamma, L) of the current-estimator discrete ESO at sample time Ts."""
        T = Ts
        Phi = np.array([[1.0, T, T * T / 2], [0.0, 1.0, T], [0.0, 0.0, 1.0]])
        Gamma = self.b0 * np.array([T * T / 2, T, 0.0])
        beta = np.exp(-self.w0 * T)
        L = np.array([1 - beta ** 3, 1.5 * (1 - beta) ** 2 * (1 + beta) / T, (1 - beta) ** 3 / T ** 2])
        return Phi, Gamma, L

    @staticmethod
    def correct(zbar, psi, L):
        """z_k = zbar_k + L (psi_k - zbar_1)."""
        innov = psi - zbar[0]
        return np.stack([zbar[i] + L[i] * innov for i in range(3)])

    @staticmethod
    def predict(z, delta, Phi, Gamma):
        """zbar_{k+1} = Phi z_k + Gamma delta_k (Phi is upper triangular: written out row by row)."""
        return np.stack([Phi[0, 0] * z[0] + Phi[0, 1] * z[1] + Phi[0, 2] * z[2] + Gamma[0] * delta,
                         z[1] + Phi[1, 2] * z[2] + Gamma[1] * delta,
                         z[2]])
