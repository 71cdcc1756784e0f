"""of_front.py - helpers of ref_dambreak_openfoam.sh (OpenFOAM reference for the dam break).

  setup CASEDIR N SIGMA     rewrite a copy of the damBreak tutorial for Martin & Moyce's column
  table OUT.csv CASEDIR...  the surge front of each finished case every 5 ms, as one CSV
"""
import glob
import os
import re
import sys

import numpy as np

A = 0.05715          # column width, m (height 2A), as cases/dambreak2d.spec
LX, LY = 5.6, 2.8    # domain, in A: room for the front to x = 0.32 m


def setup(d, n, sigma):
    dx = A / n
    nx, ny = int(round(LX * n)), int(round(LY * n))
    bm = open(d + "/system/blockMeshDict").read().split("scale")[0]
    geo = dict(L=nx * dx, H=ny * dx, d=dx, nx=nx, ny=ny)
    bm += """scale 1;
vertices ( (0 0 0) (%(L)r 0 0) (%(L)r %(H)r 0) (0 %(H)r 0) (0 0 %(d)r) (%(L)r 0 %(d)r) (%(L)r %(H)r %(d)r) (0 %(H)r %(d)r) );
blocks ( hex (0 1 2 3 4 5 6 7) (%(nx)d %(ny)d 1) simpleGrading (1 1 1) );
edges ();
boundary
(
    leftWall { type wall; faces ( (0 4 7 3) ); }
    rightWall { type wall; faces ( (2 6 5 1) ); }
    lowerWall { type wall; faces ( (1 5 4 0) ); }
    atmosphere { type patch; faces ( (3 7 6 2) ); }
);
mergePatchPairs ();
""" % geo
    open(d + "/system/blockMeshDict", "w").write(bm)
    sf = open(d + "/system/setFieldsDict").read()
    sf = re.sub(r"box\s*\([^)]*\)\s*\([^)]*\);", "box (0 0 -1) (%r %r 1);" % (A, 2 * A), sf)
    open(d + "/system/setFieldsDict", "w").write(sf)
    cd = open(d + "/system/controlDict").read()
    for k, v in [("endTime", "0.19"), ("deltaT", "1e-05"), ("writeControl", "adjustable"), ("writeInterval", "0.005"),
                 ("maxCo", "0.5"), ("maxAlphaCo", "0.5")]:
        cd = re.sub(r"^%s\s+[^;]*;" % k, "%s %s;" % (k, v), cd, flags=re.M)
    cd = re.sub(r"^#sinclude.*$", "", cd, flags=re.M)
    open(d + "/system/controlDict", "w").write(cd)
    tp = open(d + "/constant/transportProperties").read()
    tp = re.sub(r"sigma\s+[^;]*;", "sigma %s;" % sigma, tp)
    tp = re.sub(r"(water\s*\{[^}]*rho\s+)[^;]*;", r"\g<1>998;", tp)
    open(d + "/constant/transportProperties", "w").write(tp)


def front(d):
    n = int(re.search(r"N(\d+)_s", os.path.basename(d)).group(1))
    dx = A / n
    nx, ny = int(round(LX * n)), int(round(LY * n))
    out = []
    for td in glob.glob(d + "/[0-9]*"):
        t = float(os.path.basename(td))
        f = td + "/alpha.water"
        if t == 0 or not os.path.exists(f):
            continue
        m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*\d+\s*\(([^)]*)\)", open(f).read())
        al = np.array(m.group(1).split(), float).reshape(ny, nx)  # blockMesh order: x fastest
        xf = 0.0
        for row in al:
            wet = np.nonzero(row >= 0.5)[0]
            if len(wet) == 0:
                continue
            i = wet.max()
            x = (i + 0.5) * dx
            if i + 1 < nx and row[i] != row[i + 1]:
                x += dx * (row[i] - 0.5) / (row[i] - row[i + 1])
            xf = max(xf, x)
        out.append((t, xf))
    return sorted(out)


def table(path, dirs):
    runs = {os.path.basename(d): dict(front(d)) for d in sorted(dirs)}
    names = sorted(runs, key=lambda s: (-int(re.search(r"N(\d+)", s).group(1)), s))
    times = sorted(set().union(*[set(r) for r in runs.values()]))
    with open(path, "w") as f:
        f.write("# Dam break of cases/dambreak2d.spec (a = 0.05715 m, column 2a high, instant release, dry floor)\n")
        f.write("# by OpenFOAM v1912 interFoam (laminar, VOF, water 998 kg/m^3 nu 1e-6, air 1 kg/m^3 nu 1.48e-5,\n")
        f.write("# no-slip walls, maxCo 0.5); made by scripts/ref_dambreak_openfoam.sh.  Columns: time (s), then the\n")
        f.write("# surge front x (m, farthest water fraction 0.5 crossing) of each run: N cells across the column,\n")
        f.write("# surface tension sigma (N/m).\n")
        f.write("t_s," + ",".join("x_%s" % k for k in names) + "\n")
        for t in times:
            if all(t in runs[k] for k in names):
                f.write("%.6g," % t + ",".join("%.6f" % runs[k][t] for k in names) + "\n")


if __name__ == "__main__":
    if sys.argv[1] == "setup":
        setup(sys.argv[2], int(sys.argv[3]), sys.argv[4])
    elif sys.argv[1] == "table":
        table(sys.argv[2], sys.argv[3:])
