"""The three-body term of free quadrupoles and the bound on the rest, against the meniscus solver."""

import itertools
import sys
from pathlib import Path

import numpy as np
import pytest

from capsym.meniscus import Circle, Particle, quadrupole, solve
from capsym.scene import Scene, compile
from capsym.scene import three_body as tb

sys.path.insert(0, str(Path(__file__).parent))  # the shared cases live beside the tests
from scene_cases import random_centres

ELL, GAMMA = 1e-5, 0.072


def _non_additive(zs, hs, als):
    ps = [
        Particle(Circle((z.real, z.imag), 1.0), quadrupole(h, al))
        for z, h, al in zip(zs, hs, als, strict=True)
    ]
    whole = solve(ps, tol=1e-13).energy
    pairs = sum(solve([ps[i], ps[j]], tol=1e-13).energy for i, j in itertools.combinations(range(len(ps)), 2))
    return whole - pairs


def _all(n):
    i, j = np.triu_indices(n, 1)
    return i, j


@pytest.mark.parametrize("side", [3.2, 4.0, 6.0, 9.0])
def test_three_body_term_on_triangles(side):
    """E_3 is the non-additive energy to the rest's bound, which falls faster (L^-12 against L^-8)."""
    rng = np.random.default_rng(int(side * 10))
    zs = np.array([0, side, side * np.exp(1j * (np.pi / 3 + rng.normal(0, 0.2)))])
    hs, als = rng.uniform(0.05, 0.12, 3) * rng.choice([-1, 1], 3), rng.uniform(0, np.pi, 3)
    Q = hs * np.exp(-2j * als)
    a = np.ones(3)
    E3, *_ = tb.energy(zs, a, Q, *tb.triples(3, *_all(3)))
    i, j = _all(3)
    r = np.abs(zs[j] - zs[i])
    rest = tb.rest_bound(a, np.abs(Q), i, j, r)
    exact = _non_additive(zs, hs, als)
    assert abs(exact - E3) <= rest
    if side >= 6:
        assert rest < 0.3 * abs(E3)  # the term computed is the larger part


def test_three_body_gradients():
    """Forces and the Wirtinger derivative of E_3 against central differences."""
    rng = np.random.default_rng(3)
    n = 5
    z = rng.uniform(-8, 8, n) + 1j * rng.uniform(-8, 8, n)
    a = rng.uniform(0.8, 1.2, n)
    Q = rng.normal(size=n) + 1j * rng.normal(size=n)
    tri = tb.triples(n, *_all(n))
    _, grad, W, _ = tb.energy(z, a, Q, *tri)
    step = 1e-6
    for k in range(n):
        e = np.zeros(n, complex)
        e[k] = step
        dx = (tb.energy(z + e, a, Q, *tri)[0] - tb.energy(z - e, a, Q, *tri)[0]) / (2 * step)
        dy = (tb.energy(z + 1j * e, a, Q, *tri)[0] - tb.energy(z - 1j * e, a, Q, *tri)[0]) / (2 * step)
        assert grad[k] == pytest.approx(dx + 1j * dy, rel=1e-6, abs=1e-12)
        # dE = 2 Re(W dQ): a real step in Q gives 2 Re W, an imaginary one -2 Im W
        dqr = (tb.energy(z, a, Q + e, *tri)[0] - tb.energy(z, a, Q - e, *tri)[0]) / (2 * step)
        dqi = (tb.energy(z, a, Q + 1j * e, *tri)[0] - tb.energy(z, a, Q - 1j * e, *tri)[0]) / (2 * step)
        assert 2 * W[k].real == pytest.approx(dqr, rel=1e-6, abs=1e-12)
        assert -2 * W[k].imag == pytest.approx(dqi, rel=1e-6, abs=1e-12)


def test_random_spread_scenes_within_the_computed_three_body_bound():
    """3 to 6 free disks at least 3.2 radii apart: no cluster solve, and the error within the bound."""
    rng = np.random.default_rng(11)
    seen = 0
    for _ in range(6):
        n = int(rng.integers(3, 7))
        centres = random_centres(rng, n, 2.2 * n, 3.2)
        hs, als = rng.uniform(-0.02, 0.02, n), rng.uniform(0, np.pi, n)
        ref = solve(
            [
                Particle(Circle(tuple(c), 1.0), quadrupole(h, al))
                for c, h, al in zip(centres, hs, als, strict=True)
            ],
            tol=1e-13,
        )
        ps = [
            Particle(Circle(tuple(np.asarray(c) * ELL), ELL), quadrupole(h * ELL, al))
            for c, h, al in zip(centres, hs, als, strict=True)
        ]
        for tol in (1e-4, 1e-7):
            m = compile(Scene(ps, gamma=GAMMA), tol=tol, relative=True)
            err = abs(m.energy() / (GAMMA * ELL**2) - ref.energy)
            assert err <= m.error_bound / (GAMMA * ELL**2), (n, tol, m.pairs)
            if not m.clusters:
                seen += 1
                assert m.pairs["three-body triples"] > 0
                f = m.forces() / (GAMMA * ELL)
                assert np.allclose(f, ref.forces, atol=1e-3 * np.abs(ref.forces).max())
    assert seen >= 4  # at 1e-4 and some at 1e-7 no cluster solve is needed


def _check_gradients(fun, z, Q):
    """fun(z, Q) -> (E, grad, W): the gradient and dE/dQ against central differences."""
    E0, grad, W = fun(z, Q)[:3]
    step = 1e-6
    noise = 1e-13 * abs(E0) / step  # the differences' rounding
    for k in range(len(z)):
        e = np.zeros(len(z), complex)
        e[k] = step
        dx = (fun(z + e, Q)[0] - fun(z - e, Q)[0]) / (2 * step)
        dy = (fun(z + 1j * e, Q)[0] - fun(z - 1j * e, Q)[0]) / (2 * step)
        scale = abs(dx) + abs(dy) + 1e-300
        assert abs(grad[k] - (dx + 1j * dy)) <= 1e-6 * scale + noise
        dqr = (fun(z, Q + e)[0] - fun(z, Q - e)[0]) / (2 * step)
        dqi = (fun(z, Q + 1j * e)[0] - fun(z, Q - 1j * e)[0]) / (2 * step)
        assert abs(2 * W[k] - (dqr - 1j * dqi)) <= 1e-6 * (abs(dqr) + abs(dqi)) + noise


def test_post_ring_and_host_mode_gradients():
    from capsym.scene import host_modes, post_reflection

    rng = np.random.default_rng(5)
    n = 4
    phi = rng.uniform(0, 2 * np.pi, n)
    z = (12 + 6 * rng.uniform(size=n)) * np.exp(1j * phi)
    a = np.ones(n)
    Q = 0.02 * (rng.normal(size=n) + 1j * rng.normal(size=n))
    _check_gradients(lambda z, Q: post_reflection.energy(z, a, Q, 0.3j, 5.0, 60.0), z, Q)
    i, j = _all(n)

    def direct(z, Q):
        return host_modes.direct(z, a, host_modes.data(z, a, Q, 0.3j, 1.2), 0.3j, i, j)

    _check_gradients(direct, z, Q)


def test_post_reflection_against_the_solver():
    """One particle by a post in a ring: E_post is the solver's energy less the host terms, to
    the bound of what it leaves out (the host modes' reflections, bounded in host_modes)."""
    from capsym.meniscus import Micropost as PostHost
    from capsym.scene import Micropost

    for L in (15.0, 25.0):
        scene = Scene(
            [Particle(Circle((L * ELL, 0.0), ELL), quadrupole(0.02 * ELL, 0.3))],
            gamma=GAMMA,
            interface=Micropost(Rm=5 * ELL, psi=0.2, Rring=250 * ELL),
        )
        m = compile(scene, tol=1e-5, relative=True)
        sol = solve(
            [Particle(Circle((L, 0.0), 1.0), quadrupole(0.02, 0.3))],
            host=PostHost(5.0, 0.2),
            container=Circle((0, 0), 250.0),
            tol=1e-13,
        )
        assert abs(m.energy() / (GAMMA * ELL**2) - sol.energy) <= m.error_bound / (GAMMA * ELL**2)
        assert np.allclose(
            m.forces() / (GAMMA * ELL), sol.forces, rtol=1e-5, atol=1e-6 * np.abs(sol.forces).max()
        )


def test_hop_gains_against_mpmath_including_tiny_ratios():
    """The gains and last hops of the bounds (products, not powers, and no cancellation in
    (1 - y)^-k - 1 for small y) against mpmath at 40 digits, down to a / r = 1e-9."""
    import mpmath as mp

    from capsym.scene import host_modes as hm

    rng = np.random.default_rng(0)
    lam = tb.LAMBDA
    t = np.concatenate([rng.uniform(0, 1 / 3, 50), [1e-9, 1e-5]])
    s = np.concatenate([rng.uniform(0, 1 / 3, 50), [1e-3, 0.3]])
    with mp.workdps(40):

        def gain(t, s):
            y, v = mp.mpf(t) * lam, mp.mpf(s) / lam
            best = max(v**2 * y * ((1 - y) ** -3 - 1), v**3 * y * ((1 - y) ** -4 - 1))
            w = v / (1 - y)
            return max(best, y / (1 - y) * w**4 if w < 1 else mp.inf)

        def last(t, s):
            y, v = mp.mpf(t) * lam, mp.mpf(s) / lam
            return v**2 * y * ((1 - y) ** -3 - 1)

        def modes(x, y, first):
            x, y = mp.mpf(x), mp.mpf(y)
            total = mp.fsum(x**m * y * ((1 - y) ** -(m + 1) - (first == 2)) for m in range(3, hm.MODES + 1))
            w = x / (1 - y)
            return total + y / (1 - y) * w ** (hm.MODES + 1) / (1 - min(w, mp.mpf("0.999")))

        for got, want in (
            (tb._gain(t, s), [gain(*p) for p in zip(t, s, strict=True)]),
            (tb._last_hop(t, s), [last(*p) for p in zip(t, s, strict=True)]),
            (hm._sum_modes(s * 0.9, t, 1), [modes(0.9 * b, a, 1) for a, b in zip(t, s, strict=True)]),
            (hm._sum_modes(s * 0.9, t, 2), [modes(0.9 * b, a, 2) for a, b in zip(t, s, strict=True)]),
        ):
            assert np.allclose(got, [float(w) for w in want], rtol=1e-14, atol=0)


def _crowd_z(n, spacing, rng, min_gap=3.2):
    """n centres about spacing apart, no two closer than min_gap."""
    zs = []
    side = spacing * np.sqrt(n)
    while len(zs) < n:
        z = complex(rng.uniform(0, side), rng.uniform(0, side))
        if all(abs(z - w) >= min_gap for w in zs):
            zs.append(z)
    return np.array(zs)


@pytest.mark.parametrize(("n", "reach"), [(40, None), (120, 25.0)])
def test_mode_sums_equal_the_sum_over_triples(n, reach):
    """Every triple of listed pairs by mode sums, against the list of triples: E, its gradient
    and W to rounding (all pairs listed, and a neighbour list)."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(n)
    z = _crowd_z(n, 6.0, rng)
    a = rng.uniform(0.8, 1.0, n)
    Q = 0.05 * (rng.normal(size=n) + 1j * rng.normal(size=n))
    if reach is None:
        i, j = _all(n)
    else:
        i, j = cKDTree(np.column_stack([z.real, z.imag])).query_pairs(reach, output_type="ndarray").T
    ci, cj, ck = tb.triples(n, i, j)
    E1, g1, W1, _ = tb.energy(z, a, Q, ci, cj, ck)
    E2, g2, W2, tail = tb.mode_sums(z, a, Q, i, j)
    assert abs(E2 - E1) <= 1e-12 * abs(E1) + tail
    assert np.abs(g2 - g1).max() <= 1e-11 * np.abs(g1).max()
    assert np.abs(W2 - W1).max() <= 1e-11 * np.abs(W1).max()


def test_mode_sums_with_fewer_modes_within_their_tail_bound_against_mpmath():
    """Four disks 3.2 to 5 radii apart (the modes fall slowest there): the sum over every mode
    in mpmath (to 80 modes, 30 digits) against mode_sums with each tail budget; the error is
    within the tail bound and the bound is not loose beyond 1e4."""
    import mpmath as mp

    z = np.array([0, 3.2, 1.5 + 3.4j, 4.6 + 2.1j])
    a = np.array([1.0, 1.0, 0.9, 1.0])
    Q = np.array([0.08, -0.05 + 0.03j, 0.06j, 0.04 - 0.02j])
    n = len(z)
    i, j = _all(n)
    with mp.workdps(30):
        exact = mp.mpf(0)
        for c in range(n):
            for k1, k2 in itertools.permutations([x for x in range(n) if x != c], 2):
                dij = mp.mpc(z[c]) - mp.mpc(z[k1])
                dki = mp.mpc(z[k2]) - mp.mpc(z[c])
                pref = mp.conj(mp.mpc(Q[k2])) * mp.mpc(Q[k1]) * mp.mpf(a[k1]) ** 2 * mp.mpf(a[k2]) ** 2
                for m in range(2, 81):
                    cm = mp.pi * (-1) ** m * m * (m + 1) ** 2
                    geo = mp.conj(dij) ** -(m + 2) * dki ** -(m + 2)
                    exact += mp.re(cm * mp.mpf(a[c]) ** (2 * m) * pref * geo)
        exact = float(exact)
    for budget in (0.0, 1e-9, 1e-6, 1e-4):
        E, _, _, tail = tb.mode_sums(z, a, Q, i, j, budget)
        assert abs(E - exact) <= tail
        assert tail <= max(budget, 1e4 * abs(E - exact), 1e-15 * abs(exact))


def test_mode_sums_less_the_triples_inside_clusters():
    """What the compiler subtracts for clusters solved whole: the mode sums less the listed
    triples inside a group equal the sum over the triples not all in one group."""
    from scipy.spatial import cKDTree

    from capsym.scene.compile import _labels, _listed_inside

    rng = np.random.default_rng(3)
    n = 40
    z = _crowd_z(n, 6.0, rng)
    a, Q = np.ones(n), 0.05 * (rng.normal(size=n) + 1j * rng.normal(size=n))
    i, j = cKDTree(np.column_stack([z.real, z.imag])).query_pairs(20.0, output_type="ndarray").T
    groups = [[0, 3, 5, 7, 9, 12], [2, 4, 11]]
    label = _labels(n, groups)
    ci, cj, ck = tb.triples(n, i, j)
    outside = ~((label[ci] == label[cj]) & (label[ci] == label[ck]))
    assert not outside.all()
    expected = tb.energy(z, a, Q, ci[outside], cj[outside], ck[outside])[0]
    E, _, _, tail = tb.mode_sums(z, a, Q, i, j)
    E_in = tb.energy(z, a, Q, *_listed_inside(n, groups, i, j))[0]
    assert abs(E - E_in - expected) <= 1e-12 * abs(expected) + tail
