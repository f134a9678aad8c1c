"""A meniscus scene solved, then solved again turned and shifted (the invariance tests' set-up)."""

import math

import numpy as np

from capsym.meniscus import solve


def solved_and_moved(scene, tol, beta=0.7, shift=(3.0, -1.5)):
    """(base, turned, rot): the solutions before and after the rigid motion, and its rotation."""
    base = solve(scene, tol=tol)
    turned = solve([p.moved(shift, beta) for p in scene], tol=tol)
    rot = np.array([[math.cos(beta), -math.sin(beta)], [math.sin(beta), math.cos(beta)]])
    return base, turned, rot
