"""The engine: failing steps raise, verdicts are checked against print, checks are honest."""

import pytest
import sympy as sp

from capsym.engine import Check, Derivation, Session, StepError, Symbol, Verdict, VerdictError
from capsym.engine.checks import CheckFailed, exact_integrals, run_check

x = sp.Symbol("x", positive=True)
t = sp.Symbol("t", real=True)


def _d(session=None):
    return Derivation("test.x", title="t", section="s", label=None, session=session or Session())


def test_failing_step_raises_and_shows_the_step():
    d = _d()
    with pytest.raises(StepError) as err:
        d.step(sp.sin(x) ** 2, 1 - sp.cos(x), rule="a wrong identity")
    message = str(err.value)
    assert "a wrong identity" in message and "sin(x)**2" in message and "residual" in message


def test_identity_integral_series_and_solve_checks():
    d = _d()
    d.step(sp.sin(x) ** 2 + sp.cos(x) ** 2, 1, rule="Pythagoras")
    d.step(1 - sp.cos(x), 2 * sp.sin(x / 2) ** 2, rule="half angle")
    d.step(
        sp.Integral(sp.cos(3 * t) * sp.cos(t), (t, 0, 2 * sp.pi)), 0, rule="orthogonality", by=Check.INTEGRAL
    )
    eps = sp.Symbol("e", positive=True)
    d.step(sp.sqrt(1 + eps), 1 + eps / 2, rule="expand", by=Check.SERIES, order=(eps, 2))
    with pytest.raises(StepError):
        d.step(sp.sqrt(1 + eps), 1 + eps / 3, rule="bad expansion", by=Check.SERIES, order=(eps, 2))
    assert d.solve(sp.Eq(2 * x - 4, 0), x, rule="linear") == 2
    assert [s.check for s in d._steps] == [Check.IDENTITY] * 2 + [
        Check.INTEGRAL,
        Check.SERIES,
        Check.IDENTITY,
    ]


def test_integrals_with_symbolic_integer_frequencies():
    k = sp.Symbol("k", integer=True, nonnegative=True)
    integral = sp.Integral(sp.cos((k + 2) * t) * sp.sin(t), (t, 0, 2 * sp.pi))
    assert exact_integrals(integral) == 0
    with pytest.raises(CheckFailed):
        run_check(Check.INTEGRAL, sp.Integral(sp.cos(t) ** 2, (t, 0, 2 * sp.pi)), 0)


def test_numeric_check_is_recorded_as_evidence_not_proof():
    d = _d()
    d.step(sp.gamma(x + 1), x * sp.gamma(x), rule="recurrence", by=Check.NUMERIC)
    r = d.result(sp.Symbol("y"), x, symbols=(Symbol(x, "x"),), verdict=Verdict.NOT_PRINTED)
    assert r.steps[0].check is Check.NUMERIC and "digits" in r.steps[0].detail
    assert not r.proved and not Check.NUMERIC.is_proof
    with pytest.raises(StepError):
        d.step(
            sp.gamma(x + 1),
            x * sp.gamma(x) * (1 + sp.Rational(1, 10**25)),
            rule="off by 1e-25",
            by=Check.NUMERIC,
        )


def test_verdicts_are_checked_against_the_printed_form():
    syms = (Symbol(x, "x"),)
    with pytest.raises(VerdictError, match="differ"):
        _d().result(
            sp.Symbol("y"), 2 * x, symbols=syms, printed=3 * x, printed_tex="3x", verdict=Verdict.AGREES
        )
    with pytest.raises(VerdictError, match="identical"):
        _d().result(
            sp.Symbol("y"),
            2 * x,
            symbols=syms,
            printed=2 * x,
            printed_tex="2x",
            verdict=Verdict.TYPO,
            reason="r",
        )
    with pytest.raises(VerdictError, match="reason"):
        _d().result(
            sp.Symbol("y"), 2 * x, symbols=syms, printed=3 * x, printed_tex="3x", verdict=Verdict.TYPO
        )
    with pytest.raises(VerdictError, match="stated relation"):
        _d().result(
            sp.Symbol("y"),
            2 * x,
            symbols=syms,
            printed=3 * x,
            printed_tex="3x",
            verdict=Verdict.SUBTLE,
            reason="r",
            differs_by=2 * x,
        )
    ok = _d().result(
        sp.Symbol("y"),
        2 * x,
        symbols=syms,
        printed=3 * x,
        printed_tex="3x",
        verdict=Verdict.SUBTLE,
        reason="r",
        differs_by=-x,
    )
    assert ok.verdict is Verdict.SUBTLE and ok.differs_by == -x
    with pytest.raises(VerdictError, match="without a description"):
        _d().result(sp.Symbol("y"), 2 * x, symbols=(), verdict=Verdict.NOT_PRINTED)


def test_convention_map_is_applied_to_print_and_checked():
    th = sp.Symbol("theta", positive=True)
    syms = (Symbol(th, "angle"),)
    r = _d().result(
        sp.Symbol("y"),
        sp.cos(th),
        symbols=syms,
        printed=-sp.cos(th),
        printed_tex="-cos",
        verdict=Verdict.CONVENTION,
        reason="measured from the other side",
        convention={th: sp.pi - th},
    )
    assert r.convention == ((th, sp.pi - th),)
    with pytest.raises(VerdictError):
        _d().result(
            sp.Symbol("y"),
            sp.cos(th),
            symbols=syms,
            printed=sp.sin(th),
            printed_tex="sin",
            verdict=Verdict.CONVENTION,
            reason="r",
            convention={th: sp.pi - th},
        )


def test_results_are_immutable(session):
    r = session.derive("planar.distortion_energy")
    with pytest.raises(AttributeError):
        r.key = "other"
    assert r.replace(title="other").title == "other" and r.title != "other"


def test_check_cache_skips_reproving_but_not_rederiving(tmp_path):
    path = tmp_path / "checks.json"
    first = Session(path)
    first.derive("planar.wetted_area")
    first.save()
    path.with_name("results.pickle").unlink()  # re-derive, with the checks cached
    second = Session(path)
    result = second.derive("planar.wetted_area")
    assert second.recalled == 0
    assert all(s.cached for s in result.steps if s.check not in (Check.PREMISE, Check.COMPUTED))
    assert len(result.steps) == len(first.derive("planar.wetted_area").steps)


def _register(monkeypatch, key, func):
    from capsym.engine import registry

    monkeypatch.setitem(registry._REGISTRY, key, registry.Entry(key, "t", "s", None, func))


def test_a_registered_result_must_rest_on_a_checked_step(monkeypatch):
    """A result that is no side of a checked step (nor follows from one) is refused when it
    is derived; the same result ending in a step whose side it is, is accepted."""

    def untied(d):
        d.step(sp.sin(x) ** 2 + sp.cos(x) ** 2, 1, rule="Pythagoras")
        return d.result(sp.Symbol("y"), 2 * x, symbols=(Symbol(x, "x"),), verdict=Verdict.NOT_PRINTED)

    def tied(d):
        value = d.step(2 * sp.sin(x) ** 2 + 2 * sp.cos(x) ** 2, 2, rule="twice Pythagoras")
        return d.result(sp.Symbol("y"), value, symbols=(), verdict=Verdict.NOT_PRINTED)

    _register(monkeypatch, "test.untied", untied)
    _register(monkeypatch, "test.tied", tied)
    with pytest.raises(VerdictError, match="neither a side of a checked step"):
        Session().derive("test.untied")
    assert Session().derive("test.tied").tie == "step"


def test_the_list_of_untied_results_cannot_go_stale(monkeypatch):
    from capsym import sections

    def tied(d):
        value = d.step(2 * sp.sin(x) ** 2 + 2 * sp.cos(x) ** 2, 2, rule="twice Pythagoras")
        return d.result(sp.Symbol("y"), value, symbols=(), verdict=Verdict.NOT_PRINTED)

    _register(monkeypatch, "test.listed", tied)
    monkeypatch.setattr(sections, "UNTIED", sections.UNTIED | {"test.listed"})
    with pytest.raises(VerdictError, match="remove it from"):
        Session().derive("test.listed")


def test_ties_beyond_a_side(monkeypatch):
    """A solved equation rearranged, and a side with the bookkeeping epsilon set to 1, tie a
    result; the same expression with another symbol set to 1 does not."""
    from capsym.engine.derivation import BOOKKEEPING as eps

    d = _d()
    y, c = sp.Symbol("y", real=True), sp.Symbol("c", positive=True)
    d.solve(sp.Eq(y - c * x, 0), y, rule="solve for y")
    assert d.result(y - c * x, sp.S.Zero, symbols=(), verdict=Verdict.NOT_PRINTED).tie == "relation"
    d = _d()
    d.step(sp.sqrt(1 + eps * x), 1 + eps * x / 2, rule="expand", by=Check.SERIES, order=(eps, 2))
    r = d.result(sp.Symbol("s"), 1 + x / 2, symbols=(Symbol(x, "x"),), verdict=Verdict.NOT_PRINTED)
    assert r.tie == "relation"
    d = _d()
    d.step(sp.sqrt(1 + c * x) ** 2, 1 + c * x, rule="square")
    r = d.result(sp.Symbol("s"), 1 + x, symbols=(Symbol(x, "x"),), verdict=Verdict.NOT_PRINTED)
    assert r.tie is None
