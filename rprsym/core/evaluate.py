"""Chunked, threaded evaluation of a kernel on large arrays.

A generated kernel is a chain of whole-array NumPy operations; on 1e6 points its
temporaries overflow the caches.  Evaluating blocks of BLOCK points keeps them in
cache (about 1.7x faster on one core, benchmarks/run.py) and lets the blocks run on
threads, NumPy's ufuncs releasing the GIL.  Blocks are independent, so the result does
not depend on the thread count.
"""

import concurrent.futures

import numpy as np

from . import threads as _threads

BLOCK = 32768


def evaluate(kernel, *arrays, threads=None):
    """kernel(*arrays) with the arrays broadcast, flattened and cut into blocks.

    Parameters
    ----------
    kernel : callable
        A kernel with its geometry bound (``robot.kernels.NAME``): broadcasting, output
        shape broadcast(arrays).shape + trailing.
    *arrays : array_like
        Its array arguments, broadcast against each other.
    threads : int, optional
        Threads (default rprsym.core.threads.count(): RPRSYM_THREADS, else the CPU count).

    Returns
    -------
    ndarray of shape broadcast(arrays).shape + trailing, as kernel would return.
    """
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
    shape = arrays[0].shape
    flat = [a.reshape(-1) for a in arrays]
    n = flat[0].size
    if n <= BLOCK:
        return kernel(*arrays)
    starts = range(0, n, BLOCK)
    first = kernel(*(a[:1] for a in flat))
    out = np.empty((n,) + first.shape[1:])

    def block(i):
        out[i : i + BLOCK] = kernel(*(a[i : i + BLOCK] for a in flat))

    workers = _threads.count(threads)
    if workers == 1:
        for i in starts:
            block(i)
    else:
        with concurrent.futures.ThreadPoolExecutor(workers) as pool:
            list(pool.map(block, starts))
    return out.reshape(shape + first.shape[1:])
