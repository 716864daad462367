"""The package's shape, read from its source: subpackages by layer, each importing only the layers
it may (docs/architecture.md), no import cycle, no import of a shipmc module hidden in a function
(the way a cycle is dodged), no module much over 400 lines."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "shipmc"
#: the subpackages, lowest first, and the subpackages each may import beside its own and ``base``
#: (the rule the code keeps: the sea acts through the plant's hull, the autopilot's parts know no
#: plant, storage knows no model; the models and the simulation core know nothing of Hydra)
MAY_IMPORT = {
    "base": set(),
    "plants": set(),
    "environment": {"plants"},
    "control": set(),
    "manoeuvring": {"plants", "environment"},
    "simulation": {"plants", "environment", "control"},
    "storage": set(),
    "assembly": {"plants", "environment", "control", "manoeuvring", "simulation", "storage"},
    "reporting": {"simulation", "storage", "assembly"},
    "running": {"plants", "environment", "control", "manoeuvring", "simulation", "storage", "assembly", "reporting"},
}
HYDRA_FREE = ("base", "plants", "environment", "control", "manoeuvring", "simulation")
#: the package's own top-level modules: the lazy API and the entry point, in the running layer
TOP = {"__init__", "__main__"}
#: imports inside functions that are not cycles: optional dependencies, loaded only when used
OPTIONAL = {
    ("running.callbacks", "running.slurm"),  # shipmc.running.slurm needs the [slurm] extra
    # the command line sets its signals before the heavy imports (shipmc.__main__), so the package
    # and the entry point load the rest on first use
    ("__init__", "running.api"),
    ("__main__", "running.cli"),
}
MAX_LINES = 420


def _modules():
    """{dotted name under shipmc ("plants.vessel", "__init__"): path}; subpackages' own __init__
    files are checked apart (test_subpackages_are_a_docstring_only)."""
    out = {p.stem: p for p in PKG.glob("*.py")}
    out |= {f"{p.parent.name}.{p.stem}": p for p in PKG.glob("*/*.py") if p.stem != "__init__"}
    return out


def _layer(module: str) -> str:
    return "running" if module in TOP else module.split(".")[0]


def _imports():
    """{module: [(imported shipmc module, at module level?)]} for every module of the package."""
    mods = _modules()
    out = {}
    for name, path in sorted(mods.items()):
        tree = ast.parse(path.read_text())
        top = {id(n) for n in tree.body}
        found = []
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("shipmc."):
                sub = node.module.removeprefix("shipmc.")
                targets = [sub] if sub in mods else [f"{sub}.{a.name}" for a in node.names]
                found += [(t, id(node) in top) for t in targets if t in mods]
        out[name] = found
    return out


def test_imports_are_absolute():
    rel = [
        (m, n.lineno)
        for m, p in _modules().items()
        for n in ast.walk(ast.parse(p.read_text()))
        if isinstance(n, ast.ImportFrom) and n.level
    ]
    assert not rel, f"relative imports (an absolute one names the layer it reaches): {rel}"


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
    sizes = {m: len(p.read_text().splitlines()) for m, p in _modules().items()}
    assert not {n: s for n, s in sizes.items() if s > MAX_LINES}, sorted(sizes.items(), key=lambda kv: -kv[1])[:5]


def test_every_module_is_in_a_layer():
    outside = sorted(m for m in _modules() if m not in TOP and m.split(".")[0] not in MAY_IMPORT)
    subs = {p.parent.name for p in PKG.glob("*/__init__.py")} - {"data"}
    assert not outside and subs == set(MAY_IMPORT), f"outside the layers: {outside}, {sorted(subs ^ set(MAY_IMPORT))}"


def test_subpackages_are_a_docstring_only():
    """Each layer says what it holds in one paragraph and imports nothing: importing one module
    of a layer loads no other (no hidden cycle, the command line's start-up stays light)."""
    bad = []
    for sub in MAY_IMPORT:
        body = ast.parse((PKG / sub / "__init__.py").read_text()).body
        if not (len(body) == 1 and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)):
            bad.append(sub)
    assert not bad, f"subpackages whose __init__ is more than a docstring: {bad}"


def test_imports_go_down_the_layers():
    order = list(MAY_IMPORT)
    assert all(order.index(d) < order.index(k) for k, ds in MAY_IMPORT.items() for d in ds), "MAY_IMPORT points up"
    up = sorted(
        (m, d)
        for m, deps in _imports().items()
        for d, _ in deps
        if _layer(d) not in {_layer(m), "base", *MAY_IMPORT[_layer(m)]} and (m, d) not in OPTIONAL
    )
    assert not up, f"imports a layer may not make: {up}"


def test_the_models_and_the_simulation_core_import_no_hydra():
    found = []
    for m, path in sorted(_modules().items()):
        if _layer(m) not in HYDRA_FREE:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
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
    from shipmc.storage import files

    names = {files.METRICS, files.SUMMARY, files.CONFIG, files.MANIFEST, files.LOCK, files.REPLICATES, files.PAIRED}
    names |= {files.CONTROLLERS, files.MISSING}
    found = []
    for path in sorted([*_modules().values(), *(PKG.parent / "pipelines").glob("*.py")]):
        if path == PKG / "storage" / "files.py":
            continue
        hits = [s for s in _strings(ast.parse(path.read_text())) if s in names or s.rsplit("/", 1)[-1] in names]
        found += [(path.name, s) for s in hits]
    assert not found, f"result file names outside shipmc/storage/files.py: {found}"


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
