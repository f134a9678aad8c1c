"""The scene command line, the examples, and sweeps on a local Dask cluster."""

import json
from pathlib import Path

import numpy as np
import pytest

from capsym.cli import main
from capsym.scene import Scene, compile
from capsym.scene.sweep import parse_set, sweep

EXAMPLES = sorted((Path(__file__).parent.parent / "examples").glob("*.toml"))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_every_example_compiles_within_its_tolerance(path, capsys):
    assert main(["scene", "energy", "--json", str(path)]) == 0
    out = json.loads(capsys.readouterr().out)
    scene = Scene.from_toml(path)
    assert len(out["forces_N"]) == len(scene.particles)
    assert 0 <= out["error_bound_J"] <= scene.tol * abs(out["energy_J"]) * 1.001
    assert main(["scene", "explain", str(path)]) == 0
    assert "budget" in capsys.readouterr().out


def test_run_writes_the_trajectory_and_plot(tmp_path, capsys):
    path = next(p for p in EXAMPLES if p.stem == "pair_of_disks")
    out, plot = tmp_path / "traj.csv", tmp_path / "traj.png"
    args = [
        "scene",
        "run",
        str(path),
        "--time",
        "50",
        "--points",
        "5",
        "--out",
        str(out),
        "--plot",
        str(plot),
        "--quiet",
    ]
    assert main(args) == 0
    assert "stopped:" in capsys.readouterr().out
    rows = out.read_text().splitlines()
    assert rows[0] == "t_s,particle,x_m,y_m,angle_rad,energy_J" and len(rows) > 4
    assert plot.stat().st_size > 1000


def test_errors_are_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[particles]]\nshape = "circle"\ncentre = [0, 0]\nradius = -1\n')
    assert main(["scene", "energy", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "particles[0].radius (line 4)" in err


def test_sweep_on_dask_equals_serial(tmp_path):
    from dask.distributed import Client

    from capsym.scene.sweep import local_cluster

    path = next(p for p in EXAMPLES if p.stem == "pair_of_disks")
    sets = [parse_set("particles[1].centre[0]=3e-5:8e-5:4"), parse_set("particles[0].alpha=0:0.6:2")]
    serial = sweep(path, sets, serial=True)
    with local_cluster() as cluster, Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        assert client.scheduler.address.startswith("tcp://127.0.0.1:")  # loopback only
        parallel = sweep(path, sets, client=client)
    assert serial == parallel and len(serial) == 8
    assert sweep(path, sets[:1]) == sweep(path, sets[:1], serial=True)  # the embedded local cluster
    # each point is the scene itself with the value set
    scene = Scene.from_toml(path)
    r = serial[0]["particles[1].centre[0]"]
    moved = scene.moved([(0.0, 0.0), (r, 0.0)], [0.0, 0.0])
    assert serial[0]["energy_J"] == pytest.approx(compile(moved).energy(), rel=1e-9)
    energies = [row["energy_J"] for row in serial if row["particles[0].alpha"] == 0.0]
    assert np.all(np.diff(energies) > 0)  # the attraction weakens with distance


def test_sweep_command_serial(tmp_path, capsys):
    path = next(p for p in EXAMPLES if p.stem == "pair_of_disks")
    out = tmp_path / "sweep.csv"
    assert (
        main(["scene", "sweep", str(path), "--set", "gamma=0.05:0.07:3", "--serial", "--out", str(out)]) == 0
    )
    rows = out.read_text().splitlines()
    assert rows[0].startswith("gamma,energy_J") and len(rows) == 4
    assert main(["scene", "sweep", str(path), "--set", "nothing=1:2:2", "--serial"]) == 2
    assert "nothing is not in the scene file" in capsys.readouterr().err


def test_sweep_plot_and_parquet(tmp_path, capsys):
    path = next(p for p in EXAMPLES if p.stem == "pair_of_disks")
    png = tmp_path / "sweep.png"
    args = ["scene", "sweep", str(path), "--set", "gamma=0.05:0.07:3", "--serial", "--plot", str(png)]
    assert main(args) == 0 and png.stat().st_size > 1000
    out = tmp_path / "sweep.parquet"
    try:
        import pyarrow.parquet as pq
    except ImportError:  # without the extra: one clear error, not a traceback
        assert main([*args, "--out", str(out)]) == 2
        assert "needs pyarrow" in capsys.readouterr().err
        return
    assert main([*args, "--out", str(out)]) == 0
    table = pq.read_table(out).to_pydict()
    rows = sweep(path, [parse_set("gamma=0.05:0.07:3")], serial=True)
    assert table["energy_J"] == [r["energy_J"] for r in rows] and table["gamma"] == [r["gamma"] for r in rows]
