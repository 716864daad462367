"""Print a command block of README.md, so that CI runs the README's commands as written:
``setup N`` the N-th ```sh block of "Set-up on a fresh machine", ``api`` the ```python block of
"The Python API"."""

import re
import sys
from pathlib import Path

text = Path(__file__).resolve().parents[1].joinpath("README.md").read_text()


def section(title: str) -> str:
    m = re.search(rf"(?ms)^## {re.escape(title)}\n(.*?)(?=^## |\Z)", text)
    if m is None:
        sys.exit(f"README.md has no section '## {title}'")
    return m.group(1)


def blocks(body: str, lang: str) -> list[str]:
    return re.findall(rf"(?ms)^```{lang}\n(.*?)^```", body)


what = sys.argv[1]
if what == "setup":
    found = blocks(section("Set-up on a fresh machine"), "sh")
    n = int(sys.argv[2])
    if len(found) < n:
        sys.exit(f"README.md's set-up section has {len(found)} sh blocks, not {n}")
    print(found[n - 1].strip())
elif what == "api":
    found = blocks(section("The Python API"), "python")
    if len(found) != 1:
        sys.exit(f"README.md's Python API section has {len(found)} python blocks, not 1")
    print(found[0])
else:
    sys.exit("usage: readme.py setup N | api")
