"""The command line: ``shipmc`` (or ``python -m shipmc``) runs one configuration as a Monte-Carlo
batch; ``+sweep=NAME`` runs a preset multirun (``shipmc --help``).

Before Hydra starts (and makes a run folder), :func:`precheck` composes and validates what the
command line asks for, so that every input error is one line on stderr with exit code 2 and leaves
nothing on disk; then :func:`cli` hands over to the Hydra job, ``shipmc.running.app.main``.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import sys
from importlib import resources
from pathlib import Path

import pandas as pd
from hydra import compose as hydra_compose
from hydra import initialize_config_module
from hydra._internal.config_loader_impl import get_overrides_dirname
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from shipmc.assembly import config
from shipmc.assembly.validation import keys_of, no_such_key, refuse_renamed, validate
from shipmc.base.errors import ConfigError
from shipmc.running import app, callbacks
from shipmc.storage import catalog, manifest


def help_text() -> str:
    """``shipmc --help``: the groups and their options, the presets, the outputs."""
    conf = resources.files(config.CONF_MODULE)
    groups = []
    for d in sorted(p for p in conf.iterdir() if p.is_dir() and p.name not in ("hydra", "__pycache__")):
        opts = sorted(f.name[:-5] for f in d.iterdir() if f.name.endswith(".yaml"))
        groups.append(f"  {d.name:15s} {', '.join(opts)}")
        for sub in sorted(p for p in d.iterdir() if p.is_dir() and p.name != "__pycache__"):
            opts = sorted(f.name[:-5] for f in sub.iterdir() if f.name.endswith(".yaml"))
            groups.append(f"  {d.name + '/' + sub.name:15s} {', '.join(opts)}")
    return "\n".join(
        [
            "shipmc: batch Monte-Carlo simulation of ship trajectory-tracking control",
            "",
            "usage: shipmc [GROUP=OPTION ...] [KEY=VALUE ...]       one configuration, mc.runs replicates",
            "       shipmc +sweep=NAME [KEY=A,B ...]                a preset multirun (no -m needed)",
            "       shipmc -m KEY=A,B ...                           any multirun",
            "       shipmc --cfg job                                print the composed config",
            "       shipmc runs [DIR] [KEY=VALUE ...] [--csv]        the past jobs under DIR (results)",
            "       shipmc --hydra-help | --shell-completion install=bash",
            "",
            "config groups and their options (python -m shipmc is the same command):",
            *groups,
            "",
            "examples:",
            "  shipmc mc.runs=1000 waves.Hs=5",
            "  shipmc experiment=robust_10hz start=offset ship.rate_max_deg_s=3",
            "  shipmc debug=default                                  a tiny run, for trying things",
            "  shipmc +sweep=waves controller=pid",
            "",
            "units in keys: SI is implicit (m, s, m/s, rad/s); other units are named (_deg, _deg_s, _pct).",
            "",
            "outputs: results/runs/<date>/<time>/ (one job) or results/sweeps/<sweep>/<time>/<job>/ with",
            "  metrics.csv (one row per replicate), summary.csv, config.yaml, replicate_000.rrd (rerun FILE);",
            "  a sweep also writes replicates.csv, summary.csv, tables/ and paired.csv into its folder.",
            "Python API: import shipmc; shipmc.simulate([...]), shipmc.trace([...]), shipmc.sweep({...}).",
        ]
    )


def precheck(args) -> None:
    """Before Hydra starts (and makes a run folder): compose the config the command line asks for
    and validate it, once per value of each swept key (the other keys at their first value); Hydra's
    own composition errors (an unknown option or key, a malformed override) become
    :class:`ConfigError` too, so every input error is one line and exit 2 and leaves nothing on disk.
    Skipped when Hydra flags other than -m are given (--cfg, --info, ...): Hydra handles those."""
    if any(a.startswith("-") and a not in ("-m", "--multirun") for a in args):
        return
    if "hydra/launcher=slurm" in (a.lstrip("+~") for a in args) and not callbacks.slurm_installed():
        raise ConfigError(callbacks.SLURM_EXTRA_MISSING)
    try:
        parsed = OverridesParser.create().parse_overrides([a for a in args if not a.startswith("-")])
        keys, choices = [], []
        for o in parsed:
            key = o.input_line.split("=", 1)[0]
            if key.lstrip("+~").startswith("hydra") and key != "hydra.searchpath":
                continue  # launcher and output settings: Hydra's, checked by Hydra (the search path
                # decides which options exist, so it is kept)
            values = list(o.sweep_string_iterator()) if o.is_sweep_override() else [None]
            keys.append((key, o.input_line))
            choices.append(values)
        base = [line if v[0] is None else f"{k}={v[0]}" for (k, line), v in zip(keys, choices)]
        first = compose(base)
        validate(first)
        for i, ((k, line), vs) in enumerate(zip(keys, choices)):
            seen = [(vs[0], OmegaConf.select(first, k.lstrip("+~")))]
            for v in vs[1:]:
                c = compose(base[:i] + [f"{k}={v}"] + base[i + 1 :])
                validate(c)
                value = OmegaConf.select(c, k.lstrip("+~"))
                same = next((w for w, x in seen if x is not None and x == value), None)
                if same is not None:
                    # the same job twice: its replicates would be counted twice, narrowing the CI
                    raise ConfigError(f"{line}: {same} and {v} are the same value; allowed: distinct values")
                seen.append((v, value))
    except (HydraException, OmegaConfBaseException) as e:
        raise ConfigError(_one_line(e, [a for a in args if not a.startswith("-")])) from None
    except (AssertionError, AttributeError):
        raise ConfigError(_null_block([a for a in args if not a.startswith("-")])) from None
    given = dict(a.split("=", 1) for a in args if a.startswith(("hydra.run.dir=", "hydra.sweep.dir=")))
    multirun = asks_multirun(args)
    out = given.get("hydra.sweep.dir" if multirun else "hydra.run.dir")
    check_writable(Path(out or "results"))
    if out and Path(out).is_dir():
        resume = any(a.lower() == "resume=true" for a in args)
        check_finished(Path(out), [a for a in args if not a.startswith("-")], multirun, resume)


def check_finished(out: Path, args, multirun: bool, resume: bool) -> None:
    """A run or resume into a folder whose finished jobs hold another config is refused here,
    before Hydra starts and rewrites their ``.hydra/`` files: each finished job's config, composed
    as the new command would compose it (Hydra's own job list for a sweep), against its manifest."""
    if multirun:
        jobs = sweep_jobs(args)
        shared = shared_keys(jobs)
        names = [str(i) if numbered(out) else job_folder(i, over, shared) for i, over in enumerate(jobs)]
        folders = [(out / name, over) for name, over in zip(names, jobs, strict=True)]
    else:
        folders = [(out, [a for a in args if not a.startswith("hydra.")])]
    for folder, over in folders:
        if manifest.read(folder) is not None:  # finished: composed only then (unfinished jobs run)
            manifest.refuse_other_config(folder, manifest.config_text(compose(over)), resume)


def check_writable(folder: Path) -> None:
    """Refuse an output folder that cannot be written (a read-only disk, no permission, a full disk)
    before Hydra makes it: its nearest existing ancestor must be writable, with room for a job's
    fixed files."""
    p = folder if folder.is_absolute() else Path.cwd() / folder
    long = [part for part in p.parts if len(os.fsencode(part)) > config.NAME_MAX]
    if long:  # the file system would refuse it at the first write, after the simulation
        raise ConfigError(
            f"{folder}: a folder name of {len(os.fsencode(long[0]))} bytes; "
            f"allowed: at most {config.NAME_MAX} bytes per name"
        )
    while not p.exists() and p != p.parent:
        p = p.parent
    if not p.is_dir():  # a file where the folder (or a folder above it) would go
        raise ConfigError(f"{folder}: {p} is a file, not a folder; allowed: a folder (or a path not yet taken)")
    if not os.access(p, os.W_OK | os.X_OK):
        raise ConfigError(
            f"{folder}: cannot write there ({p} is read-only or not writable); allowed: a writable folder"
        )
    free = shutil.disk_usage(p).free
    if free < app.BYTES_FIXED:  # Hydra writes its config files there before the job checks its own room
        raise ConfigError(
            f"{folder}: {free / 1e3:.0f} kB free on its disk; allowed: a folder with at least "
            f"{app.BYTES_FIXED / 1e3:.0f} kB free (a job's configs, log and tables)"
        )


def sweep_jobs(args) -> list[list[str]]:
    """The overrides of each job of the multirun ``args`` asks for, in Hydra's order (job i runs
    in folder i): a preset's ``hydra.sweeper.params`` and the command line, as Hydra's basic
    sweeper combines them."""
    base = [a for a in args if not a.startswith(("-", "hydra.run.dir=", "hydra.sweep.dir="))]
    parsed = OverridesParser.create().parse_overrides(base)
    fixed = [o.input_line for o in parsed if not o.is_sweep_override()]  # a preset's params need them
    params = compose(fixed, with_hydra=True).hydra.sweeper.get("params") or {}
    lines = [f"{k}={v}" for k, v in params.items()] + base
    return BasicSweeper.split_arguments(OverridesParser.create().parse_overrides(lines), None)[0]


def shared_keys(jobs) -> list[str]:
    """The keys (or config groups) every job of a sweep sets alike: left out of its folder names."""
    parser, lines = OverridesParser.create(), {}
    for over in jobs:
        for o in parser.parse_overrides(over):
            lines.setdefault(o.key_or_group, []).append(o.input_line)
    return sorted(k for k, v in lines.items() if len(v) == len(jobs) and len(set(v)) == 1)


def numbered(sweep_dir: Path) -> bool:
    """A sweep folder written before job folders said their settings (``0``, ``1``, ...): resumed
    with the same names, so that no job is run and counted twice."""
    return (sweep_dir / "0").is_dir()


def job_folder(num: int, over, shared) -> str:
    """Job ``num``'s folder name, as Hydra names it (``hydra.sweep.subdir``, with the
    ``override_dirname`` the command line configures in :func:`cli`)."""
    parsed = OverridesParser.create().parse_overrides(over)
    return config.job_dir_name(num, get_overrides_dirname(parsed, list(shared), item_sep=",", kv_sep="="))


def compose(overrides, with_hydra: bool = False):
    """The config the overrides compose to (with Hydra's own part if ``with_hydra``), unvalidated."""
    with initialize_config_module(config_module=config.CONF_MODULE, version_base="1.3"):
        return hydra_compose(config_name="config", overrides=list(overrides), return_hydra_config=with_hydra)


def compose_or_refuse(overrides):
    """:func:`compose`, a composition error (a misspelt key, a wrong type, a value outside a
    setting's choices) raised as the CLI's one-line :class:`ConfigError`."""
    try:
        return compose(overrides)
    except (HydraException, OmegaConfBaseException) as e:
        raise ConfigError(_one_line(e, list(overrides))) from None
    except (AssertionError, AttributeError):
        raise ConfigError(_null_block(list(overrides))) from None


def _group_option(line: str) -> str | None:
    """``waves.spectrum=jonswap`` where ``waves/spectrum`` is a config group with that option: the
    message naming the group's form, else None."""
    key, _, value = line.partition("=")
    if "." not in key:  # a group chosen as groups are (debug=default)
        return None
    group = Path(config.conf_dir()) / key.lstrip("+~").replace(".", "/")
    if group.is_dir() and (group / f"{value}.yaml").is_file():
        options = ", ".join(sorted(p.stem for p in group.glob("*.yaml")))
        name = key.lstrip("+~").replace(".", "/")
        return f"{line}: {name} is a config group, chosen with a slash: {name}={value} (its options: {options})"
    return None


def _null_block(overrides) -> str:
    """The override that OmegaConf fails on without a message of its own (an assertion or an
    attribute error): a config group's option given as a key (``waves.spectrum=jonswap``), or one
    that sets keys inside a block this config has as null (``ship.mmg`` of a ship without MMG
    coefficients), found by composing the overrides one more at a time."""
    for line in overrides:
        if (why := _group_option(line)) is not None:
            return why
    for i, line in enumerate(overrides):
        try:
            compose(overrides[: i + 1])
        except (AssertionError, AttributeError):
            key, _, value = line.partition("=")
            block = key.lstrip("+~") if value.startswith("{") else key.lstrip("+~").rsplit(".", 1)[0]
            return (
                f"{line}: {block} is null in this config, so its keys cannot be set; allowed: a config that "
                f"has {block} (ship=kvlcc2 has ship.mmg) and its keys"
            )
        except (HydraException, OmegaConfBaseException):
            continue
    return "the overrides cannot be applied to this config (a block that is null here)"


#: OmegaConf's names of the types a value could not be converted to, as an error says them
EXPECTED = {"Integer": "an integer", "Float": "a number", "Boolean": "true or false", "String": "a string"}


def _one_line(e: Exception, overrides=()) -> str:
    """Hydra's composition error as one line: its message and the options it lists; for a value
    of the wrong type, the type expected; for a key that does not exist, the nearest keys that do
    (instead of Hydra's hint to add it with +, unchecked)."""
    cause = str(e.__cause__ or "")
    key = re.search(r"full_key: (\S+)", cause)
    given = {o.split("=", 1)[0].lstrip("+~"): o.split("=", 1)[1] for o in overrides if "=" in o}
    conv = re.match(r"Value '(.*)' of type '\w+' could not be converted to (\w+)", cause)
    choice = re.match(r"Invalid value '(.*)', expected one of \[(.*)\]", cause)
    if key and choice:  # a value outside a setting's choices (an enum of the schema)
        return f"{key.group(1)}={choice.group(1)!r} is out of range: allowed {choice.group(2)}"
    if key and (conv or "is not a ListConfig" in cause):
        k = key.group(1)
        value = given.get(k, conv.group(1) if conv else "")
        return f"{k}={value}: expected {EXPECTED.get(conv.group(2), conv.group(2)) if conv else 'a list, e.g. [0,5]'}"
    text = str(e).split("Config search path")[0]
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    bad = re.search(r"Could not override '([^']+)'", text)
    if bad and "To append to your config" in text:
        rest = [o for o in overrides if o.split("=", 1)[0].lstrip("+~") != bad.group(1)]
        try:
            keys = keys_of(compose(rest))
        except (HydraException, OmegaConfBaseException):  # the others fail too: suggest from the defaults
            keys = keys_of(compose([]))
        return no_such_key(bad.group(1), keys)
    if any(ln.startswith("Available options") for ln in lines):
        i = next(i for i, ln in enumerate(lines) if ln.startswith("Available options"))
        lines = lines[:i] + [f"{lines[i].rstrip(':').lower()}: {', '.join(lines[i + 1 :])}"]
    return "; ".join(ln for ln in lines if not ln.startswith(("full_key", "object_type", "reference_type")))


def asks_multirun(args) -> bool:
    """Whether the command line asks for a multirun: ``-m`` or a sweep preset (which sets
    ``hydra.mode`` itself)."""
    return "-m" in args or "--multirun" in args or any(a.startswith("+sweep=") for a in args)


def runs(args) -> int:
    """``shipmc runs [DIR] [KEY=VALUE ...] [--csv]``: the past jobs under DIR (``shipmc.storage.catalog``)."""
    csv = "--csv" in args
    rest = [a for a in args if a != "--csv"]
    where = [a for a in rest if "=" in a]
    dirs = [a for a in rest if "=" not in a]
    root = Path(dirs[0] if dirs else "results")
    if len(dirs) > 1 or not root.is_dir():
        print(f"error: shipmc runs {' '.join(dirs)}: allowed one results folder that exists (default results)",
              file=sys.stderr)  # fmt: skip
        return 2
    table = catalog.jobs(root, where)
    if csv:
        print(table.to_csv(index=False), end="")
    elif table.empty:
        print(f"no jobs under {root}" + (f" with {' '.join(where)}" if where else ""))
    else:
        with pd.option_context("display.width", 200, "display.max_colwidth", 60, "display.max_rows", 500):
            print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    return 0


def cli() -> None:
    """The ``shipmc`` console script (and ``python -m shipmc``); ``shipmc runs`` lists past jobs."""
    args = sys.argv[1:]
    if args[:1] == ["runs"]:
        sys.exit(runs(args[1:]))
    if "--help" in args or "-h" in args:
        print(help_text())
        return
    try:
        refuse_renamed(a for a in args if not a.startswith("-"))
        precheck(args)
        if asks_multirun(args) and not any(
            a.startswith(("hydra.job.config.override_dirname.", "hydra.sweep.subdir=")) for a in args
        ):
            out = dict(a.split("=", 1) for a in args if a.startswith("hydra.sweep.dir=")).get("hydra.sweep.dir")
            if out and numbered(Path(out)):
                sys.argv.append("hydra.sweep.subdir=${hydra.job.num}")
            else:  # each job's folder names what it varies, not what the whole sweep shares
                shared = ",".join(repr(k) for k in shared_keys(sweep_jobs(args)))
                sys.argv.append(f"hydra.job.config.override_dirname.exclude_keys=[{shared}]")
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    try:
        app.main()
    except KeyboardInterrupt as e:  # a job reports its own; this is a sweep's parent, between or around jobs
        if not asks_multirun(args):
            raise
        signum = getattr(e, "signum", signal.SIGINT)
        where = callbacks.SWEEP_DIRS[-1] if callbacks.SWEEP_DIRS else "its folder"
        print(
            f"interrupted ({signal.Signals(signum).name}): the sweep in {where} stopped; its finished jobs are "
            "kept (the same command with resume=true runs the others)",
            file=sys.stderr,
        )
        sys.exit(128 + signum)
