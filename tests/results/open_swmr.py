"""Opens a results.h5 (also one whose writer was killed) with h5py and prints its whole frames."""
import sys
import h5py
f = h5py.File(sys.argv[1], "r", swmr=len(sys.argv) > 2)
t = f["particles/automata/position/time"]
v = f["particles/automata/pressure/value"]
n = min(t.shape[0], v.shape[0])
assert n >= 1
v[n - 1]  # the last whole frame reads
print(n)
