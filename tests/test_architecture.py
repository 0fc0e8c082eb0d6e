"""The layers stay in order: no import circles, no import that climbs a layer, a shell solver with no REBO in it.

Every import of every module is read from its source: module level, inside
functions, and what a dynamic import loads (every ``"rebo_fold.x.y"`` or
``"rebo_fold.x.y:name"`` string is an import of that module: the lazy tables
name their targets so).  Imports under ``if TYPE_CHECKING:`` are never run
and are not counted.  An import of a name from a package counts as an import
of the submodule when the name is one, else of the package itself.
"""

from __future__ import annotations

import ast
import re
from functools import cache
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "rebo_fold"
KERNELS = ("pattern", "fold3d", "stiffness", "assembly")
# what a kernel may never import: presentation and everything above it
FORBIDDEN = ("matplotlib", "rebo_fold.formats", "rebo_fold.fabrication", "rebo_fold.jobs", "rebo_fold.cli",
             "rebo_fold.outputs", "rebo_fold.api", "rebo_fold.server", "typer", "svgwrite", "ezdxf")
# the layers, lowest first: a module may import its own layer and those below it
LAYERS = (
    ("rebo_fold.version", "rebo_fold.errors", "rebo_fold.units", "rebo_fold.validate", "rebo_fold.choices",
     "rebo_fold.tolerances", "rebo_fold.tomlfile", "rebo_fold.memo"),
    ("rebo_fold.fe",),
    ("rebo_fold.pattern",),
    ("rebo_fold.fold3d",),
    ("rebo_fold.stiffness",),
    ("rebo_fold.assembly",),
    ("rebo_fold.formats",),
    ("rebo_fold.outputs",),
    ("rebo_fold.fabrication",),
    ("rebo_fold.sweeps",),
    ("rebo_fold.jobs",),
    ("rebo_fold.api", "rebo_fold.server"),
    ("rebo_fold.cli",),
    ("rebo_fold", "rebo_fold.__main__"),
)
# the imports that climb, each with its reason (at most 5 in all)
UPWARD = {
    "rebo_fold.formats -> rebo_fold.outputs.write": "formats.export writes a file as every output is written: "
                                                    "atomically, through the one safe writer",
}
# what the shell solver may import of this package: the error type every bad input raises
SOLVER_MAY_IMPORT = ("rebo_fold.fe", "rebo_fold.errors")
MODULE_STRING = re.compile(r"^(rebo_fold(?:\.\w+)+)(?::\w+)?$")


def module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _is_module(name: str, root: Path) -> bool:
    p = root.joinpath(*name.split("."))
    return p.with_suffix(".py").is_file() or (p / "__init__.py").is_file()


def _type_checking_only(tree: ast.AST) -> set[int]:
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", getattr(node.test, "attr", None)) == "TYPE_CHECKING":
            skip.update(id(n) for stmt in node.body for n in ast.walk(stmt))
    return skip


def imports(path: Path, root: Path = PACKAGE.parent) -> set[str]:
    """Every module ``path`` imports, absolute (relative imports resolved against ``root``)."""
    tree = ast.parse(path.read_text(), str(path))
    here = module_name(path, root).split(".")
    if path.name != "__init__.py":
        here = here[:-1]                       # the package a plain module sits in
    skip = _type_checking_only(tree)
    out: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[: len(here) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            subs = {f"{mod}.{a.name}" for a in node.names if _is_module(f"{mod}.{a.name}", root)}
            out.update(subs)
            if len(subs) < len(node.names):
                out.add(mod)
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            m = MODULE_STRING.match(node.value)
            if m and _is_module(m.group(1), root):
                out.add(m.group(1))
    return out


@cache
def graph(root: Path = PACKAGE.parent) -> dict[str, set[str]]:
    """module -> the rebo_fold modules it imports (each import resolved to the longest module it names)."""
    modules = {module_name(p, root): p for p in sorted((root / "rebo_fold").rglob("*.py"))}

    def resolve(name: str) -> str | None:
        parts = name.split(".")
        while parts and ".".join(parts) not in modules:
            parts.pop()
        return ".".join(parts) or None

    out = {}
    for name, path in modules.items():
        targets = {resolve(m) for m in imports(path, root) if m.startswith("rebo_fold")}
        out[name] = {t for t in targets if t and t != name}
    return out


def circles(g: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found = []
    for start in g:
        if start in index:
            continue
        work = [(start, iter(sorted(g[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on.add(start)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(g.get(w, ())))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    found.append(sorted(comp))
    return found


def layer_of(module: str) -> int:
    best, rank = -1, -1
    for i, layer in enumerate(LAYERS):
        for prefix in layer:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > best:
                best, rank = len(prefix), i
    assert rank >= 0, f"{module} is in no layer of tests/test_architecture.py"
    return rank


def upward(g: dict[str, set[str]]) -> list[str]:
    return sorted(f"{a} -> {b}" for a, targets in g.items() for b in targets if layer_of(b) > layer_of(a))


def _violations(package: str, forbidden: tuple[str, ...]) -> list[str]:
    bad = []
    for path in sorted((PACKAGE / package).rglob("*.py")):
        for mod in sorted(imports(path)):
            if any(mod == f or mod.startswith(f + ".") for f in forbidden):
                bad.append(f"{path.relative_to(PACKAGE.parent)} imports {mod}")
    return bad


@pytest.mark.parametrize("kernel", KERNELS)
def test_kernels_compute_values_only(kernel):
    assert _violations(kernel, FORBIDDEN) == []


def test_there_is_no_import_circle():
    assert circles(graph()) == []


def test_no_import_climbs_a_layer_but_a_few_named_ones():
    assert len(UPWARD) <= 5
    assert set(upward(graph())) <= set(UPWARD)


def test_the_shell_solver_imports_nothing_of_the_rebo():
    bad = [f"{path.relative_to(PACKAGE.parent)} imports {mod}"
           for path in sorted((PACKAGE / "fe").rglob("*.py")) for mod in sorted(imports(path))
           if mod.startswith("rebo_fold") and not any(mod == s or mod.startswith(s + ".") for s in SOLVER_MAY_IMPORT)]
    assert bad == []
    assert _violations("fe", FORBIDDEN) == []


def test_dynamic_imports_name_their_targets():
    # an import_module(f"...") or __import__ of a computed name would hide an edge from the graph
    hidden = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) in (
                    "import_module", "__import__"):
                if node.args and isinstance(node.args[0], (ast.JoinedStr, ast.BinOp)):
                    hidden.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno}")
    assert hidden == []


def test_the_walker_sees_lazy_relative_and_dynamic_imports(tmp_path):
    # the checks must be able to fail: a kernel module importing presentation inside a function
    probe = tmp_path / "rebo_fold" / "pattern" / "probe.py"
    probe.parent.mkdir(parents=True)
    for pkg in ("rebo_fold", "rebo_fold/pattern", "rebo_fold/formats"):
        (tmp_path / pkg / "__init__.py").parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / pkg / "__init__.py").write_text("")
    (tmp_path / "rebo_fold" / "formats" / "svg.py").write_text("TARGETS = {'p': 'rebo_fold.pattern.probe:f'}\n")
    probe.write_text("def f():\n    from ..formats.svg import render_svg\n    import matplotlib.pyplot\n")
    found = imports(probe, tmp_path)
    assert {"rebo_fold.formats.svg", "matplotlib.pyplot"} <= found
    g = graph(tmp_path)
    assert g["rebo_fold.formats.svg"] == {"rebo_fold.pattern.probe"}                   # the string is an import
    assert circles(g) == [["rebo_fold.formats.svg", "rebo_fold.pattern.probe"]]
    assert upward(g) == ["rebo_fold.pattern.probe -> rebo_fold.formats.svg"]
    assert imports(probe, tmp_path) - {"matplotlib.pyplot"} == {"rebo_fold.formats.svg"}
