import matplotlib
import pytest

matplotlib.use("Agg")

import ctrlfric as cf  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures_and_reset():
    # refinement budgets are wall time: a loaded test machine must not change results,
    # so tests that do not set one get a generous budget
    with cf.config.use(**{"refine.max_seconds": 120.0}):
        yield
    import matplotlib.pyplot as plt

    plt.close("all")
    cf.config.reset_defaults()


@pytest.fixture(scope="session")
def two_mass():
    return cf.paper.two_mass_example()


@pytest.fixture(scope="session")
def three_mass():
    return cf.paper.three_mass_example()


@pytest.fixture(scope="session")
def paper_designs(two_mass):
    """The designs of Figures 3-9 (computed once per session)."""
    sys = two_mass.sys
    out = {}
    for _, d, positive in cf.paper.FIGURE_DESIGNS:
        out[(d, positive)] = cf.design_rest_to_rest(
            sys, cf.rigid_translation(sys, d), umax=two_mass.umax, friction=two_mass.friction,
            positive=positive)
    return out
