"""Scene files: TOML read with ``tomllib``, checked against a flat schema, written back.

The file is data only (nothing in it is evaluated).  SI units throughout: lengths and
heights in m, gamma in N/m, viscosity in Pa s, drags in N s/m and N m s, tol in J (or
relative), angles in radians, temperature in K.  ``inf`` is TOML's infinity.

::

    temperature = 298.15          # K
    gamma = 0.072                 # N/m
    viscosity = 1e-3              # Pa s, each fluid (default drags)
    tol = 1e-6                    # relative unless relative = false (then J)
    relative = true
    closure = "pinned"            # or "paper" (the printed curvature energy)
    wanted = ["energy", "forces", "torques"]

    [interface]                   # omit for a planar interface
    kind = "micropost"            # "planar", "curved" (H0, dc0, axis) or "micropost"
    Rm = 1e-4                     # m
    psi = 0.2                     # rad
    Rring = 1e-2                  # m (default inf)
    lc = inf                      # m (default inf: the logarithmic host)

    [[particles]]
    shape = "circle"              # "circle" (radius), "ellipse" (a, b, angle), "polygon" (vertices, corner_radius)
    centre = [3e-4, 0.0]          # m
    radius = 1e-5                 # m
    h = 2.5e-8                    # quadrupole amplitude h cos 2(phi - alpha) (m); on an ellipse H cos 2 eta
    alpha = 0.0                   # rad
    offset = 0.0                  # a flat part of the contact line (m)
    undulations = [[3, 1e-9, 0.0]]  # further modes [n, amplitude (m), phase (rad)]
    free = true                   # true, false (pinned) or "heave"
    drag = [2e-8, 2e-18]          # N s/m, N m s (give it for every particle or none)
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import tomllib

from capsym.meniscus import Circle, Ellipse, Particle, Polygon, elliptic_quadrupole, quadrupole, undulation
from capsym.meniscus.heights import Constant, EllipticQuadrupole, Undulation, _Sum
from capsym.scene.model import WANTED, Curved, Micropost, Scene, SceneError

__all__ = ["read", "write"]

_TOP = {"temperature", "gamma", "viscosity", "tol", "relative", "closure", "wanted", "interface", "particles"}
_INTERFACE = {
    "planar": set(),
    "curved": {"H0", "dc0", "axis"},
    "micropost": {"Rm", "psi", "Rring", "lc", "Hm", "centre"},
}
_SHAPES = {
    "circle": ({"radius"}, set()),
    "ellipse": ({"a", "b"}, {"angle"}),
    "polygon": ({"vertices", "corner_radius"}, set()),
}
_DATA = {"h", "alpha", "H", "offset", "undulations", "free", "drag", "shape", "centre"}


class _Locator:
    """Line numbers of keys in the text (tomllib reports lines only for syntax errors)."""

    def __init__(self, text):
        self.lines = text.splitlines()

    def line(self, key: str) -> int | None:
        m = re.match(r"(interface|particles)(?:\[(\d+)\])?\.?(\w*)", key)
        table, index, name = (m.group(1), m.group(2), m.group(3)) if m else (None, None, key.split("[")[0])
        seen, inside = -1, table is None
        for n, raw in enumerate(self.lines, 1):
            s = raw.split("#")[0].strip()
            if s.startswith("["):
                header = s.strip("[]").strip()
                if header == "particles":
                    seen += 1
                inside = table is not None and header == table and (index is None or seen == int(index))
                if inside and not name:
                    return n
                continue
            if inside and name and re.match(rf"{re.escape(name)}\s*=", s):
                return n
        return None


def _fail(loc, key, message):
    line = loc.line(key)
    where = f" (line {line})" if line else ""
    raise SceneError(f"{key}{where}: {message}")


def read(path) -> Scene:
    """The scene in the TOML file ``path``; a bad file raises one SceneError naming the key."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise SceneError(f"{path}: cannot read the scene file ({err.strerror})") from err
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SceneError(f"{path}: not valid TOML: {err}") from err
    try:
        return from_dict(data, _Locator(text))
    except SceneError as err:
        raise SceneError(f"{path}: {err}") from None


def _get(loc, table, key, prefix, kind, default=...):
    full = f"{prefix}{key}"
    if key not in table:
        if default is ...:
            _fail(loc, full, f"missing (expected {kind})")
        return default
    value = table[key]
    ok = {
        "number": lambda v: isinstance(v, int | float) and not isinstance(v, bool),
        "boolean": lambda v: isinstance(v, bool),
        "string": lambda v: isinstance(v, str),
        "point": lambda v: (
            isinstance(v, list)
            and len(v) == 2
            and all(isinstance(x, int | float) and not isinstance(x, bool) for x in v)
        ),
        "list": lambda v: isinstance(v, list),
    }[kind]
    if not ok(value):
        _fail(
            loc, full, f"expected {'[x, y] (two numbers)' if kind == 'point' else 'a ' + kind}; got {value!r}"
        )
    return value


def _unknown(loc, table, allowed, prefix):
    for key in table:
        if key not in allowed:
            _fail(loc, f"{prefix}{key}", f"unknown key (expected one of {', '.join(sorted(allowed))})")


def from_dict(data: dict, loc=None) -> Scene:
    """A Scene from the parsed TOML (a dict), checked key by key."""
    loc = loc or _Locator("")
    _unknown(loc, data, _TOP, "")
    top = {}
    for key in ("temperature", "gamma", "viscosity", "tol"):
        if key in data:
            top[key] = _get(loc, data, key, "", "number")
    if "relative" in data:
        top["relative"] = _get(loc, data, "relative", "", "boolean")
    if "closure" in data:
        top["closure"] = _get(loc, data, "closure", "", "string")
    if "wanted" in data:
        wanted = _get(loc, data, "wanted", "", "list")
        for w in wanted:
            if w not in WANTED:
                _fail(loc, "wanted", f"expected some of {', '.join(WANTED)}; got {w!r}")
        top["wanted"] = tuple(wanted)
    interface = _interface(loc, data.get("interface"))
    raw = data.get("particles")
    if raw is None:
        _fail(loc, "particles", "missing (expected at least one [[particles]] table)")
    if not isinstance(raw, list) or not raw or not all(isinstance(p, dict) for p in raw):
        _fail(loc, "particles", "expected one or more [[particles]] tables")
    particles, drags = [], []
    for k, table in enumerate(raw):
        p, d = _particle(loc, table, f"particles[{k}].")
        particles.append(p)
        drags.append(d)
    given = [d is not None for d in drags]
    if any(given) and not all(given):
        k = given.index(False)
        _fail(loc, f"particles[{k}].drag", "missing (give drag for every particle or for none)")
    try:
        return Scene(particles, interface=interface, drag=drags if all(given) else None, **top)
    except SceneError as err:
        key = str(err).split(":")[0]
        _fail(loc, key, str(err)[len(key) + 2 :])


def _interface(loc, table):
    if table is None:
        return None
    if not isinstance(table, dict):
        _fail(loc, "interface", "expected a table [interface]")
    kind = _get(loc, table, "kind", "interface.", "string")
    if kind not in _INTERFACE:
        _fail(loc, "interface.kind", f"expected one of {', '.join(_INTERFACE)}; got {kind!r}")
    _unknown(loc, table, _INTERFACE[kind] | {"kind"}, "interface.")
    if kind == "planar":
        return None
    values = {}
    for key in _INTERFACE[kind]:
        if key in table:
            values[key] = _get(loc, table, key, "interface.", "point" if key == "centre" else "number")
    try:
        if kind == "curved":
            return Curved(**values)
        for key in ("Rm", "psi"):
            if key not in values:
                _fail(loc, f"interface.{key}", "missing (expected a number)")
        return Micropost(**values)
    except SceneError as err:
        key = str(err).split(":")[0]
        _fail(loc, key, str(err)[len(key) + 2 :])


def _particle(loc, table, prefix):
    kind = _get(loc, table, "shape", prefix, "string")
    if kind not in _SHAPES:
        _fail(loc, f"{prefix}shape", f"expected one of {', '.join(_SHAPES)}; got {kind!r}")
    required, optional = _SHAPES[kind]
    _unknown(loc, table, _DATA | required | optional, prefix)
    centre = None if kind == "polygon" else _get(loc, table, "centre", prefix, "point")
    try:
        if kind == "circle":
            radius = _get(loc, table, "radius", prefix, "number")
            if not radius > 0:
                _fail(loc, f"{prefix}radius", f"expected a radius > 0 (m); got {radius}")
            shape = Circle(centre, radius)
        elif kind == "ellipse":
            a, b = (_get(loc, table, k, prefix, "number") for k in ("a", "b"))
            for k, v in (("a", a), ("b", b)):
                if not v > 0:
                    _fail(loc, f"{prefix}{k}", f"expected a semi-axis > 0 (m); got {v}")
            if b > a:
                _fail(loc, f"{prefix}b", f"expected b <= a (a is the major semi-axis); got a={a}, b={b}")
            shape = Ellipse(centre, a, b, _get(loc, table, "angle", prefix, "number", 0.0))
        else:
            if "centre" in table:
                _fail(
                    loc, f"{prefix}centre", "a polygon's centre is its vertices' centroid: give vertices only"
                )
            vertices = _get(loc, table, "vertices", prefix, "list")
            radius = _get(loc, table, "corner_radius", prefix, "number")
            if not radius > 0:
                _fail(loc, f"{prefix}corner_radius", f"expected a radius > 0 (m); got {radius}")
            shape = Polygon(vertices, radius)
    except (TypeError, ValueError) as err:
        if isinstance(err, SceneError):
            raise
        _fail(loc, f"{prefix}shape", str(err))
    parts = []
    offset = _get(loc, table, "offset", prefix, "number", 0.0)
    if offset:
        parts.append(offset)
    if "h" in table:
        parts.append(
            quadrupole(
                _get(loc, table, "h", prefix, "number"), _get(loc, table, "alpha", prefix, "number", 0.0)
            )
        )
    elif "alpha" in table:
        _fail(loc, f"{prefix}alpha", "given without h (the quadrupole's amplitude)")
    if "H" in table:
        if kind != "ellipse":
            _fail(loc, f"{prefix}H", "the elliptic quadrupole H needs an ellipse")
        parts.append(elliptic_quadrupole(_get(loc, table, "H", prefix, "number")))
    for i, mode in enumerate(_get(loc, table, "undulations", prefix, "list", [])):
        key = f"{prefix}undulations[{i}]"
        if not (isinstance(mode, list) and len(mode) == 3 and isinstance(mode[0], int) and mode[0] >= 0):
            _fail(loc, key, f"expected [n, amplitude, phase] with n a whole number >= 0; got {mode!r}")
        if not all(isinstance(x, int | float) and not isinstance(x, bool) for x in mode[1:]):
            _fail(loc, key, f"expected [n, amplitude, phase] with numbers; got {mode!r}")
        parts.append(undulation(mode[0], float(mode[1]), float(mode[2])))
    height = parts[0] if len(parts) == 1 else sum(parts[1:], parts[0]) if parts else 0.0
    free = table.get("free", True)
    if free not in (True, False, "heave"):
        _fail(loc, f"{prefix}free", f'expected true, false or "heave"; got {free!r}')
    drag = None
    if "drag" in table:
        drag = _get(loc, table, "drag", prefix, "point")
        for v in drag:
            if not v > 0:
                _fail(loc, f"{prefix}drag", f"expected two drag coefficients > 0; got {drag!r}")
    return Particle(shape, height, free), drag


def _float(x: float) -> str:
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(float(x))


def _modes(height):
    """(offset, quadrupole (h, alpha) or None, elliptic H or None, other modes) of a Height."""
    parts = height.parts if isinstance(height, _Sum) else (height,)
    offset, quad, H, modes = 0.0, None, None, []
    for p in parts:
        if isinstance(p, _Sum):
            o, q, e, m = _modes(p)
            offset += o
            quad, H = quad or q, H if e is None else e
            modes += m
        elif isinstance(p, Constant):
            offset += p.value
        elif isinstance(p, Undulation) and p.n == 2 and quad is None:
            quad = (p.amplitude, p.phase)
        elif isinstance(p, Undulation):
            modes.append((p.n, p.amplitude, p.phase))
        elif isinstance(p, EllipticQuadrupole) and H is None:
            H = p.H
        else:
            raise SceneError(
                f"particles: contact-line data {p!r} cannot be written to a scene file (give modes)"
            )
    return offset, quad, H, modes


def write(scene: Scene, path=None) -> str:
    """The scene as TOML text (written to ``path`` if given); ``read`` returns an equal scene."""
    out = [
        f"temperature = {_float(scene.temperature)}",
        f"gamma = {_float(scene.gamma)}",
        f"viscosity = {_float(scene.viscosity)}",
        f"tol = {_float(scene.tol)}",
        f"relative = {'true' if scene.relative else 'false'}",
        f'closure = "{scene.closure}"',
        "wanted = [" + ", ".join(f'"{w}"' for w in scene.wanted) + "]",
    ]
    i = scene.interface
    if isinstance(i, Curved):
        out += [
            "",
            "[interface]",
            'kind = "curved"',
            f"H0 = {_float(i.H0)}",
            f"dc0 = {_float(i.dc0)}",
            f"axis = {_float(i.axis)}",
        ]
    elif isinstance(i, Micropost):
        out += ["", "[interface]", 'kind = "micropost"']
        out += [f"{k} = {_float(getattr(i, k))}" for k in ("Rm", "psi", "Rring", "lc", "Hm")]
        out.append(f"centre = [{_float(i.centre[0])}, {_float(i.centre[1])}]")
    drags = scene.drag
    for k, p in enumerate(scene.particles):
        s = p.shape
        out += ["", "[[particles]]"]
        if isinstance(s, Circle):
            out += [
                'shape = "circle"',
                f"centre = [{_float(s.centre[0])}, {_float(s.centre[1])}]",
                f"radius = {_float(s.radius)}",
            ]
        elif isinstance(s, Ellipse):
            out += ['shape = "ellipse"', f"centre = [{_float(s.centre[0])}, {_float(s.centre[1])}]"]
            out += [f"a = {_float(s.a)}", f"b = {_float(s.b)}", f"angle = {_float(s.angle)}"]
        elif isinstance(s, Polygon):
            vertices = ", ".join(f"[{_float(x)}, {_float(y)}]" for x, y in s.vertices)
            out += [
                'shape = "polygon"',
                f"vertices = [{vertices}]",
                f"corner_radius = {_float(s.corner_radius)}",
            ]
        else:
            raise SceneError(f"particles[{k}].shape: a {type(s).__name__} cannot be written to a scene file")
        offset, quad, H, modes = _modes(p.height)
        if quad is not None:
            out += [f"h = {_float(quad[0])}", f"alpha = {_float(quad[1])}"]
        if offset:
            out.append(f"offset = {_float(offset)}")
        if H is not None:
            out.append(f"H = {_float(H)}")
        if modes:
            out.append(
                "undulations = [" + ", ".join(f"[{n}, {_float(a)}, {_float(ph)}]" for n, a, ph in modes) + "]"
            )
        out.append("free = " + ('"heave"' if p.free == "heave" else "true" if p.free else "false"))
        if drags is not None:
            out.append(f"drag = [{_float(drags[k][0])}, {_float(drags[k][1])}]")
    text = "\n".join(out) + "\n"
    if path is not None:
        Path(path).write_text(text, encoding="utf-8")
    return text
