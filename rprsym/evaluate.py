"""Chunked, threaded evaluation of the generated kernels on large arrays.

A generated kernel is a chain of whole-array NumPy operations; on 1e6 points its
temporaries overflow the caches.  Evaluating blocks of BLOCK points keeps them in
cache (about 1.7x faster on one core, benchmarks/run.py) and lets the blocks run on
threads, NumPy's ufuncs releasing the GIL.
"""

import concurrent.futures
import os

import numpy as np

BLOCK = 32768


def evaluate(kernel, *arrays, workers=None, **geometry):
    """kernel(*arrays, **geometry) with the arrays broadcast, flattened and cut into blocks.

    Parameters
    ----------
    kernel : callable
        A function of rprsym._generated (broadcasting, output shape (...,) + trailing).
    *arrays : array_like
        Its array arguments, broadcast against each other.
    workers : int, optional
        Threads (default: the CPU count; 1 evaluates in the calling thread).
    **geometry
        Scalar keyword arguments (rprsym.Manipulator.kernel_geometry).

    Returns
    -------
    ndarray of shape broadcast(arrays).shape + trailing, as kernel would return.
    """
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
    shape = arrays[0].shape
    flat = [a.reshape(-1) for a in arrays]
    n = flat[0].size
    if n <= BLOCK:
        return kernel(*arrays, **geometry)
    starts = range(0, n, BLOCK)
    first = kernel(*(a[:1] for a in flat), **geometry)
    out = np.empty((n,) + first.shape[1:])

    def block(i):
        out[i : i + BLOCK] = kernel(*(a[i : i + BLOCK] for a in flat), **geometry)

    workers = workers or os.cpu_count() or 1
    if workers == 1:
        for i in starts:
            block(i)
    else:
        with concurrent.futures.ThreadPoolExecutor(workers) as pool:
            list(pool.map(block, starts))
    return out.reshape(shape + first.shape[1:])
