#!/usr/bin/python3
"""p_ensemble.py - the pressure at a sensor against the case over perturbed runs (issue 14, "The
pressure at P against E over perturbed runs" in docs/results.md).

For every run (RUNDIR/probes.h5) and every window w, the largest centred time-weighted w-window
mean of the probe (pressure_noise.py's running mean) in each of the named roll cycles, averaged
over those cycles; then per case the mean and standard deviation over its runs, and each case
against the first: the relative difference and that difference in standard errors,
|m - m_1| / sqrt(s^2 / n + s_1^2 / n_1) (n >= 2 runs each).

Usage: p_ensemble.py [--probe P] [--period T] [--cycles 3,4] [--windows 0.001,0.005,...]
                     --case NAME RUNDIR... [--case NAME RUNDIR...]...
(P the probe named P, T 1.6312 s, cycles 3 and 4, windows 1, 5, 10, 20, 50, 100 ms).  Prints a
Markdown table, then one line per run; exit 2 on bad usage."""
import math
import os
import sys

import h5py
import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pressure_noise  # noqa: E402


def run_peaks(run, probe, period, cycles, windows):
    """[window] the largest window mean of each cycle, averaged over the cycles"""
    with h5py.File(os.path.join(run, "probes.h5"), "r") as f:
        t = f["time"][:]
        v = f["probes"][probe][:]
    out = []
    for w in windows:
        m = pressure_noise.running_mean(t, v, w)
        pk = []
        for c in cycles:
            sel = (t >= (c - 1) * period) & (t < c * period) & numpy.isfinite(m)
            if not sel.any():
                raise ValueError("%s: no samples in cycle %d" % (run, c))
            pk.append(m[sel].max())
        out.append(sum(pk) / len(pk))
    return out


def mean_sd(x):
    n = len(x)
    m = sum(x) / n
    s = math.sqrt(sum((a - m) ** 2 for a in x) / (n - 1)) if n > 1 else float("nan")
    return m, s


def main(argv):
    probe, period, cycles = "P", 1.6312, [3, 4]
    windows = [0.001, 0.005, 0.01, 0.02, 0.05, 0.1]
    cases = []
    a = iter(argv[1:])
    try:
        for x in a:
            if x == "--probe":
                probe = next(a)
            elif x == "--period":
                period = float(next(a))
            elif x == "--cycles":
                cycles = [int(c) for c in next(a).split(",")]
            elif x == "--windows":
                windows = [float(w) for w in next(a).split(",")]
            elif x == "--case":
                cases.append((next(a), []))
            elif x.startswith("-") or not cases:
                raise ValueError(x)
            else:
                cases[-1][1].append(x)
    except (StopIteration, ValueError):
        cases = []
    if not cases or any(not runs for _, runs in cases):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    res = []
    for name, runs in cases:
        try:
            per = [run_peaks(r, probe, period, cycles, windows) for r in runs]
        except (OSError, KeyError, ValueError) as err:
            print("p_ensemble.py: %s" % err, file=sys.stderr)
            return 2
        res.append((name, runs, per))
    head = "| window | " + " | ".join("%s (%d runs)" % (n, len(r)) for n, r, _ in res)
    head += "".join(" | %s against %s" % (n, res[0][0]) for n, _, _ in res[1:]) + " |"
    print(head)
    print("|---" * (1 + 2 * len(res) - 1) + "|")
    for k, w in enumerate(windows):
        ms = [mean_sd([p[k] for p in per]) for _, _, per in res]
        row = "| %g ms | " % (1e3 * w) + " | ".join("%.0f +- %.0f" % m for m in ms)
        m1, s1 = ms[0]
        n1 = len(res[0][1])
        for (m, s), (_, runs, _) in zip(ms[1:], res[1:]):
            se = math.sqrt(s * s / len(runs) + s1 * s1 / n1) if n1 > 1 and len(runs) > 1 else float("nan")
            row += " | %+.0f %% (%.1f SE)" % (100 * (m / m1 - 1), abs(m - m1) / se if se > 0 else float("nan"))
        print(row + " |")
    print()
    for name, runs, per in res:
        for r, p in zip(runs, per):
            print("%s %s: %s" % (name, r, " ".join("%.0f" % x for x in p)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
