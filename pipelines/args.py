"""The pipelines' command lines: argparse's, with errors of one line that suggest the nearest flag.

argparse prints its usage and the error (14 lines for ``pipelines.tune``) and, on Python < 3.14,
suggests nothing; a mistyped flag here is one line, ``error: PROG: ...``, exit 2, naming the
nearest flag where one is close (``--help`` has the usage)."""

from __future__ import annotations

import argparse
import difflib
import re
import sys


class ArgumentParser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        spec = getattr(sys.modules["__main__"], "__spec__", None)
        if "prog" not in kwargs and spec is not None:  # run as python -m pipelines.NAME: say so
            kwargs["prog"] = f"python -m {spec.name}"
        super().__init__(*args, **kwargs)

    def error(self, message):
        m = re.match(r"unrecognized arguments: (.*)", message)
        if m:
            flags = [s for a in self._actions for s in a.option_strings if s.startswith("--")]
            hints = []
            for arg in m.group(1).split():
                near = difflib.get_close_matches(arg.split("=", 1)[0], flags, n=1, cutoff=0.6)
                if arg.startswith("-") and near:
                    hints.append(f"{arg}: did you mean {near[0]}?")
            message += f" ({'; '.join(hints)})" if hints else ""
        self.exit(2, f"error: {self.prog}: {message} (--help lists the flags)\n")


def refuse(message: str):
    """An input a pipeline cannot use: ``error: MESSAGE`` on one line, exit 2."""
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(2)
