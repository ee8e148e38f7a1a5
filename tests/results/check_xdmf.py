"""ParaView's own XDMF reader (Debian's python3-paraview, run with pvpython): XDMFReader opens
RUN_DIR/results.xdmf as a time series and reads the pressure's range at two times, which must be
h5py's range of those frames (given on the command line).
Usage: pvpython check_xdmf.py RUN_DIR T1 LO1 HI1 T2 LO2 HI2 FRAMES AUTOMATA"""
import sys
from paraview.simple import XDMFReader

run = sys.argv[1]
t1, lo1, hi1, t2, lo2, hi2 = map(float, sys.argv[2:8])
frames, automata = int(sys.argv[8]), int(sys.argv[9])

r = XDMFReader(FileNames=[run + "/results.xdmf"])
r.UpdatePipelineInformation()
ts = list(r.TimestepValues)
assert len(ts) == frames, (len(ts), frames)
for t, lo, hi in ((t1, lo1, hi1), (t2, lo2, hi2)):
    r.UpdatePipeline(t)
    info = r.GetDataInformation()
    assert info.GetNumberOfPoints() == automata, info.GetNumberOfPoints()
    got = r.PointData["pressure"].GetRange()
    assert got == (lo, hi), (t, got, lo, hi)  # float32 both ways: exactly
    for name in ("velocity_x", "velocity_y", "von_mises", "plastic_strain", "damage", "body"):
        assert name in r.PointData.keys(), (name, r.PointData.keys())
print("xdmf ok:", len(ts), "times")
