#!/usr/bin/python3
"""study_report.py - the report of a study (pipelines/study.mk) as Markdown on stdout.

Usage: study_report.py STUDY_DIR PERIOD CASE...
Reads, per case, STUDY_DIR/CASE/run/summary.txt, run/spec.txt, cycles.txt (scripts/cycle_stats.py),
probes.csv and the plots in STUDY_DIR/plots.  Per case: the run's cost and counters, the pressure
peaks per roll cycle at P (the largest sample and the largest 10 ms mean), the deflection amplitudes at A-F, the wave height range at W; then the paper's
findings (docs/method.md section 4) checked one by one on the numbers, over the cycles after the
first (the start ramp); last, per dimension, the peaks at P against the averaging window (1-50 ms)
and whether they fall with E at each.  Exit 2 on bad usage."""
import bisect
import math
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


def linear_beyond_thickness(spec_path, summary):
    """a note when a linear (membrane = no) wall's largest deflection exceeds its thickness, where
    the linear plate overstates it (docs/results.md, "Berger's membrane in the 3-D walls"); None
    otherwise"""
    E, t = spec_value(spec_path, "structure", "youngs_modulus"), spec_value(spec_path, "structure", "thickness")
    if not E or not t or spec_value(spec_path, "structure", "membrane") == "yes":
        return None
    w = [float(v) for k, v in summary.items() if k.startswith("structure_") and k.endswith("_wmax_m")]
    if not w or not max(w) > float(t):
        return None
    return ("the linear walls deflect by up to %.1f thicknesses (%.3g mm on %.3g mm), where a linear plate "
            "overstates the deflection: at 20 MPa Berger's walls deflect 24-37 %% less in the impact cycles "
            "(docs/results.md, \"Berger's membrane in the 3-D walls\"); PRE_SET=\"--set structure.NAME.membrane=yes\" "
            "for each wall runs them" % (max(w) / float(t), 1e3 * max(w), 1e3 * float(t)))


def cycles(path):
    if not os.path.exists(path):
        return [], []
    lines = [l.rstrip("\n") for l in open(path) if l.strip()]
    head = lines[0].split()[1:]
    names = [" ".join(head[i:i + 3]) for i in range(0, len(head), 3)]
    rows = [[float(x) for x in l.split()] for l in lines[1:]]
    return names, rows


class TimeMean:
    """Time-weighted means of a record (t, v) that need not be evenly sampled (the probes sample at
    every step of an adaptive step: docs/results.md, "The pressure an engineer reads"): the
    trapezoidal integral of the samples, interpolated at the window's ends.  On evenly spaced
    samples the mean over 2 h intervals is the trapezoidal mean over 2 h + 1 samples (half weights
    at the ends), so an alternation from sample to sample cancels in it."""

    def __init__(self, t, v):
        self.t, self.I = t, [0.0]
        for i in range(1, len(t)):
            self.I.append(self.I[-1] + 0.5 * (v[i] + v[i - 1]) * (t[i] - t[i - 1]))

    def integral(self, x):
        t, I = self.t, self.I
        j = min(max(bisect.bisect_right(t, x) - 1, 0), len(t) - 2)
        f = (x - t[j]) / (t[j + 1] - t[j])
        return I[j] + (I[j + 1] - I[j]) * f if f <= 1 else I[j + 1]

    def mean(self, a, b):
        """the mean over [a, b], cut to the record"""
        a, b = max(a, self.t[0]), min(b, self.t[-1])
        return (self.integral(b) - self.integral(a)) / (b - a) if b > a else float("nan")

    def centred(self, w):
        """the centred running mean over w at every sample (cut to the record at its ends)"""
        return [self.mean(x - w / 2, x + w / 2) for x in self.t]


def probe_columns(csv_path, *names):
    """From a case's probes.csv: the times and the named columns as lists of floats, or None
    without the file, a column, or 20 samples."""
    if not os.path.exists(csv_path):
        return None
    lines = [l.strip().split(",") for l in open(csv_path) if l.strip()]
    head = lines[0]
    if any(n not in head for n in ("time_s",) + names) or len(lines) < 20:
        return None
    return [[float(r[head.index(n)]) for r in lines[1:]] for n in ("time_s",) + names]


def window_peaks(csv_path, period, window=0.01):
    """Per whole roll cycle (1, 2, ...), the largest `window`-wide centred time-weighted mean of P
    from a case's probes.csv, Pa (TimeMean; scripts/pressure_noise.py's "win"; a single sample
    between samples 1 ms apart counts 1 ms / window in it), over the samples whose window lies
    inside the record.  The impact pressure single samples do not move (docs/results.md, "The
    pressure an engineer reads").  None without the column."""
    w = window_sweep(csv_path, period, (window,))
    return None if w is None else w[window]


def window_sweep(csv_path, period, windows=(0.001, 0.002, 0.005, 0.01, 0.02, 0.05)):
    """Per averaging window w (s): per whole roll cycle, the largest mean of P over [t - w/2,
    t + w/2] (TimeMean; the centres t are the samples whose window lies inside the record), Pa.
    A dict {w: [cycle 1, cycle 2, ...]}, or None without the column."""
    cols = probe_columns(csv_path, "P_Pa")
    if cols is None:
        return None
    t, v = cols
    tm = TimeMean(t, v)
    out = {}
    for w in windows:
        peaks = {}
        for i in range(len(t)):
            if t[i] - w / 2 < t[0] or t[i] + w / 2 > t[-1]:
                continue
            m = tm.mean(t[i] - w / 2, t[i] + w / 2)
            k = int((t[i] + 1e-9) / period) + 1
            if k * period <= t[-1] + 1e-9:
                peaks[k] = max(peaks.get(k, m), m)
        out[w] = [peaks[k] for k in sorted(peaks)]
    return out


def vibration_decay(csv_path, period, probe="B", window=0.06):
    """The wall's vibration after each impact at P, from a case's probes.csv: per whole roll
    cycle after the first, the time of the largest 10 ms mean of P (cycles whose peak is below a
    quarter of the record's largest are left out: no impact), and the rms of the deflection at
    `probe` about its `window`-wide centred running mean (the vibration, without the slow load)
    over the 50 ms from that peak (a1) and the 100 ms after those (a2), mm.  Returns
    [(cycle, t_peak, a1, a2)], or None without the columns."""
    cols = probe_columns(csv_path, "P_Pa", probe + "_m")
    if cols is None:
        return None
    t, p, wm = cols
    P = TimeMean(t, p).centred(0.01)
    w = [1e3 * x for x in wm]
    slow = TimeMean(t, w).centred(window)
    res = [a - b for a, b in zip(w, slow)]
    sq = TimeMean(t, [x * x for x in res])
    top = max(P) if P else 0
    out = []

    def rms(a, b):  # time-weighted: the samples of a dense stretch of steps count by their time
        m = sq.mean(a, b)
        return math.sqrt(m) if m >= 0 else float("nan")

    for c in range(2, int((t[-1] + 1e-9) / period) + 1):
        idx = [i for i in range(len(t)) if (c - 1) * period <= t[i] < c * period]
        if not idx:
            continue
        i = max(idx, key=lambda k: P[k])
        if P[i] < 0.25 * top or t[i] + 0.15 > t[-1]:
            continue
        out.append((c, t[i], rms(t[i], t[i] + 0.05), rms(t[i] + 0.05, t[i] + 0.15)))
    return out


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
    print("Scheme: `large` is the large-step scheme at its adaptive step (docs/method.md 1.6, "
          "`scripts/large_step.sh`), `shipped` the cases' own keys, the paper's scheme at its fixed step.  "
          "E with \", membrane\": walls that carry the tension of their stretching (`membrane = yes`; the "
          "paper's walls are linear).\n")
    print("| case | dim | l0 (m) | E (MPa) | scheme | t_end (s) | steps | dt (s) | wall (s) | particle-steps/s | "
          "PPE it (mean) | wall-limit corrections | steps redone / kept above step_accept | escaped | "
          "largest deflection (mm) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    info = {}
    stopped = []
    presets = []
    notes = []
    for c in cases:
        s = kv(os.path.join(sdir, c, "run", "summary.txt"))
        sp = os.path.join(sdir, c, "run", "spec.txt")
        dim = spec_value(sp, "case", "dim") or "?"
        l0 = spec_value(sp, "fluid", "spacing") or "?"
        E = spec_value(sp, "structure", "youngs_modulus")
        Es = "%.0f" % (float(E) / 1e6) if E else "rigid"
        if E and spec_value(sp, "structure", "membrane") == "yes":
            Es += ", membrane"  # the walls carry their stretching's tension (not the paper's linear walls)
        wm = ", ".join("%s %.3g" % (k[len("structure_"):-len("_wmax_m")], 1e3 * float(v))
                       for k, v in s.items() if k.startswith("structure_") and k.endswith("_wmax_m")) or "-"
        mp = os.path.join(sdir, c, "model.params")
        scheme = "?"
        if os.path.exists(mp):
            with open(mp) as f:
                words = f.read().split()
            scheme = next((w[len("scheme="):] for w in words if w.startswith("scheme=")), "?")
            if any(w.startswith("set=") for w in words):
                scheme += " + PRE_SET"
                presets.append((c, " ".join(words).split("set=", 1)[1]))
        dt = s.get("dt_min_s", "?") if s.get("dt_min_s") == s.get("dt_max_s") else "%s..%s" % (s.get("dt_min_s"), s.get("dt_max_s"))
        if s.get("status") == "failed":
            stopped.append((c, s.get("t_end_s", "?"), s.get("error", "(no message)")))
        print("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s / %s | %s | %s |" % (
            c, dim, l0, Es, scheme, s.get("t_end_s", "?"), s.get("steps", "?"), dt, s.get("wall_s", "?"),
            s.get("particle_steps_per_s", "?"), s.get("ppe_iter_mean", "?"), s.get("wall_corrections", "?"),
            s.get("steps_redone", "?"), s.get("steps_over_accept", "?"), s.get("escaped", "?"), wm))
        names, rows = cycles(os.path.join(sdir, c, "cycles.txt"))
        wp = window_peaks(os.path.join(sdir, c, "probes.csv"), period)
        if wp and "P Pmax Pa" in names and len(wp) >= len(rows):
            k = names.index("P Pmax Pa") + 1
            names = names[:k] + ["P 10 ms peak Pa"] + names[k:]
            rows = [r[:k + 1] + [wp[j]] + r[k + 1:] for j, r in enumerate(rows)]
        info[c] = (dim, E, names, rows)
        note = linear_beyond_thickness(sp, s)
        if note:
            notes.append((c, note))
    print()
    for c, note in notes:
        print("**%s**: %s.\n" % (c, note))
    for c, flags in presets:
        print("`%s` was preprocessed with `PRE_SET`: `%s`\n" % (c, flags))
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
    print("Over the cycles after the first (the start ramp); a finding needs the cases it compares.  Pressure "
          "peaks are the cycles' largest 10 ms means (single samples stand 1.2-8 times above them; their "
          "means in brackets).\n")

    def stiffest_first(group):
        """the cases from the rigid tank to the softest walls"""
        return sorted(group, key=lambda c: -(float(info[c][1]) if info[c][1] else 1e30))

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
        byE = stiffest_first(group)
        def peak(c):
            """the mean peak at P after the first cycle, Pa (the 10 ms means, or the samples' when
            the case has no probes.csv), and how it reads, or (None, None)"""
            w, r = mean_after_first(c, "P 10 ms peak Pa"), mean_after_first(c, "P Pmax Pa")
            if w is not None:
                return w, "%.0f Pa (%.0f)" % (w, r)
            return (r, "%.0f Pa (samples)" % r) if r is not None else (None, None)

        peaks = [(c,) + peak(c) for c in byE]
        peaks = [pk for pk in peaks if pk[1] is not None]
        if len(peaks) >= 2:
            falls = all(peaks[i + 1][1] <= peaks[i][1] for i in range(len(peaks) - 1))
            print("- %s-D: the pressure peaks at P fall as E falls (paper%s: yes): %s (%s)" % (
                dim, "" if dim == "3" else ", in 3-D", "yes" if falls else "no", ", ".join("%s %s" % (c, txt) for c, _, txt in peaks)))
        for c in group if dim == "3" else []: # the paper's 3-D finding
            if info[c][1] and abs(float(info[c][1]) - 20e6) < 1:
                p, txt = peak(c)
                if p is not None:
                    print("- %s-D, E = 20 MPa: peaks at P below 2000 Pa (paper: yes): %s (mean peak %s)" % (
                        dim, "yes" if p < 2000 else "no", txt))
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
        for c in group if dim == "3" else []: # the paper's 3-D finding: the vibration decays after each impact
            dec = vibration_decay(os.path.join(sdir, c, "probes.csv"), period)
            if dec:
                k = sum(a2 < 0.5 * a1 for _, _, a1, a2 in dec)
                print("- %s: the vibration at B decays after each impact (paper: yes): %s, after %d of %d impacts (its rms "
                      "about its 60 ms running mean over the 50 ms from the peak at P, then over the 100 ms after; "
                      "decaying: less than half: %s)" % (
                          c, "yes" if k == len(dec) else "no", k, len(dec),
                          ", ".join("cycle %d %.2f -> %.2f mm" % (cy, a1, a2) for cy, _, a1, a2 in dec)))
    print("\nThe locality of the bulge is read from the plots and the ParaView files; it is not checked here.")
    # the pressure finding against the measure of a peak: the impact lasts a few ms, the noise
    # alternates from step to step, so what a peak means depends on the window it is read over
    sweep = {c: window_sweep(os.path.join(sdir, c, "probes.csv"), period) for c in cases}
    for dim in ("3", "2"):
        group = stiffest_first([c for c in cases if info[c][0] == dim and sweep[c] and len(sweep[c][0.01]) >= 2])
        if not group:
            continue
        print("\n## %s-D: pressure peaks at P against the averaging window\n" % dim)
        print("Per case the mean, over the cycles after the first, of each cycle's largest mean of P over a window "
              "of the width given (time-weighted); \"falls\" whether it falls from each case to the next "
              "softer one.\n")
        print("| window (ms) | " + " | ".join(group) + (" | falls with E |" if len(group) > 1 else " |"))
        print("|---|" + "---|" * (len(group) + (1 if len(group) > 1 else 0)))
        for w in sorted(sweep[group[0]]):
            m = [sum(sweep[c][w][1:]) / len(sweep[c][w][1:]) for c in group]
            falls = all(m[i + 1] <= m[i] for i in range(len(m) - 1))
            print("| %g | " % (w * 1e3) + " | ".join("%.0f" % x for x in m) +
                  (" | %s |" % ("yes" if falls else "no") if len(group) > 1 else " |"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
