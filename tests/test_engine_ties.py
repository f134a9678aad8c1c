"""Results tied region by region, steps by a used result, definitions: each accepts the
true version and rejects the false ones (a wrong piece, substitution, sign or value)."""

import pytest
import sympy as sp

from capsym.engine import Check, Derivation, Regions, Session, StepError, Symbol, Verdict, VerdictError

L, Lp = sp.symbols("L L'", positive=True)
Lless, Lgreater = sp.symbols("L_< L_>", positive=True)
MEANING = {Lless: sp.Min(L, Lp), Lgreater: sp.Max(L, Lp)}
COVER = (L <= Lp, L >= Lp)
t = sp.Symbol("t", positive=True)
x = sp.Symbol("x", real=True)
n = sp.Symbol("n", integer=True, positive=True)
A, A1, A2, lam, gamma = sp.symbols("A A_1 A_2 lambda gamma", positive=True)
NP = Verdict.NOT_PRINTED
SYMBOLS = (Symbol(Lless, "min"), Symbol(Lgreater, "max"))


def _d(session=None, key="test.ties"):
    return Derivation(key, title="t", section="s", label=None, session=session or Session())


def _register(monkeypatch, key, func):
    from capsym.engine import registry

    monkeypatch.setitem(registry._REGISTRY, key, registry.Entry(key, "t", "s", None, func))


# -- region by region -------------------------------------------------------------------------

_KERNEL = Lless / Lgreater + Lless * Lgreater  # a function of min and max


def _two_regions(below, above, *, cases=COVER, meaning=MEANING):
    """A derivation with one checked step per region, closed region by region."""
    d = _d()
    d.step(L / Lp + L * Lp, below, rule="for L <= L'", region=L <= Lp)
    d.step(Lp / L + L * Lp, above, rule="for L >= L'", region=L >= Lp)
    return d.result(sp.Symbol("K"), _KERNEL, symbols=SYMBOLS, verdict=NP, regions=Regions(meaning, cases))


def test_a_result_tied_region_by_region():
    r = _two_regions((L + L * Lp**2) / Lp, (Lp + L**2 * Lp) / L)
    assert r.tie == "regions"
    assert [dict(values) for _, values in r.regions] == [
        {Lless: L, Lgreater: Lp},
        {Lless: Lp, Lgreater: L},
    ]


_BELOW = (L / Lp + L * Lp, (L + L * Lp**2) / Lp, L <= Lp)
_ABOVE = (Lp / L + L * Lp, (Lp + L**2 * Lp) / L, L >= Lp)


@pytest.mark.parametrize(
    "steps",
    [
        [_BELOW],
        [_ABOVE],
        # the step for L <= L' taken for the other region: true, but not in its region
        [(*_BELOW[:2], L >= Lp), _ABOVE],
        # both regions, but the second piece with a wrong term (the step itself is true)
        [_BELOW, (Lp / L + L * Lp + 1, (Lp + L**2 * Lp + L) / L, L >= Lp)],
    ],
    ids=["no piece for L >= L'", "no piece for L <= L'", "in the other region", "a wrong piece for L >= L'"],
)
def test_a_wrong_piece_in_either_region_is_refused(steps):
    d = _d()
    for lhs, rhs, region in steps:
        d.step(lhs, rhs, rule="a region", region=region)
    with pytest.raises(VerdictError, match="not a side of a checked step"):
        d.result(sp.Symbol("K"), _KERNEL, symbols=SYMBOLS, verdict=NP, regions=Regions(MEANING, COVER))


def test_a_piece_that_differs_from_its_step_is_refused():
    """The result states max/min where the steps give min/max: each region's piece is the
    side of the other region's step, not of its own."""
    d = _d()
    d.step(L / Lp + L * Lp, (L + L * Lp**2) / Lp, rule="for L <= L'", region=L <= Lp)
    d.step(Lp / L + L * Lp, (Lp + L**2 * Lp) / L, rule="for L >= L'", region=L >= Lp)
    with pytest.raises(VerdictError, match="in L <= L'"):
        d.result(
            sp.Symbol("K"),
            Lgreater / Lless + Lless * Lgreater,
            symbols=SYMBOLS,
            verdict=NP,
            regions=Regions(MEANING, COVER),
        )


def test_a_step_for_a_region_is_checked_with_the_region_assumed():
    """min(L, L') = L holds for L <= L' only: the step is checked with the region assumed."""
    d = _d()
    d.step(sp.Min(L, Lp), L, rule="the smaller", region=L <= Lp)
    assert "for" in d._steps[-1].detail and d._steps[-1].region == (L <= Lp)
    for wrong in (L >= Lp, L < 2 * Lp):
        with pytest.raises(StepError):
            d.step(sp.Min(L, Lp), L, rule="the smaller, in the wrong region", region=wrong)
    with pytest.raises(StepError):
        d.step(L / Lp + L * Lp, (L - L * Lp**2) / Lp, rule="a sign error", region=L <= Lp)


@pytest.mark.parametrize(
    ("cases", "match"),
    [
        ((L < Lp, L > Lp), "do not cover"),  # L = L' is in neither
        ((L <= Lp,), "do not cover"),
        ((L <= Lp, L >= 2 * Lp), "different quantities"),
        ((L <= Lp, sp.Ne(L, Lp)), "a relation"),
    ],
    ids=["strict", "one region", "different comparisons", "not a region"],
)
def test_regions_must_cover_the_domain(cases, match):
    with pytest.raises(VerdictError, match=match):
        _two_regions((L + L * Lp**2) / Lp, (Lp + L**2 * Lp) / L, cases=cases)


def test_a_region_must_decide_the_piecewise_symbols():
    """min(L, 2 L') is not decided by the sign of L - L'."""
    meaning = {Lless: sp.Min(L, 2 * Lp), Lgreater: sp.Max(L, Lp)}
    with pytest.raises(VerdictError, match="does not decide"):
        _two_regions((L + L * Lp**2) / Lp, (Lp + L**2 * Lp) / L, meaning=meaning)


def test_equal_regions_cover_with_an_equality():
    d = _d()
    d.step(L / Lp + L * Lp, (L + L * Lp**2) / Lp, rule="for L < L'", region=L < Lp)
    d.step(Lp / L + L * Lp, (Lp + L**2 * Lp) / L, rule="for L > L'", region=L > Lp)
    d.step(1 + L**2, (L**2 * L + L) / L, rule="on L = L'", region=sp.Eq(L, Lp))
    r = d.result(
        sp.Symbol("K"),
        _KERNEL,
        symbols=SYMBOLS,
        verdict=NP,
        regions=Regions(MEANING, (L < Lp, sp.Eq(L, Lp), L > Lp)),
    )
    assert r.tie == "regions"


# -- steps by a used result -------------------------------------------------------------------


def _lemma(d):
    closed = -sp.log(1 - 2 * t * sp.cos(x) + t**2) / 2
    d.step(-sp.log((1 - t) ** 2 + 4 * t * sp.sin(x / 2) ** 2) / 2, closed, rule="|1 - t e^{ix}|^2")
    return d.result(
        sp.Sum(t**n * sp.cos(n * x) / n, (n, 1, sp.oo)),
        closed,
        symbols=(Symbol(t, "t"), Symbol(x, "x")),
        verdict=NP,
    )


def _series(ratio, angle=x):
    return sp.Sum(ratio**n * sp.cos(n * angle) / n, (n, 1, sp.oo))


def _closed(ratio, angle=x):
    return -sp.log(1 - 2 * ratio * sp.cos(angle) + ratio**2) / 2


@pytest.fixture
def lemma(monkeypatch):
    _register(monkeypatch, "test.lemma", _lemma)
    return "test.lemma"


def test_a_step_by_a_result(lemma):
    session = Session()
    d = _d(session)
    a, b = L / (2 * Lp), L * Lp / (L + Lp) ** 2
    d.step(
        _series(a) - _series(b) + 1,
        _closed(a) - _closed(b) + 1,
        rule="two instances of the lemma",
        by=Check.BY_RESULT,
        using=lemma,
        at=({t: a}, {t: b}),
    )
    step = d._steps[-1]
    assert step.check is Check.BY_RESULT and step.uses == lemma and lemma in d._depends
    described = (Symbol(L, "L"), Symbol(Lp, "L'"), Symbol(x, "x"))
    r = d.result(sp.Symbol("S"), step.rhs, symbols=described, verdict=NP)
    assert r.tie == "step" and r.depends == (lemma,)


@pytest.mark.parametrize(
    ("lhs", "rhs", "at", "match"),
    [
        # the value of the wrong instance
        (_series(t / 2), _closed(t / 3), ({t: t / 2},), "not identical"),
        # a sign error after the substitution
        (_series(t / 2) + 1, -_closed(t / 2) + 1, ({t: t / 2},), "not identical"),
        # the instance named does not occur: nothing was substituted
        (_series(t / 2), _closed(t / 2), ({t: t / 3},), "occurs in neither side"),
        # a ratio that is not positive, as t is
        (_series(-t), _closed(-t), ({t: -t},), "not known to be positive"),
        # the angle is not real
        (_series(t, sp.I * x), _closed(t, sp.I * x), ({x: sp.I * x},), "not known to be real"),
        # the summation index is bound, not a symbol of the result to substitute
        (_series(t), _closed(t), ({n: 2},), "not a free symbol"),
    ],
    ids=["wrong instance", "sign error", "not used", "negative ratio", "complex angle", "bound index"],
)
def test_a_false_step_by_a_result_is_refused(lemma, lhs, rhs, at, match):
    with pytest.raises(StepError, match=match):
        _d().step(lhs, rhs, rule="by the lemma", by=Check.BY_RESULT, using=lemma, at=at)


def test_a_step_by_a_result_not_registered_or_not_named_is_refused(lemma):
    with pytest.raises(StepError, match="no result is registered"):
        _d().step(_series(t), _closed(t), rule="r", by=Check.BY_RESULT, using="test.none")
    with pytest.raises(StepError, match="names it"):
        _d().step(_series(t), _closed(t), rule="r", by=Check.BY_RESULT)
    with pytest.raises(ValueError, match="BY_RESULT"):
        _d().step(_series(t), _closed(t), rule="r", using=lemma)


def test_a_captured_variable_is_refused(lemma):
    """An instance naming a variable that a sum in the step binds could be captured."""
    s = sp.Symbol("s", positive=True)
    inner = sp.Sum(_series(s / 2), (s, 1, 3))
    with pytest.raises(StepError, match="captured"):
        _d().step(
            inner,
            sp.Sum(_closed(s / 2), (s, 1, 3)),
            rule="r",
            by=Check.BY_RESULT,
            using=lemma,
            at=({t: s / 2},),
        )


def test_proved_needs_the_used_result_proved(monkeypatch, lemma):
    def using(d):
        value = d.step(
            _series(t / 2),
            _closed(t / 2),
            rule="by the lemma",
            by=Check.BY_RESULT,
            using="test.lemma",
            at=({t: t / 2},),
        )
        return d.result(sp.Symbol("S"), value, symbols=(Symbol(t, "t"), Symbol(x, "x")), verdict=NP)

    def unproved_lemma(d):
        closed = _lemma_closed = _closed(t)
        d.step(sp.gamma(t + 1), t * sp.gamma(t), rule="numeric evidence only", by=Check.NUMERIC)
        d.step(-sp.log((1 - t) ** 2 + 4 * t * sp.sin(x / 2) ** 2) / 2, _lemma_closed, rule="|1 - t e^{ix}|^2")
        return d.result(_series(t), closed, symbols=(Symbol(t, "t"), Symbol(x, "x")), verdict=NP)

    _register(monkeypatch, "test.using", using)
    assert Session().proved("test.using")
    _register(monkeypatch, "test.lemma", unproved_lemma)
    session = Session()
    assert not session.proved("test.lemma") and not session.proved("test.using")


# -- definitions ------------------------------------------------------------------------------

E = gamma * (A1**2 + A1 * A2) / 7  # an energy quadratic in the amplitudes


def _scale_free(scale):
    """E / E_s unchanged when every amplitude, and the scale's A, is multiplied by lambda."""
    return sp.Subs(E / scale, (A1, A2, A), (lam * A1, lam * A2, lam * A)), E / scale


SCALE = sp.Symbol("E_s", positive=True)


def test_a_definition_ties_a_result_that_restates_it_but_proves_nothing():
    d = _d()
    scale = d.define(SCALE, gamma * A**2, rule="the energy scale, chosen")
    d.step(*_scale_free(scale), rule="E / E_s is scale free")
    r = d.result(SCALE, gamma * A**2, symbols=(Symbol(gamma, "g"), Symbol(A, "A")), verdict=NP)
    assert r.tie == "definition" and r.kinds == {"definition": 1, "symbolic identity": 1}
    assert r.proved  # its steps are a definition and a proof ...
    assert "definition" in d._steps[-1].detail


def test_a_step_resting_on_a_wrong_definition_fails():
    d = _d()
    scale = d.define(SCALE, gamma * A, rule="linear: the wrong scale")
    with pytest.raises(StepError):
        d.step(*_scale_free(scale), rule="E / E_s is scale free")


def test_a_definition_nothing_checked_rests_on_is_not_a_tie():
    d = _d()
    d.define(SCALE, gamma * A**2, rule="chosen")
    d.step(sp.sin(A) ** 2 + sp.cos(A) ** 2, 1, rule="unrelated")
    r = d.result(SCALE, gamma * A**2, symbols=(Symbol(gamma, "g"), Symbol(A, "A")), verdict=NP)
    assert r.tie == "premise"


def test_a_restated_definition_is_computed_not_checked():
    d = _d()
    scale = d.define(SCALE, gamma * A**2, rule="chosen")
    d.step(scale, gamma * A**2, rule="restated")
    assert d._steps[-1].check is Check.COMPUTED


@pytest.mark.parametrize(
    ("symbol", "value", "match"),
    [
        (SCALE, SCALE * gamma, "its own definition"),
        (gamma * A, A, "names a symbol"),
        (SCALE, sp.zoo, "not finite"),
    ],
    ids=["circular", "not a symbol", "zoo"],
)
def test_a_bad_definition_is_refused(symbol, value, match):
    with pytest.raises(StepError, match=match):
        _d().define(symbol, value, rule="bad")


def test_a_symbol_is_defined_once():
    d = _d()
    d.define(SCALE, gamma * A**2, rule="chosen")
    with pytest.raises(StepError, match="defined already"):
        d.define(SCALE, gamma * A, rule="again")


def test_proved_relative_to_a_definition(monkeypatch):
    """The definition itself is not proved; a result resting on it is, relative to it."""

    def scale(d):
        s = d.define(SCALE, gamma * A**2, rule="chosen")
        d.step(*_scale_free(s), rule="scale free")
        return d.result(SCALE, gamma * A**2, symbols=(Symbol(gamma, "g"), Symbol(A, "A")), verdict=NP)

    def normalised(d):
        value = d.use("test.scale").rhs
        ratio = d.step(
            sp.Subs(E / value, A2, A1), 2 * A1**2 / (7 * A**2), rule="the energy in units of the scale"
        )
        return d.result(sp.Symbol("e"), ratio, symbols=(Symbol(A1, "A_1"), Symbol(A, "A")), verdict=NP)

    _register(monkeypatch, "test.scale", scale)
    _register(monkeypatch, "test.normalised", normalised)
    session = Session()
    assert session.derive("test.scale").tie == "definition"
    assert not session.proved("test.scale")
    assert session.proved("test.normalised")
