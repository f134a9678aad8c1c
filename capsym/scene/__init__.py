"""Scenes: describe a set-up once; ``compile`` models only what it needs, to a stated accuracy.

>>> from capsym.meniscus import Circle, Particle, quadrupole
>>> from capsym.scene import Scene, compile
>>> scene = Scene([Particle(Circle((0, 0), 1e-5), quadrupole(1e-7)), Particle(Circle((3e-5, 0), 1e-5), quadrupole(1e-7))])
>>> model = compile(scene, tol=1e-8, relative=True)
>>> model.forces().shape, model.torques().shape
((2, 2), (2,))
"""

from capsym.scene.compile import Model, compile
from capsym.scene.model import Curved, Micropost, Scene, SceneError

__all__ = ["Curved", "Micropost", "Model", "Scene", "SceneError", "compile"]
