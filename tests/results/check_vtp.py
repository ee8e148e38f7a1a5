"""VTK's own XML PolyData reader (Debian's python3-vtk9, under /usr/bin/python3) reads the .vtp
files that `mca export --vtp` listed in VTP_DIR/results.pvd; frame 1's and the last frame's
pressure ranges must be h5py's (given on the command line).
Usage: /usr/bin/python3 check_vtp.py VTP_DIR T1 LO1 HI1 T2 LO2 HI2 FRAMES AUTOMATA"""
import sys
import xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

vtp = sys.argv[1]
t1, lo1, hi1, t2, lo2, hi2 = map(float, sys.argv[2:8])
frames, automata = int(sys.argv[8]), int(sys.argv[9])

pvd = ET.parse(vtp + "/results.pvd").getroot()
sets = pvd.findall("./Collection/DataSet")
assert len(sets) == frames, (len(sets), frames)
for k, (t, lo, hi) in ((1, (t1, lo1, hi1)), (frames - 1, (t2, lo2, hi2))):
    assert abs(float(sets[k].get("timestep")) - t) <= 1e-12 * max(t, 1e-12)
    rd = vtkXMLPolyDataReader()
    rd.SetFileName(vtp + "/" + sets[k].get("file"))
    rd.Update()
    assert rd.GetErrorCode() == 0
    pd = rd.GetOutput()
    assert pd.GetNumberOfPoints() == automata and pd.GetNumberOfVerts() == automata
    got = pd.GetPointData().GetArray("pressure").GetRange()
    assert got == (lo, hi), (got, lo, hi)  # float32 both ways: exactly
    v = pd.GetPointData().GetArray("velocity")
    assert v.GetNumberOfComponents() == 3
    for name in ("von_mises", "plastic_strain", "damage", "id", "body", "radius"):
        assert pd.GetPointData().GetArray(name) is not None, name
print("vtp ok")
