"""The seams of the package: one-way data flow, one writer, no cycles, no private reach-ins."""

import ast
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "tactstiff"
MODULES = sorted(PACKAGE.rglob("*.py"))
WRITERS = {"io.py", "pipeline.py"}  # the only modules that open files for writing


def _name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def _type_checking_nodes(tree: ast.Module) -> set[int]:
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip |= {id(n) for n in ast.walk(node)}
    return skip


def _imports(path: Path, *, type_only: bool = False) -> list[tuple[str, list[str]]]:
    """(imported module, imported names) of every import, inside functions too (and, with
    ``type_only``, those under ``if TYPE_CHECKING:``)."""
    tree = _tree(path)
    skip = set() if type_only else _type_checking_nodes(tree)
    package = _name(path) if path.name == "__init__.py" else _name(path).rpartition(".")[0]
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out += [(a.name, []) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")
            if node.level:
                base = base[: len(base) - node.level + 1]
                module = ".".join([*base, node.module] if node.module else base)
            else:
                module = node.module or ""
            names = [a.name for a in node.names]
            out.append((module, names))
            # ``from . import x`` imports the submodule x
            out += [(f"{module}.{n}", []) for n in names if _is_module(f"{module}.{n}")]
    return out


def _is_module(name: str) -> bool:
    path = ROOT.joinpath(*name.split("."))
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


def test_matplotlib_only_in_plots_and_the_pipeline():
    offenders = []
    for path in MODULES:
        rel = path.relative_to(PACKAGE).as_posix()
        if rel.startswith("plots/") or rel == "pipeline.py":
            continue
        if any(m == "matplotlib" or m.startswith("matplotlib.") for m, _ in _imports(path)):
            offenders.append(rel)
    assert offenders == []


_WRITE = re.compile(
    r"open\([^)]*['\"][wax]b?\+?['\"]|\.write_text\(|\.write_bytes\(|\.savefig\(|np\.save|"
    r"\.tofile\(|shutil\.copy|extractall\("
)


def test_only_io_and_the_pipeline_write_files():
    offenders = [
        p.relative_to(PACKAGE).as_posix()
        for p in MODULES
        if p.name not in WRITERS and _WRITE.search(p.read_text(encoding="utf-8"))
    ]
    assert offenders == []


def test_no_domain_module_references_the_output_folders():
    allowed = {"io.py", "pipeline.py", "report.py", "cli/outputs.py"}
    pattern = re.compile(r"DATA_DIR|FIGURES_DIR|['\"](data|figures)/")
    offenders = [
        p.relative_to(PACKAGE).as_posix()
        for p in MODULES
        if p.relative_to(PACKAGE).as_posix() not in allowed
        and pattern.search(p.read_text(encoding="utf-8"))
    ]
    assert offenders == []


def _graph(*, type_only: bool = False) -> dict[str, set[str]]:
    names = {_name(p): p for p in MODULES}
    graph = {}
    for name, path in names.items():
        deps = {m for m, _ in _imports(path, type_only=type_only) if m in names and m != name}
        graph[name] = deps
    return graph


@pytest.mark.parametrize("type_only", [False, True], ids=["run-time", "with-type-only"])
def test_no_import_cycles(type_only):
    """No cycle, counting the imports inside functions and, second, those made only for type
    checking (``if TYPE_CHECKING:``), which a reader follows just the same."""
    graph = _graph(type_only=type_only)
    # a package's __init__ re-exporting its submodules is not a cycle with them
    for name in graph:
        graph[name] = {d for d in graph[name] if not name.startswith(d + ".")}
    state: dict[str, int] = {}
    cycles = []

    def visit(node, stack):
        state[node] = 1
        for dep in sorted(graph[node]):
            if state.get(dep) == 1:
                cycles.append([*stack[stack.index(dep) :], dep])
            elif dep not in state:
                visit(dep, [*stack, dep])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])
    assert cycles == []


def test_no_module_imports_another_modules_private_names():
    offenders = []
    for path in MODULES:
        for module, names in _imports(path):
            if not module.startswith("tactstiff") or module == _name(path):
                continue
            private = [n for n in names if n.startswith("_") and not n.startswith("__")]
            if private:
                offenders.append(f"{_name(path)}: from {module} import {', '.join(private)}")
    assert offenders == []


def _public_functions(path: Path):
    tree = _tree(path)
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            yield node.name, node
        elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not item.name.startswith("_"):
                    yield f"{node.name}.{item.name}", item


def test_public_functions_have_return_hints():
    missing = [
        f"{_name(p)}.{name}"
        for p in MODULES
        for name, node in _public_functions(p)
        if node.returns is None
    ]
    assert missing == []


def test_typed_marker_ships():
    assert (PACKAGE / "py.typed").exists()
    assert "py.typed" in (ROOT / "pyproject.toml").read_text(encoding="utf-8")


TRACKER = re.compile(r"\bissues?\s*#?\d+", re.IGNORECASE)


@pytest.mark.parametrize(
    "path",
    [
        *MODULES,
        ROOT / "README.md",
        *sorted((ROOT / "notebooks").glob("*.ipynb")),
        *sorted((ROOT / "tests").glob("*.py")),
        ROOT / "Makefile",
    ],
    ids=lambda p: p.relative_to(ROOT).as_posix(),
)
def test_no_tracker_numbers(path):
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".ipynb":
        text = "\n".join("".join(c["source"]) for c in json.loads(text)["cells"])
    assert TRACKER.findall(text) == []


MAX_MODULE_LINES = 900
"""No module is longer than this (the aim is about 800: split by job, not by kind)."""


def test_no_module_is_too_long():
    lengths = {
        p.relative_to(PACKAGE).as_posix(): len(p.read_text(encoding="utf-8").splitlines())
        for p in MODULES
    }
    assert {p: n for p, n in lengths.items() if n >= MAX_MODULE_LINES} == {}
