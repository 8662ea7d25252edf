"""The module paths of ctrlfric 0.1, kept working for one release.

ctrlfric 0.2 groups its modules into subpackages (:mod:`ctrlfric.model`,
:mod:`ctrlfric.simulation`, the private engine ``ctrlfric._lp``,
:mod:`ctrlfric.studies`, :mod:`ctrlfric.io`).  ``import ctrlfric.lp`` and
``from ctrlfric.verify import verify_input`` still work: they give the module
at its new place, with a :class:`DeprecationWarning` that names it.  The
public names of :mod:`ctrlfric` itself (``cf.design_rest_to_rest`` ...) have
not moved.

Examples
--------
>>> import importlib, sys, warnings
>>> _ = sys.modules.pop("ctrlfric.verify", None)  # (as in a fresh interpreter)
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     old = importlib.import_module("ctrlfric.verify")
>>> old.verify_input.__module__, caught[0].category.__name__
('ctrlfric.simulation.verify', 'DeprecationWarning')
"""

import importlib
import importlib.abc
import importlib.machinery
import sys
import warnings

__all__ = ["MOVED", "install"]

#: old module below ctrlfric -> its module now, the names inside unchanged; ``intersample``
#: was split (its grid went to ``model.intersample``, its cut rows to ``_lp.cuts``): its old
#: path gives a module with the public names of both
MOVED = {
    "chain": "model.chain", "friction": "model.friction", "plant": "model.plant",
    "manoeuvre": "model.manoeuvre", "constraints": "model.constraints",
    "sensitivity": "model.sensitivity", "robust": "model.robust",
    "augmentation": "model.augmentation", "equivalent": "model.equivalent",
    "simulate": "simulation.simulate", "energy": "simulation.energy",
    "verify": "simulation.verify",
    "responses": "_lp.responses", "lpsolvers": "_lp.backends", "condensed": "_lp.condensed",
    "lp": "_lp.sampled", "search": "_lp.search", "convex": "_lp.convex",
    "intersample": ("model.intersample", "_lp.cuts"),
    "batch": "studies.batch", "parallel": "studies.parallel", "regions": "studies.regions",
    "sweep": "studies.sweep", "switching": "studies.switching", "compare": "studies.compare",
    "tradeoff": "studies.tradeoff", "paper": "studies.paper",
    "export": "io.export", "progress": "io.progress", "pickling": "io.pickling",
}


def _warn(old, new):
    where = " and ".join(f"ctrlfric.{n}" for n in new)
    warnings.warn(f"ctrlfric.{old} has moved to {where}; the old path goes in the next "
                  "release", DeprecationWarning, stacklevel=3)


class _Alias(importlib.abc.Loader):
    """Loads an old path as the module at its new place (the same module object)."""

    def __init__(self, old, new):
        self.old = old
        self.new = (new,) if isinstance(new, str) else tuple(new)
        self.spec = None

    def create_module(self, spec):
        modules = [importlib.import_module(f"ctrlfric.{n}") for n in self.new]
        if len(modules) > 1:  # a split module: the public names of its parts
            return None
        self.spec = modules[0].__spec__
        return modules[0]

    def exec_module(self, module):
        if self.spec is None:
            for name in self.new:
                part = importlib.import_module(f"ctrlfric.{name}")
                module.__dict__.update({n: getattr(part, n) for n in part.__all__})
        else:  # the import system stamped the alias's spec on the module: give its own back
            module.__spec__ = self.spec
        _warn(self.old, self.new)


class _Finder(importlib.abc.MetaPathFinder):
    """Finds ``ctrlfric.<old>`` for every old path of :data:`MOVED`."""

    def find_spec(self, fullname, path=None, target=None):
        package, _, name = fullname.rpartition(".")
        if package != "ctrlfric" or name not in MOVED:
            return None
        return importlib.machinery.ModuleSpec(fullname, _Alias(name, MOVED[name]))


def install():
    """Put the finder of the old paths on :data:`sys.meta_path` (once)."""
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.append(_Finder())


def moved_attribute(name):
    """``ctrlfric.<name>`` for an old module name (the package's ``__getattr__``)."""
    if name not in MOVED:
        raise AttributeError(f"module 'ctrlfric' has no attribute {name!r}")
    return importlib.import_module(f"ctrlfric.{name}")
