"""Tracked trajectories around a micropost: reading them, and inferring h_p as experiments do.

A track is a CSV file with a header naming a time column ``t`` and either a distance
column ``L`` (from the post's centre) or positions ``x`` and ``y`` (the post's centre given
separately).  :func:`infer` takes the energy dissipated along the path,
W = mu a C_d times the integral of U dL (U = abs(dL/dt), from a Savitzky-Golay fit to L(t)), and
regresses it on the change of deviatoric curvature X = dc0(L) - dc0(L0):

* paper's closure:  W = gamma pi a^2 (h_p / 2) X;
* pinned closure:   W = gamma pi a^2 h_p X - gamma pi a^4 (dc0^2 - dc0(L0)^2) / 8.

The uncertainty of h_p is a parametric bootstrap: the noise of the positions is estimated
from second differences of L, and the inference is repeated on the smoothed path with fresh
noise of that size.  :func:`loglog_slope` fits L = C (t_c - t)^n, the test of the 1/4 law.

Units: SI (s, m, N/m, Pa s); energies in J (see :mod:`capsym.units` for kT).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from capsym import micropost
from capsym._numeric import Arg

__all__ = ["Fit", "Slope", "Track", "TrackError", "dissipated_energy", "infer", "loglog_slope", "read_track"]

MIN_POINTS = 8
#: the largest track read: a million rows (a few seconds of parsing and fitting at boot=0)
MAX_ROWS = 10**6
#: rows times (bootstrap replicates + 1) beyond which infer refuses before any work:
#: each replicate costs a smoothing and a regression of the whole track
MAX_WORK = 10**7
#: the log-log fit uses at most this many points of a track
SLOPE_POINTS = 20_000


class TrackError(ValueError):
    """A malformed track file; the message names the row (1 = the header)."""


@dataclass(frozen=True)
class Track:
    """Times (increasing) and distances from the post's centre."""

    t: np.ndarray
    L: np.ndarray
    source: str = "<array>"

    def __post_init__(self):
        t, L = np.asarray(self.t, dtype=float), np.asarray(self.L, dtype=float)
        if t.ndim != 1 or t.shape != L.shape:
            raise ValueError("t and L must be 1-d arrays of the same length")
        if t.size < MIN_POINTS:
            raise ValueError(f"a track needs at least {MIN_POINTS} points; got {t.size}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(L))):
            raise ValueError("t and L must be finite")
        if np.any(np.diff(t) <= 0):
            raise ValueError("t must be strictly increasing")
        if np.any(L <= 0):
            raise ValueError("L must be > 0")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "L", L)


def _rows(path: Path, name: str, max_rows: int = MAX_ROWS, why: str = "") -> list[list[str]]:
    """The CSV rows of a UTF-8 text file (a byte-order mark allowed), at most max_rows + 1."""
    if path.is_dir():
        raise TrackError(f"{name}: is a folder, not a CSV file")
    size = path.stat().st_size
    if size > 64 * MAX_ROWS:  # 64 bytes a row is generous for t,x,y
        raise TrackError(f"{name}: {size / 1e6:.0f} MB is too large; a track is at most {MAX_ROWS:,} rows")
    data = path.read_bytes()
    lines = data.count(b"\n") + (not data.endswith(b"\n"))
    if lines - 1 > max_rows:  # before any parsing: a quick, sure overcount of the data rows
        rows_here = sum(1 for line in data.splitlines()[1:] if line.strip())
        if rows_here > max_rows:
            raise TrackError(
                f"{name}: {rows_here:,} data rows, more than {max_rows:,}{why}; thin the track first"
            )
    nul = data.find(b"\0")
    if nul >= 0:
        raise TrackError(f"{name}: a binary file, not CSV text (a NUL byte at offset {nul})")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise TrackError(
            f"{name}, row {line}: not UTF-8 text (byte 0x{data[err.start]:02x} at offset {err.start});"
            " save the file as UTF-8"
        ) from None
    rows = []
    try:
        for row in csv.reader(io.StringIO(text, newline="")):
            rows.append(row)
            if len(rows) > max_rows + 1 and sum(1 for r in rows[1:] if any(c.strip() for c in r)) > max_rows:
                raise TrackError(f"{name}: more than {max_rows:,} data rows{why}; thin the track first")
    except csv.Error as err:
        raise TrackError(f"{name}, row {len(rows) + 1}: {err}") from None
    return rows


def read_track(path, *, centre=(0.0, 0.0), max_rows: int = MAX_ROWS, why: str = "") -> Track:
    """Read a track from CSV (header ``t,L`` or ``t,x,y``; extra columns are ignored).

    The file is UTF-8 text, with or without a byte-order mark, of at most
    :data:`MAX_ROWS` data rows (or ``max_rows``, checked before parsing; ``why`` is said
    with it).  Raises :class:`TrackError` naming the row for a missing
    column, an empty or non-numeric cell, a non-finite value, a non-positive distance, a
    time not after the previous one, text that is not UTF-8, or too few rows, and for a
    binary file or a folder.
    """
    path = Path(path)
    name = str(path)
    rows = _rows(path, name, min(int(max_rows), MAX_ROWS), why)
    if not rows or not any(cell.strip() for cell in rows[0]):
        raise TrackError(f"{name}, row 1: no header (expected columns t and L, or t, x and y)")
    header = [cell.strip() for cell in rows[0]]
    index = {col: i for i, col in enumerate(header)}
    if "t" not in index:
        raise TrackError(f"{name}, row 1: no column 't' (header: {', '.join(header)})")
    if "L" in index:
        cols = ["t", "L"]
    elif "x" in index and "y" in index:
        cols = ["t", "x", "y"]
    else:
        raise TrackError(
            f"{name}, row 1: need a column 'L', or columns 'x' and 'y' (header: {', '.join(header)})"
        )
    values: list[list[float]] = []
    for number, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue  # blank line
        parsed = []
        for col in cols:
            i = index[col]
            if i >= len(row) or not row[i].strip():
                raise TrackError(f"{name}, row {number}: column '{col}' is empty")
            try:
                value = float(row[i])
            except ValueError:
                raise TrackError(
                    f"{name}, row {number}: column '{col}' is not a number: {row[i]!r}"
                ) from None
            if not math.isfinite(value):
                raise TrackError(f"{name}, row {number}: column '{col}' is not finite: {row[i]!r}")
            parsed.append(value)
        if values and parsed[0] <= values[-1][0]:
            what = "repeats" if parsed[0] == values[-1][0] else "is before"
            raise TrackError(
                f"{name}, row {number}: time {parsed[0]:g} {what} the previous row's; times must increase"
            )
        if cols[1] == "L" and parsed[1] <= 0:
            raise TrackError(f"{name}, row {number}: L must be > 0; got {parsed[1]:g}")
        values.append(parsed)
    if len(values) < MIN_POINTS:
        raise TrackError(f"{name}: {len(values)} data rows; a track needs at least {MIN_POINTS}")
    data = np.array(values)
    if cols[1] == "L":
        L = data[:, 1]
    else:
        L = np.hypot(data[:, 1] - centre[0], data[:, 2] - centre[1])
        if np.any(L <= 0):
            bad = int(np.flatnonzero(L <= 0)[0])
            raise TrackError(f"{name}: the point of data row {bad + 2} is at the post's centre")
    return Track(data[:, 0], L, name)


def _odd(w: int, n: int) -> int:
    return min(w if w % 2 else w + 1, n if n % 2 else n - 1)


#: the window search tries at most this many windows (geometrically spaced beyond)
_CANDIDATES = 64
#: above this many multiply-adds a filter is done by FFT rather than directly
_DIRECT = 2 * 10**7


def _filter(L: np.ndarray, w: int, deriv: int = 0, delta: float = 1.0) -> np.ndarray:
    """scipy's cubic Savitzky-Golay filter (mode "interp"), by FFT for long tracks and windows."""
    from scipy.signal import fftconvolve, savgol_coeffs, savgol_filter

    n = L.size
    if n * w <= _DIRECT:
        return savgol_filter(L, w, 3, deriv=deriv, delta=delta)
    out = fftconvolve(L, savgol_coeffs(w, 3, deriv=deriv, delta=delta), mode="same")
    half = w // 2
    for start, stop in ((0, half), (n - half, n)):  # the edges: a cubic fitted to the end window
        begin = 0 if start == 0 else n - w
        fit = np.polynomial.polynomial.polyfit(np.arange(w), L[begin : begin + w], 3)
        fit = np.polynomial.polynomial.polyder(fit, deriv) / delta**deriv if deriv else fit
        out[start:stop] = np.polynomial.polynomial.polyval(np.arange(start - begin, stop - begin), fit)
    return out


def _window(L: np.ndarray, window: int | None) -> int:
    """The given window, or the widest (up to n/4) whose residuals are what the noise explains.

    A window too wide for the path's curvature leaves residuals larger than the noise
    (estimated from second differences); that bias is invisible to the bootstrap, so such
    windows are not taken.  Every odd window from 9 is tried, or for long tracks
    :data:`_CANDIDATES` of them spaced geometrically.
    """
    n = L.size
    if window is not None:
        w = _odd(int(window), n)
        if w < 5:
            raise ValueError("window must be >= 5 points")
        return w
    sigma = _noise(L)
    best = _odd(7, n)
    widest = max(9, n // 4)
    if (widest - 9) // 2 + 1 <= _CANDIDATES:
        candidates = range(9, widest + 1, 2)
    else:
        candidates = sorted({_odd(int(w), n) for w in np.geomspace(9, widest, _CANDIDATES)})
    scale = 1e-12 * float(np.max(np.abs(L)))
    for w in candidates:
        w = _odd(w, n)
        residual = L - _filter(L, w)
        expected = sigma * math.sqrt(max(w - 4, 1) / w)
        if math.sqrt(float(np.mean(residual**2))) <= 1.3 * expected + scale:
            best = w
    return best


def _uniform(t: np.ndarray) -> bool:
    dt = np.diff(t)
    return not np.ptp(dt) > 1e-6 * np.mean(dt)


def _smooth(track: Track, window: int | None):
    """Smoothed L and U = -dL/dt (Savitzky-Golay, cubic, for uniform sampling; else raw)."""
    if not _uniform(track.t):
        return track.L, -np.gradient(track.L, track.t)
    w = _window(track.L, window)
    L = _filter(track.L, w)
    U = -_filter(track.L, w, deriv=1, delta=float(np.mean(np.diff(track.t))))
    return L, U


def dissipated_energy(track: Track, *, a, mu, Cd, window=None) -> np.ndarray:
    """Energy dissipated by drag from the first point: mu a C_d times the integral of U^2 dt
    (= the integral of U abs(dL)), J for SI inputs; one value per point, starting at 0."""
    from scipy.integrate import cumulative_trapezoid

    for n, v in (("a", a), ("mu", mu), ("Cd", Cd)):
        Arg(0.0, lo_open=True).validate(n, v, False)
    _, U = _smooth(track, window)
    return float(mu) * float(a) * float(Cd) * cumulative_trapezoid(U**2, track.t, initial=0.0)


@dataclass(frozen=True)
class Slope:
    """A fit L = C (t_c - t)^n: the exponent, its standard error, t_c and C."""

    n: float
    n_err: float
    tc: float
    C: float


def loglog_slope(track: Track) -> Slope:
    """Fit L = C (t_c - t)^n by least squares (t_c free), starting from the L^4-linear fit.

    The paper's law predicts n = 1/4 against t_c, the time at which it extrapolates to L = 0.
    A track longer than :data:`SLOPE_POINTS` is fitted on that many evenly spaced points
    (the standard error is then that of the subsample, an upper estimate).  Raises
    ValueError if the fit does not converge or its uncertainty cannot be estimated.
    """
    import warnings

    from scipy.optimize import OptimizeWarning, curve_fit

    step = max(1, -(-track.t.size // SLOPE_POINTS))
    t, L = track.t[::step], track.L[::step]
    with np.errstate(all="ignore"):
        slope, intercept = np.polyfit(t, L**4, 1)  # L^4 = 4B (t_c - t)
    if not slope * np.ptp(t) < -1e-8 * float(np.max(L**4)):  # beyond the rounding of a flat track
        raise ValueError("the track does not approach the post (L^4 does not decrease)")
    if slope >= 0:
        raise ValueError("the track does not approach the post (L^4 does not decrease)")
    tc0 = -intercept / slope
    tc0 = max(tc0, t[-1] + 1e-3 * np.ptp(t))

    def model(tt, n, tc, logC):
        return np.exp(logC) * np.clip(tc - tt, 1e-300, None) ** n

    p0 = (0.25, tc0, math.log(L[0] / (tc0 - t[0]) ** 0.25))
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("error", OptimizeWarning)
            params, cov = curve_fit(model, t, L, p0=p0, maxfev=20000)
    except (RuntimeError, OptimizeWarning, ValueError) as err:
        raise ValueError(f"the log-log fit L = C (t_c - t)^n failed: {err}") from None
    n_err = math.sqrt(cov[0, 0]) if cov[0, 0] >= 0 else math.nan
    if not all(math.isfinite(x) for x in (*params, n_err)):
        raise ValueError("the log-log fit L = C (t_c - t)^n has no finite estimate or uncertainty")
    return Slope(float(params[0]), float(n_err), float(params[1]), float(math.exp(params[2])))


@dataclass(frozen=True)
class Fit:
    """h_p inferred under each closure, with bootstrap standard errors, and the evidence."""

    h_pinned: float
    h_pinned_err: float
    h_paper: float
    h_paper_err: float
    noise: float
    X: np.ndarray = field(repr=False)
    W: np.ndarray = field(repr=False)
    linearity: float = 0.0  # R^2 of W against X

    def summary(self) -> str:
        return (
            f"h_p (pinned closure) = {self.h_pinned:.4g} +- {self.h_pinned_err:.2g}\n"
            f"h_p (paper's closure) = {self.h_paper:.4g} +- {self.h_paper_err:.2g}\n"
            f"position noise = {self.noise:.2g}; R^2 of W against X = {self.linearity:.4f}"
        )


def _estimate(track, host, a, gamma, mu, Cd, window):
    dc0 = micropost.deviatoric_curvature(track.L, **host)
    X = dc0 - dc0[0]
    xx = float(np.dot(X, X))
    if not xx > 0:
        raise ValueError(
            "the deviatoric curvature does not change along the track (psi = 0, or L constant):"
            " h_p cannot be inferred"
        )
    W = dissipated_energy(track, a=a, mu=mu, Cd=Cd, window=window)
    scale = math.pi * float(gamma) * float(a) ** 2
    h_paper = 2 * float(np.dot(W, X)) / xx / scale
    pinning = math.pi * float(gamma) * float(a) ** 4 * (dc0**2 - dc0[0] ** 2) / 8
    h_pinned = float(np.dot(W + pinning, X)) / xx / scale
    if not (math.isfinite(h_paper) and math.isfinite(h_pinned)):
        raise ValueError("h_p is not representable in float64 for this track and scene; check the units (SI)")
    return h_pinned, h_paper, X, W


def _noise(L: np.ndarray) -> float:
    second = np.diff(L, 2)
    return float(1.4826 * np.median(np.abs(second - np.median(second))) / math.sqrt(6))


def infer(
    track: Track,
    *,
    a,
    gamma,
    mu,
    Cd,
    Rm,
    psi,
    Hm=0.0,
    Rring=math.inf,
    lc=math.inf,
    window=None,
    boot=100,
    seed=0,
) -> Fit:
    """Infer the quadrupole amplitude h_p from a track, under both closures.

    Examples
    --------
    >>> import numpy as np
    >>> from capsym.migration import trajectory
    >>> kw = dict(a=5e-6, gamma=0.05, mu=3e-3, Cd=10.0, Rm=1e-4, psi=0.28)
    >>> path = trajectory(np.linspace(0, 400, 200), L0=6e-4, h=25e-9, closure="paper", **kw)
    >>> fit = infer(Track(path.t, path.L), boot=0, **kw)
    >>> bool(abs(fit.h_paper / 25e-9 - 1) < 0.01)
    True
    """
    host = {"Rm": Rm, "psi": psi, "Hm": Hm, "Rring": Rring, "lc": lc}
    a, gamma, mu, Cd, Rm = (
        float(Arg(0.0, lo_open=True).validate(n, v, False))
        for n, v in (("a", a), ("gamma", gamma), ("mu", mu), ("Cd", Cd), ("Rm", Rm))
    )
    boot = int(Arg(0, 10**4, integer=True).validate("boot", boot, False))
    if track.t.size * (boot + 1) > MAX_WORK:
        raise ValueError(
            f"{track.t.size:,} points with {boot} bootstrap replicates is beyond {MAX_WORK:.0e} point-fits;"
            f" use at most {max(0, MAX_WORK // track.t.size - 1)} replicates (--boot) or thin the track"
        )
    if np.any(track.L < Rm):
        raise ValueError("the track enters the post (L < Rm)")
    # the smoothing window is chosen once, from the data: the replicates reuse it
    window = _window(track.L, window) if _uniform(track.t) else window
    h_pinned, h_paper, X, W = _estimate(track, host, a, gamma, mu, Cd, window)
    residual = W - np.polyval(np.polyfit(X, W, 1), X)
    spread_W = float(np.sum((W - W.mean()) ** 2))
    linearity = 1 - float(np.sum(residual**2)) / spread_W if spread_W > 0 else 0.0
    noise = _noise(track.L)
    smooth, _ = _smooth(track, window)
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(boot):
        fake = Track(track.t, np.abs(smooth + rng.normal(0.0, noise, smooth.size)) + 1e-300)
        draws.append(_estimate(fake, host, a, gamma, mu, Cd, window)[:2])
    if len(draws) < 2:
        return Fit(h_pinned, math.nan, h_paper, math.nan, noise, X, W, linearity)
    draws = np.array(draws)
    # Noise adds to U^2 on average, so W and h_p are biased up; the replicates, noisy
    # copies of the smoothed path, measure that bias against the smoothed path itself.
    clean = np.array(_estimate(Track(track.t, smooth), host, a, gamma, mu, Cd, window)[:2])
    bias = draws.mean(axis=0) - clean
    spread = draws.std(axis=0, ddof=1)
    return Fit(
        h_pinned - float(bias[0]),
        float(spread[0]),
        h_paper - float(bias[1]),
        float(spread[1]),
        noise,
        X,
        W,
        linearity,
    )
