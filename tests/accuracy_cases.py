"""Random valid inputs of every public function with an mpmath path, and how to score them.

Shared by ``tests/test_accuracy_properties.py`` (hypothesis) and the README's accuracy
table (``python tests/accuracy_cases.py`` measures it).  Each case draws keyword arguments
from ``draw(strategy)`` and gives the scale its error is measured against: the sum of the
magnitudes of the formula's terms, so that a result near a zero crossing is judged by the
cancellation it suffers, not by its own size.  ``BOUND`` is the documented error.
"""

from __future__ import annotations

import math
from functools import partial

from hypothesis import strategies as st

from capsym import asymptotics, curvature, electrostatics, micropost, migration, pair, trapping


def _floats(lo, hi):
    return st.floats(lo, hi, allow_subnormal=False)  # subnormal numbers carry fewer digits


def _log(lo, hi):
    return _floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)


ANGLE = _floats(0.0, math.pi)
SMALL_ANGLE = _log(1e-8, 1e-2)
REAL = _floats(-1.0, 1.0)
POSITIVE = _log(1e-3, 1e3)


def _trapping(draw):
    return {"a": draw(POSITIVE), "theta": draw(st.one_of(ANGLE, SMALL_ANGLE)), "gamma": draw(POSITIVE)}


def _pinned(draw):
    kw = _trapping(draw)
    return {**kw, "h": draw(REAL) * kw["a"] * 0.1, "theta0": draw(ANGLE)}


def _curvature(draw):
    a = draw(POSITIVE)
    return {
        "dc0": draw(_log(1e-6, 1.0)) / a,
        "a": a,
        "h": draw(REAL) * a * 0.1,
        "alpha": draw(_floats(-4.0, 4.0)),
        "gamma": draw(POSITIVE),
        "H0": draw(REAL) / a,
        "displaced": draw(REAL) * a**3,
    }


def _pair_far(draw):
    return {
        "r12": 2.0 * (1.0 + draw(_log(1e-3, 1e3))),
        "a": 1.0,
        "h1": draw(REAL),
        "h2": draw(REAL),
        "alpha1": draw(_floats(-4.0, 4.0)),
        "alpha2": draw(_floats(-4.0, 4.0)),
        "gamma": draw(POSITIVE),
        "order": draw(st.sampled_from([4, 8, 12, 26])),
    }


def _post(draw, exact):
    Rm = draw(_log(1e-5, 1e-3))
    Rring = Rm * draw(_log(10.0, 1e3))
    kw = {"Rm": Rm, "psi": draw(_floats(-1.4, 1.4)), "Hm": draw(REAL) * Rm, "Rring": Rring}
    kw["lc"] = Rring * draw(_log(0.05, 2.0)) if exact else math.inf
    kw["L"] = Rm * (Rring / Rm) ** draw(_floats(0.0, 1.0))
    return kw


def _electrostatics(draw):
    return {"a": draw(POSITIVE), "psi0": draw(REAL), "qp": draw(REAL), "eps0": draw(POSITIVE), "R": math.inf}


def _law(draw):
    return {
        "a": draw(_log(1e-7, 1e-5)),
        "h": draw(_log(1e-9, 1e-7)),
        "Rm": draw(_log(1e-5, 1e-3)),
        "psi": draw(_floats(0.01, 1.5)),
        "gamma": draw(_log(1e-3, 0.1)),
        "mu": draw(_log(1e-4, 1.0)),
        "Cd": draw(_log(1.0, 30.0)),
    }


def _power_law(draw):
    return {
        "t": draw(_floats(-1e3, 0.0)),
        "tf": draw(_floats(0.0, 1e3)),
        "Lf": draw(POSITIVE),
        "B": draw(POSITIVE),
    }


def _reach(draw):
    kw = _law(draw)
    stall = kw["a"] * math.sqrt(kw["Rm"] * math.tan(kw["psi"]) / (2 * kw["h"]))
    L = stall * draw(_log(1.001, 100.0))
    return {
        **kw,
        "L": L,
        "L0": L * draw(_log(1.0, 10.0)),
        "closure": draw(st.sampled_from(["pinned", "paper"])),
    }


def _pair_law(draw):
    return {
        "t": draw(_floats(-1e3, 0.0)),
        "tc": draw(_floats(0.0, 1e3)),
        "a": draw(POSITIVE),
        "h1": draw(_log(1e-3, 1.0)),
        "h2": draw(_log(1e-3, 1.0)),
        "alpha1": draw(_floats(-0.3, 0.3)),
        "alpha2": draw(_floats(-0.3, 0.3)),
        "gamma": draw(POSITIVE),
        "mu": draw(POSITIVE),
        "Cd": draw(_log(1.0, 30.0)),
    }


def _near_post(draw):
    a = draw(_floats(0.05, 0.3))
    L0 = 1.0 + a + draw(_floats(0.5, 5.0))
    r = a * draw(_floats(1.0, 4.0))
    phi = draw(_floats(-math.pi, math.pi))
    X, Y = L0 + r * math.cos(phi), r * math.sin(phi)
    if math.hypot(X, Y) < 1.0:
        X, Y = L0 + r, 0.0
    return {
        "X": X,
        "Y": Y,
        "a": a,
        "h_qp": draw(REAL) * 0.01,
        "L0": L0,
        "Rm": 1.0,
        "psi": draw(_floats(-1.2, 1.2)),
        "Hm": draw(REAL),
        "alpha": draw(_floats(-4.0, 4.0)),
        "order": draw(st.sampled_from([0, 1, 2])),
    }


#: name -> (function, draw of its keyword arguments, scale(kw, value) of its error, BOUND)
CASES = {
    "trapping.trapping_energy": (trapping.trapping_energy, _trapping, lambda kw, v: abs(v), 2e-15),
    "trapping.distortion_energy": (
        trapping.distortion_energy,
        lambda d: {"h": d(REAL), "gamma": d(POSITIVE), "m": d(st.integers(1, 40))},
        lambda kw, v: abs(v),
        2e-15,
    ),
    "trapping.pinned_trapping_energy": (
        trapping.pinned_trapping_energy,
        _pinned,
        lambda kw, v: math.pi * kw["gamma"] * (4 * kw["a"] ** 2 + 1.5 * kw["h"] ** 2),
        2e-15,
    ),
    "curvature.curvature_energy": (
        curvature.curvature_energy,
        _curvature,
        lambda kw, v: (
            math.pi
            * kw["gamma"]
            * (
                kw["a"] ** 4 * kw["H0"] ** 2 / 4
                + kw["a"] ** 2 * abs(kw["h"]) * kw["dc0"]
                + kw["dc0"] ** 2 * kw["a"] ** 4 / 8
                + 2 * abs(kw["H0"] * kw["displaced"]) / math.pi
            )
        ),
        2e-15,
    ),
    "curvature.curvature_torque": (
        curvature.curvature_torque,
        lambda d: {k: v for k, v in _curvature(d).items() if k not in ("H0", "displaced")},
        lambda kw, v: 2 * math.pi * kw["gamma"] * kw["a"] ** 2 * abs(kw["h"]) * kw["dc0"],
        2e-15,
    ),
    "pair.reflections_energy": (
        pair.reflections_energy,
        _pair_far,
        # the self and pair series have opposite signs: the scale takes them with one sign
        lambda kw, v: abs(
            pair.reflections_energy(
                **{**kw, "h1": abs(kw["h1"]), "h2": abs(kw["h2"]), "alpha1": math.pi / 2, "alpha2": 0.0}
            )
        ),
        4e-15,
    ),
    "micropost.deviatoric_curvature (log host)": (
        micropost.deviatoric_curvature,
        lambda d: _post(d, False),
        lambda kw, v: abs(v),
        2e-15,
    ),
    "micropost.host_height (exact host)": (
        micropost.host_height,
        lambda d: _post(d, True),
        lambda kw, v: (
            abs(kw["Hm"]) + abs(kw["Rm"] * math.tan(kw["psi"])) * (1 + math.log(kw["Rring"] / kw["Rm"]))
        ),
        1e-13,
    ),
    "micropost.deviatoric_curvature (exact host)": (
        micropost.deviatoric_curvature,
        lambda d: _post(d, True),
        lambda kw, v: abs(v) + abs(kw["Hm"]) / kw["lc"] ** 2 * 1e-12,
        1e-13,
    ),
    "micropost.curvature_gradient (exact host)": (
        micropost.curvature_gradient,
        lambda d: _post(d, True),
        lambda kw, v: abs(v) + abs(kw["Hm"]) / kw["lc"] ** 3 * 1e-12,
        1e-13,
    ),
    "electrostatics.energy (direct)": (
        partial(electrostatics.energy, "charged"),
        _electrostatics,
        lambda kw, v: (
            math.pi
            * kw["eps0"]
            * (kw["qp"] ** 2 + (kw["psi0"] * kw["a"] ** 2) ** 2 + abs(kw["qp"] * kw["psi0"]) * kw["a"] ** 2)
        ),
        2e-15,
    ),
    "electrostatics.energy (green)": (
        partial(electrostatics.energy, "charged", method="green"),
        _electrostatics,
        lambda kw, v: (
            math.pi
            * kw["eps0"]
            * (kw["qp"] ** 2 + (kw["psi0"] * kw["a"] ** 2) ** 2 + abs(kw["qp"] * kw["psi0"]) * kw["a"] ** 2)
        ),
        2e-15,
    ),
    "migration.power_law_constant": (migration.power_law_constant, _law, lambda kw, v: abs(v), 2e-15),
    "migration.power_law": (migration.power_law, _power_law, lambda kw, v: abs(v), 2e-15),
    "migration.time_to_reach": (
        migration.time_to_reach,
        _reach,
        # the closed form is a difference of two terms, one at L0 and one at L: the error is
        # measured against the time scale L0^4 / 4B (that of the paper's law from L0 to 0)
        lambda kw, v: (
            abs(v)
            + kw["L0"] ** 4
            / (
                4
                * migration.power_law_constant(
                    **{k: kw[k] for k in ("a", "h", "Rm", "psi", "gamma", "mu", "Cd")}
                )
            )
        ),
        1e-13,  # its logarithms near the stall radius cancel further
    ),
    "migration.pair_separation": (migration.pair_separation, _pair_law, lambda kw, v: abs(v), 2e-14),
    "asymptotics.composite_height": (
        asymptotics.composite_height,
        _near_post,
        lambda kw, v: (
            abs(kw["Hm"])
            + abs(math.tan(kw["psi"])) * (1 + math.log(kw["L0"] + 2 * kw["a"]))
            + abs(kw["h_qp"])
        ),
        2e-15,
    ),
    "asymptotics.inner_height": (
        asymptotics.inner_height,
        _near_post,
        lambda kw, v: (
            abs(kw["Hm"])
            + abs(math.tan(kw["psi"])) * (1 + math.log(kw["L0"] + 2 * kw["a"]))
            + abs(kw["h_qp"])
        ),
        2e-15,
    ),
}


def error(name: str, kw: dict) -> float:
    """|float64 - mpmath at 40 digits| / max(scale, 1e-290) for one draw."""
    function, _, scale, _ = CASES[name]
    value = float(function(**kw))
    reference = float(function(**kw, dps=40))
    # below ~1e-290 intermediate products are subnormal and carry fewer digits: the floor
    return abs(value - reference) / max(scale(kw, reference), 1e-290)


def measure(examples: int = 2000) -> dict[str, float]:
    """The largest error of each case over ``examples`` hypothesis draws in all."""
    from hypothesis import given, settings

    worst: dict[str, float] = {}

    @settings(max_examples=examples, deadline=None, database=None)
    @given(st.sampled_from(sorted(CASES)), st.data())
    def run(name, data):
        worst[name] = max(worst.get(name, 0.0), error(name, CASES[name][1](data.draw)))

    run()
    return worst


if __name__ == "__main__":
    for key, value in sorted(measure().items()):
        print(f"| `capsym.{key}` | {value:.1e} | {CASES[key][3]:.0e} |")
