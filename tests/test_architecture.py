"""Architecture rules of ``src/wmds`` (docs/architecture.md, spec ARCHITECTURE.md), checked on the
import statements themselves.

Every module under ``src/wmds`` is parsed with :mod:`ast`; every ``import`` / ``from ... import``
counts, also those inside functions, methods and ``if`` blocks (lazy imports are dependencies too).
Each rule is its own test, and a failure lists every offending ``file:line -> imported module``.

a. Private modules stay private: ``wmds.<pkg>._<x>`` only from inside ``wmds/<pkg>/``; the
   top-level shared modules (``SHARED``) from everywhere; ``wmds._cli*`` only from the CLI.
b. Nothing imports the CLI (``wmds.cli``, ``wmds._cli*``, ``wmds.__main__``) or ``wmds.report``
   except the CLI modules and ``wmds/report/`` itself.
c. No import cycle between packages (package-level graph; shared top-level modules and the CLI are
   nodes of their own), and none among the CLI modules.
d. No upward import: ``LAYERS`` is the signal chain, most upstream first; a package may import
   only packages of earlier layers (or of its own layer through an edge in ``ALLOWED_SAME_LAYER``).

Print the current package graph and the violations with ``python tests/test_architecture.py``.
"""

from __future__ import annotations

import ast
import sys
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import pytest

_REPO_SRC = Path(__file__).resolve().parents[1] / "src" / "wmds"


def _package_root() -> Path:
    if _REPO_SRC.is_dir():
        return _REPO_SRC
    import wmds  # a test tree without src/ next to it: check the installed package

    return Path(wmds.__file__).resolve().parent


ROOT = _package_root()

# Top-level private modules that every package may import (small shared types and helpers: errors,
# atomic I/O, named signals, typed results, validation, the stepped-model contract, geometry, and
# the named layouts of kernel arrays, sampled linear systems). Any other top-level private module is private to the top
# level; add it here when it is meant to be shared.
SHARED = ("_errors", "_io", "_signals", "_results", "_validate", "_model", "_geometry", "_layout", "_lti", "_progress")

# The signal chain, most upstream layer first. A package may import any package of an earlier
# layer; within a layer only the edges in ALLOWED_SAME_LAYER. Layer 0 is the foundation: the root
# package ``wmds`` (version, error re-exports) and the SHARED modules, which may import each other
# (only acyclically: test_no_import_cycle_between_packages). ``safety`` does not exist yet; it has
# its intended place.
FOUNDATION = ("wmds", *SHARED)
LAYERS: tuple[tuple[str, ...], ...] = (
    FOUNDATION,  # errors, atomic I/O, named signals, results, validation, layouts
    ("design",),  # validated designs, imported by all
    ("surface", "perception", "scenario", "tyre"),  # inputs and models of the chain's ends
    ("cueing",),  # motion cueing: vehicle motion -> platform commands
    ("platform",),  # motion control and platform dynamics (uses tyre)
    ("powertrain",),  # drive power and energy of the platform's motion
    ("vertical",),  # road-induced vibration of the platform (uses surface, perception, tyre)
    ("hexapod",),  # Stewart platform, actuators and vertical-dynamics control on the vertical model
    ("latency",),  # acceleration-cue latency of the whole horizontal chain
    ("safety",),  # hazards, risk, braking (future)
    ("studies",),  # analyses combining the models
    ("report",),  # figures, HTML report, main job
    ("cli",),  # the `wmds` command: cli.py, _cli_*.py, __main__.py
)
# (importer, imported) pairs inside one layer that are intended: any within the foundation; none
# else today (surface, perception, scenario and tyre are independent of each other).
ALLOWED_SAME_LAYER: frozenset[tuple[str, str]] = frozenset(
    (a, b) for a in FOUNDATION for b in FOUNDATION if a != b
)

CLI_NODE = "cli"


@dataclass(frozen=True)
class Import:
    file: str  # relative to src/, e.g. "wmds/tyre/_magic.py"
    line: int
    importer: str  # dotted module name of the importing file
    target: str  # dotted name of the imported wmds module

    def __str__(self) -> str:
        return f"{self.file}:{self.line} -> {self.target}"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(ROOT.rglob("*.py")) if "__pycache__" not in p.parts}


def _is_package(path: Path) -> bool:
    return path.name == "__init__.py"


def collect_imports() -> list[Import]:
    """Every import of a ``wmds`` module in ``src/wmds``, with file and line."""
    modules = _modules()
    found: list[Import] = []
    for name, path in modules.items():
        rel = path.relative_to(ROOT.parent).as_posix()
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        package = name if _is_package(path) else name.rpartition(".")[0]
        for node in ast.walk(tree):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    up = package.split(".")
                    up = up[: len(up) - (node.level - 1)]
                    base = ".".join(up + ([node.module] if node.module else []))
                else:
                    base = node.module or ""
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    # "from wmds.x import _y" imports module wmds.x._y when there is one
                    targets.append(sub if sub in modules else base)
            for target in targets:
                if target == "wmds" or target.startswith("wmds."):
                    found.append(Import(rel, node.lineno, name, target))
    return sorted(set(found), key=lambda i: (i.file, i.line, i.target))


def is_cli_module(module: str) -> bool:
    """``wmds.cli``, ``wmds._cli*`` and ``wmds.__main__`` (which runs the CLI)."""
    parts = module.split(".")
    return len(parts) == 2 and (parts[1] in ("cli", "__main__") or parts[1].startswith("_cli"))


def node_of(module: str) -> str:
    """Package-level node of a module: the subpackage, ``cli``, a top-level module, or ``wmds``."""
    parts = module.split(".")
    if len(parts) == 1:
        return "wmds"
    if is_cli_module(module):
        return CLI_NODE
    return parts[1]


def _private(part: str) -> bool:
    return part.startswith("_") and not (part.startswith("__") and part.endswith("__"))


def private_violations(imports: list[Import]) -> list[Import]:
    bad = []
    for imp in imports:
        parts = imp.target.split(".")
        importer = imp.importer.split(".")
        if imp.file.endswith("/__init__.py"):
            importer = importer + ["__init__"]  # wmds.tyre's __init__ is inside wmds/tyre/
        for i in range(1, len(parts)):
            if not _private(parts[i]):
                continue
            if i == 1:  # top-level private module
                if parts[1] in SHARED:
                    ok = True
                elif parts[1].startswith("_cli"):
                    ok = is_cli_module(imp.importer)
                else:  # unlisted: private to the top level (add it to SHARED if it is shared)
                    ok = len(importer) == 2
            else:  # wmds.<pkg>(...)._x: only from inside wmds/<pkg>(...)/
                owner = parts[:i]
                ok = importer[: len(owner)] == owner and len(importer) > len(owner)
            if not ok:
                bad.append(imp)
                break
    return bad


def cli_report_violations(imports: list[Import]) -> list[Import]:
    bad = []
    for imp in imports:
        t = imp.target.split(".")
        forbidden = is_cli_module(imp.target) or t[:2] == ["wmds", "report"]
        allowed = is_cli_module(imp.importer) or imp.importer.split(".")[:2] == ["wmds", "report"]
        if forbidden and not allowed:
            bad.append(imp)
    return bad


def package_graph(imports: list[Import]) -> dict[tuple[str, str], list[Import]]:
    """(importer node, imported node) -> the imports that make the edge; self-edges left out."""
    edges: dict[tuple[str, str], list[Import]] = defaultdict(list)
    for imp in imports:
        a, b = node_of(imp.importer), node_of(imp.target)
        if a != b:
            edges[(a, b)].append(imp)
    return dict(edges)


def strongly_connected(nodes: set[str], edges: set[tuple[str, str]]) -> list[list[str]]:
    """Components with more than one node (Tarjan), i.e. the import cycles."""
    succ: dict[str, list[str]] = defaultdict(list)
    for a, b in sorted(edges):
        succ[a].append(b)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in succ[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return sorted(out)


def _cycle_message(edges: dict[tuple[str, str], list[Import]], what: str) -> str:
    nodes = {n for e in edges for n in e}
    cycles = strongly_connected(nodes, set(edges))
    lines = []
    for comp in cycles:
        lines.append(f"{what} cycle among {', '.join(comp)}:")
        for (a, b), imps in sorted(edges.items()):
            if a in comp and b in comp:
                lines.append(f"  {a} -> {b}")
                lines.extend(f"    {imp}" for imp in imps)
    return "\n".join(lines)


def layer_of() -> dict[str, int]:
    return {node: i for i, layer in enumerate(LAYERS) for node in layer}


def upward_violations(imports: list[Import]) -> list[tuple[str, str, list[Import]]]:
    rank = layer_of()
    bad = []
    for (a, b), imps in sorted(package_graph(imports).items()):
        ra, rb = rank.get(a), rank.get(b)
        if ra is None or rb is None:
            continue  # reported by test_every_package_has_a_layer
        if rb > ra or (rb == ra and (a, b) not in ALLOWED_SAME_LAYER):
            bad.append((a, b, imps))
    return bad


def _listing(imps: list[Import]) -> str:
    return "\n".join(f"  {imp}" for imp in imps)


# ---------------------------------------------------------------------------------------------
# tests

@pytest.fixture(scope="module")
def imports() -> list[Import]:
    return collect_imports()


def test_imports_are_found(imports):
    """The collector sees the package (guards the other tests against passing vacuously)."""
    assert len(_modules()) > 20
    assert any(node_of(i.target) == "design" for i in imports)
    assert any(i.target.startswith("wmds._cli") and i.file == "wmds/cli.py" for i in imports)


def test_every_package_has_a_layer():
    """A new package (or top-level module) must be placed in the signal chain's LAYERS."""
    rank = layer_of()
    nodes = {node_of(m) for m in _modules()}
    missing = sorted(n for n in nodes if n not in rank)
    assert not missing, f"add to LAYERS in {Path(__file__).name}: {', '.join(missing)}"


def test_no_private_module_of_another_package(imports):
    """wmds.<pkg>._x only from inside wmds/<pkg>/; SHARED top-level modules from anywhere;
    wmds._cli* only from the CLI modules."""
    bad = private_violations(imports)
    assert not bad, (
        f"{len(bad)} import(s) of another package's private module "
        f"(import the package's public API instead, or move the helper to a shared module):\n"
        + _listing(bad)
    )


def test_nothing_imports_cli_or_report(imports):
    """Only the CLI modules and wmds/report/ import wmds.cli, wmds._cli*, wmds.report."""
    bad = cli_report_violations(imports)
    assert not bad, f"{len(bad)} import(s) of the CLI or of wmds.report from outside them:\n" + _listing(bad)


def test_no_import_cycle_between_packages(imports):
    msg = _cycle_message(package_graph(imports), "package")
    assert not msg, msg


def cli_module_graph(imports: list[Import]) -> dict[tuple[str, str], list[Import]]:
    """Module-level edges among the CLI modules (cli.py, _cli_*.py, __main__.py)."""
    edges: dict[tuple[str, str], list[Import]] = defaultdict(list)
    for imp in imports:
        if is_cli_module(imp.importer) and is_cli_module(imp.target) and imp.importer != imp.target:
            edges[(imp.importer, imp.target)].append(imp)
    return dict(edges)


def test_no_import_cycle_among_cli_modules(imports):
    """cli.py and the _cli_* modules must not import each other in both directions (shared
    helpers such as the JSON printer belong in a module both import)."""
    msg = _cycle_message(cli_module_graph(imports), "CLI module")
    assert not msg, msg


def test_no_upward_import(imports):
    """Imports point downstream the signal chain (LAYERS), never up or sideways."""
    bad = upward_violations(imports)
    rank = layer_of()
    lines = []
    for a, b, imps in bad:
        lines.append(f"{a} (layer {rank[a]}) -> {b} (layer {rank[b]}):")
        lines.extend(f"    {imp}" for imp in imps)
    assert not bad, f"{len(bad)} upward/sideways package edge(s):\n" + "\n".join(lines)


def test_rules_on_a_synthetic_example():
    """The checks themselves: each rule flags what it should and nothing else."""
    imp = lambda f, importer, target: Import(f, 1, importer, target)  # noqa: E731
    ok = [
        imp("wmds/tyre/_magic.py", "wmds.tyre._magic", "wmds.tyre._kernels"),
        imp("wmds/tyre/__init__.py", "wmds.tyre", "wmds.tyre._magic"),
        imp("wmds/platform/_dynamics.py", "wmds.platform._dynamics", "wmds.tyre"),
        imp("wmds/platform/_dynamics.py", "wmds.platform._dynamics", "wmds._errors"),
        imp("wmds/cli.py", "wmds.cli", "wmds._cli_power"),
        imp("wmds/cli.py", "wmds.cli", "wmds.report"),
        imp("wmds/__main__.py", "wmds.__main__", "wmds.cli"),
    ]
    assert private_violations(ok) == [] and cli_report_violations(ok) == []
    bad_private = [
        imp("wmds/platform/_x.py", "wmds.platform._x", "wmds.tyre._kernels"),
        imp("wmds/tyre/_x.py", "wmds.tyre._x", "wmds._cli_power"),
        imp("wmds/tyre/_x.py", "wmds.tyre._x", "wmds._unlisted"),
    ]
    assert private_violations(bad_private) == bad_private
    bad_cli = [
        imp("wmds/studies/_x.py", "wmds.studies._x", "wmds.report"),
        imp("wmds/studies/_x.py", "wmds.studies._x", "wmds.cli"),
        imp("wmds/tyre/_x.py", "wmds.tyre._x", "wmds._cli_power"),
    ]
    assert cli_report_violations(bad_cli) == bad_cli
    assert strongly_connected({"a", "b", "c"}, {("a", "b"), ("b", "a"), ("b", "c")}) == [["a", "b"]]
    up = [imp("wmds/design/_x.py", "wmds.design._x", "wmds.studies"),
          imp("wmds/surface/_x.py", "wmds.surface._x", "wmds.tyre"),
          imp("wmds/studies/_x.py", "wmds.studies._x", "wmds.design")]
    assert [(a, b) for a, b, _ in upward_violations(up)] == [("design", "studies"), ("surface", "tyre")]


# ---------------------------------------------------------------------------------------------

def _print_report() -> None:  # pragma: no cover - diagnostic
    imps = collect_imports()
    graph = package_graph(imps)
    succ: dict[str, set[str]] = defaultdict(set)
    for a, b in graph:
        succ[a].add(b)
    print("package graph (importer -> imported [number of imports]):")
    for a in sorted({node_of(m) for m in _modules()}):
        row = ", ".join(f"{b}[{len(graph[(a, b)])}]" for b in sorted(succ[a]))
        print(f"  {a:12s} -> {row}")
    print("\nlayers:", " < ".join("/".join(layer) for layer in LAYERS))
    print("\n(a) private:\n" + _listing(private_violations(imps)))
    print("\n(b) cli/report:\n" + _listing(cli_report_violations(imps)))
    print("\n(c) cycles:\n" + _cycle_message(graph, "package"))
    print("\n(c') CLI module cycles:\n" + _cycle_message(cli_module_graph(imps), "CLI module"))
    print("\n(d) upward:")
    for a, b, lst in upward_violations(imps):
        print(f"  {a} -> {b}:\n" + _listing(lst))


if __name__ == "__main__":  # pragma: no cover
    _print_report()
    sys.exit(0)
