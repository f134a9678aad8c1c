"""A scene: particles on an interface, described once, in SI units.

A ``Scene`` holds what a set-up is (the particles as ``capsym.meniscus.Particle`` objects,
the host interface, the fluids' tension and viscosity, the temperature) and what is
wanted of it (the tolerance, absolute in joules or relative, and the outputs).  Lengths
are metres, heights metres, gamma N/m, viscosity Pa s, drags N s/m (translation) and
N m s (rotation), energies J.  ``capsym.scene.compile`` scales lengths by the smallest
particle size and energies by gamma times its square once, at the boundary, so that the
solvers work with numbers of order one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from capsym.meniscus import Circle, Particle
from capsym.meniscus.geometry import approaches, inside

__all__ = ["Curved", "Micropost", "Scene", "SceneError"]

#: outputs a scene may ask for
WANTED = ("energy", "forces", "torques", "trajectories")
BOLTZMANN = 1.380649e-23  # J/K


class SceneError(ValueError):
    """A scene that cannot be modelled: one message naming the key and what was expected."""


def _number(key, value, *, positive=False, nonnegative=False, finite=True):
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise SceneError(f"{key}: expected a number; got {value!r}")
    value = float(value)
    if math.isnan(value) or (finite and not math.isfinite(value)):
        raise SceneError(f"{key}: expected a finite number; got {value}")
    if positive and not value > 0:
        raise SceneError(f"{key}: expected a number > 0; got {value}")
    if nonnegative and not value >= 0:
        raise SceneError(f"{key}: expected a number >= 0; got {value}")
    return value


@dataclass(frozen=True)
class Curved:
    """A host of uniform mean curvature ``H0`` (1/m) and deviatoric curvature ``dc0`` >= 0 (1/m),
    its larger principal curvature along ``axis`` (radians from the x axis)."""

    H0: float = 0.0
    dc0: float = 0.0
    axis: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "H0", _number("interface.H0", self.H0))
        object.__setattr__(self, "dc0", _number("interface.dc0", self.dc0, nonnegative=True))
        object.__setattr__(self, "axis", _number("interface.axis", self.axis))


@dataclass(frozen=True)
class Micropost:
    """A circular post of radius ``Rm`` (m) at ``centre`` with contact slope angle ``psi`` (rad),
    the interface pinned at height ``Hm`` on it and flat at the ring ``Rring`` (m); ``lc`` the
    capillary length (m; ``math.inf``: no gravity, the logarithmic host)."""

    Rm: float
    psi: float
    Rring: float = math.inf
    lc: float = math.inf
    Hm: float = 0.0
    centre: tuple = (0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "Rm", _number("interface.Rm", self.Rm, positive=True))
        psi = _number("interface.psi", self.psi)
        if not 0 < psi < math.pi / 2:
            raise SceneError(f"interface.psi: expected 0 < psi < pi/2 (radians); got {psi}")
        object.__setattr__(self, "psi", psi)
        rring = _number("interface.Rring", self.Rring, positive=True, finite=False)
        if not rring > self.Rm:
            raise SceneError(
                f"interface.Rring: expected a ring larger than the post (> Rm = {self.Rm}); got {rring}"
            )
        object.__setattr__(self, "Rring", rring)
        object.__setattr__(self, "lc", _number("interface.lc", self.lc, positive=True, finite=False))
        if math.isfinite(self.lc) and not math.isfinite(rring):
            raise SceneError(
                "interface.Rring: a finite capillary length needs a finite ring (the Bessel host)"
            )
        object.__setattr__(self, "Hm", _number("interface.Hm", self.Hm))
        c = self.centre
        if not isinstance(c, list | tuple) or len(c) != 2:
            raise SceneError(f"interface.centre: expected [x, y]; got {c!r}")
        object.__setattr__(
            self, "centre", (_number("interface.centre[0]", c[0]), _number("interface.centre[1]", c[1]))
        )


@dataclass(frozen=True)
class Scene:
    """Particles on an interface; every quantity in SI units (see the module docstring).

    Parameters
    ----------
    particles : list of capsym.meniscus.Particle
        Footprints in metres with their contact-line data (heights in metres).
    interface : None, Curved or Micropost
        None is a planar interface.
    temperature : float
        Kelvin; energies are also reported in kT.
    gamma : float
        Interfacial tension (N/m).
    viscosity : float
        Viscosity of each fluid (Pa s), for the default drags.
    drag : list of (float, float), optional
        Per particle (translation N s/m, rotation N m s).  Default: Lamb's edgewise disk in
        the interface between two fluids of ``viscosity``, (32/3) mu a and (32/3) mu a^3,
        a the particle's size.
    tol, relative : float, bool
        The accuracy wanted: an absolute energy (J), or relative to the energy.
    closure : {"pinned", "paper"}
        The curvature energy's closure (``capsym.curvature``).
    wanted : tuple of str
        Outputs asked for, among "energy", "forces", "torques", "trajectories".

    Examples
    --------
    >>> from capsym.meniscus import Circle, Particle, quadrupole
    >>> s = Scene([Particle(Circle((0, 0), 1e-5), quadrupole(1e-7)),
    ...            Particle(Circle((3e-5, 0), 1e-5), quadrupole(1e-7))])
    >>> len(s.particles), s.interface is None
    (2, True)
    """

    particles: list
    interface: object = None
    temperature: float = 298.15
    gamma: float = 0.072
    viscosity: float = 1e-3
    drag: list | None = None
    tol: float = 1e-6
    relative: bool = True
    closure: str = "pinned"
    wanted: tuple = ("energy", "forces", "torques")
    names: tuple = field(default=(), compare=False)

    def __post_init__(self):
        if isinstance(self.particles, Particle):
            object.__setattr__(self, "particles", [self.particles])
        if not isinstance(self.particles, list | tuple) or not self.particles:
            raise SceneError(f"particles: expected a non-empty list of Particle; got {self.particles!r}")
        object.__setattr__(self, "particles", list(self.particles))
        for k, p in enumerate(self.particles):
            if not isinstance(p, Particle):
                raise SceneError(f"particles[{k}]: expected a capsym.meniscus.Particle; got {p!r}")
        if self.interface is not None and not isinstance(self.interface, Curved | Micropost):
            raise SceneError(f"interface: expected None, Curved or Micropost; got {self.interface!r}")
        object.__setattr__(self, "temperature", _number("temperature", self.temperature, positive=True))
        object.__setattr__(self, "gamma", _number("gamma", self.gamma, positive=True))
        object.__setattr__(self, "viscosity", _number("viscosity", self.viscosity, positive=True))
        object.__setattr__(self, "tol", _number("tol", self.tol, positive=True))
        if not isinstance(self.relative, bool):
            raise SceneError(f"relative: expected true or false; got {self.relative!r}")
        if self.relative and not self.tol < 1:
            raise SceneError(f"tol: a relative tolerance must be < 1; got {self.tol}")
        if self.closure not in ("pinned", "paper"):
            raise SceneError(f'closure: expected "pinned" or "paper"; got {self.closure!r}')
        wanted = tuple(self.wanted)
        for w in wanted:
            if w not in WANTED:
                raise SceneError(f"wanted: expected some of {', '.join(WANTED)}; got {w!r}")
        object.__setattr__(self, "wanted", wanted)
        if self.drag is not None:
            if len(self.drag) != len(self.particles):
                raise SceneError(
                    f"drag: expected one (translation, rotation) per particle; got {len(self.drag)}"
                )
            drag = []
            for k, d in enumerate(self.drag):
                if not isinstance(d, list | tuple) or len(d) != 2:
                    raise SceneError(f"particles[{k}].drag: expected [translation, rotation]; got {d!r}")
                drag.append(
                    tuple(_number(f"particles[{k}].drag[{i}]", v, positive=True) for i, v in enumerate(d))
                )
            object.__setattr__(self, "drag", drag)
        _check_overlaps(self.particles, self.interface)

    @property
    def kT(self) -> float:
        """The thermal energy (J)."""
        return BOLTZMANN * self.temperature

    def drags(self) -> np.ndarray:
        """(N, 2) drag coefficients: translation (N s/m), rotation (N m s)."""
        if self.drag is not None:
            return np.array(self.drag, dtype=float)
        size = np.array([p.shape.size for p in self.particles])
        return np.column_stack([32 / 3 * self.viscosity * size, 32 / 3 * self.viscosity * size**3])

    def moved(self, positions, angles) -> Scene:
        """The scene with particle k's centre at ``positions[k]`` (m) and turned by ``angles[k]``
        (rad) from its given orientation, its data turning with it.  No overlap check: the
        dynamics stop at contact by an event, and trial stages may pass closer."""
        particles = []
        for p, (x, y), angle in zip(self.particles, positions, angles, strict=True):
            c = p.shape.centre
            particles.append(p.moved((x - c[0], y - c[1]), float(angle), c))
        new = object.__new__(Scene)
        for f in self.__dataclass_fields__:
            object.__setattr__(new, f, getattr(self, f))
        object.__setattr__(new, "particles", particles)
        return new

    @classmethod
    def from_toml(cls, path) -> Scene:
        """Read a scene file (see ``capsym.scene.toml`` for the schema)."""
        from capsym.scene.toml import read

        return read(path)

    def to_toml(self, path=None) -> str:
        """Write the scene as TOML to ``path`` (if given) and return the text."""
        from capsym.scene.toml import write

        return write(self, path)


def _check_overlaps(particles, interface):
    shapes = [p.shape for p in particles]
    sizes = np.array([s.size for s in shapes])
    centres = np.array([s.centre for s in shapes])
    if len(shapes) > 1:
        from scipy.spatial import cKDTree

        for i, j in sorted(cKDTree(centres).query_pairs(2 * sizes.max())):
            gap = np.hypot(*(centres[i] - centres[j])) - sizes[i] - sizes[j]
            if gap > 0:
                continue
            if isinstance(shapes[i], Circle) and isinstance(shapes[j], Circle):
                raise SceneError(f"particles[{i}] and particles[{j}]: they overlap (gap {gap:.3g} m)")
            near = approaches([shapes[i], shapes[j]], within=0.5 * min(sizes[i], sizes[j]))
            nested = (
                inside(shapes[i], shapes[j].z(np.array([0.0])))[0]
                or inside(shapes[j], shapes[i].z(np.array([0.0])))[0]
            )
            if nested or any(a.distance < 1e-9 * max(sizes[i], sizes[j]) for a in near):
                raise SceneError(f"particles[{i}] and particles[{j}]: they overlap or touch")
    if isinstance(interface, Micropost):
        L = np.hypot(*(centres - np.array(interface.centre)).T)
        for k in np.flatnonzero(L - sizes <= interface.Rm):
            raise SceneError(
                f"particles[{k}]: it overlaps the post (centre {L[k]:.3g} m from the post's axis)"
            )
        for k in np.flatnonzero(L + sizes >= interface.Rring):
            raise SceneError(f"particles[{k}]: it lies outside the ring Rring = {interface.Rring:.3g} m")
