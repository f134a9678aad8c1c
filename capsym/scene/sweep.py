"""Parameter sweeps of a scene file: every grid point a task, serially or on Dask.

A key names a value of the scene file by its path: ``gamma``, ``interface.psi``,
``particles[1].centre[0]``, ``particles[0].h``.  ``KEY=START:STOP:N`` sets it to N values
from START to STOP (both included); several keys make the grid of all their combinations.
Each point is checked and compiled like the file itself (the same errors).
"""

from __future__ import annotations

import copy
import itertools
import re
from pathlib import Path

import numpy as np
import tomllib

from capsym.scene.model import SceneError

__all__ = ["evaluate", "grid", "parse_set", "sweep"]

_PART = re.compile(r"([A-Za-z_]\w*)((?:\[\d+\])*)")


def parse_set(text: str):
    """(key, values) from "KEY=START:STOP:N"."""
    if "=" not in text:
        raise SceneError(f"--set {text!r}: expected KEY=START:STOP:N")
    key, spec = text.split("=", 1)
    parts = spec.split(":")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3 or count < 1:
            raise ValueError
    except (ValueError, IndexError):
        raise SceneError(f"--set {text!r}: expected KEY=START:STOP:N with N a positive integer") from None
    return key.strip(), np.linspace(start, stop, count)


def _assign(data: dict, key: str, value: float) -> None:
    node, path = data, []
    pieces = key.split(".")
    for n, piece in enumerate(pieces):
        m = _PART.fullmatch(piece)
        if not m:
            raise SceneError(f"--set: {key!r} is not a key of the scene file")
        name, indices = m.group(1), [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
        last = n == len(pieces) - 1
        path.append(piece)
        if not isinstance(node, dict) or name not in node:
            raise SceneError(f"--set: {'.'.join(path)} is not in the scene file")
        if last and not indices:
            node[name] = float(value)
            return
        node_parent, node = node, node[name]
        for k, i in enumerate(indices):
            if not isinstance(node, list) or i >= len(node):
                raise SceneError(f"--set: {'.'.join(path)} has no item [{i}]")
            if last and k == len(indices) - 1:
                node[i] = float(value)
                return
            node = node[i]
        del node_parent


def grid(base: dict, sets):
    """The scene dicts of every combination of the swept values, with the values themselves."""
    keys = [k for k, _ in sets]
    points = []
    for values in itertools.product(*(v for _, v in sets)):
        data = copy.deepcopy(base)
        for k, v in zip(keys, values, strict=True):
            _assign(data, k, v)
        points.append((dict(zip(keys, map(float, values), strict=True)), data))
    return points


def evaluate(data: dict) -> dict:
    """Energy (J, kT) and error bound of one scene dict; a bad point gives its error message."""
    from capsym.scene.compile import compile
    from capsym.scene.toml import from_dict

    try:
        scene = from_dict(data)
        model = compile(scene)
    except SceneError as err:
        return {
            "energy_J": float("nan"),
            "energy_kT": float("nan"),
            "error_bound_J": float("nan"),
            "error": str(err),
        }
    return {
        "energy_J": model.energy(),
        "energy_kT": model.energy_kT(),
        "error_bound_J": model.error_bound,
        "error": "",
    }


def sweep(path, sets, *, scheduler=None, serial=False, client=None):
    """Rows (dicts) of the swept parameters and each point's results.

    ``serial``: in this process.  Otherwise each point is a task on Dask: on ``client``, on
    the scheduler at ``scheduler`` (an address such as tcp://127.0.0.1:8786), or on an
    embedded local cluster of two single-threaded workers on the loopback interface that is
    started and closed here.
    """
    path = Path(path)
    from capsym.scene.toml import read

    read(path)  # the file itself must be valid: its errors name lines
    base = tomllib.loads(path.read_text(encoding="utf-8"))
    points = grid(base, sets)
    datas = [d for _, d in points]
    if serial:
        results = [evaluate(d) for d in datas]
    elif client is not None:
        results = client.gather(client.map(evaluate, datas, pure=False))
    else:
        from dask.distributed import Client

        if scheduler is not None:
            with Client(scheduler) as c:
                results = c.gather(c.map(evaluate, datas, pure=False))
        else:
            with local_cluster() as cluster, Client(cluster) as c:
                results = c.gather(c.map(evaluate, datas, pure=False))
    return [{**p, **r} for (p, _), r in zip(points, results, strict=True)]


def to_csv(rows, path) -> None:
    keys = list(rows[0])
    with open(path, "w", encoding="utf-8") as out:
        out.write(",".join(keys) + "\n")
        for row in rows:
            out.write(
                ",".join(repr(row[k]) if isinstance(row[k], float) else f'"{row[k]}"' for k in keys) + "\n"
            )


def to_parquet(rows, path) -> None:
    """The rows as a Parquet table (needs pyarrow: ``pip install capsym[parquet]``)."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as err:
        raise SceneError(
            "--out: a .parquet file needs pyarrow (pip install 'capsym[parquet]'); use .csv"
        ) from err
    keys = list(rows[0])
    pq.write_table(pa.table({k: [row[k] for row in rows] for k in keys}), path)


def write(rows, path) -> None:
    """CSV, or Parquet when ``path`` ends in .parquet."""
    if str(path).endswith(".parquet"):
        to_parquet(rows, path)
    else:
        to_csv(rows, path)


def plot(rows, sets, path) -> None:
    """The energy (kT) with its error bound against the first swept key (one line for each
    value of the others) to an image file."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    key = sets[0][0]
    others = [k for k, *_ in sets[1:]]
    fig, ax = plt.subplots(figsize=(6, 4))
    groups = {}
    for row in rows:
        groups.setdefault(tuple(row[k] for k in others), []).append(row)
    for label, group in groups.items():
        x = [r[key] for r in group]
        kT = group[0]["energy_kT"] / group[0]["energy_J"] if group[0]["energy_J"] else 1.0
        y = [r["energy_kT"] for r in group]
        err = [r["error_bound_J"] * kT for r in group]
        name = ", ".join(f"{k} = {v:.3g}" for k, v in zip(others, label, strict=True)) or None
        ax.errorbar(x, y, yerr=err, marker="o", label=name)
    ax.set_xlabel(key)
    ax.set_ylabel("interaction energy (kT)")
    if others:
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def local_cluster():
    """The embedded cluster: two single-threaded workers in this process, on the loopback interface only."""
    from dask.distributed import LocalCluster

    return LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=False,
        protocol="tcp://",
        host="127.0.0.1",
        dashboard_address=None,
    )
