"""BLAS threads around a design's small dense work.

A design multiplies matrices of a few to a few hundred rows, thousands of
times: far too small for a threaded BLAS to gain, large enough for its
threads to fight another busy process for the cores (on a 2-core machine beside
a process busy with threaded matrix products, the paper's designs took 3 to 5
times their quiet time with OpenBLAS's default threads and 1.05 to 1.2 times
with one; ``benchmarks/results/design_2026-12-17_engine.txt``).  So the design runs
with one BLAS thread (``config.defaults['design.blas_threads']``; None leaves
the BLAS as it is), and restores the user's setting afterwards.

The limit is process-wide (:mod:`threadpoolctl`): designs running at the same
time in several threads share one limit, set by the first to start and
restored by the last to finish.
"""

import contextlib
import functools
import threading

from threadpoolctl import ThreadpoolController

from .config import get
from .exceptions import CtrlfricError

__all__ = ["design_threads", "with_design_threads"]

_lock = threading.Lock()
_depth = 0
_limiter = None
_controller = None


def _blas_controller():
    """The threadpoolctl controller of the BLAS libraries loaded now (made once: numpy
    and scipy are imported by then)."""
    global _controller
    if _controller is None:
        _controller = ThreadpoolController()
    return _controller


@contextlib.contextmanager
def design_threads():
    """Run the block with ``design.blas_threads`` BLAS threads (None: unchanged).

    Examples
    --------
    >>> import ctrlfric as cf
    >>> from threadpoolctl import threadpool_info
    >>> with design_threads():
    ...     inside = {i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}
    >>> inside <= {1}
    True
    """
    global _depth, _limiter
    threads = get("design.blas_threads")
    if threads is None:
        yield
        return
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise CtrlfricError(f"config 'design.blas_threads' must be a positive integer or "
                            f"None (leave the BLAS alone), got {threads!r}")
    with _lock:
        if _depth == 0:
            _limiter = _blas_controller().limit(limits=threads, user_api="blas")
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                _limiter.restore_original_limits()
                _limiter = None


def with_design_threads(func):
    """``func`` run inside :func:`design_threads` (its signature and docstring kept)."""
    @functools.wraps(func)
    def run(*args, **kwargs):
        with design_threads():
            return func(*args, **kwargs)
    return run
