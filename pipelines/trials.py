"""Measured trials replayed through the plants: python -m pipelines.trials [DIR] [--ship S] [--out DIR].

Every trial file under DIR (shipmc's trial format or FRT-DS-ESSO's, ``shipmc/manoeuvring/trials.py``; other
CSV files are passed over with a line saying why) is replayed open loop, its measured rudder and
propeller rate from the measured state 2 s before the execute, through:

- ``identified``: the Nomoto model K' T' identified from the folder's measured zig-zags, each
  zig-zag replayed with the model of the *other* zig-zags (leave one out: a prediction, not a fit);
  a turn with the model of all of them; its neutral rudder delta_0 (the median of theirs: the
  propeller's asymmetry and the pond's wind) taken off the measured rudder;
- the ship config's truth plants named by ``--plants`` (default ``clarke``, the linear model from
  main dimensions, ``clarke_fin``, the same with the rudder's fin damping, and ``mmg``: for
  ``ship=esso_osaka`` the authors' coefficient set on its cross-flow hull, ``shipmc/plants/osaka.py``,
  with the config's ``mmg_fit`` in place of its hull coefficients, and as ``mmg, starting set``
  without them);
- with ``--fit-mmg``, ``mmg, leave one out``: each trial replayed with the hull coefficients
  fitted to the *other* trials (``shipmc.manoeuvring.mmgfit``), a prediction where ``mmg`` is in-sample;

each at the trial's mean measured speed over the replay (a yaw-only plant holds it; Nomoto
scaling); a 3-DOF plant feels the measured wind (``shipmc.environment.windload``, Blendermann's loads on the
ship's windage; ``--no-wind`` leaves it out).  A replay whose drift angle exceeds 60 deg is flagged ``diverged``.

Identification: each measured zig-zag is fitted with Nomoto's first-order model at its mean speed,
the same with the speed schedule of the trial (K', T' held), and Norrbin's cubic
(``shipmc.manoeuvring.manoeuvres.fit_nomoto``, unbounded in the damping: a course-unstable fit is reported,
not clipped).  The design model is the median K', T' of the first-order fits over the zig-zags.

``--fit-mmg`` fits ``shipmc.manoeuvring.mmgfit.FREE`` from the starting set to all the trials and to all but
each one (``--jobs`` at a time; some 25 min on 2 cores for the eight Esso Osaka trials) into
mmg_fit.csv, and says so when the ship config's ``mmg_fit`` is not the fit to all of them.

Writes into --out (default results/trials/): identified.csv (each fit and the pooled design
model, with the files it came from), trials.csv (each trial x plant: RMS heading, yaw-rate, speed
and position errors, each index measured, simulated and their difference), trials.md, and a
figure per trial (fig_<trial>.png/pdf: heading and track, measured against each plant).  The
figures draw the measured records: for the FRT-DS-ESSO files (CC BY-NC-SA 4.0) they are not
committed (results/trials/.gitignore), the tables of derived numbers are.
"""

from __future__ import annotations

import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from pipelines.args import ArgumentParser, refuse
from pipelines.common import PAGE, cfg_of, figure, save
from shipmc.assembly.build import make_truth, windage
from shipmc.base.errors import ConfigError
from shipmc.manoeuvring import manoeuvres as mv
from shipmc.manoeuvring import mmgfit, openloop
from shipmc.manoeuvring import trials as tl
from shipmc.running import api
from shipmc.storage.files import write_csv

DEFAULT_DIR = tl.data_dir() / "esso_osaka"


def load(folder: Path) -> list[tl.Trial]:
    """Every trial file under ``folder``, sorted by name; a file that is not a trial is named and passed over."""
    out = []
    for p in sorted(Path(folder).rglob("*.csv")):
        try:
            t = tl.read(p)
            t.kind  # noqa: B018  (a record whose rudder is never held is not a trial)
        except ConfigError as e:
            print(f"passed over: {e}", file=sys.stderr)
            continue
        out.append(t)
    return out


def identify(zigzags: list[tl.Trial], L: float) -> pd.DataFrame:
    """identified.csv: each zig-zag's fits (module docstring) and the pooled design model."""
    rows = []
    for z in zigzags:
        for model, kw in (("nomoto", {}), ("nomoto_scheduled", {"scheduled": True}), ("norrbin", {"cubic": True})):
            f = api.identify(z, L, **kw)
            U = f["U"]
            rows.append(
                {
                    "trial": z.name,
                    "model": model,
                    "U_m_s": U,
                    "K_nd": f["K_nd"],
                    "T_nd": f["T_nd"],
                    "n3_nd": f["a2"] / f["a1"] * (U / L) ** 2 if f["a1"] else np.nan,  # n3 = alpha K = a2/a1
                    "K_1_s": f["K"],
                    "T_s": f["T"],
                    "delta_0_deg": np.rad2deg(f["delta_0"]),
                    "stable": f["stable"],
                    "heading_rms_deg": np.rad2deg(f["psi_rms"]),
                    "yaw_rate_rms_deg_s": np.rad2deg(f["r_rms"]),
                    "at_bound": " ".join(f["at_bound"]),
                }
            )
    df = pd.DataFrame(rows)
    first = df[df.model == "nomoto"]
    K, T, d0 = design(df)
    pooled = {"trial": "median of " + " ".join(first.trial), "model": "design", "K_nd": K, "T_nd": T}
    pooled |= {"delta_0_deg": np.rad2deg(d0), "stable": T > 0}
    return pd.concat([df, pd.DataFrame([pooled])], ignore_index=True)


def design(ident: pd.DataFrame, leave_out: str | None = None) -> tuple[float, float, float]:
    """(K', T', delta_0 [rad]): the medians of the first-order fits over the zig-zags, without ``leave_out``."""
    f = ident[(ident.model == "nomoto") & (ident.trial != leave_out)]
    return float(f.K_nd.median()), float(f.T_nd.median()), float(np.deg2rad(f.delta_0_deg.median()))


def ship_at(base, U: float, model: str, KT=None):
    """The ship config node at speed U [m/s] on truth plant ``model``; K, T from (K', T') if given."""
    c = OmegaConf.create(OmegaConf.to_container(base))
    c.model, c.speed = model, float(U)  # the config's K, T scaled to U
    if KT is not None:  # or (K', T') at U
        c.U, c.speed, c.K, c.T, c.alpha = float(U), None, KT[0] * U / c.L, KT[1] * c.L / U, 0.0
    return c


def _fit(args):
    run, records, leave_out = args
    used = [r for r in records if r.name != leave_out]
    f = api.fit_mmg(used, run)
    return {"fit": "all" if leave_out is None else f"without {leave_out}", "trials": len(used)} | f


def fit_mmg(trials: list[tl.Trial], ship: str, jobs: int) -> pd.DataFrame:
    """mmg_fit.csv: ``shipmc.manoeuvring.mmgfit.FREE`` of ``ship`` fitted from its MMG set (its files'
    values, without the config's ``mmg_fit``) to all the trials, and to all but each one (leave one
    out), ``jobs`` fits at a time; a row per fit: the values, the objective before and after, the
    coefficients on a bound of the authors' search, the evaluations."""
    run = [f"ship={ship}"]
    tasks = [(run, trials, None)] + [(run, trials, t.name) for t in trials]
    with ProcessPoolExecutor(jobs) as pool:
        fits = list(pool.map(_fit, tasks))
    rows = []
    for f in fits:
        row = {"fit": f["fit"], "trials": f["trials"]} | f["values"]
        row |= {"cost_start": f["cost_start"], "cost": f["cost"], "at_bound": " ".join(f["at_bound"])}
        rows.append(row | {"nfev": f["nfev"], "status": f["status"]})
    return pd.DataFrame(rows)


def fitted(mfit: pd.DataFrame | None, row: str) -> dict | None:
    """The coefficients of mmg_fit.csv's row ``row`` ("all", "without <trial>"), or None."""
    if mfit is None or row not in set(mfit.fit):
        return None
    r = mfit[mfit.fit == row].iloc[0]
    return {k: float(r[k]) for k in mmgfit.FREE}


DRIFT_MAX = 60.0  #: deg: a replay whose drift angle goes beyond has left every plant's range: diverged


def replay_all(
    trials: list[tl.Trial], base, ident: pd.DataFrame, plants, wind: bool = True, mfit: pd.DataFrame | None = None
) -> tuple[pd.DataFrame, dict, list]:
    """Each trial on each plant at the trial's mean measured speed over the replay; a 3-DOF plant
    of a record with wind twice, with the measured wind and, as ``<plant>, no wind``, without.
    On ``mmg`` with a ship whose config has an ``mmg_fit``, also ``mmg, starting set`` (without
    it); with ``mfit`` (:func:`fit_mmg`), ``mmg, leave one out`` (the fit to the other trials).
    Returns the rows, the traces and the (trial, plant) replays that could not run."""
    rows, traces, skipped = [], {}, []
    for tr in trials:
        i0 = openloop.replay_start(tr)
        U = float(np.hypot(tr.u[i0 : tr.end], tr.v[i0 : tr.end]).mean())
        K, T, d0 = design(ident, tr.name if tr.kind == "zigzag" else None)
        # the identified model's neutral rudder: the plant sees delta - delta_0
        runs = {"identified": (ship_at(base, U, "norrbin", (K, T)), d0, False)}
        for p in plants:
            runs[p] = (ship_at(base, U, p), 0.0, wind)
            if wind and tr.air_velocity() is not None:
                runs[f"{p}, no wind"] = (ship_at(base, U, p), 0.0, False)
        if "mmg" in plants and base.get("mmg_fit"):
            runs["mmg, starting set"] = (OmegaConf.merge(ship_at(base, U, "mmg"), {"mmg_fit": None}), 0.0, wind)
        loo = fitted(mfit, f"without {tr.name}")
        if "mmg" in plants and loo is not None:
            runs["mmg, leave one out"] = (OmegaConf.merge(ship_at(base, U, "mmg"), {"mmg_fit": loo}), 0.0, wind)
        for name, (c, d0, blow) in runs.items():
            given = tr.window(0, len(tr.t))
            given.delta = tr.delta - d0
            try:
                truth = make_truth(c)
                if blow and not truth.ip:
                    continue  # a yaw-only plant takes no wind: its row is the no-wind one
                sim = openloop.replay(truth, given, start=i0, windage=windage(c) if blow else None)
            except ConfigError as e:
                print(f"{tr.name} on {name}: {e}", file=sys.stderr)
                skipped.append((tr.name, name))
                continue
            traces[tr.name, name] = sim
            row = {"trial": tr.name, "plant": name, "U_m_s": U} | openloop.compare(tr, sim, i0)
            drift = mv.max_drift_deg(sim) if np.all(np.isfinite(sim["v"])) else np.inf
            row["max_drift_deg_simulated"] = drift
            row["diverged"] = bool(drift > DRIFT_MAX)
            rows.append(row)
    return pd.DataFrame(rows), traces, skipped


def fig_trial(tr: tl.Trial, traces: dict, out: Path) -> None:
    fig, (a, b) = figure(PAGE, 2.6, ncols=2)
    i0 = openloop.replay_start(tr)
    sl = slice(i0, tr.end)
    a.plot(tr.t[sl], np.rad2deg(tr.psi[sl]), "k", label="measured")
    b.plot(tr.y[sl], tr.x[sl], "k", label="measured")
    for (name, plant), sim in traces.items():
        if name != tr.name:
            continue
        ok = np.abs(sim["psi"][:, 0] - sim["psi"][0, 0]) < 4 * np.pi  # a diverging plant is drawn to 720 deg
        a.plot(sim["t"][ok, 0], np.rad2deg(sim["psi"][ok, 0]), label=plant)
        b.plot(sim["y"][ok, 0], sim["x"][ok, 0], label=plant)
    lo, hi = np.rad2deg([tr.psi[sl].min(), tr.psi[sl].max()])
    a.set_ylim(lo - 0.5 * (hi - lo) - 10, hi + 0.5 * (hi - lo) + 10)  # a diverging plant leaves the view
    a.set_xlabel("t [s]")
    a.set_ylabel("heading [deg]")
    b.set_xlabel("y [m] (east)")
    b.set_ylabel("x [m] (north)")
    b.set_aspect("equal", adjustable="datalim")
    a.legend(loc="best")
    save(fig, out / f"fig_{tr.name}.png")


def markdown(df: pd.DataFrame, ident: pd.DataFrame, command: str) -> str:
    cols = ["trial", "plant", "heading_rms_deg", "yaw_rate_rms_deg_s", "speed_rms_m_s", "position_rms_m"]
    idx = [c for c in df.columns if c.endswith("_error")]
    lines = [
        f"# Measured trials replayed (`{command}`)",
        "",
        "Generated: rewritten by every run. Open loop: the measured rudder and propeller rate from the",
        "measured state 2 s before the execute. `identified`: Nomoto K', T' of the other zig-zags.",
        "`mmg`: the config's fitted hull coefficients (mmg_fit.csv, all trials: in-sample); `mmg, leave one",
        "out`: those fitted to the other trials (a prediction); `mmg, starting set`: the authors' values.",
        "",
        "| " + " | ".join(cols + [c.replace("_error", " error") for c in idx]) + " |",
        "|" + "---|" * (len(cols) + len(idx)),
    ]
    for _, r in df.iterrows():
        cells = [r.trial, r.plant] + [f"{r[c]:.3g}" for c in cols[2:] + idx]
        lines.append("| " + " | ".join(str(c).replace("nan", "") for c in cells) + " |")
    d = ident[ident.model == "design"].iloc[0]
    lines += ["", f"Design model (median of the zig-zags' first-order fits): K' = {d.K_nd:.3g}, T' = {d.T_nd:.3g}."]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path, default=DEFAULT_DIR, help="trial files (searched recursively)")
    ap.add_argument("--ship", default="esso_osaka", help="the ship config of the trials")
    ap.add_argument(
        "--plants", nargs="*", default=["clarke", "clarke_fin", "mmg"], help="the ship's truth plants to replay on"
    )
    ap.add_argument("--out", type=Path, default=Path("results/trials"))
    ap.add_argument("--no-wind", action="store_true", help="replay without the measured wind")
    ap.add_argument(
        "--fit-mmg",
        action="store_true",
        help="fit the MMG hull coefficients to the trials, and to each leave-one-out subset (mmg_fit.csv)",
    )
    ap.add_argument("--jobs", type=int, default=2, help="fits at a time with --fit-mmg")
    a = ap.parse_args(argv)
    if not a.folder.is_dir():
        refuse(f"{a.folder}: no such folder; allowed: the measured trials (../shared/data/esso_osaka, or SHIPMC_DATA)")
    if a.out.exists() and not a.out.is_dir():
        refuse(f"--out {a.out}: a file, not a folder; allowed: a folder (or a path not yet taken)")
    trials = load(a.folder)
    zigzags = [t for t in trials if t.kind == "zigzag"]
    if len(zigzags) < 2:  # each zig-zag is replayed with the model of the others
        refuse(
            f"{a.folder}: {len(zigzags)} zig-zag among {len(trials)} trials; allowed: two or more, for the "
            "leave-one-out design model"
        )
    base = cfg_of(f"ship={a.ship}").ship
    ident = identify(zigzags, base.L)
    a.out.mkdir(parents=True, exist_ok=True)
    mfit = None
    if a.fit_mmg:
        mfit = fit_mmg(trials, a.ship, a.jobs)
        write_csv(mfit, a.out / "mmg_fit.csv")
        print(mfit.to_string(index=False))
        held = base.get("mmg_fit")
        new = fitted(mfit, "all")
        if held is None or any(abs(held[k] / new[k] - 1) > 1e-3 for k in new):
            values = ", ".join(f"{k}: {v:.4g}" for k, v in new.items())
            print(f"ship={a.ship}'s mmg_fit is not this fit: set mmg_fit: {{{values}}}", file=sys.stderr)
    df, traces, skipped = replay_all(trials, base, ident, a.plants, wind=not a.no_wind, mfit=mfit)
    write_csv(ident, a.out / "identified.csv")
    write_csv(df, a.out / "trials.csv")
    command = " ".join(["python -m pipelines.trials", *(argv if argv is not None else sys.argv[1:])])
    (a.out / "trials.md").write_text(markdown(df, ident, command))
    for tr in trials:
        fig_trial(tr, traces, a.out)
    print(df[["trial", "plant", "heading_rms_deg", "position_rms_m"]].to_string(index=False))
    if skipped:  # the tables hold what ran; the run is not complete
        plants = sorted({p for _, p in skipped})
        print(f"error: {len(skipped)} replays could not run ({', '.join(plants)}; the lines above say why)",
              file=sys.stderr)  # fmt: skip
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
