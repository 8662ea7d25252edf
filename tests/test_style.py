"""The tree stays clean under the project's ruff rules (pyproject.toml)."""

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
