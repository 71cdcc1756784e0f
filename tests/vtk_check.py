#!/usr/bin/python3
"""vtk_check.py - reads the ParaView files of mpsfem-post with VTK's own readers and checks them
against expected numbers given on the command line; prints PASS/FAIL lines like the C tests.
Run with Debian's /usr/bin/python3 (python3-vtk9).  Used by tests/test_post.sh.

  vtk_check.py vtp FILE --points N [--pressure MIN MAX] [--speed MIN MAX] [--type MIN MAX]
                        [--pressure-is-id-plus C]     pressure[k] == id[k] + C at every point
  vtk_check.py vtu FILE --points N --cells M --cell-type T [--deflection MIN MAX]
  vtk_check.py pvd FILE --times T0 T1 ...             each listed file exists, reads, time matches
  vtk_check.py - < CHECKS                             one check per line (VTK is loaded once)
"""
import argparse
import math
import os
import shlex
import sys
import xml.etree.ElementTree as ET

failed = 0


def report(ok, name, why=""):
    global failed
    if ok:
        print("PASS %s" % name)
    else:
        failed += 1
        print("FAIL %s: %s" % (name, why))
    sys.stdout.flush()


def short(path):
    """the last three components of a path: names the file in PASS/FAIL lines"""
    return "/".join(os.path.normpath(path).split(os.sep)[-3:])


def close(got, want, rel=1e-8):
    """expected values come printed with %.9g"""
    return abs(got - want) <= rel * max(abs(want), 1e-300) + 1e-300


try:  # the modules only: "import vtk" loads all of VTK and takes 4 times longer
    from vtkmodules.vtkCommonCore import VTK_DOUBLE, VTK_INT, VTK_SIGNED_CHAR, VTK_STRING
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader
except ImportError as exc:  # make deps installs python3-vtk9
    print("FAIL import vtk: %s (install python3-vtk9; run with /usr/bin/python3)" % exc)
    sys.exit(1)


def values(a):
    """a vtkDataArray as a list of numbers (1 component) or tuples (no numpy needed)"""
    n, c = a.GetNumberOfTuples(), a.GetNumberOfComponents()
    return [a.GetTuple1(k) for k in range(n)] if c == 1 else [a.GetTuple(k) for k in range(n)]


class Errors:
    """collects the reader's error events (VTK prints them too)"""

    def __init__(self, reader):
        self.msgs = []
        reader.AddObserver("ErrorEvent", self.add)

    def add(self, obj, event, data=None):
        self.msgs.append(str(data).strip() if data else event)

    add.CallDataType = VTK_STRING


def read(kind, path):
    reader = vtkXMLPolyDataReader() if kind == "vtp" else vtkXMLUnstructuredGridReader()
    errors = Errors(reader)
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput(), errors.msgs


def check_range(name, arr, want):
    if want is None:
        return
    lo, hi = min(arr), max(arr)
    report(close(lo, want[0]) and close(hi, want[1]), name, "range %.9g .. %.9g, expected %.9g .. %.9g" % (lo, hi, want[0], want[1]))


def point_array(out, name, base, vtktype, ncomp):
    a = out.GetPointData().GetArray(name)
    ok = a is not None and a.GetDataType() == vtktype and a.GetNumberOfComponents() == ncomp
    report(ok, "%s: point array %s (type %d, %d components)" % (base, name, vtktype, ncomp),
           "missing or wrong type/components" if a is None else "type %d, %d components" % (a.GetDataType(), a.GetNumberOfComponents()))
    return values(a) if ok else None


def check_vtp(a):
    base = short(a.file)
    out, errs = read("vtp", a.file)
    n = out.GetNumberOfPoints()
    report(not errs and n == a.points, "%s: read, %d points" % (base, a.points), "errors %s, %d points" % (errs, n))
    if errs or n != a.points:
        return
    report(out.GetNumberOfVerts() == n and out.GetVerts().GetNumberOfConnectivityIds() == n,
           "%s: one vertex cell per point" % base, "%d verts" % out.GetNumberOfVerts())
    pts = out.GetPoints().GetData()
    report(pts.GetDataType() == VTK_DOUBLE, "%s: Float64 points" % base, "type %d" % pts.GetDataType())
    p = point_array(out, "pressure", base, VTK_DOUBLE, 1)
    v = point_array(out, "velocity", base, VTK_DOUBLE, 3)
    t = point_array(out, "type", base, VTK_SIGNED_CHAR, 1)
    s = point_array(out, "surface", base, VTK_SIGNED_CHAR, 1)
    i = point_array(out, "id", base, VTK_INT, 1)
    if n == 0 or p is None or v is None or t is None or s is None or i is None:
        return
    check_range("%s: pressure range" % base, p, a.pressure)
    speed = [math.sqrt(x * x + y * y + z * z) for x, y, z in v]
    check_range("%s: speed range" % base, speed, a.speed)
    check_range("%s: type range" % base, t, a.type)
    report(set(s) <= {0, 1}, "%s: surface flags are 0/1" % base, str(sorted(set(s))))
    report(len(set(i)) == n and min(i) >= 0, "%s: distinct ids" % base, "repeated or negative ids")
    if a.pressure_is_id_plus is not None:
        bad = [k for k in range(n) if p[k] != i[k] + a.pressure_is_id_plus]
        report(not bad, "%s: pressure follows the particle id at every point" % base,
               "%d points differ, first: id %d pressure %.17g" % (len(bad), i[bad[0]], p[bad[0]]) if bad else "")


def check_vtu(a):
    base = short(a.file)
    out, errs = read("vtu", a.file)
    n, m = out.GetNumberOfPoints(), out.GetNumberOfCells()
    report(not errs and n == a.points and m == a.cells, "%s: read, %d points, %d cells" % (base, a.points, a.cells),
           "errors %s, %d points, %d cells" % (errs, n, m))
    if errs or n != a.points or m != a.cells:
        return
    types = {out.GetCellType(k) for k in range(m)}
    report(types == {a.cell_type}, "%s: cell type %d" % (base, a.cell_type), "cell types %s" % sorted(types))
    npc = 4 if a.cell_type == 9 else 2
    ok = all(out.GetCell(k).GetNumberOfPoints() == npc for k in range(m))
    report(ok, "%s: %d nodes per cell" % (base, npc), "wrong node count")
    d = point_array(out, "deflection", base, VTK_DOUBLE, 1)
    if d is not None:
        check_range("%s: deflection range" % base, d, a.deflection)


def check_pvd(a):
    base = short(a.file)
    try:
        root = ET.parse(a.file).getroot()
    except (ET.ParseError, OSError) as exc:
        report(False, "%s: XML" % base, str(exc))
        return
    sets = root.findall("./Collection/DataSet")
    ok = root.tag == "VTKFile" and root.get("type") == "Collection" and len(sets) == len(a.times)
    report(ok, "%s: collection of %d files" % (base, len(a.times)), "type %s, %d data sets" % (root.get("type"), len(sets)))
    if not ok:
        return
    folder = os.path.dirname(a.file)
    for ds, want in zip(sets, a.times):
        f = os.path.join(folder, ds.get("file", ""))
        t = float(ds.get("timestep", "nan"))
        kind = "vtp" if f.endswith(".vtp") else "vtu"
        out, errs = read(kind, f) if os.path.exists(f) else (None, ["missing"])
        tv = out.GetFieldData().GetArray("TimeValue") if not errs else None
        tv = tv.GetTuple1(0) if tv is not None and tv.GetNumberOfTuples() == 1 else float("nan")
        report(close(t, want) and not errs and out.GetNumberOfPoints() > 0 and close(tv, want),
               "%s: %s at t = %.9g readable, TimeValue matches" % (base, ds.get("file"), want),
               "timestep %s, TimeValue %s, errors %s" % (t, tv, errs))


def parser():
    ap = argparse.ArgumentParser(prog="vtk_check.py", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="kind", required=True)
    vp = sub.add_parser("vtp")
    vp.add_argument("file")
    vp.add_argument("--points", type=int, required=True)
    for k in ("pressure", "speed", "type"):
        vp.add_argument("--" + k, type=float, nargs=2)
    vp.add_argument("--pressure-is-id-plus", type=float)
    vu = sub.add_parser("vtu")
    vu.add_argument("file")
    vu.add_argument("--points", type=int, required=True)
    vu.add_argument("--cells", type=int, required=True)
    vu.add_argument("--cell-type", type=int, required=True)
    vu.add_argument("--deflection", type=float, nargs=2)
    pv = sub.add_parser("pvd")
    pv.add_argument("file")
    pv.add_argument("--times", type=float, nargs="+", required=True)
    return ap


def run(args):
    a = parser().parse_args(args)
    {"vtp": check_vtp, "vtu": check_vtu, "pvd": check_pvd}[a.kind](a)


def main():
    if sys.argv[1:] == ["-"]:
        lines = [shlex.split(line) for line in sys.stdin if line.strip()]
        report(bool(lines), "checks given on stdin", "none")
        for args in lines:
            run(args)
    else:
        run(sys.argv[1:])
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
