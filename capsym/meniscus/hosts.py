"""Host interfaces: the harmonic height field the particles disturb.

A host is the interface without particles, h_host(x, y), harmonic (small slopes, no
gravity).  The particles' contact lines are pinned relative to the host's datum; the
energy is reported relative to the undisturbed host with the far interface pinned to it
(the closure ``capsym.curvature`` calls "pinned"), so that on an unbounded interface the
conditionally convergent coupling integral has the value that the torque, Dirichlet's
principle and the pair energy all confirm (see the errata of the curved-interface section).

- ``Planar()``: h = 0.
- ``Tilt(gx, gy)``: h = gx x + gy y (a tilted plane).
- ``Saddle(dc0, axis)``: h = (dc0 / 4) r^2 cos 2(phi - axis), deviatoric curvature dc0 with
  its larger principal curvature along ``axis`` (as ``capsym.curved.host``, with H0 = 0).
- ``Harmonic(coefficients, centre)``: h = Re sum_n c_n (z - z0)^n, any harmonic polynomial.
- ``Micropost(Rm, psi, Hm, centre)``: the logarithmic host around a circular post of radius
  Rm, h = Hm - Rm tan(psi) ln(L / Rm), pinned at Hm on the post (the post is a boundary of
  the interface, where the disturbance vanishes); give the ring as the ``container``.
  With gravity (``solve(lc=...)``) it becomes ``DecayingMicropost``: lc tan(psi) K0(L/lc) /
  K1(Rm/lc), the same slope at the post, decaying (Hm must then be 0: the post's height is
  set by psi).  The other hosts are harmonic fields, not solutions of
  (laplacian - 1/lc^2) h = 0, and are refused with gravity.

Units: lengths in any unit L (heights too); dc0 in 1/L; angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from capsym.meniscus.shapes import Circle, _point, _real

__all__ = ["DecayingMicropost", "Harmonic", "Host", "Micropost", "Planar", "Saddle", "Tilt"]


class Host:
    """A harmonic host field; ``value(z)`` and ``gradient(z)`` (= h_x + i h_y) at points z = x + i y."""

    #: boundaries on which the host is pinned and the disturbance vanishes (posts)
    walls: tuple = ()

    def value(self, z):
        raise NotImplementedError

    def gradient(self, z):
        raise NotImplementedError

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)) -> Host:
        """The host of the scene translated by ``shift`` after rotating by ``rotation`` about ``about``."""
        raise NotImplementedError


@dataclass(frozen=True)
class Planar(Host):
    def value(self, z):
        return np.zeros(np.shape(z))

    def gradient(self, z):
        return np.zeros(np.shape(z), complex)

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        return self


@dataclass(frozen=True)
class Harmonic(Host):
    """h = Re sum_n c_n (z - z0)^n with complex coefficients c_0, c_1, ... (c_n in L^(1-n))."""

    coefficients: tuple
    centre: np.ndarray = field(default=(0.0, 0.0))

    def __post_init__(self):
        try:
            c = np.asarray(self.coefficients, dtype=complex).ravel()
        except (TypeError, ValueError) as err:
            raise TypeError(f"coefficients must be numbers; got {self.coefficients!r}") from err
        if c.size == 0 or not np.all(np.isfinite(c)):
            raise ValueError("coefficients must be a non-empty list of finite numbers")
        object.__setattr__(self, "coefficients", tuple(c))
        object.__setattr__(self, "centre", _point("centre", self.centre))

    def _w(self, z):
        return np.asarray(z) - complex(*self.centre)

    def value(self, z):
        w, out = self._w(z), 0j
        for c in self.coefficients[::-1]:
            out = out * w + c
        return np.real(out) + np.zeros(np.shape(z))

    def gradient(self, z):
        # h = Re f, f analytic: h_x - i h_y = f'(z), so h_x + i h_y = conj(f')
        w, out = self._w(z), 0j
        for n in range(len(self.coefficients) - 1, 0, -1):
            out = out * w + n * self.coefficients[n]
        return np.conj(out) + np.zeros(np.shape(z), complex)

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        # h'(z) = h(R^-1 (z - shift - about) + about): expand about the moved centre
        rot = np.exp(-1j * rotation)
        c = [coef * rot**n for n, coef in enumerate(self.coefficients)]
        centre = (
            (complex(*self.centre) - complex(*about)) * np.exp(1j * rotation)
            + complex(*about)
            + complex(*shift)
        )
        return Harmonic(tuple(c), (centre.real, centre.imag))


def Tilt(gx=0.0, gy=0.0, height=0.0) -> Harmonic:
    """A tilted plane h = height + gx x + gy y (gradients dimensionless)."""
    gx, gy, height = _real("gx", gx), _real("gy", gy), _real("height", height)
    return Harmonic((height, gx - 1j * gy))


def Saddle(dc0, axis=0.0, centre=(0.0, 0.0)) -> Harmonic:
    """The saddle (dc0 / 4) r^2 cos 2(phi - axis) about ``centre`` (dc0 in 1/L)."""
    dc0, axis = _real("dc0", dc0), _real("axis", axis)
    return Harmonic((0.0, 0.0, dc0 / 4 * np.exp(-2j * axis)), centre)


@dataclass(frozen=True)
class Micropost(Host):
    """The host around a circular post: Hm - Rm tan(psi) ln(L / Rm), L the distance from its centre."""

    Rm: float
    psi: float
    Hm: float = 0.0
    centre: np.ndarray = field(default=(0.0, 0.0))

    def __post_init__(self):
        object.__setattr__(self, "Rm", _real("Rm", self.Rm))
        if self.Rm <= 0:
            raise ValueError(f"Rm must be > 0; got {self.Rm}")
        psi = _real("psi", self.psi)
        if not abs(psi) < math.pi / 2:
            raise ValueError(f"psi must lie in (-pi/2, pi/2); got {psi}")
        object.__setattr__(self, "psi", psi)
        object.__setattr__(self, "Hm", _real("Hm", self.Hm))
        object.__setattr__(self, "centre", _point("centre", self.centre))

    @property
    def slope(self) -> float:
        return self.Rm * math.tan(self.psi)

    @property
    def walls(self):
        return (Circle(self.centre, self.Rm),)

    def value(self, z):
        L = np.abs(np.asarray(z) - complex(*self.centre))
        return self.Hm - self.slope * np.log(L / self.Rm)

    def gradient(self, z):
        w = np.asarray(z) - complex(*self.centre)
        return -self.slope * w / np.abs(w) ** 2

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        centre = (
            (complex(*self.centre) - complex(*about)) * np.exp(1j * rotation)
            + complex(*about)
            + complex(*shift)
        )
        return Micropost(self.Rm, self.psi, self.Hm, (centre.real, centre.imag))

    def with_gravity(self, lc: float) -> DecayingMicropost:
        """The same post with gravity: the decaying host of result ``meniscus.gravity_post_host``."""
        if self.Hm != 0.0:
            raise ValueError(
                f"with gravity (lc={lc:g}) the post's height is set by psi, lc tan(psi) K0(Rm/lc) / K1(Rm/lc) "
                f"(a constant does not solve (laplacian - 1/lc^2) h = 0): give Hm=0, not {self.Hm!r}"
            )
        return DecayingMicropost(self.Rm, self.psi, lc, self.centre)


@dataclass(frozen=True)
class DecayingMicropost(Host):
    """The host around a post with gravity on an unbounded interface: lc tan(psi) K0(L/lc) / K1(Rm/lc).

    Slope -tan(psi) at the post's edge L = Rm, decaying on the capillary length; as
    lc -> infinity it is the logarithmic host plus the constant Rm tan(psi) (ln(2 lc/Rm) - gamma_E)
    (result ``meniscus.gravity_post_host``).  Made by ``Micropost.with_gravity`` (``solve`` does it).
    """

    Rm: float
    psi: float
    lc: float
    centre: np.ndarray = field(default=(0.0, 0.0))

    @property
    def walls(self):
        return (Circle(self.centre, self.Rm),)

    def _scale(self, L):
        from scipy import special

        x, xm = L / self.lc, self.Rm / self.lc
        return special, x, np.exp(xm - x) * self.lc * math.tan(self.psi) / special.k1e(xm)

    def value(self, z):
        L = np.abs(np.asarray(z) - complex(*self.centre))
        special, x, s = self._scale(L)
        return special.k0e(x) * s

    def gradient(self, z):
        w = np.asarray(z) - complex(*self.centre)
        L = np.abs(w)
        special, x, s = self._scale(L)
        return -special.k1e(x) * s / self.lc * w / L

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        m = Micropost(self.Rm, self.psi, 0.0, self.centre).moved(shift, rotation, about)
        return DecayingMicropost(self.Rm, self.psi, self.lc, m.centre)
