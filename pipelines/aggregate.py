"""Aggregate a sweep folder, complete or partial: python -m pipelines.aggregate DIR.

Writes replicates.csv, summary.csv, tables/<metric>.{csv,tex,md} and paired.csv into DIR, and lists
the jobs missing.csv names (cluster tasks that ended without results).
"""

import sys

from pipelines.args import ArgumentParser
from shipmc.base.errors import ConfigError
from shipmc.reporting.aggregation import aggregate


def main(argv=None):
    p = ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweep_dir", help="a folder of job folders (results/sweeps/<name>/<time>)")
    args = p.parse_args(argv)
    try:
        out = aggregate(args.sweep_dir)
    except (FileNotFoundError, ConfigError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    rep = out["replicates"]
    print(f"{rep['job'].nunique()} jobs, {len(rep)} replicates; swept: {', '.join(rep.attrs['swept']) or '-'}")
    for m in out["missing"].itertuples():
        print(f"missing: job #{m.job} (Slurm {m.slurm_job}) ended {m.state} ({m.reason}): {m.overrides}")
    for metric, (_, t) in out["tables"].items():
        print(f"\n{metric}\n{t.to_string()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
