"""Threads: how many rprsym's own loops use, and one thread per process inside parallel pools.

Two kinds of work run on threads: the chunked kernel evaluation (rprsym.evaluate) and the
direct kinematics of many joint vectors.  By default they use every CPU.  Where the work is
already parallel -- a task on a process pool (`rprsym reproduce`, surface tracing, design
sweeps) or on a Dask worker -- each process must use one thread, or two pools multiply
and oversubscribe the cores; `single()` sets that for rprsym (the RPRSYM_THREADS
environment variable, which a user may also set) and for BLAS (threadpoolctl).  One BLAS
thread also makes results independent of the process that computed them: a threaded BLAS
rounds some products differently with its thread count.
"""

import contextlib
import os

from .errors import RprsymError

ENVIRONMENT = "RPRSYM_THREADS"


class InvalidThreadsError(RprsymError, ValueError):
    """A thread count that is not a positive integer."""


def count(threads=None):
    """The number of threads to use: `threads` if given, else RPRSYM_THREADS, else the CPU count."""
    if threads is None:
        threads = os.environ.get(ENVIRONMENT) or os.cpu_count() or 1
        source = ENVIRONMENT if os.environ.get(ENVIRONMENT) else "the CPU count"
    else:
        source = "threads"
    try:
        value = int(threads)
    except (TypeError, ValueError):
        raise InvalidThreadsError(f"{source} = {threads!r} must be a positive integer") from None
    if value < 1 or isinstance(threads, float) and threads != value:
        raise InvalidThreadsError(f"{source} = {threads!r} must be a positive integer")
    return value


@contextlib.contextmanager
def single():
    """Run the block with one rprsym thread and one BLAS thread (a task of a parallel pool)."""
    from threadpoolctl import threadpool_limits

    previous = os.environ.get(ENVIRONMENT)
    os.environ[ENVIRONMENT] = "1"
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            yield
    finally:
        if previous is None:
            os.environ.pop(ENVIRONMENT, None)
        else:
            os.environ[ENVIRONMENT] = previous


def call_single(fn, *args, **kwargs):
    """fn(*args, **kwargs) inside `single()`: the function a process pool or Dask runs."""
    with single():
        return fn(*args, **kwargs)
