"""docs/extending.md as a new user would follow it: its shell blocks, run in a fresh directory
outside the repository on a copy of the example."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]


def test_the_walk_through(tmp_path):
    example = tmp_path / "example"
    shutil.copytree(ROOT / "docs" / "extending_example", example)
    work = tmp_path / "work"
    work.mkdir()
    blocks = re.findall(r"```sh\n(.*?)```", (ROOT / "docs" / "extending.md").read_text(), re.S)
    assert len(blocks) == 2
    # "python" in the blocks is the interpreter running the tests (with shipmc installed)
    env = {**os.environ, "EXAMPLE": str(example),
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    # one shell session, as a user types them one after the other
    p = subprocess.run(["bash", "-euc", "\n".join(blocks)], cwd=work, env=env, capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    m = pd.read_csv(work / "runs" / "spiral" / "metrics.csv")
    assert len(m) == 16 and (m.status == "ok").all()
    assert (work / "runs" / "spiral" / "replicate_000.rrd").exists()
    t = pd.read_csv(work / "sweeps" / "mine" / "tables" / "rudder_travel_deg.csv", index_col=0)
    assert set(t.columns) == {"eso_bftsm_robust", "los_pd"} and list(t.index) == [2, 4]
    paired = pd.read_csv(work / "sweeps" / "mine" / "paired.csv")
    assert set(paired.A) | set(paired.B) == {"eso_bftsm_robust", "los_pd"}
    figs = work / "sweeps" / "mine" / "figures"
    assert (figs / "rudder_travel_deg.png").exists() and (figs / "tradeoff.pdf").exists()
