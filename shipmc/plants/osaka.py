r"""MMG coefficients in Osaka University's format (the FRT-DS-ESSO dataset's ``mmg/`` folder, the
format of its ``mmg-1p1r-simulator``): ``MMG_params.csv`` (column ``params_init``) and
``principal_particulars.csv`` (column ``value``), read into :class:`~shipmc.plants.mmg.MMGParams`.

The files are CC BY-NC-SA 4.0: they are read where they are (``ship.mmg_data``, a folder relative
to the measured data, ``shipmc.manoeuvring.trials.data_dir``), never copied into the project.  Their set is
"the starting values of the authors' parameter search" (the data's README), not final values.

Their model, and how it maps onto shipmc's MMG (``shipmc/plants/mmg.py``) [choices stated]::

    hull       Yoshimura's cross-flow model                    -> hull = crossflow
               X_0F, X_0A = coeff_drag_fore, coeff_drag_aft;  X_vr, Y_v, Y_r, N_v, N_r = xvr_nd ... nr_nd
               C_D, C_rY, C_rN = coeff_drag_sway, cry_cross_flow, crn_cross_flow
               R_0 = -X_0F (the straight-ahead resistance the propeller rate is solved against)
    masses     m = mass_nd 1/2 rho L^2 d, x_G = x_lcg L;  m_x, m_y = massx_nd, massy_nd
               I_zz + J_z = IzzJzz_nd 1/2 rho L^4 d:  J_z = IzzJzz_nd - mass_nd k_zz^2 with k_zz = 0.25,
               so that shipmc's I_z = m (k_zz L)^2 + J_z + x_G^2 m is theirs exactly
    propeller  K_T = kt_coeff0 + kt_coeff1 J + kt_coeff2 J^2 (their first quadrant), t_P, w_P0, x_P
               wake w_P = w_P0 - tau |b_P| - C_P b_P^2 -> wake = quadratic (tau_P = tau_prop,
               C_P = coeff_cp_prop), with shipmc's b_P = beta - x_P r' for their v' + x_P r' (the same
               to first order in the drift angle); their second to fourth quadrants (astern, n < 0)
               and Y_P, N_P (zero going ahead) are not modelled
    rudder     t_R, a_H, x_H, l_R, epsilon = t_rudder, ah_rudder, xh_rudder_nd, lr_rudder_nd, epsilon_rudder
               x_R = x_location_rudder / L;  kappa = kx_rudder / epsilon_rudder;  H_R = sqrt(A_R lambda_rudder)
               f_alpha = 6.13 lambda / (2.25 + lambda) (Fujii's normal force, their default)
               gamma_R: theirs by the sign of v + x_R r (gammaP for >= 0), shipmc's by the sign of beta_R
               (gamma_R_minus for beta_R < 0, i.e. v + l_R r > 0): gamma_R_minus = gammaP_rudder,
               gamma_R_plus = gammaN_rudder
    wind       their wind areas (:func:`windage`) with Blendermann's coefficients (``shipmc.environment.windload``)
               in place of their Fujiwara's
    scale      a ship config of another length than the files' model (ship=esso_osaka_full) takes their hull at
               Froude similarity, lambda = ship.L / lpp: the coefficients as they are (no Reynolds
               correction: the model's friction and self-propulsion point at full scale), D_P x lambda,
               A_R and the wind areas x lambda^2, rho of sea water (1025 kg/m^3) in place of the pond's;
               ship.L / ship.d must be the files' lpp / draft (1 %): one hull at any scale
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from shipmc.base.errors import ConfigError
from shipmc.plants.vessel import RHO_WATER

K_ZZ = 0.25  #: the yaw radius of gyration / L that splits their I_zz + J_z (any value gives the same I_z)


def _table(path: Path, column: str) -> dict:
    if not path.is_file():
        raise ConfigError(
            f"ship.mmg_data: {path} not found; allowed: a folder with MMG_params.csv and principal_particulars.csv "
            "(the FRT-DS-ESSO dataset's mmg/, CC BY-NC-SA, not shipped: set SHIPMC_DATA to the measured data)"
        )
    df = pd.read_csv(path, skipinitialspace=True)
    return {str(k).strip(): float(v) for k, v in zip(df.iloc[:, 0], df[column])}


def scale(pp: dict, L: float, d: float, folder) -> float:
    """The Froude scale lambda = L / lpp of the ship of length L and draught d [m] on the hull of
    the principal particulars ``pp`` (module docstring): its L / d must be theirs to 1 %."""
    ours, theirs = L / d, pp["lpp"] / pp["draft"]
    if abs(theirs / ours - 1) > 0.01:
        raise ConfigError(
            f"ship.mmg_data: {folder}'s lpp / draft {theirs:.4g} is not ship.L / ship.d = {ours:.4g}; "
            "allowed: within 1 % (coefficients belong to one hull, at any scale)"
        )
    return L / pp["lpp"]


def read(folder, L: float, d: float) -> dict:
    """The MMGParams fields (a dict) of the coefficient set in ``folder`` (module docstring) for
    the ship of length L and draught d [m], at the Froude scale :func:`scale`."""
    folder = Path(folder)
    c = _table(folder / "MMG_params.csv", "params_init")
    pp = _table(folder / "principal_particulars.csv", "value")
    lam = scale(pp, L, d, folder)
    model = abs(lam - 1) <= 0.01  # the files' own model, in their pond's water
    aspect, A_R = pp["lambda_rudder"], pp["area_rudder"] * lam**2
    zero = dict.fromkeys(["X_vv", "X_rr", "X_vvvv", "Y_vvv", "Y_vvr", "Y_vrr", "Y_rrr"], 0.0)
    zero |= dict.fromkeys(["N_vvv", "N_vvr", "N_vrr", "N_rrr", "C1", "C2_plus", "C2_minus"], 0.0)
    return zero | {
        "hull": "crossflow",
        "wake": "quadratic",
        "rho": pp["rho_fresh"] if model else RHO_WATER,
        "nabla": pp["mass_nd"] * 0.5 * L * L * d,
        "x_G": pp["x_lcg"] * L,
        "D_P": pp["dia_prop"] * lam,
        "H_R": float(np.sqrt(A_R * aspect)),
        "A_R": A_R,
        "m_x": c["massx_nd"],
        "m_y": c["massy_nd"],
        "k_zz": K_ZZ,
        "J_z": c["IzzJzz_nd"] - pp["mass_nd"] * K_ZZ**2,
        "R_0": -c["coeff_drag_fore"],
        "X_0F": c["coeff_drag_fore"],
        "X_0A": c["coeff_drag_aft"],
        "X_vr": c["xvr_nd"],
        "Y_v": c["yv_nd"],
        "Y_r": c["yr_nd"],
        "N_v": c["nv_nd"],
        "N_r": c["nr_nd"],
        "C_D": c["coeff_drag_sway"],
        "C_rY": c["cry_cross_flow"],
        "C_rN": c["crn_cross_flow"],
        "k0": c["kt_coeff0"],
        "k1": c["kt_coeff1"],
        "k2": c["kt_coeff2"],
        "t_P": c["t_prop"],
        "w_P0": c["w_prop_zero"],
        "x_P": c["xp_prop_nd"],
        "tau_P": c["tau_prop"],
        "C_P": c["coeff_cp_prop"],
        "t_R": c["t_rudder"],
        "a_H": c["ah_rudder"],
        "x_H": c["xh_rudder_nd"],
        "x_R": pp["x_location_rudder"] / pp["lpp"],
        "l_R": c["lr_rudder_nd"],
        "epsilon": c["epsilon_rudder"],
        "kappa": c["kx_rudder"] / c["epsilon_rudder"],
        "f_alpha": 6.13 * aspect / (2.25 + aspect),
        "gamma_R_minus": c["gammaP_rudder"],
        "gamma_R_plus": c["gammaN_rudder"],
    }


#: the MMGParams fields that are one of the files' coefficients as they are: field -> file name
DIRECT = {
    "m_x": "massx_nd", "m_y": "massy_nd", "X_0F": "coeff_drag_fore", "X_0A": "coeff_drag_aft",
    "X_vr": "xvr_nd", "Y_v": "yv_nd", "Y_r": "yr_nd", "N_v": "nv_nd", "N_r": "nr_nd",
    "C_D": "coeff_drag_sway", "C_rY": "cry_cross_flow", "C_rN": "crn_cross_flow",
    "t_P": "t_prop", "w_P0": "w_prop_zero", "tau_P": "tau_prop", "C_P": "coeff_cp_prop",
    "t_R": "t_rudder", "a_H": "ah_rudder", "l_R": "lr_rudder_nd", "epsilon": "epsilon_rudder",
    "gamma_R_minus": "gammaP_rudder", "gamma_R_plus": "gammaN_rudder",
}  # fmt: skip


def bounds(folder, names) -> dict:
    """The authors' search bounds (the files' params_min, params_max) of the MMGParams fields
    ``names`` (each in :data:`DIRECT`): {field: (lo, hi)}."""
    path = Path(folder) / "MMG_params.csv"
    x0, lo, hi = (_table(path, k) for k in ("params_init", "params_min", "params_max"))
    out = {}
    for n in names:
        k = DIRECT.get(n)
        # some of the files' bounds are of the magnitude (lr_rudder_nd -1.08 in [0.5, 1.5]): not a search space
        if k is None or not lo[k] <= x0[k] <= hi[k]:
            ok = [f for f, k in DIRECT.items() if lo[k] <= x0[k] <= hi[k]]
            raise ConfigError(f"{n}: no search bounds in {path} that hold its starting value; allowed: {', '.join(ok)}")
        out[n] = (lo[k], hi[k])
    return out


def windage(folder, L: float, d: float) -> dict:
    """The wind areas of the files' principal particulars for the ship of length L and draught d
    [m] (at the Froude scale :func:`scale`): A_F, A_L [m^2] (projected transverse and lateral) and
    x_AL [m] (their LCW, midship to the lateral area's centre, taken as forward-positive: -0.013 m on
    the 3 m Esso Osaka model, 0.4 % of L, so the sign hardly matters)."""
    pp = _table(Path(folder) / "principal_particulars.csv", "value")
    lam = scale(pp, L, d, folder)
    A_F, A_L = pp["area_projected_trans"] * lam**2, pp["area_projected_lateral"] * lam**2
    return {"A_F": A_F, "A_L": A_L, "x_AL": pp["LCW"] * lam}
