#!/usr/bin/env python3
"""Writes tests/viewer/run_fixture/: a small run in the format of `sca simulate --out DIR` (the
run-output contract, README "Viewer"), made without the simulator so the viewer can be tested
before and independently of it. The motion is prescribed (open loop, not simulated): Justin goes
from "home" to "arms_crossed" with a smoothstep over 0.1 s at the model's 1 ms cycle. Each row's
pair values come from the real library through the CLI: `sca distance --all` for d of every
pair, `sca cycle --q --qd` for F_rep, damping, action, E_pair, d_ke, d_os of the n_p closest pairs;
F_damp = -c * d_dot (the relative-mode damping force along e).

usage: make_run_fixture.py SCA_BINARY   (run from the repository root)
"""
import json
import subprocess
import sys
from pathlib import Path

sca = sys.argv[1]
model = "models/justin"
out = Path("tests/viewer/run_fixture")
info = json.loads(subprocess.check_output([sca, "info", model, "--json"]))
joints = [j["name"] for j in info["joints"]]


def config_q(name):
    """q of an SRDF <group_state> (joints it does not mention are 0), as the model reader does."""
    import xml.etree.ElementTree as ET
    values = {}
    for state in ET.parse("models/justin/justin.srdf").getroot().iter("group_state"):
        if state.get("name") == name:
            for j in state.iter("joint"):
                values[j.get("name")] = float(j.get("value"))
    return [values.get(j, 0.0) for j in joints]


q0, q1 = config_q("home"), config_q("arms_crossed")
dt, steps = 1e-3, 100
d_start = 0.15


def smooth(s):
    return s * s * (3 - 2 * s)


def dsmooth(s):
    return 6 * s * (1 - s)


rows, traj = [], []
pair_names = []
for k in range(steps + 1):
    s = k / steps
    q = [a + (b - a) * smooth(s) for a, b in zip(q0, q1)]
    qd = [(b - a) * dsmooth(s) / (steps * dt) for a, b in zip(q0, q1)]
    qs = ",".join(f"{v:.9g}" for v in q)
    dist = json.loads(subprocess.check_output([sca, "distance", model, "--q", qs, "--all", "--json"]))
    cyc = json.loads(subprocess.check_output(
        [sca, "cycle", model, "--q", qs, "--qd", ",".join(f"{v:.9g}" for v in qd), "--json"]))
    d_all = {(p["volume_a"], p["volume_b"]): p["distance"] for p in dist["pairs"]}
    field = {(p["volume_a"], p["volume_b"]): p for p in cyc["pairs"]}
    for key, d in d_all.items():
        if d < d_start and key not in pair_names:
            pair_names.append(key)
    rows.append((k * dt, d_all, field))
    traj.append([k * dt] + q)

header = ["time", "kinetic_energy", "field_energy"]
for a, b in pair_names:
    header += [f"{a}|{b}:{f}" for f in ("d", "d_dot", "F_rep", "F_damp", "E_pair", "d_ke", "d_os", "action")]
lines = [",".join(header)]
for t, d_all, field in rows:
    cells = [f"{t:.6g}", "0", "0"]
    for key in pair_names:
        p = field.get(key)
        if p is None:  # not among the n_p closest: no field
            cells += [f"{d_all[key]:.6g}", "0", "0", "0", "0", "0", "0", "outside"]
            continue
        d_dot = p["d_dot_b"] - p["d_dot_a"]
        cells += [f"{p['distance']:.6g}", f"{d_dot:.6g}", f"{p['force']:.6g}", f"{-p['damping'] * d_dot:.6g}",
                  f"{p['e_pair']:.6g}", f"{p['d_ke']:.6g}", f"{p['d_os']:.6g}", p["action"]]
    lines.append(",".join(cells))

out.mkdir(parents=True, exist_ok=True)
stem = "arms_cross_zeta0.7"
(out / f"{stem}.csv").write_text("\n".join(lines) + "\n")
(out / f"{stem}.traj.csv").write_text(
    ",".join(["time"] + joints) + "\n" + "\n".join(",".join(f"{v:.9g}" for v in r) for r in traj) + "\n")
closest = min(((min(d_all[k] for _, d_all, _ in rows), k) for k in pair_names))
summary = {
    "model": info["name"], "model_path": model, "dof": len(joints), "joints": joints,
    "volumes": [v["name"] for v in json.loads(subprocess.check_output([sca, "pose", model, "--json"]))["volumes"]],
    "runs": [{"scenario": "arms_cross", "zeta": 0.7, "csv": f"{stem}.csv", "trajectory": f"{stem}.traj.csv",
              "initial_kinetic_energy": 0.0, "min_distance": closest[0], "min_distance_pair": list(closest[1]),
              "collisions": 0, "brakes_engaged": False, "note": "prescribed motion for the viewer tests, not simulated"}],
}
(out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
print(f"wrote {out}: {len(rows)} rows, {len(pair_names)} pairs")
