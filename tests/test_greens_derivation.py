"""The derived Green's function and its printed form, symbolically; the generated numeric
pieces against their mpmath twins."""

import mpmath
import numpy as np
import pytest
import sympy as sp

from capsym._generated import greens as gen
from capsym._generated import greens_mp as gen_mp
from capsym.engine import Check, Verdict, is_zero
from capsym.sections import greens as g


def test_the_derived_modes_vanish_on_both_circles_and_the_printed_ones_do_not(session):
    r = session.derive("greens.annulus_green")
    assert r.verdict is Verdict.TYPO
    below = {g.Lless: g.L, g.Lgreater: g.Lp}
    derived = sum(r.rhs).subs(below).subs(g.L, g.Rm)
    printed = sum(r.printed).subs(below).subs(g.L, g.Rm)
    assert is_zero(derived)
    value = printed.subs({g.Lp: 3, g.Rm: 1, g.Rring: 5, g.n: 2, g.theta: 0, g.thetap: 0})
    assert abs(float(value)) > 1e-3  # as printed, G is not zero on the post


def test_the_printed_zero_mode_with_its_prime_restored_is_the_derived_one(session):
    r = session.derive("greens.annulus_green")
    assert not is_zero(r.printed[0] - r.rhs[0])
    restored = r.printed[0].xreplace({sp.log(g.L / g.Rring): sp.log(g.Lp / g.Rring)})
    assert is_zero(restored - r.rhs[0])
    for subs in ({g.Lless: g.L, g.Lgreater: g.Lp}, {g.Lless: g.Lp, g.Lgreater: g.L}):
        assert is_zero(
            r.rhs[1].subs(subs)
            - g._mode(subs[g.Lless], subs[g.Lgreater]) * sp.cos(g.n * (g.theta - g.thetap))
        )


def test_the_printed_representation_turns_a_constant_height_negative(session):
    r = session.derive("greens.representation")
    assert r.verdict is Verdict.TYPO
    assert r.label == "bi-eq"


def test_log_series_numerically(session):
    """The derived closed form of the logarithmic series against the series summed by mpmath."""
    r = session.derive("greens.log_series")
    for t, x in ((0.7, 1.1), (0.95, 0.05), (0.2, 3.0)):
        closed = r.rhs.subs({g.t: t, g.x: x}).evalf(30)
        series = mpmath.nsum(lambda k, t=t, x=x: t**k * mpmath.cos(k * x) / k, [1, mpmath.inf])
        assert abs(float(closed) - float(series)) < 1e-14 * max(1.0, abs(float(series)))


def test_generated_numpy_and_mpmath_agree():
    rng = np.random.default_rng(0)
    Rm, Rring = 1.0, 7.0
    L = rng.uniform(Rm, Rring, (2, 20))
    less, greater = L.min(axis=0), L.max(axis=0)
    dtheta = rng.uniform(-3, 3, 20)
    n = rng.integers(1, 30, 20).astype(float)
    for name, args in (
        ("regular_closed", (less, greater, dtheta, Rm, Rring)),
        ("green_closed", (less, greater, dtheta, Rm, Rring)),
        ("remainder_coefficient", (n, less, greater, Rm, Rring)),
    ):
        fast = getattr(gen, name)(*args)
        with mpmath.workdps(40):
            slow = [
                float(
                    getattr(gen_mp, f"{name}_mp")(
                        *(mpmath.mpf(float(np.broadcast_to(a, (20,))[i])) for a in args)
                    )
                )
                for i in range(20)
            ]
        np.testing.assert_allclose(fast, slow, rtol=1e-13, atol=1e-15)


def test_the_green_function_is_tied_region_by_region(session):
    """In L_< and L_> the result is, region by region, the side of that region's steps."""
    r = session.derive("greens.annulus_green")
    assert r.tie == "regions" and session.proved("greens.annulus_green")
    assert [(case, dict(values)) for case, values in r.regions] == [
        (g.L <= g.Lp, {g.Lless: g.L, g.Lgreater: g.Lp}),
        (g.L >= g.Lp, {g.Lless: g.Lp, g.Lgreater: g.L}),
    ]


def test_the_green_function_with_min_and_max_swapped_is_not_tied(monkeypatch):
    """L_< read as the larger radius: the pieces are not the sides of the regions' steps."""
    from capsym.engine import Session, VerdictError

    monkeypatch.setattr(g, "_MINMAX", {g.Lless: sp.Max(g.L, g.Lp), g.Lgreater: sp.Min(g.L, g.Lp)})
    with pytest.raises(VerdictError, match="not a side of a checked step taken for that region"):
        Session().derive("greens.annulus_green")


def test_the_image_split_rests_on_the_log_series(session):
    r = session.derive("greens.image_split")
    by = [s for s in r.steps if s.check is Check.BY_RESULT]
    assert len(by) == 1 and by[0].uses == "greens.log_series" and "greens.log_series" in r.depends
    assert r.tie == "step" and r.rhs is by[0].rhs and session.proved("greens.image_split")


def test_the_image_split_with_an_image_of_the_wrong_sign_fails(session):
    """The post's image added instead of subtracted: the step by the lemma does not check."""
    from capsym.engine import Derivation, StepError

    by = next(s for s in session.derive("greens.image_split").steps if s.check is Check.BY_RESULT)
    wrong = by.rhs + 2 * g._log_part(g._IMAGES[1]) / (2 * sp.pi)
    d = Derivation("test.split", title="t", section="s", label=None, session=session)
    at = [{g.t: ratio, g.x: g.delta} for ratio in (g.Lless / g.Lgreater, *g._IMAGES)]
    with pytest.raises(StepError, match="not identical"):
        d.step(by.lhs, wrong, rule="r", by=Check.BY_RESULT, using="greens.log_series", at=at)
    d.step(by.lhs, by.rhs, rule="r", by=Check.BY_RESULT, using="greens.log_series", at=at)
    with pytest.raises(StepError, match="occurs in neither side"):  # the free-space series left out
        d.step(
            by.lhs,
            by.rhs,
            rule="r",
            by=Check.BY_RESULT,
            using="greens.log_series",
            at=[{g.t: g.Lless / (2 * g.Lgreater), g.x: g.delta}],
        )


def test_the_representation_is_the_identity_with_the_boundary_put_in(session):
    """Its two boundary integrals and the premise's one over both circles compare only with
    the integrals' variables renamed alike; with the printed signs the step fails."""
    from capsym.engine import Derivation, StepError

    r = session.derive("greens.representation")
    assert r.tie == "step" and session.proved("greens.representation")
    step = next(s for s in r.steps if s.rhs is r.rhs)
    assert step.check is Check.IDENTITY and step.lhs.has(sp.Symbol("phi", real=True))
    d = Derivation("test.bi", title="t", section="s", label=None, session=session)
    with pytest.raises(StepError):
        d.step(step.lhs, r.printed, rule="the printed signs")


def test_the_remainder_coefficient_is_proved_from_the_green_function(session):
    """c_n is checked against the annulus Green's function's own coefficient, region by region."""
    r = session.derive("greens.remainder_coefficient")
    assert r.tie == "regions" and session.proved("greens.remainder_coefficient")
    assert "greens.annulus_green" in r.depends and "greens.image_split" not in r.depends
    assert {s.check for s in r.steps} == {Check.IDENTITY}


def test_a_remainder_coefficient_with_a_sign_lost_fails(monkeypatch):
    """One of the four ratios' powers with the wrong sign: the regions' steps do not check."""
    from capsym.engine import Session, StepError

    def wrong():
        p, q, r, s = (ratio**g.n for ratio in g._REMAINDER_RATIOS)
        return (p + q - r + s) / (1 - g._ratio ** (-2 * g.n)) / (2 * sp.pi * g.n)

    monkeypatch.setattr(g, "remainder_coefficient", wrong)
    with pytest.raises(StepError, match="for L < L'"):
        Session().derive("greens.remainder_coefficient")
