"""h5py (Debian's python3-h5py) reads a run's results.h5 and checks it against the run's own CSV
files: the last frame equals automata.csv within float32 precision, the history datasets equal
history.csv, the provenance is scene.json, the broken pairs are summary.json's count.
Usage: /usr/bin/python3 check_frames.py RUN_DIR"""
import csv, json, sys
import h5py
import numpy as np

run = sys.argv[1]
f = h5py.File(run + "/results.h5", "r")
assert f.attrs["schema"] == "mca-results", f.attrs["schema"]
assert f.attrs["schema_version"] == 1
scene = json.load(open(run + "/scene.json"))
assert json.loads(f["provenance/scene_json"][()]) == scene, "provenance differs from scene.json"
summary = json.load(open(run + "/summary.json"))

rows = list(csv.DictReader(open(run + "/automata.csv")))
n = len(rows)
part = f["particles/automata"]
assert part["id"].shape == (n,), part["id"].shape
t = part["position/time"][:]
assert abs(t[-1] - summary["final_time"]) <= 1e-12 * summary["final_time"], (t[-1], summary["final_time"])
# Frames every output.frame_interval (end_time/100 by default) and the last one at the end.
interval = scene["output"]["frame_interval"] or scene["solver"]["end_time"] / 100
assert len(t) >= int(summary["final_time"] / interval), (len(t), interval)
assert np.all(np.diff(t) > 0)
# Every element shares the position's step and time (H5MD hard links).
assert part["pressure/time"].id == part["position/time"].id or np.array_equal(part["pressure/time"][:], t)

def col(name):
    return np.array([float(r[name]) for r in rows])

def close(a, b, what):
    # float32 keeps 24 bits: |a - b| <= 2^-23 |b| (plus a floor for the zeros of a field).
    scale = np.max(np.abs(b)) if len(b) else 1.0
    err = np.abs(a.astype(np.float64) - b)
    ok = err <= 2.0 ** -23 * np.abs(b) * 1.01 + 1e-30 + 1e-7 * scale * (np.abs(b) < 1e-6 * scale)
    assert np.all(ok), "%s: %d of %d differ, worst %g" % (what, np.sum(~ok), len(b), np.max(err))

pos = part["position/value"][-1]
vel = part["velocity/value"][-1]
close(pos[:, 0], col("x_m"), "x")
close(pos[:, 1], col("y_m"), "y")
close(vel[:, 0], col("vx_m_s"), "vx")
close(vel[:, 1], col("vy_m_s"), "vy")
close(part["pressure/value"][-1], col("pressure_Pa"), "pressure")
close(part["von_mises/value"][-1], col("von_mises_Pa"), "von Mises")
# automata.csv prints these with 6 and 4 significant digits.
assert np.allclose(part["plastic_strain/value"][-1], col("plastic_strain"), rtol=1e-5, atol=1e-12)
assert np.allclose(part["damage/value"][-1], col("damage"), rtol=1e-3, atol=1e-6)
assert np.all(np.isclose(part["radius"][:], scene["solver"]["automaton_size"] / 2))
bodies = [b.decode() if isinstance(b, bytes) else b for b in part["body"].attrs["names"]]
assert [bodies[b] for b in part["body"][:]] == [r["body"] for r in rows]

# The history datasets are history.csv's columns.
hist = list(csv.DictReader(open(run + "/history.csv")))
cols = [c.decode() if isinstance(c, bytes) else c for c in f["observables"].attrs["columns"]]
assert cols == list(hist[0].keys()), (cols, list(hist[0].keys()))
for c in cols:
    v = f["observables/" + c][:]
    assert len(v) == len(hist), (c, len(v), len(hist))
    ref = np.array([float(r[c]) for r in hist])
    # history.csv prints 9 significant digits (6 for the balance error, a ratio).
    rtol = 5e-6 if c == "energy_balance_error" else 1e-8
    assert np.allclose(v, ref, rtol=rtol, atol=1e-300), c

# Lattice pairs once, and each broken one with the step it broke at.
pairs = f["connectivity/lattice_pairs"][:].reshape(-1, 2)
broken = f["connectivity/broken/pair"][:]
steps = f["connectivity/broken/step"][:]
assert len(broken) == summary["broken_pairs"], (len(broken), summary["broken_pairs"])
assert len(set(broken.tolist())) == len(broken)
assert np.all((steps > 0) & (steps <= summary["steps"]))
assert np.all(np.diff(steps) >= 0)
assert pairs.shape[0] > 0 and np.all(pairs[:, 0] < pairs[:, 1])
print("ok: %d frames of %d automata, %d history rows, %d broken pairs" % (len(t), n, len(hist), len(broken)))
