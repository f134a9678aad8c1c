"""What a compiled model chose, as a table or as data."""

from __future__ import annotations

import json

__all__ = ["explain"]


def explain(model, as_dict: bool = False):
    """A text table (or, with ``as_dict``, a JSON-ready dict) of every choice the compiler made."""
    s = model.scene
    data = {
        "particles": len(s.particles),
        "interface": type(s.interface).__name__ if s.interface is not None else "planar",
        "units": {"length scale (m)": model.ell, "energy scale gamma ell^2 (J)": model.unit, "kT (J)": s.kT},
        "tolerance (J)": model.tol_abs,
        "energy (J)": model.energy(),
        "energy (kT)": model.energy_kT(),
        "error bound (J)": model.error_bound,
        "force bound (N)": model.force_bound.tolist(),
        "torque bound (N m)": model.torque_bound.tolist(),
        "force and torque bounds by part (largest over particles)": model.gradient_bounds,
        "budget": model.budget,
        "pairs": model.pairs,
        "host": model.host,
        "clusters": model.clusters,
        "timings": model.timings,
    }
    data = json.loads(json.dumps(data, default=float))
    if as_dict:
        return data
    rows = [
        f"scene: {data['particles']} particles, {data['interface']} interface",
        f"energy {data['energy (J)']:.6e} J = {data['energy (kT)']:.6g} kT, error bound {data['error bound (J)']:.3e} J "
        f"(tolerance {data['tolerance (J)']:.3e} J)",
        f"lengths scaled by {model.ell:.4g} m, energies by gamma ell^2 = {model.unit:.4g} J",
        "",
        "budget            share (J)     spent (J)",
    ]
    for k, v in data["budget"].items():
        rows.append(f"  {k:<14}  {v['share (J)']:.3e}     {v['spent (J)']:.3e}")
    fb, tb = data["force bound (N)"], data["torque bound (N m)"]
    rows += [
        "",
        f"force error bound: largest {max(fb, default=0.0):.3e} N, torque {max(tb, default=0.0):.3e} N m "
        "(per particle in --json; parts marked estimated are not bounds)",
        "  part                                                       force (N)     torque (N m)",
    ]
    for k, v in data["force and torque bounds by part (largest over particles)"].items():
        rows.append(f"  {k:<58} {v['force (N)']:.3e}     {v['torque (N m)']:.3e}")
    rows += ["", "pairs"]
    for k, v in data["pairs"].items():
        rows.append(f"  {k:<32} {v}")
    rows += ["", "host"]
    for k, v in data["host"].items():
        rows.append(f"  {k:<32} {v}")
    if data["clusters"]:
        rows += ["", "cluster solves (capsym.meniscus.solve)"]
        for c in data["clusters"]:
            rows.append(
                f"  particles {c['members']}: energy {c['energy']:.6e}, error {c['error']:.1e}, {c['nodes']} nodes"
            )
    return "\n".join(rows)
