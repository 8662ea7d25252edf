"""Package defaults: precedence, unknown keys, per-thread overrides."""

import threading
from concurrent.futures import ThreadPoolExecutor

import pytest

import ctrlfric as cf


def test_keyword_beats_override_beats_default():
    assert cf.config.get("design.num_samples") == 400
    with cf.config.use(**{"design.num_samples": 120}):
        assert cf.config.get("design.num_samples") == 120
        assert cf.config.get("design.num_samples", 60) == 60
    assert cf.config.get("design.num_samples") == 400


def test_unknown_key_refused():
    with pytest.raises(cf.CtrlfricError, match="unknown ctrlfric default"):
        with cf.config.use(**{"design.samples": 3}):
            pass


def test_overrides_stay_in_their_thread():
    barrier = threading.Barrier(2)

    def work(n):
        with cf.config.use(**{"design.num_samples": n}):
            barrier.wait(timeout=10)  # both overrides are active at once
            seen = cf.config.defaults["design.num_samples"]
            barrier.wait(timeout=10)
        return seen

    with ThreadPoolExecutor(2) as pool:
        assert list(pool.map(work, [100, 200])) == [100, 200]
    assert cf.config.defaults["design.num_samples"] == 400


def test_two_designs_in_a_pool_use_their_own_sample_count():
    sys = cf.mass_spring_chain([1, 1], 1.0)

    def design(n):
        with cf.config.use(**{"design.num_samples": n}):
            return cf.design_rest_to_rest(sys, [1, 1, 0, 0], umax=1).num_samples

    with ThreadPoolExecutor(2) as pool:
        assert sorted(pool.map(design, [40, 60, 40, 60])) == [40, 40, 60, 60]


def test_nested_overrides_and_reset():
    with cf.config.use(**{"design.num_samples": 100}):
        with cf.config.use(**{"design.solver": "highs"}):
            assert cf.config.get("design.num_samples") == 100
            assert cf.config.get("design.solver") == "highs"
        assert cf.config.get("design.solver") == "auto"
    cf.config.defaults["design.num_samples"] = 50
    cf.config.reset_defaults()
    assert cf.config.defaults["design.num_samples"] == 400
