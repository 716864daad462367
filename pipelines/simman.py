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
from shipmc.manoeuvring import manoeuvres as mv
from shipmc.manoeuvring import trials as tl
from shipmc.storage.files import write_csv

G = 9.81
MARIN_RPM = 91.65  #: the mean propeller rate of MARIN's two turning circles [rpm, full scale]
TURN = ["advance_L", "transfer_L", "tactical_diameter_L", "time_90_nd", "steady_speed_ratio"]
NAMES = {"time_90_nd": "time_90_s"}  #: the file's column holds seconds
ZIGZAG = ["overshoot1_deg", "overshoot2_deg", "overshoot3_deg"]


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
        tc = mv.turning_circle(truth, np.deg2rad(35), dt=0.5, side=side)
        return {
            "advance_L": tc["advance_m"] / s.L,
            "transfer_L": tc["transfer_m"] / s.L,
            "tactical_diameter_L": tc["tactical_diameter_m"] / s.L,
            "time_90_nd": tc["time_90_s"],
            "steady_speed_ratio": tc["steady_speed_ratio"],
        }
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


def main(argv=None):
    ap = ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/manoeuvres"))
    ap.add_argument("--data", type=Path, default=tl.data_dir() / "kvlcc2_freerunning.csv")
    a = ap.parse_args(argv)
    if not a.data.is_file():
        print(f"{a.data}: no such file (the SIMMAN indices: ../shared/data, or SHIPMC_DATA)", file=sys.stderr)
        return 2
    df = table(pd.read_csv(a.data))
    a.out.mkdir(parents=True, exist_ok=True)
    write_csv(df, a.out / "simman.csv")
    (a.out / "simman.md").write_text(markdown(df))
    print(markdown(df))
    return 0


if __name__ == "__main__":
    sys.exit(main())
