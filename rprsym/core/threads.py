"""Threads: how many rprsym's own loops use, and one thread per process inside parallel pools.

Two kinds of work run on threads: the chunked kernel evaluation (rprsym.core.evaluate) and the
direct kinematics of many joint vectors.  By default they use every CPU.  Where the work is
already parallel -- a task on a process pool (`rprsym reproduce`, surface tracing, design
sweeps) or on a Dask worker -- each process must use one thread, or two pools multiply
and oversubscribe the cores; `single()` sets that for rprsym (the RPRSYM_THREADS
environment variable, which a user may also set) and for BLAS (threadpoolctl).  One BLAS
thread also makes results independent of the process that computed them: a threaded BLAS
rounds some products differently with its thread count.

`pool` is the process pool every parallel loop uses: its workers ignore Ctrl-C, and when the
parent is interrupted it stops them at once (the finished results are the caller's to keep),
so an interrupt gives one line, not a traceback per worker, and no wait for running tasks.  Its
workers end with their parent however it ends (a signal's default action, SIGKILL, the OOM killer).
"""

import concurrent.futures
import contextlib
import ctypes
import multiprocessing
import numbers
import os
import signal
import sys
import threading
import time

from . import interrupts
from .errors import InvalidThreadsError

ENVIRONMENT = "RPRSYM_THREADS"
MAX_THREADS = 1024
PR_SET_PDEATHSIG = 1  # linux/prctl.h
WATCH_SECONDS = 0.5  # where there is no parent-death signal: how often a worker looks for its parent


def count(threads=None):
    """The number of threads to use: `threads` if given, else RPRSYM_THREADS, else the CPU count."""
    if threads is None:
        threads = os.environ.get(ENVIRONMENT) or os.cpu_count() or 1
        source = ENVIRONMENT if os.environ.get(ENVIRONMENT) else "the CPU count"
    else:
        source = "threads"
    if isinstance(threads, str):
        threads = int(threads) if threads.strip().isdigit() else threads
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or not 1 <= threads <= MAX_THREADS:
        raise InvalidThreadsError(f"{source} = {threads!r} must be an integer from 1 to {MAX_THREADS}")
    return int(threads)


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


def _worker_signals(parent):
    """Worker initializer: Ctrl-C goes to the whole process group and the parent alone handles it; a
    termination signal ends the worker at once.  (A forked worker inherits the parent's SIGTERM
    handler, which raises an exception: the pool would catch it as a task's error, and the worker
    would outlive the signal.)  The worker was forked with both signals blocked (`_launch`): one that
    arrived since is delivered only now, under these dispositions (a SIGINT discarded, a SIGTERM fatal).
    And the worker ends with its parent, however the parent ends (`_die_with`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with(parent)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, interrupts.STOP_SIGNALS)


def _die_with(parent):
    """End this worker when the process `parent` ends (SIGTERM, SIGKILL, the OOM killer, a crash).

    On Linux the kernel sends SIGKILL at the parent's death (prctl PR_SET_PDEATHSIG; it fires when
    the thread that forked ends, and `pool` forks in the thread that holds the pool until its end);
    elsewhere a daemon thread watches the parent id.  A parent already gone ends the worker here.
    """
    if not _parent_death_signal():
        threading.Thread(target=_watch, args=(parent,), daemon=True, name="rprsym-parent-watch").start()
    if os.getppid() != parent:
        os._exit(1)


def _parent_death_signal():
    """Ask the Linux kernel for SIGKILL at the parent's death; False where it cannot (not Linux)."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch(parent):
    while os.getppid() == parent:
        time.sleep(WATCH_SECONDS)
    os._exit(1)


def _launch(executor):
    """Fork the executor's workers now, with SIGINT and SIGTERM held back until they all exist
    (`interrupts.deferred`).  A forked worker runs the parent's Python handlers until its initializer
    replaces them: a Ctrl-C in that window raised KeyboardInterrupt inside the initializer, which printed
    the worker's traceback (seen once in CI, at a Ctrl-C of `rprsym box`; 14 of 40 Ctrl-Cs of a loop that
    makes pools).  And an interrupt of the parent between a fork and multiprocessing's record of the
    child would leave a worker that `pool` cannot find to stop.  (With the fork start method, the first
    submit forks every worker in the calling thread; `int` is the cheapest task to submit.)"""
    with interrupts.deferred():
        executor.submit(int)


@contextlib.contextmanager
def pool(workers):
    """A ProcessPoolExecutor of `workers` processes; on an interrupt of the block (KeyboardInterrupt,
    or SystemExit from a termination signal) its workers are stopped and its pending tasks fail.

    The workers are stopped first and no future is cancelled: the pool's manager thread then finds
    them gone and fails every pending future itself.  Cancelling them too races with it (a termination
    signal has often killed the workers already): on CPython 3.11 the manager thread then dies on a
    cancelled future (InvalidStateError) and the process can hang at exit waiting for it.  Hence `ordered`
    instead of Executor.map, whose iterator cancels the pending futures when it is left early."""
    before = {child.pid for child in multiprocessing.active_children()}
    executor = concurrent.futures.ProcessPoolExecutor(workers, initializer=_worker_signals, initargs=(os.getpid(),))
    try:
        _launch(executor)
        yield executor
        executor.shutdown()  # an interrupt while it waits must stop the workers too
    except (KeyboardInterrupt, SystemExit):
        for child in multiprocessing.active_children():
            if child.pid not in before:
                child.terminate()
        executor.shutdown(wait=False)
        raise


def ordered(executor, fn, items, chunksize=1):
    """fn over items on `executor` (a `pool`), results in order, as Executor.map(fn, items, chunksize=)
    but leaving the pending tasks alone when the caller stops early (see `pool`)."""
    items = list(items)
    chunks = [items[i:i + chunksize] for i in range(0, len(items), chunksize)]
    futures = [executor.submit(_apply, fn, chunk) for chunk in chunks]
    for future in futures:
        yield from future.result()


def _apply(fn, chunk):
    return [fn(item) for item in chunk]
