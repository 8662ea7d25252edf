"""Batch designs: design_sweep's rows, failures as rows, process pools and dask."""

import os
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pandas as pd
import pytest

import ctrlfric as cf

#: columns that measure wall time, and may differ between runs
TIMING = ["design_seconds [s]"]


def _same(a, b):
    """Two sweep tables equal bit for bit, timing columns aside."""
    pd.testing.assert_frame_equal(a.drop(columns=TIMING), b.drop(columns=TIMING),
                                  check_exact=True)


@pytest.fixture(scope="module")
def paper():
    return cf.paper.two_mass_example()


def _cases():
    return cf.sweep_grid(distance=[0.001, 0.003, 0.01, 0.03, 0.1], positive=[False, True])


def test_rigid_body_seek_table_matches_the_closed_form():
    # a 2 kg body, |u| <= 3 N: t_f = 2 sqrt(m d / u) for every move d
    body = cf.mass_spring_chain([2.0], [])
    d = np.array([0.01, 0.1, 1.0, 10.0])
    table = cf.design_sweep(body, {"distance": d}, umax=3.0, num_samples=200, progress=False)
    np.testing.assert_allclose(table["tf [s]"], 2 * np.sqrt(2.0 * d / 3.0), rtol=1e-6)
    assert table["success"].all() and (table["pulses"] == 2).all()
    np.testing.assert_allclose([w[0] for w in table["pulse_widths [s]"]],
                               np.sqrt(2.0 * d / 3.0), rtol=1e-6)
    assert list(table.columns[:1]) == ["distance"] and table["error"].eq("").all()


def test_grid_order_and_paper_structure(paper):
    table = cf.design_sweep(paper.sys, _cases(), umax=paper.umax, friction=paper.friction,
                            num_samples=200, progress=False)
    assert table[["distance", "positive"]].values.tolist() == [
        [c["distance"], c["positive"]] for c in _cases()]
    positive = table[table["positive"]]
    assert positive["region"].iloc[0] == "I" and positive["region"].iloc[-1] == "III"
    assert table.loc[(table.distance == 0.1) & ~table.positive, "switch_times [s]"] \
        .map(len).item() == 3                                   # Figure 3
    # a positive input is a bipolar one too: never faster
    bip = table[~table.positive]["tf [s]"].to_numpy()
    assert np.all(positive["tf [s]"].to_numpy() >= bip * (1 - 1e-7))


def test_failed_designs_are_rows_not_exceptions(paper):
    cases = [{"distance": 0.01}, {"distance": 0.01, "umax": 100.0},
             {"distance": 0.01, "static": 150.0, "coulomb": 100.0},
             {"distance": 0.01, "scale_k": 1.2}, {"distance": 0.01, "scale_q": 2.0}]
    table = cf.design_sweep(paper.sys, cases, umax=paper.umax, friction=paper.friction,
                            num_samples=150, progress=False)
    assert table["error"].astype(bool).tolist() == [False, True, False, False, True]
    assert "break away" in table["error"][1] and "unknown parameter" in table["error"][4]
    assert np.isnan(table["tf [s]"][1]) and not table["success"][1]
    # the scaled case is the design of the scaled chain
    stiff = cf.MassSpringChain([80, 100], 111111.1111 * 1.2).statespace()
    ref = cf.design_rest_to_rest(stiff, cf.rigid_translation(stiff, 0.01), umax=paper.umax,
                                 friction=paper.friction, num_samples=150)
    assert table["tf [s]"][3] == ref.tf
    with pytest.raises(cf.CtrlfricError, match="neither 'distance' nor 'final_state'"):
        cf.design_sweep(paper.sys, [{"positive": True}], umax=1)


def test_process_pool_gives_the_serial_table(paper):
    kw = dict(umax=paper.umax, friction=paper.friction, num_samples=150, progress=False)
    serial = cf.design_sweep(paper.sys, _cases(), **kw)
    with ProcessPoolExecutor(2) as pool:
        pooled = cf.design_sweep(paper.sys, _cases(), executor=pool, **kw)
    _same(serial, pooled)


def test_keep_results_and_studies_on_the_sweep(paper):
    table = cf.design_sweep(paper.sys, [{"distance": 0.001, "positive": True}],
                            umax=paper.umax, friction=paper.friction, num_samples=150,
                            keep_results=True, progress=False)
    res = table["result"][0]
    assert isinstance(res, cf.DesignResult) and res.tf == table["tf [s]"][0]
    m = cf.switching_map(paper.sys, paper.friction, paper.umax, [0.001, 0.1],
                         num_samples=150, progress=False)
    assert m.regions == ["I", "III"] and m.errors == []
    with pytest.raises(cf.CtrlfricError, match="every design of the switching map failed"):
        cf.switching_map(paper.sys, paper.friction, 100.0, [0.001], num_samples=60,
                         progress=False)


def test_bad_executor():
    with pytest.raises(cf.CtrlfricError, match="concurrent.futures.Executor"):
        cf.design_sweep(cf.mass_spring_chain([1.0], []), {"distance": [1.0]}, umax=1,
                        executor=object(), progress=False)


# ---- dask ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=50) as cl, \
            distributed.Client(cl) as client:
        yield cl, client


def test_dask_local_cluster_gives_the_serial_table(paper, cluster):
    _, client = cluster
    kw = dict(umax=paper.umax, friction=paper.friction, num_samples=150, progress=False)
    serial = cf.design_sweep(paper.sys, _cases(), **kw)
    distributed = cf.design_sweep(paper.sys, _cases(), executor=client, **kw)
    _same(serial, distributed)


def test_a_worker_killed_mid_sweep_loses_nothing(paper, cluster):
    _, client = cluster
    cases = cf.sweep_grid(distance=np.geomspace(1e-3, 0.1, 18), positive=[False, True])
    kw = dict(umax=paper.umax, friction=paper.friction, num_samples=200, progress=False)
    serial = cf.design_sweep(paper.sys, cases, **kw)
    pids = list(client.run(os.getpid).values())
    killed = []

    def kill_one():
        time.sleep(0.3)           # the sweep is under way
        os.kill(pids[0], signal.SIGKILL)
        killed.append(time.perf_counter())

    killer = threading.Thread(target=kill_one)
    out = {}

    def run():
        out["table"] = cf.design_sweep(paper.sys, cases, executor=client, **kw)
        out["done"] = time.perf_counter()

    sweep = threading.Thread(target=run)
    killer.start()
    sweep.start()
    sweep.join(timeout=300)
    killer.join()
    assert not sweep.is_alive(), "the sweep hangs after a worker died"
    assert killed and "table" in out
    assert killed[0] < out["done"], "the worker died after the sweep: nothing was tested"
    _same(serial, out["table"])
    client.wait_for_workers(2, timeout=60)   # the nanny restarted the worker


def test_results_and_studies_travel_through_a_process_pool():
    """control.StateSpace does not pickle by itself; ctrlfric registers a reducer."""
    import pickle

    sys = cf.mass_spring_chain([1.0, 1.0], 1.0)
    back = pickle.loads(pickle.dumps(sys))
    assert np.array_equal(back.A, sys.A) and back.state_labels == sys.state_labels
    kw = dict(umax=1, tolerances=(0.05,), num_samples=60, progress=False)
    serial = cf.robust_tradeoff(sys, [1, 1, 0, 0], **kw)
    with ProcessPoolExecutor(2) as pool:
        table = cf.design_sweep(sys, [{"final_state": [1, 1, 0, 0]}], umax=1, num_samples=60,
                                keep_results=True, executor=pool, progress=False)
        pooled = cf.robust_tradeoff(sys, [1, 1, 0, 0], executor=pool, **kw)
    res = table["result"][0]
    assert isinstance(res, cf.DesignResult) and res.success and res.tf == table["tf [s]"][0]
    assert np.array_equal(pooled.tf, serial.tf)
    assert np.array_equal(pooled.energies, serial.energies)
