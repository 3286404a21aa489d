"""The package's layers: imports flow one way, downward (issue 8).

    base (errors, formatting, defaults, resources, _version)
      < mechanics < criteria < inputs < studies < reports < cli / api / package root

A module may import its own layer and the layers below it, never one above. Every import is
checked, including those inside functions (lazy imports count: they run). Third-party
libraries with one job are confined to the layer that does that job.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "handarm_cli"

LAYERS = ("base", "mechanics", "criteria", "inputs", "studies", "reports", "top")
BASE = {"_version", "errors", "formatting", "defaults", "resources"}
TOP = {"cli", "cli_couple", "cli_reference", "api", "__init__", "__main__"}

# third-party modules and the only layers allowed to import them
CONFINED = {
    "matplotlib": {"reports"},
    "jinja2": {"reports"},
    "weasyprint": {"reports"},
    "click": {"top"},
    "tqdm": {"top"},
    "yaml": {"inputs", "studies", "top"},
    "jsonschema": {"inputs"},
}


def layer_of(module: str) -> str:
    """Layer of a dotted module name inside handarm_cli."""
    parts = module.split(".")
    assert parts[0] == "handarm_cli", module
    if len(parts) == 1:
        return "top"
    head = parts[1]
    if head in BASE:
        return "base"
    if head in TOP:
        return "top"
    if head in LAYERS:
        return head
    if head == "_bundled":
        return "base"
    raise AssertionError(f"{module}: not in any layer; add it to tests/test_layers.py")


def modules() -> list[tuple[str, Path]]:
    out = []
    for p in sorted(PKG.rglob("*.py")):
        rel = p.relative_to(PKG.parent).with_suffix("")
        name = ".".join(rel.parts)
        out.append((name.removesuffix(".__init__"), p))
    return out


def imports_of(path: Path, module: str) -> list[tuple[int, str]]:
    """(line, imported module) for every import statement in the file, nested ones too."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    is_pkg = path.name == "__init__.py"
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".")
                base = base if is_pkg else base[:-1]
                base = base[: len(base) - (node.level - 1)]
                target = ".".join([*base, node.module] if node.module else base)
            else:
                target = node.module or ""
            out.append((node.lineno, target))
            # 'from handarm_cli import api' imports the submodule
            if target == "handarm_cli":
                out += [(node.lineno, f"handarm_cli.{a.name}") for a in node.names]
    return out


ALL = modules()


def test_every_module_has_a_layer():
    for name, _ in ALL:
        layer_of(name)


@pytest.mark.parametrize("name,path", ALL, ids=[n for n, _ in ALL])
def test_imports_flow_downward(name, path):
    mine = LAYERS.index(layer_of(name))
    bad = []
    for line, target in imports_of(path, name):
        if target.startswith("handarm_cli."):
            theirs = LAYERS.index(layer_of(target))
            if theirs > mine:
                bad.append(f"{path.name}:{line} imports {target} ({LAYERS[theirs]} layer)")
        root = target.split(".")[0]
        if root in CONFINED and layer_of(name) not in CONFINED[root]:
            bad.append(f"{path.name}:{line} imports {root}, allowed only in {CONFINED[root]}")
    assert not bad, f"{name} ({layer_of(name)} layer): " + "; ".join(bad)


def test_the_check_sees_an_upward_import(tmp_path):
    """Positive control: a mechanics module that imports a report is caught."""
    p = tmp_path / "bad.py"
    p.write_text("def f():\n    from handarm_cli.reports import render\n")
    found = imports_of(p, "handarm_cli.mechanics.bad")
    assert (2, "handarm_cli.reports") in found or (2, "handarm_cli.reports.render") in found
    assert max(LAYERS.index(layer_of(t)) for _, t in found) > LAYERS.index("mechanics")


def test_no_module_over_600_lines():
    long = [
        f"{p.relative_to(PKG)} ({n} lines)"
        for _, p in ALL
        if (n := len(p.read_text(encoding="utf-8").splitlines())) > 600
    ]
    assert not long, "modules over ~600 lines: " + ", ".join(long)


def test_no_function_over_80_lines():
    """Code lines, the docstring not counted."""
    long = []
    for _, p in ALL:
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                doc = node.body[0]
                if isinstance(doc, ast.Expr) and isinstance(doc.value, ast.Constant):
                    n -= doc.end_lineno - doc.lineno + 1  # the docstring is documentation
                if n > 80:
                    long.append(f"{p.relative_to(PKG)}:{node.lineno} {node.name} ({n} lines)")
    assert not long, "functions over ~80 lines: " + ", ".join(long)


def test_a_study_imports_only_its_own_report_module():
    """The command line takes each study's report writer from one table; asking for one must
    not import the other reports (couple's and design's pull in their studies: ~0.3 s)."""
    import subprocess
    import sys

    code = (
        "import sys; from handarm_cli.cli import _report_writer; _report_writer('evaluate'); "
        "print(sorted(m for m in sys.modules if m.startswith('handarm_cli.reports.')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded = set(ast.literal_eval(out.stdout))
    assert "handarm_cli.reports.evaluate" in loaded
    assert not loaded & {f"handarm_cli.reports.{m}" for m in ("couple", "design", "fit", "sweep")}
