#!/usr/bin/python3
"""bench_report.py - OUT/report.md (and OUT/cost_error.png with gnuplot) from the benchmark's
results.csv.  Usage: bench_report.py RESULTS.csv OUTDIR QUICK"""
import csv
import math
import os
import platform
import subprocess
import sys

# The peer, run beside ours on this machine (issue 16): DualSPHysics 5.4, CPU, OpenMP, 2 threads,
# the rigid 3-D tank over one roll period.
PEER = [("0.02", 30.5, 4264), ("0.01", 388.0, 8532)]


def sh(cmd):
    try:
        return subprocess.run(cmd, shell=True, capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def num(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return float("nan")


def fmt(x, f="%.3g"):
    return "-" if x != x else f % x


def redone(r):
    """steps taken again under time.step_accept, and those kept above its bound (- before the
    bench recorded them)"""
    a, b = r.get("steps_redone") or "", r.get("steps_over_accept") or ""
    return "%s (%s)" % (a, b) if a else "-"


def err_of(r):
    """the run's error: the worst of the wave height's, the pressure window means' and the
    wall deflection's rms"""
    e = [num(r, "e_W"), num(r, "e_P_rms"), num(r, "e_D")]
    e = [x for x in e if x == x]
    return max(e) if e else float("nan")


def pareto(rows):
    """indices of the runs no other run beats in both wall time and error"""
    pts = [(num(r, "wall_s"), err_of(r), i) for i, r in enumerate(rows)]
    pts = [p for p in pts if p[0] == p[0] and p[1] == p[1]]
    front = []
    for w, e, i in pts:
        if not any((w2 <= w and e2 <= e) and (w2 < w or e2 < e) for w2, e2, _ in pts):
            front.append(i)
    return set(front)


def main(argv):
    if len(argv) != 4:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    rows = list(csv.DictReader(open(argv[1])))
    out, quick = argv[2], argv[3] == "1"
    cpu = sh("lscpu | sed -n 's/^Model name: *//p'") or platform.processor()
    # BENCH_COMMIT: the commit the runs were made on, when the report is remade elsewhere
    commit = os.environ.get("BENCH_COMMIT") or (
        sh("git rev-parse --short HEAD") + (" (modified)" if sh("git status --porcelain -uno -- . ':!bench'") else ""))
    L = []
    L.append("# Benchmark: speed against error%s\n" % (" (QUICK=1)" if quick else ""))
    L.append("Written by `make bench%s` (scripts/bench.sh, scripts/bench_report.py) on %s; %s, %s cores; "
             "commit %s.  Wall times are single runs (the speed rows: medians of `reps`); on a shared machine "
             "compare ratios within one report.\n" % (" QUICK=1" if quick else "", sh("date -u +%Y-%m-%d"), cpu,
                                                       os.cpu_count(), commit))
    L.append("Schemes: **shipped** = the cases as shipped (dt = 1e-4 s, the paper's gamma = 0.01); **large** = the "
             "large-step scheme (`mps.gamma_time = 0.005` s, `mps.shifting = 0.02`, `mps.collision_distance_wall = 0.9`, in 3-D for all fluid particles, `mps.surface_dense = 1`, in 2-D the PPE's compressibility term `mps.acoustic_courant = 8` and the smooth free-surface condition `mps.surface_band = 0.05`, in 3-D the Laplacian radius `mps.re_laplacian = 3.1`; `scripts/large_step.sh`, docs/method.md section 1.6), at "
             "a fixed step or adaptive (velocity Courant 0.2, `time.cfl_accel = 0`, dt_max the spring limit at rest, 0.21 l0 s/m, at most 2e-3 s or 0.2 l0 s/m; with elastic walls at most 1e-3 s and generalized-alpha plates, rho_inf = 0.5; a step whose pressure correction moves a particle more than 0.2 l0 is halved and taken again, `time.step_accept`).  Errors "
             "(scripts/probe_error.py) are against the row named in `ref`, the shipped scheme at the paper's step: "
             "e_W the wave height at W (rms relative to its range), e_P the 10 ms window means of the pressure at "
             "P (rms relative to the largest, and the worst per-period peak), e_D the worst wall deflection at "
             "A-F (rms relative to its largest).  Short runs (QUICK) end before the waves and impacts are "
             "large: their relative errors are of small signals.\n")
    L.append("## Runs\n")
    L.append("| run | status | wall s | steps | dt s | PPE it | particle-steps/s | MB | corrections | escaped | redone (kept above) | e_W | e_P rms | e_P peak | e_D | ref |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    front = pareto(rows)
    for i, r in enumerate(rows):
        dt = "%s..%s" % (fmt(num(r, "dt_min_s")), fmt(num(r, "dt_max_s")))
        L.append("| %s%s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["name"], " *" if i in front else "", r["status"], fmt(num(r, "wall_s"), "%.2f"), r["steps"], dt,
            fmt(num(r, "ppe_iter_mean"), "%.0f"), fmt(num(r, "particle_steps_per_s")), fmt(num(r, "peak_memory_mb"), "%.0f"),
            r["wall_corrections"], r["escaped"], redone(r), fmt(num(r, "e_W")), fmt(num(r, "e_P_rms")), fmt(num(r, "e_P_peak")),
            fmt(num(r, "e_D")), r["ref"] or "-"))
    L.append("\n`*`: on the Pareto front of wall time against error (no other run is both faster and more accurate).\n")
    sweep = [r for r in rows if r["name"].endswith("-3periods")]
    if sweep:
        clean = [r for r in sweep if r["status"] == "ok" and r["wall_corrections"] == "0" and r["escaped"] == "0"
                 and (r.get("steps_over_accept") or "0") == "0"]
        L.append("## Robustness: the large-step scheme over three roll periods\n")
        L.append("%d of %d runs of the rigid 2-D tank (spacings and starts as named) ended ok with no wall-limit "
                 "correction, none escaped and no step kept above `time.step_accept`:\n" % (len(clean), len(sweep)))
        for r in sweep:
            L.append("- %s: %s, %s corrections, %s escaped, %s steps redone (kept above the bound), %s steps (dt %s..%s s), %s s" % (
                r["name"], r["status"], r["wall_corrections"], r["escaped"], redone(r), r["steps"], fmt(num(r, "dt_min_s")),
                fmt(num(r, "dt_max_s")), fmt(num(r, "wall_s"), "%.1f")))
        L.append("")
    steps = [r for r in rows if "-large-adaptive-dt_max=" in r["name"]]
    if steps:
        L.append("## The step's own error: the adaptive step's cap\n")
        L.append("The rigid 3-D tank at l0 = 0.02 m, the large-step scheme at its adaptive step with `time.dt_max` as "
                 "named (the rule, `scripts/large_step.sh run 0.02`, gives 4e-3 s; 2e-3 s was its cap before), against the same scheme at a fixed "
                 "2.5e-4 s: the error of the step alone, without the scheme's against the paper's.\n")
        L.append("| run | wall s | steps | dt s | corrections | e_W | e_P rms | e_P peak |")
        L.append("|---|---|---|---|---|---|---|---|")
        for r in steps:
            L.append("| %s | %s | %s | %s..%s | %s | %s | %s | %s |" % (
                r["name"], fmt(num(r, "wall_s"), "%.2f"), r["steps"], fmt(num(r, "dt_min_s")), fmt(num(r, "dt_max_s")),
                r["wall_corrections"], fmt(num(r, "e_W")), fmt(num(r, "e_P_rms")), fmt(num(r, "e_P_peak"))))
        L.append("")
    L.append("## The shipped defaults\n")
    L.append("The shipped cases keep the paper's scheme at dt = 1e-4 s: it is the paper's method and the reference "
             "every error here is measured against.  The large-step scheme lies on the front (about ten times cheaper "
             "for errors of the size the two schemes differ by at the paper's step, docs/results.md \"Large steps\") "
             "and, with `mps.surface_dense`, holds the rigid 2-D tank at every spacing and start of the full sweep "
             "(0.01-0.004 m, with and without the ramp: no correction, docs/results.md) and the rigid 3-D tank at "
             "0.01 m; it is what `make study` runs by default (`SCHEME=shipped` for the paper's step).  It does not replace the cases' keys: a scheme "
             "change moves every validated number of the shipped cases (docs/results.md), and the elastic walls "
             "need its 1e-3 s cap.\n")

    L.append("## Where the time goes (per cent of the run's wall time)\n")
    ph = ["time_neighbours_s", "time_explicit_s", "time_density_surface_s", "time_ppe_assembly_s", "time_ppe_solve_s",
          "time_correction_s", "time_coupling_s", "time_output_s"]
    L.append("| run | neighbours | explicit | density, surface | PPE assembly | PPE solve | correction | coupling | I/O |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        w = num(r, "wall_s")
        if not w > 0 or int(r["reps"] or 1) > 1:
            continue  # repeated rows: the phases are of the last repeat, not the median
        L.append("| %s | %s |" % (r["name"], " | ".join(fmt(100 * num(r, k) / w, "%.0f") for k in ph)))
    L.append("")

    L.append("## Beside the peer\n")
    L.append("DualSPHysics 5.4 (weakly compressible SPH, CPU, OpenMP, 2 threads), measured on this machine (issue 16): "
             "the rigid 3-D tank over one roll period.\n")
    L.append("| l0 m | peer: wall s (steps) | ours: run | ours: wall s | simulated s | ours, per period s |")
    L.append("|---|---|---|---|---|---|")
    for l0, w, n in PEER:
        for r in rows:
            if r["scene"] == "tank3d" and r["l0_m"] == l0:
                t = num(r, "t_end_s")
                per = num(r, "wall_s") * 1.6312 / t if t > 0 else float("nan")
                L.append("| %s | %.1f (%d) | %s | %s | %s | %s |" % (l0, w, n, r["name"], fmt(num(r, "wall_s"), "%.1f"),
                                                                 fmt(t, "%.3g"), fmt(per, "%.0f")))
    L.append("\nA run shorter than a period is scaled to one (the first 0.4 s is the ramp's gentle start: the scaled "
             "figure is a lower bound).\n")

    pairs = [("hydrostatic2d-1thread", "hydrostatic2d-2threads", "the 2-D hydrostatic column")]
    tl = []
    # the tank's thread rows: one thread and N alternately (scripts/bench.sh pair), the median of
    # the pairs' ratios, so that both counts saw the same load of the shared machine
    label = {"threads-tank3d-l0=0.02": "the rigid 3-D tank at l0 = 0.02 m, one roll period (QUICK: the first 0.4 s)",
            "threads-tank3d-l0=0.01-0.4s": "the rigid 3-D tank at l0 = 0.01 m, the first 0.4 s"}
    try:
        with open(os.path.join(out, "threads.csv")) as f:
            for t in csv.DictReader(f):
                tl.append("- %s (%s particles): %s threads %.2f times faster than 1, the median of %s alternating pairs "
                          "(%.2f-%.2f; medians %.2f s against %.2f s)" % (
                              label.get(t["name"], t["name"]), t["particles"], t["threads"], float(t["ratio_median"]),
                              t["pairs"], float(t["ratio_min"]), float(t["ratio_max"]),
                              float(t["wall_threads_median_s"]), float(t["wall_1thread_median_s"])))
    except (OSError, KeyError, ValueError):
        pass
    for a, b, what in pairs:
        ra = [r for r in rows if r["name"] == a]
        rb = [r for r in rows if r["name"] == b]
        if ra and rb and num(rb[0], "wall_s") > 0:
            tl.append("- %s (%s particles): %s threads %.2f times faster than 1 (%s s against %s s)" % (
                what, ra[0]["particles"], rb[0]["threads"], num(ra[0], "wall_s") / num(rb[0], "wall_s"),
                rb[0]["wall_s"], ra[0]["wall_s"]))
    try:  # scripts/omp_ceiling.c, run by bench.sh: the speedup two threads give simple kernels here
        ce = [l.split() for l in open(os.path.join(out, "ceiling.txt")) if l.strip() and not l.startswith("#")]
        if ce:
            tl.append("- the machine itself (scripts/omp_ceiling.c, medians of 7): 2 threads %s times faster than 1; "
                      "compute: a multiply-add chain without memory traffic; stream: the triad over 3 x 64 MB; gather: "
                      "a CSR product over a 64^3 lattice with the 4.0-l0 sphere as its stencil, the solver's access "
                      "pattern.  The solver cannot scale beyond what its loops' kind gets here" %
                      ", ".join("%s %s" % (c[0], c[3]) for c in ce))
    except OSError:
        pass
    if tl:
        L.append("## Threads\n")
        L += tl
        L.append("")

    # cost against the particle count: log-log slopes between consecutive spacings
    sc = sorted([r for r in rows if r["name"].startswith("tank3d-scaling-l0=") and not r["name"].endswith("thread")
                 and "re_lap" not in r["name"] and r["status"] == "ok"], key=lambda r: num(r, "particles"))
    if len(sc) >= 2:
        L.append("## Cost against the particle count\n")
        L.append("The rigid 3-D tank's first 0.4 s, the large-step scheme at its adaptive step.  The cost of a simulated "
                 "second is the cost of a step times the steps: at a step bound by the velocity Courant number and the "
                 "spring limit (both proportional to l0), the steps of a simulated second grow as 1/l0, N^(1/3) in the "
                 "fluid's count, so cost per simulated second grows at least as N^(4/3) even when a step's cost per "
                 "particle stays constant.  Both slopes are given.  Two counts: N, every particle (in this tank mostly "
                 "the walls' and dummies', which grow as 1/l0^2 with the walls' area), and N_f, the fluid's (1/l0^3); "
                 "the walls no fluid reaches are never solved, the wetted walls' rows grow as 1/l0^2.  The N^(4/3) floor is "
                 "in N_f.\n")
        L.append("| l0 m | particles N | fluid N_f | steps | PPE it | wall s | s per simulated s | us per particle-step "
                 "| slope of s per simulated s, in N | in N_f | slope of s per step, in N |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|")
        prev = None
        for r in sc:
            n, nf, w, st, te = num(r, "particles"), num(r, "fluid_particles"), num(r, "wall_s"), num(r, "steps"), num(r, "t_end_s")
            cps, cst = w / te, w / st
            sl = ("%.2f" % (math.log(cps / prev[0]) / math.log(n / prev[2])),
                  "%.2f" % (math.log(cps / prev[0]) / math.log(nf / prev[3])),
                  "%.2f" % (math.log(cst / prev[1]) / math.log(n / prev[2]))) if prev else ("", "", "")
            L.append("| %s | %d | %d | %d | %s | %.1f | %.1f | %.2f | %s | %s | %s |" % (
                r["l0_m"], n, nf, st, r["ppe_iter_mean"], w, cps, 1e6 * w / (n * st), sl[0], sl[1], sl[2]))
            prev = (cps, cst, n, nf)
        a, b = sc[0], sc[-1]

        def slope(key, cnt):
            return math.log((num(b, "wall_s") / num(b, key)) / (num(a, "wall_s") / num(a, key))) / math.log(num(b, cnt) / num(a, cnt))
        L.append("\nOver the whole range: cost per simulated second as N^%.2f (N_f^%.2f), cost per step as N^%.2f "
                 "(N_f^%.2f).\n" % (slope("t_end_s", "particles"), slope("t_end_s", "fluid_particles"),
                                      slope("steps", "particles"), slope("steps", "fluid_particles")))

    # the error-against-cost plot
    pts = [(num(r, "wall_s"), err_of(r), r["name"], i in front) for i, r in enumerate(rows)]
    pts = [p for p in pts if p[0] > 0 and p[1] > 0]
    if pts and sh("command -v gnuplot"):
        dat = os.path.join(out, "cost_error.dat")
        with open(dat, "w") as f:
            for w, e, n, fr in sorted(pts):
                f.write("%g %g %s %d\n" % (w, e, n, fr))
        with open(os.path.join(out, "front.dat"), "w") as f:
            for w, e, n, fr in sorted(p for p in pts if p[3]):
                f.write("%g %g\n" % (w, e))
        gp = ("set terminal pngcairo size 900,600; set output '%s/cost_error.png'; set logscale xy; "
              "set xlabel 'wall time (s)'; set ylabel 'error: max(e_W, e_P rms, e_D)'; set key top right; "
              "plot '%s' using 1:2 with points pt 7 title 'runs', '' using 1:2:3 with labels offset 0,1 font ',7' notitle, "
              "'%s/front.dat' with linespoints lw 2 title 'Pareto front'" % (out, dat, out))
        subprocess.run(["gnuplot", "-e", gp])
        if os.path.exists(os.path.join(out, "cost_error.png")):
            L.append("## Error against cost\n")
            L.append("![error against wall time](cost_error.png)\n")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
