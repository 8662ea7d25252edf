"""Every public function and class is documented (numpydoc) with a runnable example."""

import inspect

import pytest

import ctrlfric as cf

PUBLIC = [n for n in cf.__all__ if not inspect.ismodule(getattr(cf, n))]
EXCEPTIONS = {"ModelError", "NonCollocatedError", "InfeasibleError", "SolverError",
              "VerificationWarning"}


@pytest.mark.parametrize("name", PUBLIC)
def test_public_name_documented(name):
    obj = getattr(cf, name)
    doc = inspect.getdoc(obj)
    assert doc, f"{name} has no docstring"
    assert doc.splitlines()[0].endswith("."), f"{name}: summary line must end with a period"
    if name in EXCEPTIONS:
        return
    assert "Examples" in doc, f"{name} has no Examples section"


@pytest.mark.parametrize("name", [n for n in PUBLIC if inspect.isfunction(getattr(cf, n))])
def test_every_argument_documented(name):
    func = getattr(cf, name)
    doc = inspect.getdoc(func)
    params = doc.split("Parameters", 1)[1].split("Returns", 1)[0] if "Parameters" in doc else ""
    for arg in inspect.signature(func).parameters:
        if arg in ("args", "kwargs", "x0", "xf"):  # aliases are described with their names
            continue
        assert arg in params, f"{name}: argument {arg!r} is not documented"
