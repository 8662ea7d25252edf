"""The tree stays clean under the project's ruff rules (pyproject.toml)."""

import ast
import pathlib
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_ruff_check_is_clean():
    if shutil.which("ruff") is None and subprocess.run(
            [sys.executable, "-m", "ruff", "--version"], capture_output=True).returncode:
        pytest.fail("ruff is not installed: it comes with the test extra "
                    "(pip install -e '.[test]')")
    out = subprocess.run([sys.executable, "-m", "ruff", "check", "ctrlfric", "tests",
                          "benchmarks", "docs", "tutorials"], cwd=ROOT, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def _package_imports():
    """``{module: (top-level package imports, function-level package imports)}``."""
    out = {}
    for path in sorted((ROOT / "ctrlfric").glob("*.py")):
        tree = ast.parse(path.read_text())
        top, nested = set(), set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                names = [node.module] if node.module else [a.name for a in node.names]
                (top if node in tree.body else nested).update(names)
        out[path.stem] = (top, nested)
    return out


def _cycle(graph):
    """An import cycle of ``{module: (imports, ...)}`` as a list of modules, or None."""
    state = {}

    def visit(module, path):
        if state.get(module) == "done":
            return None
        if state.get(module) == "open":
            return path[path.index(module):] + [module]
        state[module] = "open"
        for dep in sorted(graph.get(module, (set(),))[0]):
            found = visit(dep, path + [module])
            if found:
                return found
        state[module] = "done"
        return None

    for module in sorted(graph):
        found = visit(module, [])
        if found:
            return found
    return None


def test_no_import_cycles_and_no_function_level_package_imports():
    graph = _package_imports()
    nested = {m: sorted(n) for m, (_, n) in graph.items() if n}
    assert not nested, f"function-level imports of package modules: {nested}"
    assert _cycle(graph) is None, "import cycle: " + " -> ".join(_cycle(graph))
    # the check finds a cycle where there is one (robust -> design -> robust, as it was)
    assert _cycle({"robust": ({"design"},), "design": ({"robust", "lp"},), "lp": (set(),)}) \
        == ["design", "robust", "design"]
