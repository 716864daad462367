"""The package's shape, read from its source: no import cycle, no import of a shipmc module hidden
in a function (the way a cycle is dodged), no module much over 400 lines (docs/architecture.md)."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "shipmc"
#: imports inside functions that are not cycles: optional dependencies, loaded only when used
OPTIONAL = {
    ("callbacks", "slurm"),  # shipmc.slurm needs the [slurm] extra
    # the command line sets its signals before the heavy imports (shipmc.__main__), so the package
    # and the entry point load the rest on first use
    ("__init__", "api"),
    ("__main__", "cli"),
}
MAX_LINES = 420


def _imports():
    """{module: [(imported shipmc module, at module level?)]} for every module of the package."""
    out = {}
    for path in sorted(PKG.glob("*.py")):
        name = path.stem
        tree = ast.parse(path.read_text())
        top = {id(n) for n in tree.body}
        found = []
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                mods = [node.module] if node.module else [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("shipmc"):
                mods = [node.module.split(".")[1] if "." in node.module else a.name for a in node.names]
            else:
                continue
            found += [(m.split(".")[0], id(node) in top) for m in mods if (PKG / f"{m.split('.')[0]}.py").exists()]
        out[name] = found
    return out


def test_no_import_cycle_in_the_package():
    graph = {m: {d for d, _ in deps} for m, deps in _imports().items()}
    state, cycle = {}, []

    def visit(m, stack):
        state[m] = "open"
        for d in sorted(graph.get(m, ())):
            if state.get(d) == "open":
                cycle.append(stack[stack.index(d) :] + [d])
            elif d not in state:
                visit(d, stack + [d])
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert not cycle, f"import cycles: {cycle}"


def test_no_shipmc_import_deferred_into_a_function():
    deferred = sorted((m, d) for m, deps in _imports().items() for d, top in deps if not top and (m, d) not in OPTIONAL)
    assert not deferred, f"imports inside functions: {deferred}"


def test_no_module_much_over_400_lines():
    sizes = {p.name: len(p.read_text().splitlines()) for p in PKG.glob("*.py")}
    assert not {n: s for n, s in sizes.items() if s > MAX_LINES}, sorted(sizes.items(), key=lambda kv: -kv[1])[:5]


#: the package's layers, lowest first: a module imports from its own layer and those below it
#: (docs/architecture.md); the models and the simulation core know nothing of Hydra or OmegaConf
LAYERS = {
    "base": {"batchmath", "errors", "ranges", "contracts", "labels"},
    "models": {
        "vessel", "clarke", "mmg", "hydro", "waves", "sea", "wind", "windload", "forcing", "tracks", "guidance",
        "controllers", "observer", "sensors", "wavefilter", "navigation", "osaka", "manoeuvres", "trials", "openloop",
        "mmgfit",
    },
    "simulation": {"autopilot", "loop", "integrator", "monitor", "metrics", "tracing"},
    "assembly": {"config", "build", "validation", "files", "manifest", "catalog", "montecarlo", "progress"},
    "outputs": {"tables", "aggregation", "drawing", "recording", "quicklook", "outputs", "comparison"},
    "running": {"app", "cli", "api", "callbacks", "launching", "slurm", "__init__", "__main__"},
}  # fmt: skip
HYDRA_FREE = ("base", "models", "simulation")


def _layer(module: str) -> int:
    return next(i for i, mods in enumerate(LAYERS.values()) if module in mods)


def test_every_module_has_a_layer():
    have = {p.stem for p in PKG.glob("*.py")}
    named = set().union(*LAYERS.values())
    assert have == named, f"without a layer: {sorted(have - named)}; no such module: {sorted(named - have)}"


def test_imports_go_down_the_layers():
    up = sorted(
        (m, d) for m, deps in _imports().items() for d, _ in deps if _layer(d) > _layer(m) and (m, d) not in OPTIONAL
    )
    assert not up, f"imports from a higher layer: {up}"


def test_the_models_and_the_simulation_core_import_no_hydra():
    mods = set().union(*(LAYERS[k] for k in HYDRA_FREE))
    found = []
    for m in sorted(mods):
        for node in ast.walk(ast.parse((PKG / f"{m}.py").read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            names += [node.module] if isinstance(node, ast.ImportFrom) and node.module and not node.level else []
            found += [(m, n) for n in names if n.split(".")[0] in ("hydra", "omegaconf")]
    assert not found, f"Hydra in the models or the simulation core: {found}"


def _strings(tree):
    """The string constants of a module that are not docstrings."""
    docs = {
        id(n.body[0].value)
        for n in ast.walk(tree)
        if isinstance(n, ast.Module | ast.ClassDef | ast.FunctionDef) and n.body and isinstance(n.body[0], ast.Expr)
    }
    return [
        n.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs
    ]


def test_the_result_folders_layout_has_one_owner():
    from shipmc import files

    names = {files.METRICS, files.SUMMARY, files.CONFIG, files.MANIFEST, files.LOCK, files.REPLICATES, files.PAIRED}
    names |= {files.CONTROLLERS, files.MISSING}
    found = []
    for path in sorted([*PKG.glob("*.py"), *(PKG.parent / "pipelines").glob("*.py")]):
        if path == PKG / "files.py":
            continue
        hits = [s for s in _strings(ast.parse(path.read_text())) if s in names or s.rsplit("/", 1)[-1] in names]
        found += [(path.name, s) for s in hits]
    assert not found, f"result file names outside shipmc/files.py: {found}"


def test_pipelines_use_the_packages_public_names():
    private = []
    for path in sorted((PKG.parent / "pipelines").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("shipmc"):
                private += [(path.name, f"{node.module}.{a.name}") for a in node.names if a.name.startswith("_")]
            elif isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
                base = node.value
                if isinstance(base, ast.Name) and base.id not in ("self", "cls"):
                    private.append((path.name, f"{base.id}.{node.attr}"))
    assert not private, f"private names of shipmc reached from pipelines/: {private}"
