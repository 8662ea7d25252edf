"""The Sphinx docs build offline with warnings as errors (pages are executed)."""

import os
import pathlib
import subprocess
import sys

import pytest

DOCS = pathlib.Path(__file__).parents[1] / "docs"


@pytest.mark.slow
def test_docs_build_without_warnings(tmp_path):
    pytest.importorskip("sphinx")
    pytest.importorskip("myst_nb")
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)          # myst-nb captures figures with its own backend
    env.pop("CTRLFRIC_INTERSPHINX", None)  # no network
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", str(tmp_path / "doctrees"), str(DOCS), str(tmp_path / "html")],
        capture_output=True, text=True, env=env, timeout=1500)
    assert proc.returncode == 0, proc.stderr[-4000:]
    assert (tmp_path / "html" / "gallery" / "fig16_comparison.html").exists()
