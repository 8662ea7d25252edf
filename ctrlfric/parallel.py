"""Running sweeps: optional executor and a progress bar that appears when slow."""

import sys
import time

__all__ = ["map_sweep"]

#: a sweep shows its progress bar once it has run this long (seconds)
PROGRESS_DELAY = 1.0


class _Progress:
    def __init__(self, total, label, enabled, stream=None):
        self.total, self.label, self.enabled = total, label, enabled
        self.stream = stream or sys.stderr
        self.start = time.perf_counter()
        self.shown = False

    def update(self, done):
        if not self.enabled:
            return
        elapsed = time.perf_counter() - self.start
        if not self.shown and elapsed < PROGRESS_DELAY:
            return
        self.shown = True
        width = 30
        filled = int(width * done / max(self.total, 1))
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] "
                          f"{done}/{self.total} {elapsed:5.1f} s")
        if done == self.total:
            self.stream.write("\n")
        self.stream.flush()


def map_sweep(func, items, *, executor=None, progress=True, label="sweep"):
    """Apply ``func`` to every item, in order, optionally on an executor.

    Parameters
    ----------
    func : callable
        A module-level function (picklable, for process pools).
    items : sequence
    executor : concurrent.futures.Executor, optional
        Any executor: a ``ProcessPoolExecutor`` locally, or the executor of a
        ``dask.distributed`` client (``client.get_executor()``) to spread a
        large sweep over machines.  None runs in this process.
    progress : bool
        Show a progress bar on stderr once the sweep has run for more than a
        second.
    label : str

    Returns
    -------
    list
        ``[func(item) for item in items]``.

    Examples
    --------
    >>> from ctrlfric.parallel import map_sweep
    >>> map_sweep(abs, [-1, 2, -3], progress=False)
    [1, 2, 3]
    """
    items = list(items)
    bar = _Progress(len(items), label, progress)
    if executor is None:
        out = []
        for i, item in enumerate(items):
            out.append(func(item))
            bar.update(i + 1)
        return out
    futures = [executor.submit(func, item) for item in items]
    out = []
    for i, fut in enumerate(futures):
        out.append(fut.result())
        bar.update(i + 1)
    return out
