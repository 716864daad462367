"""KVLCC2 on the MMG plant against the SIMMAN 2008 free-running tests: python -m pipelines.simman [--out DIR].

Every trial of ``kvlcc2_freerunning.csv`` (``../shared/data``, or SHIPMC_DATA: the indices of
MARIN's and HSVA's free-running model tests, full-scale units; cite them as "SIMMAN 2008
free-running tests of KVLCC2 (MARIN; HSVA)") is run on ``ship=kvlcc2`` at the trial's approach
speed (HSVA's model-scale speed at full scale by its Froude number), to the side the trial turns
first, with the definitions of ``shipmc.manoeuvring.manoeuvres`` (the ones the indices were computed with):
35 deg turning circles (advance, transfer, tactical diameter over L, time to 90 deg [s], steady
speed ratio), a/b zig-zags (first three overshoots).  The file's ``time_90_nd`` holds 164.7 and
175.6: seconds at full scale (t U/L would be about 4.3), compared as such.

Three variants, each a column:
- ``config``: the propeller rate that holds the approach speed going straight (the plant's
  default, Yasukawa and Yoshimura's self-propulsion point), k_zz = 0.25 (their value);
- ``simman_rpm``: MARIN's measured propeller rate (the trial's own, or 91.65 rpm, the mean of its
  turning circles', where a zig-zag's is not given; HSVA gives none, so this column is empty
  there): the ship then slowly changes speed from the approach speed;
- ``kzz_0.24``: the yaw radius of gyration SIMMAN specifies, 0.24 L, the rate as ``config``.

Writes simman.csv (one row per trial x index: measured, each variant and its difference) and
simman.md into --out (default results/manoeuvres/).

``--fit``: KVLCC2's yaw coefficients fitted to the indices (``shipmc.manoeuvring.indexfit``), leave
one manoeuvre out: a manoeuvre is a rudder/switch angle pair and side, both facilities' runs of it
together (MARIN's zz_10 port with HSVA's Z_10_10_P), or one turning circle; each is predicted by
the coefficients fitted on all the others, and an all-manoeuvres fit is reported beside.  Writes
simman_fit.csv (trial x index: measured, the published set, held out, in sample),
simman_fit_coefficients.csv (each fold's coefficients) and simman_fit.md.  ``--workers`` folds
run at once (one process each).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from pipelines.args import ArgumentParser
from pipelines.common import cfg_of
from shipmc.assembly.build import make_truth
from shipmc.manoeuvring import indexfit
from shipmc.manoeuvring import manoeuvres as mv
from shipmc.manoeuvring import trials as tl
from shipmc.storage.files import write_csv

G = 9.81
MARIN_RPM = 91.65  #: the mean propeller rate of MARIN's two turning circles [rpm, full scale]
TURN = ["advance_L", "transfer_L", "tactical_diameter_L", "time_90_nd", "steady_speed_ratio"]
NAMES = {"time_90_nd": "time_90_s"}  #: the file's column holds seconds
ZIGZAG = list(indexfit.OVERSHOOTS)


def zigzag_angles(trial: str) -> tuple[float, float]:
    """(rudder, switching heading) [deg] of a trial name: zz_10 = 10/10, Z_20_10_S = 20/10."""
    m = re.fullmatch(r"zz_-?(\d+)", trial) or re.fullmatch(r"Z_(\d+)_(\d+)_[SP]", trial)
    a = float(m.group(1))
    return a, float(m.group(2)) if m.lastindex == 2 else a


def variants(row) -> dict:
    """{variant: overrides} for one trial (module docstring)."""
    L = 320.0
    U = row.U0_m_s if row.facility == "MARIN" else row.Fn * np.sqrt(G * L)
    base = ["ship=kvlcc2", f"ship.speed={U:.4f}"]
    rpm = row.rev0 if np.isfinite(row.rev0) else MARIN_RPM
    out = {"config": base, "kzz_0.24": base + ["ship.mmg.k_zz=0.24"]}
    if row.facility == "MARIN":
        out["simman_rpm"] = base + [f"ship.mmg.n_P={rpm / 60:.5f}"]
    return out


def indices(row, overrides) -> dict:
    truth = make_truth(cfg_of(*overrides).ship)
    s = truth.ship
    side = 1.0 if row.side == "starboard" else -1.0
    if row.trial.startswith("tc"):
        tc = indexfit.turning_indices(mv.turning_circle(truth, np.deg2rad(35), dt=0.5, side=side), s.L)
        tc["time_90_nd"] = tc.pop("time_90_s")  # the file's name for it
        return tc
    a, b = zigzag_angles(row.trial)
    o = mv.zigzag(truth, np.deg2rad(a), np.deg2rad(b), dt=0.1, reversals=3, side=side)["overshoots_deg"]
    return dict(zip(ZIGZAG, o + [np.nan] * 3))


def table(measured: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for _, r in measured.iterrows():
        sims = {v: indices(r, o) for v, o in variants(r).items()}
        for k in TURN if r.trial.startswith("tc") else ZIGZAG:
            if not np.isfinite(r[k]):
                continue
            row = {"facility": r.facility, "trial": r.trial, "side": r.side, "index": NAMES.get(k, k), "measured": r[k]}
            for v in ("config", "simman_rpm", "kzz_0.24"):
                x = sims.get(v, {}).get(k, np.nan)
                row[v], row[f"{v}_minus_measured"] = x, x - r[k]
            rows.append(row)
    return pd.DataFrame(rows)


def markdown(df: pd.DataFrame) -> str:
    cols = ["facility", "trial", "side", "index", "measured", "config", "simman_rpm", "kzz_0.24"]
    lines = [
        "# KVLCC2 (MMG) against the SIMMAN 2008 free-running tests (`python -m pipelines.simman`)",
        "",
        "Generated: rewritten by every run. Measured: SIMMAN 2008 free-running tests of KVLCC2 (MARIN; HSVA),",
        "indices computed with shipmc's definitions. `config`: the plant as configured (propeller at the",
        "self-propulsion point of the approach speed, k_zz 0.25); `simman_rpm`: MARIN's propeller rate;",
        "`kzz_0.24`: SIMMAN's yaw radius of gyration. Overshoots in deg, turning distances over L, time in s.",
        "",
        "| " + " | ".join(cols) + " |",
        "|" + "---|" * len(cols),
    ]
    for _, r in df.iterrows():
        cells = [r[c] if isinstance(r[c], str) else ("" if not np.isfinite(r[c]) else f"{r[c]:.3g}") for c in cols]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def manoeuvres(measured: pd.DataFrame) -> list[tuple[str, indexfit.Manoeuvre]]:
    """[(group, manoeuvre)] of the measured trials: the group is what leave-one-out holds out
    together (the same angles and side at either facility; one turning circle)."""
    out = []
    for _, r in measured.iterrows():
        truth = make_truth(cfg_of(*variants(r)["config"]).ship)
        side = 1.0 if r.side == "starboard" else -1.0
        common = {"name": f"{r.facility} {r.trial}", "ship": truth.ship, "params": truth.plant.p, "side": side}
        if r.trial.startswith("tc"):
            m = indexfit.Manoeuvre(kind="turning", delta=np.deg2rad(35), measured=_measured(r, TURN), **common)
            group = f"tc {r.side}"
        else:
            a, b = zigzag_angles(r.trial)
            m = indexfit.Manoeuvre(
                kind="zigzag", delta=np.deg2rad(a), psi_switch=np.deg2rad(b), measured=_measured(r, ZIGZAG), **common
            )
            group = f"{a:g}/{b:g} {r.side}"
        out.append((group, m))
    return out


def _measured(r, keys) -> dict:
    """{index: measured} of the row's indices that the fit uses (not the steady speed ratio)."""
    fitted = (*indexfit.TURNING, *ZIGZAG)
    return {NAMES.get(k, k): float(r[k]) for k in keys if NAMES.get(k, k) in fitted}


def _fit_fold(args):
    held, ms = args
    train = [m for g, m in ms if g != held]
    return held, indexfit.fit(train, train[0].params)


def predicted(m: indexfit.Manoeuvre, values: dict) -> dict:
    """The indices of ``m`` with the coefficients ``values`` at simman's steps (0.1 s, 0.5 s)."""
    names = list(values)
    theta = np.array([[values[n]] for n in names])
    return indexfit.indices(m, names, theta, dt=0.1 if m.kind == "zigzag" else 0.5)[0]


def fit_table(measured: pd.DataFrame, workers: int = 1) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(indices, coefficients): every index measured, by the published set, held out and in
    sample; each fold's fitted coefficients (fold "all": every manoeuvre)."""
    ms = manoeuvres(measured)
    groups = list(dict.fromkeys(g for g, _ in ms))
    jobs = [(g, ms) for g in groups] + [(None, ms)]
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers) as ex:
            fits = dict(ex.map(_fit_fold, jobs))
    else:
        fits = dict(map(_fit_fold, jobs))
    published = {n: getattr(ms[0][1].params, n) for n in indexfit.YAW}
    rows = []
    for g, m in ms:
        sims = {
            "published": predicted(m, published),
            "held_out": predicted(m, fits[g]["values"]),
            "in_sample": predicted(m, fits[None]["values"]),
        }
        for k, meas in m.measured.items():
            if np.isfinite(meas):
                row = {"manoeuvre": m.name, "group": g, "index": k, "measured": meas}
                rows.append(row | {v: sims[v][k] for v in sims})
    coefs = [
        {"held_out": "none (all)" if g is None else g, "cost": f["cost"], "cost_start": f["cost_start"]}
        | f["values"]
        | {"at_bound": " ".join(f["at_bound"]), "nfev": f["nfev"]}
        for g, f in fits.items()
    ]
    return pd.DataFrame(rows), pd.DataFrame(coefs)


def within(df: pd.DataFrame, column: str) -> tuple[int, int, int, int]:
    """(MARIN's first two overshoots within 2 deg, of how many; turning indices within 7 %, of how many)."""
    zz = df[(df.manoeuvre.str.startswith("MARIN")) & df["index"].isin(["overshoot1_deg", "overshoot2_deg"])]
    tc = df[df["index"].isin(indexfit.TURNING)]
    ok_zz = int((np.abs(zz[column] - zz.measured) <= indexfit.TOL_OVERSHOOT).sum())
    ok_tc = int((np.abs(tc[column] / tc.measured - 1) <= indexfit.TOL_TURNING).sum())
    return ok_zz, len(zz), ok_tc, len(tc)


def fit_markdown(df: pd.DataFrame, coefs: pd.DataFrame) -> str:
    cols = ["manoeuvre", "index", "measured", "published", "held_out", "in_sample"]
    lines = [
        "# KVLCC2's yaw coefficients fitted to SIMMAN 2008 (`python -m pipelines.simman --fit`)",
        "",
        "Generated: rewritten by every run. The six MMG yaw coefficients (N_v, N_r, N_vvv, N_vvr, N_vrr, N_rrr)",
        "fitted to the free-running indices (shipmc/manoeuvring/indexfit.py: overshoots in units of 2 deg,",
        "turning indices in units of 7 %). `held_out`: predicted by the fit on every other manoeuvre (the same",
        "angles and side at the other facility held out too); `in_sample`: the fit on all; `published`:",
        "Yasukawa and Yoshimura's set. Overshoots in deg, distances over L, time in s.",
        "",
    ]
    for col in ("published", "held_out", "in_sample"):
        a, n, b, m = within(df, col)
        lines.append(
            f"- {col}: MARIN's 10/10 and 20/20 first two overshoots within 2 deg: {a} of {n}; "
            f"turning indices within 7 %: {b} of {m}"
        )
    lines += ["", "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in df.iterrows():
        lines.append("| " + " | ".join(r[c] if isinstance(r[c], str) else f"{r[c]:.3g}" for c in cols) + " |")
    names = [n for n in indexfit.YAW if n in coefs]
    lines += ["", "Coefficients per fold (cost in squared tolerances):", ""]
    lines += ["| held out | cost | " + " | ".join(names) + " | at bound |", "|" + "---|" * (len(names) + 3)]
    for _, r in coefs.iterrows():
        vals = " | ".join(f"{r[n]:.4g}" for n in names)
        lines.append(f"| {r.held_out} | {r.cost:.3g} | {vals} | {r.at_bound} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/manoeuvres"))
    ap.add_argument("--data", type=Path, default=tl.data_dir() / "kvlcc2_freerunning.csv")
    ap.add_argument("--fit", action="store_true", help="fit the yaw coefficients, leave one manoeuvre out")
    ap.add_argument("--workers", type=int, default=1, help="--fit: folds run at once")
    a = ap.parse_args(argv)
    if not a.data.is_file():
        print(f"{a.data}: no such file (the SIMMAN indices: ../shared/data, or SHIPMC_DATA)", file=sys.stderr)
        return 2
    if a.workers < 1:
        print(f"error: --workers={a.workers}: allowed 1 or more", file=sys.stderr)
        return 2
    a.out.mkdir(parents=True, exist_ok=True)
    if a.fit:
        df, coefs = fit_table(pd.read_csv(a.data), a.workers)
        write_csv(df, a.out / "simman_fit.csv")
        write_csv(coefs, a.out / "simman_fit_coefficients.csv")
        text = fit_markdown(df, coefs)
        (a.out / "simman_fit.md").write_text(text)
        print(text)
        return 0
    df = table(pd.read_csv(a.data))
    write_csv(df, a.out / "simman.csv")
    (a.out / "simman.md").write_text(markdown(df))
    print(markdown(df))
    return 0


if __name__ == "__main__":
    sys.exit(main())
