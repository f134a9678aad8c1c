"""Energy scales: tensions in kT/nm^2, energies in kT, and the paper's stated numbers checked.

:func:`claims` recomputes each number the review states about energy scales from the
parameters it gives, and says whether it follows.  Where the review leaves a parameter out
(the oil-water tension, the post radius, the path), the assumption is stated in the claim.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from capsym._numeric import Arg

__all__ = [
    "BOLTZMANN",
    "Claim",
    "chain_rigidity",
    "claims",
    "kT",
    "particle_energies",
    "tension_kT_per_nm2",
    "to_kT",
]

BOLTZMANN = 1.380649e-23  # J/K (exact, SI 2019)
ROOM = 298.15  # K


def kT(T: float = ROOM) -> float:
    """The thermal energy k_B T in J."""
    return BOLTZMANN * float(Arg(0.0, lo_open=True).validate("T", T, False))


def to_kT(energy, T: float = ROOM):
    """An energy in J expressed in units of k_B T."""
    return energy / kT(T)


def tension_kT_per_nm2(gamma_mN_per_m, T: float = ROOM):
    """A tension in mN/m (= mJ/m^2) expressed in kT/nm^2.

    >>> round(float(tension_kT_per_nm2(72.0)), 1)
    17.5
    """
    gamma = Arg(0.0).validate("gamma_mN_per_m", gamma_mN_per_m, False)
    return gamma * 1e-3 * 1e-18 / kT(T)


def chain_rigidity(e1, gamma, R):
    """Flexural rigidity kappa = e1 gamma R^3 of a chain of particles (J m for SI inputs)."""
    return e1 * gamma * R**3


def particle_energies(*, a, gamma, h, dc0=0.0, T: float = ROOM) -> dict[str, float]:
    """Energy scales of a pinned particle of radius ``a`` with quadrupole ``h`` (SI), in kT.

    hole: gamma pi a^2 (the trapping scale for a disk or a sphere at 90 degrees);
    distortion: gamma pi h^2; coupling: gamma pi a^2 h dc0 (consistent closure) and half of
    it (paper's closure); pinning: gamma pi a^4 dc0^2 / 8.
    """
    hole = math.pi * gamma * a**2
    return {
        "hole": to_kT(hole, T),
        "distortion": to_kT(math.pi * gamma * h**2, T),
        "coupling (pinned)": to_kT(hole * h * dc0, T),
        "coupling (paper)": to_kT(hole * h * dc0 / 2, T),
        "pinning cost": to_kT(hole * a**2 * dc0**2 / 8, T),
    }


@dataclass(frozen=True)
class Claim:
    """A number the paper states, recomputed: whether it follows, and why."""

    where: str
    printed: str
    computed: str
    follows: bool | None  # None: underspecified, the paper omits what it needs
    note: str


_OIL_WATER = 0.050  # N/m: hexadecane-water is about 50-53 mN/m; the review gives no value


def claims(T: float = ROOM) -> list[Claim]:
    """Every energy-scale number of the sections on experiments and curved interfaces."""
    kt = kT(T)
    out = []
    lo, hi = 10 * kt / 1e-21, 20 * kt / 1e-21  # mN/m
    out.append(
        Claim(
            "Experimental observations",
            "typical surface tensions are roughly 10-20 kT/nm^2",
            f"10-20 kT/nm^2 is {lo:.0f}-{hi:.0f} mN/m; air-water 72 mN/m = "
            f"{tension_kT_per_nm2(72.0, T):.1f} kT/nm^2, oil-water 50 mN/m = {tension_kT_per_nm2(50.0, T):.1f}",
            True,
            "follows for the usual air-water and oil-water tensions",
        )
    )
    small, large = (math.pi * 0.072 * (d / 2) ** 2 / kt for d in (7e-6, 10e-6))
    out.append(
        Claim(
            "Experimental observations",
            "microcylinders 7-10 um in diameter: gamma pi a^2 ~ 10^7 kT",
            f"gamma pi a^2 = {small:.1e}-{large:.1e} kT at 72 mN/m (a = 3.5-5 um)",
            False,
            "gamma pi a^2 is ~10^9 kT, a hundred times the stated estimate (at 50 mN/m still 5e8-1e9)",
        )
    )
    kappa = chain_rigidity(0.003, 0.070, 2.25e-6)
    out.append(
        Claim(
            "Experimental observations",
            "kappa = e1 gamma R^3 with e1 ~ 0.003, gamma = 70 mN/m, R = 2.25 um: about 6x10^5 kT um",
            f"kappa = {kappa / kt / 1e-6:.2e} kT um",
            True,
            "follows",
        )
    )
    per_length = kappa * (1 / 100e-6) ** 2 / 2 / kt  # kT per metre of chain
    out.append(
        Claim(
            "Experimental observations",
            "10^3-10^4 kT of elastic energy for a chain of curvature (100 um)^-1",
            f"kappa C^2 / 2 = {per_length * 1e-6:.0f} kT per um of chain: 10^3-10^4 kT for chains "
            f"{1e3 / per_length * 1e6:.0f}-{1e4 / per_length * 1e6:.0f} um long",
            None,
            "the chain length is not given; the range follows for chains of tens to hundreds of um",
        )
    )
    a, h_hi = 5e-6, 30e-9
    need = 2 * 1e5 * kt / (math.pi * _OIL_WATER * a**2 * h_hi)
    out.append(
        Claim(
            "Curved interface, microdisks",
            "disks a = 5 um, h_p 25-30 nm: dissipation energies over paths > 10^5 kT",
            f"with the paper's closure at {_OIL_WATER * 1e3:.0f} mN/m this needs a change of deviatoric "
            f"curvature of at least {need:.2e} 1/m (h_p = 30 nm) along the path, i.e. 2 R_m tan(psi)/L^2 "
            f"reaching it: L <= {math.sqrt(2 * 100e-6 * math.tan(math.radians(16.5)) / need) * 1e6:.0f} um "
            "for a 100 um post",
            None,
            "the post radius, path and tension are not given; 10^5 kT is reached only on paths ending a few "
            "radii from a post of ~100 um, while the analysis is said to stop ~10 radii from contact; with the "
            "consistent closure h_p is about half the inferred 25-30 nm",
        )
    )
    out.append(
        Claim(
            "Curved interface, microspheres",
            "6x10^3 < Delta E < 5x10^5 kT",
            "not recomputable (h_p not given)",
            None,
            "the cited study of microspheres reports 6x10^3-5x10^4 kT; the upper bound here is ten times that",
        )
    )
    return out
