"""Angles: the one wrap of an angle onto [-pi, pi) used everywhere in rprsym."""

import numpy as np


def wrap(angle):
    """Angles (rad, array_like) shifted by multiples of 2 pi into [-pi, pi).

    Returns an ndarray of the same shape (a 0-d array for a scalar: use float() on it).
    """
    return np.mod(np.asarray(angle, dtype=float) + np.pi, 2 * np.pi) - np.pi
