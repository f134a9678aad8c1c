"""Energy scales: tensions in kT/nm^2, energies in kT, and the paper's stated numbers checked.

:func:`claims` lists each number the review states about energy scales, recomputed by the
derivations ``claims.*`` of ``capsym check`` from the parameters it gives, and whether it
follows.  Where the review leaves a parameter out (the oil-water tension, the post radius,
the path), the assumption is stated in the result.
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


def claims(session=None) -> list[Claim]:
    """Every energy-scale number of the sections on experiments and curved interfaces.

    A thin view of the results ``claims.*`` of ``capsym check`` (module
    ``capsym.sections.claims``, at T = 298.15 K), where each is derived with its assumptions
    and verdict; this imports SymPy.  ``session`` is a ``capsym.engine.Session``; by default
    one with the caches of ``capsym check``, so that results already derived are recalled.
    """
    from capsym.engine import Session, Verdict, entries
    from capsym.engine.registry import default_cache_path
    from capsym.sections import load
    from capsym.sections.claims import SUMMARY

    load()
    own = session is None
    if own:
        session = Session(default_cache_path())
    out = []
    for entry in entries():
        if not entry.key.startswith("claims."):
            continue
        r = session.derive(entry.key)
        follows = {Verdict.AGREES: True, Verdict.UNDERSPECIFIED: None}.get(r.verdict, False)
        where = r.section if r.subsection is None else f"{r.section}: {r.subsection}"
        out.append(Claim(where, SUMMARY[entry.key], "; ".join(r.conditions), follows, r.reason or "follows"))
    if own:
        session.save()
    return out
