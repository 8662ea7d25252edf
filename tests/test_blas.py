"""A design runs with one BLAS thread and gives the user's setting back (ctrlfric.blas)."""

import threading

import pytest
from threadpoolctl import threadpool_info, threadpool_limits

import ctrlfric as cf
import ctrlfric.design as design

SYS = cf.mass_spring_chain([1, 1], 1.0)


def _blas_threads():
    return {i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}


def test_a_design_runs_on_one_blas_thread_and_restores_the_setting(monkeypatch):
    seen = []
    verify = design.verify_input

    def recording(*args, **kwargs):
        seen.append(_blas_threads())
        return verify(*args, **kwargs)

    monkeypatch.setattr(design, "verify_input", recording)
    with threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        res = cf.design_rest_to_rest(SYS, [1, 1, 0, 0], umax=1, num_samples=60)
        assert res.success and seen == [{1}] and _blas_threads() == before
    # None leaves the BLAS alone (some BLAS builds are single-threaded: as they were)
    seen.clear()
    with cf.config.use(**{"design.blas_threads": None}), \
            threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        cf.design_rest_to_rest(SYS, [1, 1, 0, 0], umax=1, num_samples=60)
        assert seen == [before] and 2 in before


def test_designs_in_several_threads_share_the_limit_and_the_last_restores_it():
    with threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        results = []

        def run():
            results.append(cf.design_rest_to_rest(SYS, [1, 1, 0, 0], umax=1,
                                                  num_samples=60).success)

        threads = [threading.Thread(target=run) for _ in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert results == [True] * 3 and _blas_threads() == before


def test_a_bad_thread_count_is_refused_with_the_package_error():
    for bad in ("two", 0, 1.5, True):
        with cf.config.use(**{"design.blas_threads": bad}):
            with pytest.raises(cf.CtrlfricError, match="design.blas_threads"):
                cf.design_rest_to_rest(SYS, [1, 1, 0, 0], umax=1, num_samples=60)
    assert cf.design_rest_to_rest(SYS, [1, 1, 0, 0], umax=1, num_samples=60).success
