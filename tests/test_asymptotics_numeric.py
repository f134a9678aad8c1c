"""The numeric composite near a micropost: against the exact image solution, mpmath, the
multipole reference with the post pinned, and its validation."""

import math

import mpmath
import numpy as np
import pytest

from capsym import asymptotics as A

RNG = np.random.default_rng(0)
SCENE = {"a": 0.2, "h_qp": 0.004, "L0": 3.0, "Rm": 1.0, "psi": math.radians(15.0), "alpha": 0.3}


def _around(s, n, rng=RNG, reach=3.0):
    r = s["a"] * rng.uniform(1.0, reach, n)
    t = rng.uniform(0, 2 * np.pi, n)
    return s["L0"] + r * np.cos(t), r * np.sin(t)


@pytest.mark.parametrize("order", A.ORDERS)
def test_composite_is_within_its_bound_of_the_exact_image_solution(order):
    X, Y = _around(SCENE, 500)
    h, bound = A.composite_height(X, Y, **SCENE, order=order, error=True)
    gap = np.abs(h - A.image_height(X, Y, **SCENE))
    assert np.all(gap <= bound * (1 + 1e-9) + 1e-15)
    assert np.max(gap / bound) > 0.5  # the bound is not loose: its first term dominates


@pytest.mark.parametrize("order", A.ORDERS)
def test_error_falls_as_the_first_omitted_mode(order):
    """On the contact line the omitted host modes n >= order + 2 scale as (a / L_0)^n."""
    ratios = np.array([0.08, 0.04, 0.02, 0.01])
    errors = []
    for ratio in ratios:
        s = {**SCENE, "L0": SCENE["a"] / ratio}
        t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
        X, Y = s["L0"] + s["a"] * np.cos(t), s["a"] * np.sin(t)
        errors.append(np.max(np.abs(A.composite_height(X, Y, **s, order=order) - A.image_height(X, Y, **s))))
    slopes = np.diff(np.log(errors)) / np.diff(np.log(ratios))
    np.testing.assert_allclose(slopes, order + 2, atol=0.1)


def test_composite_meets_the_contact_line():
    """At r = a the composite of order N plus the omitted modes is the contact line; the image
    solution meets it exactly: Z_0 + epsilon a cos(phi) + h_qp cos 2(phi - alpha)."""
    s = SCENE
    t = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    X, Y = s["L0"] + s["a"] * np.cos(t), s["a"] * np.sin(t)
    z0 = A.host_height(s["L0"], 0.0, Rm=s["Rm"], psi=s["psi"])
    line = (
        z0
        - s["Rm"] * math.tan(s["psi"]) / s["L0"] * s["a"] * np.cos(t)
        + s["h_qp"] * np.cos(2 * (t - s["alpha"]))
    )
    np.testing.assert_allclose(A.image_height(X, Y, **s), line, rtol=0, atol=1e-15)


def test_float64_against_mpmath():
    X, Y = _around(SCENE, 40)
    for order in A.ORDERS:
        fast = A.composite_height(X, Y, **SCENE, order=order)
        slow = A.composite_height(X, Y, **SCENE, order=order, dps=40)
        assert slow.dtype == object and isinstance(slow[0], mpmath.mpf)
        np.testing.assert_allclose(fast, np.array(slow, dtype=float), rtol=2e-15, atol=0)
        inner = A.inner_height(X, Y, **SCENE, order=order)
        np.testing.assert_allclose(
            inner, np.array(A.inner_height(X, Y, **SCENE, order=order, dps=40), dtype=float), rtol=2e-15
        )


def test_inner_solution_matches_near_and_departs_far():
    """inner - composite is the host's Taylor remainder about the particle, of degree order + 2 in
    r / L_0: small near the particle, large towards the post."""
    s = SCENE
    t = s["Rm"] * math.tan(s["psi"])
    for order in A.ORDERS:
        gaps = []
        for r in (1.2 * s["a"], 1.5 * s["Rm"]):
            x = s["L0"] - r  # towards the post
            gap = abs(A.inner_height(x, 0.0, **s, order=order) - A.composite_height(x, 0.0, **s, order=order))
            q, n = r / s["L0"], order + 2
            assert gap <= t * q**n / (n * (1 - q)) * (1 + 1e-9)
            gaps.append(gap)
        assert gaps[1] > 10 * gaps[0]


def test_heights_are_homogeneous_in_lengths():
    """Every length scaled by k scales the height by k, down to and beyond the float range of a^6."""
    X, Y = _around(SCENE, 20)
    base = A.composite_height(X, Y, **SCENE)
    lengths = ("a", "h_qp", "L0", "Rm")
    for k in (1e-150, 1e150):
        s = {key: (v * k if key in lengths else v) for key, v in SCENE.items()}
        np.testing.assert_allclose(A.composite_height(X * k, Y * k, **s), base * k, rtol=1e-12)


def test_broadcasting_and_scalars():
    assert isinstance(A.composite_height(3.3, 0.1, **SCENE), float)
    X = np.full((3, 4), 3.3)
    assert A.composite_height(X, 0.1, **SCENE).shape == (3, 4)
    hq = np.array([0.0, 0.004])[:, None]
    assert A.composite_height(np.array([3.3, 3.4]), 0.0, **{**SCENE, "h_qp": hq}).shape == (2, 2)


def test_tiny_particle_and_flat_host():
    s = {**SCENE, "a": 1e-9}
    x = s["L0"] + 2e-9
    orders = [A.composite_height(x, 0.0, **s, order=n) for n in A.ORDERS]
    assert abs(orders[2] - orders[0]) < 1e-18
    flat = {**SCENE, "psi": 0.0}
    h = A.composite_height(3.3, 0.0, **flat)
    r = 0.3
    assert h == pytest.approx(flat["h_qp"] * (flat["a"] / r) ** 2 * math.cos(2 * flat["alpha"]), rel=1e-14)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"a": 0.0}, "a must be"),
        ({"Rm": -1.0}, "Rm must be"),
        ({"psi": math.pi / 2}, "psi must be"),
        ({"h_qp": math.nan}, "h_qp must be"),
        ({"L0": 1.1}, "L0 must exceed"),
        ({"order": 3}, "order must be"),
        ({"order": True}, "order must be"),
        ({"X": 0.5, "Y": 0.0}, "outside the post"),
        ({"X": 3.05, "Y": 0.0}, "outside the particle"),
        ({"X": math.inf}, "X must be"),
        ({"dps": -3}, "dps must be"),
    ],
)
def test_invalid_arguments(change, message):
    args = {"X": 3.3, "Y": 0.0, **SCENE, **change}
    with pytest.raises(ValueError, match=message):
        A.composite_height(args.pop("X"), args.pop("Y"), **args)


def test_points_on_the_contact_line_are_accepted():
    t = np.linspace(0, 2 * np.pi, 7)
    X, Y = SCENE["L0"] + SCENE["a"] * np.cos(t), SCENE["a"] * np.sin(t)
    assert np.all(np.isfinite(A.composite_height(X, Y, **SCENE)))


def test_reference_solution_pins_both_circles_and_converges():
    ref = A.reference_solution(**SCENE)
    assert ref.residual < 1e-12 and ref.error < 1e-12
    t = np.linspace(0, 2 * np.pi, 33)
    np.testing.assert_allclose(ref(SCENE["Rm"] * np.cos(t), SCENE["Rm"] * np.sin(t)), 0.0, atol=1e-12)
    coarse = A.reference_solution(**SCENE, tol=1e-4)
    assert coarse.terms < ref.terms
    X, Y = _around(SCENE, 200)
    assert np.max(np.abs(coarse(X, Y) - ref(X, Y))) < 1e-4 * (
        SCENE["h_qp"] + SCENE["Rm"] * math.tan(SCENE["psi"])
    )


def test_post_reflection_fades_with_distance():
    """The pinned post's correction to the image solution falls as (a / L_0)^2 (its value at the
    post's centre), the limit of every order of the composite."""
    gaps, distances = [], np.array([3.0, 6.0, 12.0])
    for L0 in distances:
        s = {**SCENE, "L0": L0, "alpha": 0.0}
        ref = A.reference_solution(**s)
        X, Y = _around(s, 100, np.random.default_rng(1), reach=2.0)
        gaps.append(np.max(np.abs(ref(X, Y) - A.image_height(X, Y, **s))))
    slopes = np.diff(np.log(gaps)) / np.diff(np.log(distances))
    assert np.all(slopes < -1.8)


def test_error_table_takes_any_reference():
    s = {**SCENE, "alpha": 0.0}

    def exact(X, Y):
        return A.image_height(X, Y, **s)

    table = A.composite_error_table(exact, scene=s, points=1000, checked=200)
    lines = table.splitlines()
    assert lines[0].startswith("| a = 0.2") and len([x for x in lines if x.startswith("| composite")]) == 3
    image_row = next(x for x in lines if x.startswith("| image"))
    assert "| 0.00e+00 |" in image_row  # the image solution against itself
    errors = [float(x.split("|")[4]) for x in lines if x.startswith("| composite")]
    assert errors[0] > errors[1] > errors[2] > 0
