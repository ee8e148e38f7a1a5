"""ParaView's own readers (Debian's paraview / python3-paraview, run with pvpython): XDMFReader
opens RUN_DIR/results.xdmf as a time series and reads the pressure's range at two times, which must
equal h5py's range of those frames (given on the command line); vtkXMLPolyDataReader reads the
exported .vtp files listed in VTP_DIR/results.pvd.
Usage: pvpython check_paraview.py RUN_DIR VTP_DIR T1 LO1 HI1 T2 LO2 HI2 FRAMES AUTOMATA"""
import sys
from paraview.simple import XDMFReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
import xml.etree.ElementTree as ET

run, vtp = sys.argv[1], sys.argv[2]
t1, lo1, hi1, t2, lo2, hi2 = map(float, sys.argv[3:9])
frames, automata = int(sys.argv[9]), int(sys.argv[10])

r = XDMFReader(FileNames=[run + "/results.xdmf"])
r.UpdatePipelineInformation()
ts = list(r.TimestepValues)
assert len(ts) == frames, (len(ts), frames)
for t, lo, hi in ((t1, lo1, hi1), (t2, lo2, hi2)):
    r.UpdatePipeline(t)
    info = r.GetDataInformation()
    assert info.GetNumberOfPoints() == automata, info.GetNumberOfPoints()
    got = r.PointData["pressure"].GetRange()
    assert abs(got[0] - lo) <= 1e-6 * max(abs(lo), 1) and abs(got[1] - hi) <= 1e-6 * max(abs(hi), 1), (t, got, lo, hi)
    for name in ("velocity_x", "velocity_y", "von_mises", "plastic_strain", "damage", "body"):
        assert name in r.PointData.keys(), (name, r.PointData.keys())
print("xdmf ok:", len(ts), "times")

pvd = ET.parse(vtp + "/results.pvd").getroot()
sets = pvd.findall("./Collection/DataSet")
assert len(sets) == frames, (len(sets), frames)
for k, (t, lo, hi) in ((1, (t1, lo1, hi1)), (frames - 1, (t2, lo2, hi2))):
    assert abs(float(sets[k].get("timestep")) - t) <= 1e-12 * max(t, 1e-12)
    rd = vtkXMLPolyDataReader()
    rd.SetFileName(vtp + "/" + sets[k].get("file"))
    rd.Update()
    pd = rd.GetOutput()
    assert rd.GetErrorCode() == 0
    assert pd.GetNumberOfPoints() == automata and pd.GetNumberOfVerts() == automata
    got = pd.GetPointData().GetArray("pressure").GetRange()
    assert abs(got[0] - lo) <= 1e-6 * max(abs(lo), 1) and abs(got[1] - hi) <= 1e-6 * max(abs(hi), 1), (got, lo, hi)
    assert pd.GetPointData().GetArray("velocity").GetNumberOfComponents() == 3
print("vtp ok")
