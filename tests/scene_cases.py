"""Random scenes shared by the scene tests."""

import numpy as np


def random_centres(rng, n: int, half_width: float, min_distance: float) -> list[np.ndarray]:
    """n points uniform in the square |x|, |y| <= half_width, pairwise farther than min_distance."""
    centres: list[np.ndarray] = []
    while len(centres) < n:
        c = rng.uniform(-half_width, half_width, 2)
        if all(np.hypot(*(c - d)) > min_distance for d in centres):
            centres.append(c)
    return centres
