"""The pair law's leading term over the pairs not listed: direct, by the FMM, in a compile."""

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.spatial import cKDTree

from capsym.scene import far_sums


def _crowd(n, spacing=40.0, seed=0):
    """n centres at least 2.5 apart (disks of radius 1), mean spacing ``spacing``."""
    rng = np.random.default_rng(seed)
    side = spacing * math.sqrt(n)
    z = []
    while len(z) < n:
        w = complex(*rng.uniform(0, side, 2))
        if all(abs(w - v) > 2.5 for v in z[-400:]) and (not z or np.min(np.abs(np.array(z) - w)) > 2.5):
            z.append(w)
    return np.array(z), 0.005 * np.exp(1j * rng.uniform(0, 2 * math.pi, n))


def _listed(z, rc):
    ij = cKDTree(np.column_stack([z.real, z.imag])).query_pairs(rc, output_type="ndarray")
    return ij[:, 0], ij[:, 1]


def test_direct_against_mpmath():
    z, c = _crowd(40, spacing=6.0)
    i, j = _listed(z, 10.0)
    p4, p5, e4, e5 = far_sums.leading_sums(z, c, i, j, 10.0, method="direct")
    listed = set(zip(i.tolist(), j.tolist(), strict=True))
    with mp.workdps(40):
        for k in range(0, 40, 7):
            s4 = s5 = mp.mpc(0)
            for m in range(40):
                if m == k or (min(k, m), max(k, m)) in listed:
                    continue
                d = mp.mpc(complex(z[k])) - mp.mpc(complex(z[m]))
                s4 += mp.mpc(complex(c[m])) / d**4
                s5 += mp.mpc(complex(c[m])) / d**5
            assert abs(complex(s4) - p4[k]) <= e4[k] + 1e-30 and abs(complex(s5) - p5[k]) <= e5[k] + 1e-30
            assert e4[k] < 1e-9 * abs(complex(s4))  # and the bound is not loose


@pytest.mark.parametrize("rc", [6.0, 30.0, 120.0])
def test_fmm_against_direct(rc):
    z, c = _crowd(700, seed=1)
    i, j = _listed(z, rc)
    a4, a5, ea4, ea5 = far_sums.leading_sums(z, c, i, j, rc, method="direct")
    b4, b5, eb4, eb5 = far_sums.leading_sums(z, c, i, j, rc, method="fmm")
    assert np.all(np.abs(a4 - b4) <= ea4 + eb4) and np.all(np.abs(a5 - b5) <= ea5 + eb5)
    # (measured: 8e-9 relative at rc = 6 to 1.2e-7 at rc = 120, where the far sums are smallest
    # against the circles' values, from which the FMM's error is relative)


def test_energy_and_gradient_against_the_pair_law():
    """-6 pi Re sum c Phi4 is the pair law's leading term over the pairs not listed, and
    conj(48 pi c Phi5) its gradient (central differences)."""
    z, c = _crowd(60, spacing=8.0, seed=2)
    rc = 12.0
    i, j = _listed(z, rc)
    p4, p5, _, _ = far_sums.leading_sums(z, c, i, j, rc)
    listed = set(zip(i.tolist(), j.tolist(), strict=True))

    def energy(zz):
        e = 0.0
        for a in range(len(zz)):
            for b in range(a + 1, len(zz)):
                if (a, b) not in listed:
                    e += (-12 * math.pi * c[a] * c[b] / (zz[a] - zz[b]) ** 4).real
        return e

    assert math.isclose(far_sums.pair_energy(c, p4), energy(z), rel_tol=1e-12)
    k, h = 5, 1e-4
    grad = np.conj(48 * math.pi * c[k] * p5[k])
    num = [
        (energy(z + h * s * (np.arange(60) == k)) - energy(z - h * s * (np.arange(60) == k))) / (2 * h)
        for s in (1, 1j)
    ]
    assert abs(grad - (num[0] + 1j * num[1])) < 1e-6 * abs(grad)


@pytest.mark.parametrize("rc", [4.0, 6.0, 10.0, 40.0])
def test_remainder_bounds_the_pair_part_beyond_its_leading_term(rc):
    from capsym.scene.compile import _far_RP, _far_slopes

    P_rest, kappa = far_sums.remainder(rc, 1.0)
    r = rc * np.array([1.0, 1.01, 1.5, 3.0])
    _, P, _, eP = _far_RP(r, np.ones_like(r), 26)
    _, dP, _, edP = _far_slopes(r, np.ones_like(r), 26)
    rest = np.abs(P + 12 * math.pi / r**4)  # P < 0: the leading term is -12 pi (a/r)^4
    slope = np.abs(dP - 48 * math.pi / r**5)
    allow = 1e-15 * np.abs(P)  # the subtraction's rounding
    assert np.all(rest <= P_rest * (rc / r) ** 12 + allow + eP)
    assert np.all(slope <= kappa * P_rest * rc**12 / r**13 + 1e-15 * np.abs(dP) + edP)
    assert rest[0] > P_rest / 3  # and not loose


@pytest.mark.parametrize(
    "args, message",
    [
        ((np.zeros(2, complex), np.zeros(3, complex), [], [], 1.0), "one shape"),
        ((np.array([0, 1 + 0j]), np.ones(2, complex), [0], [], 1.0), "i_idx, j_idx"),
        ((np.array([0, 1 + 0j]), np.ones(2, complex), [], [], 0.0), "rc"),
    ],
)
def test_bad_input(args, message):
    with pytest.raises(ValueError, match=message):
        far_sums.leading_sums(*args)


def test_bad_method_and_radius():
    with pytest.raises(ValueError, match="method"):
        far_sums.leading_sums(np.array([0, 1 + 0j]), np.ones(2, complex), [], [], 1.0, method="tree")
    with pytest.raises(ValueError, match="rc"):
        far_sums.remainder(3.0, 1.0)  # the remainder's bound holds from rc = 4 a


def test_compiled_crowd_against_every_pair_listed(monkeypatch):
    """A crowd compiled with the far sums (few pairs listed) against the same crowd with every
    pair listed: energies and forces within the sum of the two models' bounds."""
    import importlib

    from capsym.meniscus import Circle, Particle, quadrupole
    from capsym.scene import Scene, compile

    compile_module = importlib.import_module("capsym.scene.compile")

    z, _ = _crowd(120, spacing=25.0, seed=3)
    ps = [
        Particle(Circle((w.real * 1e-5, w.imag * 1e-5), 1e-5), quadrupole(1e-7, k * 0.37))
        for k, w in enumerate(z)
    ]
    s = Scene(ps)
    m = compile(s, tol=3e-19, relative=False)
    assert m.pairs.get("far pairs (leading term summed)", 0) > 0
    monkeypatch.setattr(compile_module, "_ALL_PAIRS", 10**6)
    ref = compile(s, tol=3e-19, relative=False)
    assert ref.pairs["enumerated"] == 120 * 119 // 2
    assert abs(m.energy() - ref.energy()) <= m.error_bound + ref.error_bound
    assert np.all(np.hypot(*(m.forces() - ref.forces()).T) <= m.force_bound + ref.force_bound)
