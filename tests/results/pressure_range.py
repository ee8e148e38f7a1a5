"""Prints 'frames automata t1 lo1 hi1 t2 lo2 hi2' of results.h5 (frame 1 and the last), by h5py."""
import sys
import h5py
f = h5py.File(sys.argv[1] + "/results.h5", "r")
p = f["particles/automata/pressure/value"]
t = f["particles/automata/position/time"][:]
a, b = p[1], p[-1]
print(len(t), p.shape[1], repr(t[1]), repr(float(a.min())), repr(float(a.max())), repr(t[-1]), repr(float(b.min())), repr(float(b.max())))
