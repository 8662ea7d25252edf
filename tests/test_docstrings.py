"""Every public name is documented (numpydoc, parsed with numpydoc.docscrape) with an example."""

import inspect

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc

import ctrlfric as cf

PUBLIC = [n for n in cf.__all__ if not inspect.ismodule(getattr(cf, n))]
EXCEPTIONS = {"ModelError", "NonCollocatedError", "InfeasibleError", "SolverError",
              "VerificationError", "VerificationWarning"}
#: aliases are described under the name they alias
ALIASES = {"x0", "xf"}


def _doc(obj):
    return ClassDoc(obj) if inspect.isclass(obj) else FunctionDoc(obj)


def _names(section):
    """Parameter names of a docscrape section (``a, b : float`` documents both)."""
    return {n.strip() for p in section for n in p.name.split(",")}


@pytest.mark.parametrize("name", PUBLIC)
def test_public_name_documented(name):
    obj = getattr(cf, name)
    doc = _doc(obj)
    summary = " ".join(doc["Summary"])
    assert summary, f"{name} has no summary line"
    assert summary.endswith("."), f"{name}: summary line must end with a period"
    if name in EXCEPTIONS:
        return
    assert "".join(doc["Examples"]).strip(), f"{name} has no Examples section"


@pytest.mark.parametrize("name", [n for n in PUBLIC if inspect.isfunction(getattr(cf, n))])
def test_every_argument_documented(name):
    func = getattr(cf, name)
    documented = _names(_doc(func)["Parameters"])
    for arg, param in inspect.signature(func).parameters.items():
        if arg in ALIASES or param.kind in (param.VAR_POSITIONAL, param.VAR_KEYWORD):
            continue
        assert arg in documented, f"{name}: argument {arg!r} is not in its Parameters section"
    assert _doc(func)["Returns"] or _doc(func)["Yields"], f"{name} has no Returns section"


@pytest.mark.parametrize("name", ["DesignResult", "Manoeuvre", "RefinedDesign"])
def test_result_attributes_are_documented(name):
    cls = getattr(cf, name)
    documented = _names(ClassDoc(cls)["Attributes"])
    if name == "DesignResult":
        res = cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0], umax=1,
                                     num_samples=30)
        public = {a for a in vars(res) if not a.startswith("_")}
        public |= {a for a, v in vars(cls).items() if isinstance(v, property)}
    elif name == "Manoeuvre":
        import dataclasses

        public = {f.name for f in dataclasses.fields(cls)}
    else:
        res = cf.design_rest_to_rest(cf.mass_spring_chain([1, 1], 1.0), [1, 1, 0, 0], umax=1,
                                     num_samples=30)
        public = {a for a in vars(res.refine()) if not a.startswith("_")}
    missing = public - documented
    assert not missing, f"{name}: attributes without documentation: {sorted(missing)}"
