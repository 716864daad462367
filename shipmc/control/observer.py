r"""Linear extended state observer (paper eq. 13-14, gains corrected; docs/model.md, Observer).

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
(eigenvalue -w0, triple).  Error form for exponential integrators: with eps = z - (psi, r, 0),

    eps' = A eps + (0, b0 delta - r', 0),   A = [[-3 w0, 1, 0], [-3 w0^2, 0, 1], [-w0^3, 0, 0]]

(the same observer in other coordinates; ``error_inputs``).  Its input is small and smooth,
whereas z' = A z + (3 w0 psi, ...) feeds psi through the gain w0^3, which amplifies the O(h^2)
errors of the intermediate stage values of psi (stiff order reduction: at w0 = 100 and
h = 0.01 s an ETD-RK4 step in z coordinates is 20 % off in z3).  ``etd_coefficients`` gives the
Cox-Matthews ETD-RK4 matrices, which integrate the stiff linear part exactly.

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
from scipy.linalg import expm

RK4_STABILITY = 2.78  # RK4's stability bound on the negative real axis, |lambda| dt


class LESO:
    """Third-order linear ESO with bandwidth w0 [rad/s] and input gain b0 [1/s^2].  w0 may be one
    value per replicate (an array over the batch: candidates tuned together, ``shipmc.running.api.candidates``)
    in the discrete form only; the continuous forms need one w0 (one matrix)."""

    def __init__(self, w0, b0: float):
        self.w0, self.b0 = (float(w0) if np.ndim(w0) == 0 else np.asarray(w0, float)), float(b0)
        self.l1, self.l2, self.l3 = 3 * w0, 3 * w0**2, w0**3

    def init(self, psi, r):
        """The initial estimate (z1, z2, z3) = (psi, r, 0): no disturbance known at the start."""
        z = np.zeros((3, np.shape(psi)[0]))
        z[0], z[1] = psi, r
        return z

    def derivative(self, z, psi, delta):
        e = z[0] - psi
        return np.stack((z[1] - self.l1 * e, z[2] - self.l2 * e + self.b0 * delta, -self.l3 * e))

    @property
    def matrix(self):
        return np.array([[-self.l1, 1.0, 0.0], [-self.l2, 0.0, 1.0], [-self.l3, 0.0, 0.0]])

    def error_inputs(self, delta, r_dot):
        """The input (0, b0 delta - r', 0) of the error form eps' = A eps + n."""
        z = np.zeros_like(delta)
        return np.stack((z, self.b0 * delta - r_dot, z))

    def etd_coefficients(self, h: float) -> dict:
        """ETD-RK4 (Cox and Matthews 2002) matrices for step h, from phi_k(A h) computed exactly
        as blocks of the exponential of an augmented matrix (Saad 1992):
        E = e^{Ah}, E2 = e^{Ah/2}, P2 = (h/2) phi1(Ah/2), F1 = h(phi1 - 3 phi2 + 4 phi3),
        F2 = 2h(phi2 - 2 phi3), F3 = h(4 phi3 - phi2)."""

        def phis(M):
            W = np.zeros((12, 12))
            W[:3, :3] = M
            for k in range(3):
                W[3 * k : 3 * k + 3, 3 * k + 3 : 3 * k + 6] = np.eye(3)
            X = expm(W)
            return [X[:3, 3 * k : 3 * k + 3] for k in range(4)]  # e^M, phi1, phi2, phi3

        A = self.matrix
        E, p1, p2, p3 = phis(A * h)
        E2, q1, _, _ = phis(A * h / 2)
        return dict(
            E=E, E2=E2, P2=0.5 * h * q1, F1=h * (p1 - 3 * p2 + 4 * p3), F2=2 * h * (p2 - 2 * p3), F3=h * (4 * p3 - p2)
        )

    def discretise(self, Ts: float):
        """(Phi, Gamma, L) of the current-estimator discrete ESO at sample time Ts."""
        T = Ts
        Phi = np.array([[1.0, T, T * T / 2], [0.0, 1.0, T], [0.0, 0.0, 1.0]])
        Gamma = self.b0 * np.array([T * T / 2, T, 0.0])
        beta = np.exp(-self.w0 * T)
        L = np.array([1 - beta**3, 1.5 * (1 - beta) ** 2 * (1 + beta) / T, (1 - beta) ** 3 / T**2])
        return Phi, Gamma, L

    @staticmethod
    def correct(zbar, psi, L):
        """z_k = zbar_k + L (psi_k - zbar_1)."""
        innov = psi - zbar[0]
        return np.stack([zbar[i] + L[i] * innov for i in range(3)])

    @staticmethod
    def predict(z, delta, Phi, Gamma):
        """zbar_{k+1} = Phi z_k + Gamma delta_k (Phi is upper triangular: written out row by row)."""
        return np.stack(
            [
                Phi[0, 0] * z[0] + Phi[0, 1] * z[1] + Phi[0, 2] * z[2] + Gamma[0] * delta,
                z[1] + Phi[1, 2] * z[2] + Gamma[1] * delta,
                z[2],
            ]
        )
