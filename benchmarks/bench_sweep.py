"""Throughput of design sweeps: designs per second, serial and on local workers.

Run: ``python benchmarks/bench_sweep.py [--designs 48] [--samples 200 400]``.
For the paper's two-mass plant (positive pulses, friction, moves log-spaced
from 0.1 mm to 10 cm) it times, at each N:

* the plain loop of ``design_rest_to_rest`` calls;
* ``design_sweep`` in this process (its overhead per design over the loop);
* ``design_sweep`` on a ``ProcessPoolExecutor`` and on a dask ``LocalCluster``
  with 1 and 2 worker processes (one thread each).

The per-design overhead of an executor path is its time with one worker
minus the serial sweep's, divided by the number of designs.  Finally the
switching map of Figure 10 at ``--map-points`` (200) distances, N = 400, on
two dask workers.  Needs ``ctrlfric[dask]``.
"""

import argparse
import platform
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from dask.distributed import Client, LocalCluster

import ctrlfric as cf


def timed(func):
    start = time.perf_counter()
    out = func()
    return time.perf_counter() - start, out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--designs", type=int, default=48)
    parser.add_argument("--samples", type=int, nargs="+", default=[200, 400])
    parser.add_argument("--map-points", type=int, default=200)
    args = parser.parse_args()
    ex = cf.paper.two_mass_example()
    kw = dict(umax=ex.umax, friction=ex.friction, positive=True, progress=False)
    distances = np.geomspace(1e-4, 0.1, args.designs)
    print(f"# {time.strftime('%Y-%m-%d %H:%M')} on {platform.node()} "
          f"({platform.machine()}, {len(__import__('os').sched_getaffinity(0))} cores), "
          f"{args.designs} positive-pulse designs of the paper's two-mass plant")
    print(f"{'N':>4} {'path':<32} {'workers':>7} {'s':>7} {'designs/s':>9} "
          f"{'overhead ms':>11}")
    cf.design_sweep(ex.sys, {"distance": distances[:2]}, num_samples=50, **kw)  # imports
    for N in args.samples:
        cases = [{"distance": float(d)} for d in distances]

        def loop(N=N):
            for d in distances:
                cf.design_rest_to_rest(ex.sys, cf.rigid_translation(ex.sys, float(d)),
                                       umax=ex.umax, friction=ex.friction, positive=True,
                                       num_samples=N)

        t_loop, _ = timed(loop)
        def sweep(executor=None, N=N, cases=cases):
            return cf.design_sweep(ex.sys, cases, num_samples=N, executor=executor, **kw)

        t_serial, serial = timed(sweep)
        rows = [("plain loop", 1, t_loop, None),
                ("design_sweep, this process", 1, t_serial,
                 (t_serial - t_loop) / args.designs)]
        for workers in (1, 2):
            with ProcessPoolExecutor(workers) as pool:
                pool.submit(abs, 0).result()  # started
                t, table = timed(lambda pool=pool, sweep=sweep: sweep(pool))
            assert table["tf [s]"].equals(serial["tf [s]"])
            rows.append(("design_sweep, process pool", workers, t,
                         (t - t_serial) / args.designs if workers == 1 else None))
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                              dashboard_address=None, silence_logs=50) as cluster, \
                    Client(cluster) as client:
                client.run(lambda: __import__("ctrlfric"))  # imported on every worker
                t, table = timed(lambda client=client, sweep=sweep: sweep(client))
            assert table["tf [s]"].equals(serial["tf [s]"])
            rows.append(("design_sweep, dask LocalCluster", workers, t,
                         (t - t_serial) / args.designs if workers == 1 else None))
        for path, workers, t, overhead in rows:
            extra = f"{1e3 * overhead:>11.1f}" if overhead is not None else f"{'-':>11}"
            print(f"{N:>4} {path:<32} {workers:>7} {t:>7.2f} {args.designs / t:>9.1f} {extra}")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=50) as cluster, \
            Client(cluster) as client:
        client.run(lambda: __import__("ctrlfric"))
        t, m = timed(lambda: cf.switching_map(ex.sys, ex.friction, ex.umax,
                                              np.geomspace(1e-4, 0.1, args.map_points),
                                              num_samples=400, executor=client,
                                              progress=False))
    print(f"Figure 10 at {args.map_points} points (N = 400) on 2 dask workers: {t:.1f} s, "
          f"{int(m.success.sum())} verified, regions {sorted(set(m.regions))}")


if __name__ == "__main__":
    main()
