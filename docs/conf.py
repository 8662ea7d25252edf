"""Sphinx configuration for ctrlfric.

The guide pages, the gallery and the comparison page are jupytext
percent-format ``.py`` notebooks executed by myst-nb at every build, so their
numbers and figures always come from the current code.  The build works
offline: MathJax is the copy of ``sphinx-mathjax-offline`` (no CDN at build or
view time), and intersphinx is enabled only when ``CTRLFRIC_INTERSPHINX`` is
set.  ``TQDM_DISABLE`` keeps progress bars out of the executed pages.
"""

import os

os.environ["TQDM_DISABLE"] = "1"  # the notebook kernels inherit it: no progress bars in pages

project = "ctrlfric"
author = "ctrlfric developers"
copyright = "2026, ctrlfric developers"
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",
    "sphinx_design",
    "numpydoc",
    "myst_nb",
]
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
autosummary_generate = True
templates_path = ["_templates"]  # class pages document their methods (plot, response, ...)
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
exclude_patterns = ["_build", "conf.py", "**.ipynb_checkpoints"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".py": "myst-nb"}
nb_custom_formats = {".py": ["jupytext.reads", {"fmt": "py:percent"}]}
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_timeout = 600
nb_merge_streams = True
html_theme = "alabaster"
html_theme_options = {"page_width": "1180px", "sidebar_width": "230px"}
html_static_path = ["_static"]
html_favicon = "_static/favicon.svg"
suppress_warnings = ["mystnb.unknown_mime_type"]

if os.environ.get("CTRLFRIC_INTERSPHINX"):
    extensions.append("sphinx.ext.intersphinx")
    intersphinx_mapping = {
        "python": ("https://docs.python.org/3", None),
        "numpy": ("https://numpy.org/doc/stable", None),
        "control": ("https://python-control.readthedocs.io/en/latest", None),
    }
