"""Sphinx configuration for ctrlfric (skeleton; see issue on documentation)."""

import os

project = "ctrlfric"
author = "ctrlfric developers"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "numpydoc"]
autosummary_generate = True
numpydoc_show_class_members = False
exclude_patterns = ["_build", "conf.py"]
html_theme = "alabaster"
if os.environ.get("CTRLFRIC_INTERSPHINX"):
    extensions.append("sphinx.ext.intersphinx")
    intersphinx_mapping = {"python": ("https://docs.python.org/3", None)}
