"""The paper's printed LaTeX, read by SymPy's LaTeX parser after a documented
normalisation, against the hand transcriptions."""

import os

import pytest
import sympy as sp

from capsym.engine import entries, is_zero
from capsym.engine.printed import _parser, normalise, read_printed

KEYS = [e.key for e in entries()]
# the transcription is of an integrand the paper prints inside an integral it equates to 0;
# the parser reads the right-most side, 0 (the verdicts say why the integrands differ)
INTEGRANDS = {"electrostatics.grounded_direct_integrand", "electrostatics.cross_integrand"}

a, r = sp.symbols("a r", positive=True)
theta0 = sp.Symbol("theta_0", positive=True)
gamma = sp.Symbol("gamma_LV", positive=True)
h2 = sp.Symbol("h_qp2", real=True)
r12 = sp.Symbol("r_12", positive=True)


@pytest.fixture(scope="module", autouse=True)
def parser():
    if _parser() is None:
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
            pytest.fail("the LaTeX parser needs antlr4-python3-runtime 4.11 (the test extra)")
        pytest.skip("the LaTeX parser needs antlr4-python3-runtime 4.11")


def _same(x, y):
    return is_zero(x - y)


def test_normalisation_of_the_papers_macros():
    sides, names = normalise(r"\Delta E = {E_2} - {E_1} =  - {\gamma _{LV}}\pi {a^2}, ")
    assert len(sides) == 3  # a chain of three sides, read right to left
    assert sorted(names.values()) == ["DeltaE", "E_1", "E_2", "gamma_LV"]
    sides, _ = normalise(
        r"\omega_0={{{a^2}{H_0}} \mathord{\left/  {\vphantom {{{a^2}{H_0}} 2}} \right.  \kern-\nulldelimiterspace} 2}"
    )
    assert "\\mathord" not in sides[-1] and "/" in sides[-1]
    sides, _ = normalise(r"\sum\limits_{m = 1}^\infty {x_m}")  # an = inside braces is not a side
    assert len(sides) == 1
    _, names = normalise(r"\frac{{{h_{{{qp}_2}}}{a^2}}}{{{r_{12} ^2}}}")
    assert sorted(names.values()) == ["h_qp2", "r_12"]


def test_a_faithful_transcription_agrees_and_a_wrong_one_differs():
    tex = r"\Delta E = - {\gamma _{LV}}\pi {a^2}{(1 - \left| {\cos {\theta _0}} \right|)^2}."
    right = -gamma * sp.pi * a**2 * (1 - sp.Abs(sp.cos(theta0))) ** 2
    assert read_printed(tex, right, _same).status == "agrees"
    assert read_printed(tex, 2 * right, _same).status == "differs"
    assert read_printed(tex, right.subs(sp.Abs(sp.cos(theta0)), sp.cos(theta0)), _same).status == "differs"
    tex = r"\frac{{2{h_{{{qp}_2}}}{a^2}}}{{{r_{12} ^3}}}"
    assert read_printed(tex, 2 * h2 * a**2 / r12**3, _same).status == "agrees"
    assert read_printed(tex, 2 * h2 * a**3 / r12**3, _same).status == "differs"
    # a function of one symbol takes that symbol only: tan(psi) R_m, not tan(psi R_m)
    psi, rm = sp.Symbol(r"\psi", positive=True), sp.Symbol("R_m", positive=True)
    assert read_printed(r"4\tan \psi {R_m}", 4 * sp.tan(psi) * rm, _same).status == "agrees"


def test_what_cannot_be_read_says_so():
    assert read_printed(r"\text{the fifth term is identically zero}", sp.S.Zero, _same).status == "unparsed"
    unmatched = read_printed(r"\gamma \pi {a^2}", sp.pi * gamma * a**2, _same)
    assert unmatched.status == "unmatched" and "gamma" in unmatched.detail


@pytest.mark.parametrize("key", KEYS)
def test_printed_forms_that_parse_agree_with_their_transcription(session, key):
    result = session.derive(key)
    if result.printed_tex is None:
        assert result.reading is None
        return
    assert result.reading in ("agrees", "differs", "unmatched", "unparsed")
    if key in INTEGRANDS:
        assert result.reading == "differs" and result.reading_detail == "parsed 0"
    else:
        assert result.reading != "differs", result.reading_detail


def test_most_printed_forms_are_read(session):
    readings = [session.derive(k).reading for k in KEYS]
    assert readings.count("agrees") >= 39
    # every transcription that is the derived expression itself and agrees is confirmed by
    # the parser, independently of the derivation
    same = [session.derive(k) for k in KEYS if session.derive(k).printed_is_derived]
    assert sum(r.reading == "agrees" for r in same) >= 19
