#!/usr/bin/python3
"""study_report.py - the report of a study (pipelines/study.mk) as Markdown on stdout.

Usage: study_report.py STUDY_DIR PERIOD CASE...
Reads, per case, STUDY_DIR/CASE/run/summary.txt, run/spec.txt, cycles.txt (scripts/cycle_stats.py)
and the plots in STUDY_DIR/plots.  Per case: the run's cost and counters, the pressure peaks per
roll cycle at P, the deflection amplitudes at A-F, the wave height range at W; then the paper's
findings (docs/method.md section 4) checked one by one on the numbers, over the cycles after the
first (the start ramp).  Exit 2 on bad usage."""
import os
import sys


def kv(path):
    out = {}
    if os.path.exists(path):
        for line in open(path):
            if "=" in line and not line.startswith("#"):
                k, v = line.split("=", 1)
                out[k.strip()] = v.strip()
    return out


def spec_value(path, section, key):
    sec = None
    if not os.path.exists(path):
        return None
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if line.startswith("["):
            sec = line.strip("[]").split()[0]
        elif "=" in line and sec == section:
            k, v = line.split("=", 1)
            if k.strip() == key:
                return v.strip()
    return None


def cycles(path):
    if not os.path.exists(path):
        return [], []
    lines = [l.rstrip("\n") for l in open(path) if l.strip()]
    head = lines[0].split()[1:]
    names = [" ".join(head[i:i + 3]) for i in range(0, len(head), 3)]
    rows = [[float(x) for x in l.split()] for l in lines[1:]]
    return names, rows


def main(argv):
    if len(argv) < 4:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    sdir, period, cases = argv[1], float(argv[2]), argv[3:]
    study = os.path.basename(os.path.normpath(sdir))
    print("# Study `%s`\n" % study)
    print("Cases: %s.  Made by `pipelines/study.mk`; every number below is read from the runs' own "
          "files (`<case>/run/summary.txt`, `<case>/cycles.txt`, `<case>/probes.csv`).  ParaView: open "
          "`<case>/vtk/particles.pvd` and `<case>/vtk/structure_<wall>.pvd`.\n" % ", ".join("`%s`" % c for c in cases))
    print("## Runs\n")
    print("| case | dim | l0 (m) | E (MPa) | t_end (s) | steps | dt (s) | wall (s) | particle-steps/s | "
          "PPE it (mean) | wall-limit corrections | escaped | largest deflection (mm) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    info = {}
    stopped = []
    for c in cases:
        s = kv(os.path.join(sdir, c, "run", "summary.txt"))
        sp = os.path.join(sdir, c, "run", "spec.txt")
        dim = spec_value(sp, "case", "dim") or "?"
        l0 = spec_value(sp, "fluid", "spacing") or "?"
        E = spec_value(sp, "structure", "youngs_modulus")
        Es = "%.0f" % (float(E) / 1e6) if E else "rigid"
        wm = ", ".join("%s %.3g" % (k[len("structure_"):-len("_wmax_m")], 1e3 * float(v))
                       for k, v in s.items() if k.startswith("structure_") and k.endswith("_wmax_m")) or "-"
        dt = s.get("dt_min_s", "?") if s.get("dt_min_s") == s.get("dt_max_s") else "%s..%s" % (s.get("dt_min_s"), s.get("dt_max_s"))
        if s.get("status") == "failed":
            stopped.append((c, s.get("t_end_s", "?"), s.get("error", "(no message)")))
        print("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            c, dim, l0, Es, s.get("t_end_s", "?"), s.get("steps", "?"), dt, s.get("wall_s", "?"),
            s.get("particle_steps_per_s", "?"), s.get("ppe_iter_mean", "?"), s.get("wall_corrections", "?"),
            s.get("escaped", "?"), wm))
        names, rows = cycles(os.path.join(sdir, c, "cycles.txt"))
        info[c] = (dim, E, names, rows)
    print()
    for c, t, why in stopped:
        print("**%s stopped at t = %s s**: %s\n" % (c, t, why))
    for c in cases:
        dim, E, names, rows = info[c]
        if not rows:
            print("## %s\n\nno whole roll cycle of %g s yet.\n" % (c, period))
            continue
        print("## %s: per roll cycle (T = %g s)\n" % (c, period))
        print("| cycle | " + " | ".join(names) + " |")
        print("|---|" + "---|" * len(names))
        for r in rows:
            print("| %d | " % r[0] + " | ".join("%.4g" % x for x in r[1:]) + " |")
        print()
    for c in cases:
        path = os.path.join(sdir, c, "impacts", "impacts.csv")
        if not os.path.exists(path):
            continue
        rows = [l.rstrip("\n").split(",") for l in open(path) if l.strip()]
        if len(rows) < 2:
            continue
        print("## %s: impacts at P (`mpsfem-post impacts`)\n" % c)
        print("| " + " | ".join(rows[0]) + " |")
        print("|" + "---|" * len(rows[0]))
        for r in rows[1:]:
            print("| " + " | ".join(r) + " |")
        print()
    for stem, what in (("impacts_P", "impacts at P, overlaid"), ("pressure_P", "pressure at P"), ("wave_W", "wave height at W"),
                       ("deflection_B", "deflection at B"), ("deflection_AF_t", "deflection at A-F"),
                       ("deflection_AF", "largest deflection at A-F")):
        for ext in (".png", ".svg"):
            if os.path.exists(os.path.join(sdir, "plots", stem + ext)):
                print("![%s](plots/%s)\n" % (what, stem + ext))
    walls = sorted(f for f in os.listdir(os.path.join(sdir, "plots")) if f.startswith("wall_") and f[-4:] in (".png", ".svg")) \
        if os.path.isdir(os.path.join(sdir, "plots")) else []
    for f in walls:
        print("![%s](plots/%s)\n" % (f[5:-4].replace("_", " "), f))
    print("## The paper's findings, on these numbers\n")
    print("Over the cycles after the first (the start ramp); a finding needs the cases it compares.\n")

    def mean_after_first(c, label):
        dim, E, names, rows = info[c]
        if label not in names or len(rows) < 2:
            return None
        k = names.index(label) + 1
        v = [r[k] for r in rows[1:]]
        return sum(v) / len(v)

    for dim in ("3", "2"):
        group = [c for c in cases if info[c][0] == dim and info[c][3]]
        if not group:
            continue
        byE = sorted(group, key=lambda c: -(float(info[c][1]) if info[c][1] else 1e30))
        peaks = [(c, mean_after_first(c, "P Pmax Pa")) for c in byE]
        peaks = [(c, p) for c, p in peaks if p is not None]
        if len(peaks) >= 2:
            falls = all(peaks[i + 1][1] <= peaks[i][1] for i in range(len(peaks) - 1))
            print("- %s-D: the pressure peaks at P fall as E falls (paper%s: yes): %s (%s)" % (
                dim, "" if dim == "3" else ", in 3-D", "yes" if falls else "no", ", ".join("%s %.0f Pa" % cp for cp in peaks)))
        for c in group if dim == "3" else []: # the paper's 3-D finding
            if info[c][1] and abs(float(info[c][1]) - 20e6) < 1:
                p = mean_after_first(c, "P Pmax Pa")
                if p is not None:
                    print("- %s-D, E = 20 MPa: peaks at P below 2000 Pa (paper: yes): %s (mean peak %.0f Pa)" % (
                        dim, "yes" if p < 2000 else "no", p))
        waves = [(c, mean_after_first(c, "W range m")) for c in byE]
        waves = [(c, w) for c, w in waves if w is not None]
        if len(waves) >= 2:
            print("- %s-D: the wave height range at W falls from the rigid tank to the softest (paper%s: yes): %s (%s)" % (
                dim, "" if dim == "3" else ", in 3-D", "yes" if waves[-1][1] < waves[0][1] else "no", ", ".join("%s %.3g m" % cw for cw in waves)))
        for c in group:
            amps = [(s, mean_after_first(c, "%s |w|max mm" % s)) for s in "ABCDEF"]
            amps = [(s, a) for s, a in amps if a is not None]
            if amps:
                top = max(amps, key=lambda sa: sa[1])
                want = "B, near the impact (local bulge)" if dim == "3" else \
                    "the middle of the wall, E-F (global bending; Zhang & Wan 2018)"
                print("- %s: the sensor that vibrates most (paper: %s): %s (%s)" % (
                    c, want, top[0], ", ".join("%s %.3g mm" % sa for sa in amps)))
    print("\nThe decay of the vibration after each impact (3-D) and the locality of the bulge are read "
          "from the plots and the ParaView files; they are not checked here.")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
