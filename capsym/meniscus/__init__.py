"""The general small-slope meniscus: any footprints, any number of particles, hosts, posts, containers.

See ``capsym.meniscus.solver`` for the method.  Units as in the rest of capsym: lengths in
any unit L, gamma in energy / L^2, energies in that unit, forces in energy / L.
"""

from capsym.meniscus.dish import Dish
from capsym.meniscus.heights import Height, elliptic_quadrupole, fourier, quadrupole, samples, undulation
from capsym.meniscus.hosts import DecayingMicropost, Harmonic, Host, Micropost, Planar, Saddle, Tilt
from capsym.meniscus.shapes import Circle, Curve, Ellipse, Polygon, Shape
from capsym.meniscus.solver import Particle, Solution, solve

__all__ = [
    "Circle",
    "Curve",
    "DecayingMicropost",
    "Dish",
    "Ellipse",
    "Harmonic",
    "Height",
    "Host",
    "Micropost",
    "Particle",
    "Planar",
    "Polygon",
    "Saddle",
    "Shape",
    "Solution",
    "Tilt",
    "elliptic_quadrupole",
    "fourier",
    "quadrupole",
    "samples",
    "solve",
    "undulation",
]
