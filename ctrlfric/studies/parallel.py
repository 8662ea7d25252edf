"""Running sweeps: in this process or on any executor, with a progress bar."""

from concurrent.futures import as_completed

from ..exceptions import CtrlfricError
from ..io.progress import progress_bar

__all__ = ["map_sweep"]


def map_sweep(func, items, *, executor=None, progress=None, label="sweep"):
    """Apply ``func`` to every item, in order, optionally on an executor.

    Parameters
    ----------
    func : callable
        A module-level function (picklable, for process pools).
    items : sequence
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Any executor: a ``ProcessPoolExecutor`` locally, or a
        ``dask.distributed.Client`` (its ``get_executor()`` is used) to spread
        a large sweep over machines; dask re-runs the task of a worker that
        dies.  None runs in this process.
    progress : bool or None
        Progress bar (tqdm, :mod:`ctrlfric.io.progress`): None shows it on a
        terminal or in a notebook, True always, False never.  On an executor
        it advances as futures complete, in any order.
    label : str

    Returns
    -------
    list
        ``[func(item) for item in items]``, in the order of ``items``.

    Examples
    --------
    >>> from ctrlfric.studies.parallel import map_sweep
    >>> map_sweep(abs, [-1, 2, -3], progress=False)
    [1, 2, 3]
    """
    items = list(items)
    if executor is not None and hasattr(executor, "get_executor"):
        executor = executor.get_executor()  # a dask.distributed.Client
    if executor is not None and not hasattr(executor, "submit"):
        raise CtrlfricError(f"executor must be a concurrent.futures.Executor or a "
                            f"dask.distributed.Client, got {type(executor).__name__}")
    with progress_bar(len(items), label, progress) as bar:
        if executor is None:
            out = []
            for item in items:
                out.append(func(item))
                bar.update(1)
            return out
        futures = [executor.submit(func, item) for item in items]
        for _ in as_completed(futures):
            bar.update(1)
        return [fut.result() for fut in futures]
