#!/usr/bin/python3
"""wall_spikes.py - the single-sample spikes of a run's wall pressure sensors, over many sensors
at once (issue 16, "The pressure an engineer reads"; docs/results.md, "The impacts' single-sample
spikes").  Each figure is taken over the record after --from T0 (default one roll period, the
ramp's calm start left out), for every pressure probe whose name matches --probes (a regular
expression, default: all):

  ratio    the largest sample against the largest 10 ms centred running mean (time-weighted,
           pressure_noise.py's "win"): the median and the largest over the sensors
  events   excursions above 3 times the 10 ms running mean and above --floor Pa (300): the
           samples beyond both, those less than 1 ms apart counted as one, summed over the
           sensors (a count comparable between steps of any length)
  2/10     the largest 2 ms running mean against the largest 10 ms one, median over the sensors
  hf       the share of the record's variance above 50 Hz, median over the sensors: from the
           record's 1 ms means (time-weighted, so steps of any length give the same series;
           Nyquist 500 Hz), the periodogram of the series less its mean

--ref REF adds a second table: each sensor's largest sample and its largest 0.5, 1, 2, 5 and
10 ms running means as ratios to REF's at the same sensor, the median and quartiles over the
sensors whose 10 ms peak in REF exceeds the floor (how the short windows' peaks move with the
step or the spacing while the long ones stay).

--who RUN lists each event of RUN with the fluid particles the sensor held at that sample: how
many lie within its radius, the share of the estimate the largest contribution carries, that
particle's distance from the nearest wall of the box ([tank] size) in l0
and its free-surface flag at this and the previous sample.  It needs a snapshot at every sample
(`--set time.snapshot_interval=1e-5` with `time.output_interval = 0`) and a roll motion (the
tank frame is rebuilt from RUN/spec.txt's [motion]); it reads the snapshots' pressures, not the
acting pressures the solver's estimator clamps, so its shares are approximate.

Usage: wall_spikes.py [--from T0] [--floor PA] [--probes REGEX] [--ref REF] RUNDIR...
       wall_spikes.py --who RUNDIR [--from T0] [--floor PA] [--probes REGEX]
Exit 2 on bad usage or unreadable input."""
import math
import os
import re
import sys

import h5py
import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import timemean  # noqa: E402
from pressure_noise import running_mean  # noqa: E402

WINDOWS = (0.0005, 0.001, 0.002, 0.005, 0.01)


def pressure_probes(f, pattern):
    out = []
    for name, d in f["probes"].items():
        ty = d.attrs["type"]
        ty = ty.decode() if isinstance(ty, bytes) else str(ty)
        if ty == "pressure" and re.search(pattern, name):
            out.append(name)
    return out


def sensor_figures(run, t0, floor, pattern):
    """{probe: dict(ratio, events, w=[largest sample, largest 0.5 .. 10 ms means], idx=event
    sample indices)} and the record's times"""
    res = {}
    with h5py.File(os.path.join(run, "probes.h5"), "r") as f:
        t = f["time"][:]
        for name in pressure_probes(f, pattern):
            v = f["probes"][name][:]
            m10 = running_mean(t, v, 0.01)
            ok = (t >= t0) & numpy.isfinite(m10)
            if not ok.any():
                continue
            peaks = [float(v[ok].max())] + [float(numpy.nanmax(running_mean(t, v, w)[ok])) for w in WINDOWS]
            ev = numpy.where(ok & (v > 3 * numpy.maximum(m10, 0)) & (v > floor))[0]
            nev = int(len(ev) > 0) + int(numpy.sum(numpy.diff(t[ev]) > 0.001))
            edges = numpy.arange(max(t0, t[0]), t[-1], 0.001)
            hf = float("nan")
            if len(edges) > 16:
                b = numpy.diff(numpy.interp(edges, t, timemean.integral(t, v))) / 0.001
                x = b - b.mean()
                pw = numpy.abs(numpy.fft.rfft(x)) ** 2
                fr = numpy.fft.rfftfreq(len(x), 0.001)
                hf = 100 * pw[fr > 50].sum() / pw[1:].sum() if pw[1:].sum() > 0 else float("nan")
            res[name] = {"nev": nev, "hf": hf, "ratio": peaks[0] / peaks[-1] if peaks[-1] > 0 else float("nan"), "w": peaks, "idx": ev,
                         "m10": m10, "v": v}
    return res, t


def read_spec(run):
    """RUN/spec.txt as {section: {key: value}} (sections as written, "probe P" etc.)"""
    sec, out = None, {}
    with open(os.path.join(run, "spec.txt")) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line.startswith("[") and line.endswith("]"):
                sec = line[1:-1].strip()
                out.setdefault(sec, {})
            elif "=" in line and sec is not None:
                k, _, v = line.partition("=")
                out[sec][k.strip()] = v.strip()
    return out


def who(run, t0, floor, pattern):
    spec = read_spec(run)
    mo = spec.get("motion", {})
    if mo.get("type") != "roll":
        raise ValueError("%s: --who rebuilds the tank frame of a roll motion only" % run)
    l0 = float(spec["fluid"]["spacing"])
    ax = [float(x) for x in mo["axis_point"].split()]
    th0, T, ramp = math.radians(float(mo["amplitude"])), float(mo["period"]), mo.get("ramp", "tanh")
    size = [float(x) for x in spec["tank"]["size"].split()]

    def wall_distance(X):  # from the nearest wall of the box [0, Lx] x [0, Ly] (x [-Lz/2, Lz/2])
        d = min(X[0], size[0] - X[0], X[1], size[1] - X[1])
        return min(d, size[2] / 2 - abs(X[2])) if len(size) > 2 else d

    def to_tank(x, t):  # solver/motion.c: theta = alpha theta0 sin(2 pi t / T), about axis_point
        a = 0.5 * (1 + math.tanh(2 * math.pi * t / T - math.pi)) if ramp == "tanh" and t < T else 1.0
        th = -a * th0 * math.sin(2 * math.pi * t / T)
        c, s = math.cos(th), math.sin(th)
        d0, d1 = x[:, 0] - ax[0], x[:, 1] - ax[1]
        return numpy.c_[c * d0 - s * d1 + ax[0], s * d0 + c * d1 + ax[1], x[:, 2]]

    fig, t = sensor_figures(run, t0, floor, pattern)
    cache = {}

    def snap(k):
        if k not in cache:
            p = os.path.join(run, "snap", "snap_%06d.h5" % k)
            with h5py.File(p, "r") as g:
                tt = float(g.attrs["time"][0])
                if abs(tt - t[k]) > 1e-9:
                    raise ValueError("%s holds t = %.9g, not the sample's %.9g: one snapshot a sample is needed "
                                     "(--set time.snapshot_interval=1e-5)" % (p, tt, t[k]))
                x = g["position"][:]
                cache[k] = (to_tank(x, tt), g["pressure"][:], g["type"][:], g["surface"][:])
        return cache[k]

    print("| probe | t s | sample Pa | 10 ms mean Pa | particles in radius | largest share | its wall distance, l0 "
          "| surface flag, previous / this sample |")
    print("|---|---|---|---|---|---|---|---|")
    n = nsurf = 0
    for name, d in sorted(fig.items()):
        ps = spec.get("probe " + name, {})
        pos = [float(x) for x in ps.get("position", "nan nan").split()]
        rad = float(ps["radius"]) if ps.get("radius") else 2.1 * l0
        for k in d["idx"]:
            X, p, ty, su = snap(k)
            r = numpy.sqrt(sum((X[:, a] - pos[a]) ** 2 for a in range(len(pos))))
            inn = numpy.where((ty == 0) & (r < rad))[0]
            if not len(inn):
                continue
            w = rad / numpy.maximum(r[inn], 1e-12) - 1  # the probe's kernel (solver/probe.c)
            c = w * p[inn]
            j = int(numpy.argmax(c))
            i = inn[j]
            share = c[j] / c.sum() if c.sum() > 0 else float("nan")
            dw = wall_distance(X[i])
            Xp, _, typ, sup = snap(k - 1)
            fl = numpy.where(typ == 0)[0]
            jp = fl[numpy.argmin(numpy.hypot(Xp[fl, 0] - X[i, 0], Xp[fl, 1] - X[i, 1]))]
            n += 1
            nsurf += int(sup[jp] != 0)
            print("| %s | %.4f | %.0f | %.0f | %d | %.2f | %.2f | %d / %d |" % (
                name, t[k], d["v"][k], d["m10"][k], len(inn), share, dw / l0, sup[jp], su[i]))
    print("\n%d events; the largest contribution's particle was on the free surface at the previous sample in %d"
          % (n, nsurf))


def main(argv):
    t0, floor, pattern, ref, whorun, runs = 1.6312, 300.0, "", None, None, []
    a = iter(argv[1:])
    try:
        for x in a:
            if x == "--from":
                t0 = float(next(a))
            elif x == "--floor":
                floor = float(next(a))
            elif x == "--probes":
                pattern = next(a)
                re.compile(pattern)
            elif x == "--ref":
                ref = next(a)
            elif x == "--who":
                whorun = next(a)
            elif x.startswith("-"):
                raise ValueError(x)
            else:
                runs.append(x)
    except (StopIteration, ValueError, re.error):
        runs, whorun = [], None
    if not runs and not whorun:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        if whorun:
            who(whorun, t0, floor, pattern)
            return 0
        figs = {r: sensor_figures(r, t0, floor, pattern)[0] for r in runs + ([ref] if ref else [])}
    except (OSError, KeyError, ValueError) as e:
        print("wall_spikes.py: %s" % e, file=sys.stderr)
        return 2
    print("| run | sensors | ratio, median | ratio, largest | events | 2/10, median | hf %, median |")
    print("|---|---|---|---|---|---|---|")
    for r in runs:
        d = figs[r]
        if not d:
            print("| %s | 0 | | | | | |" % r)
            continue
        rat = [x["ratio"] for x in d.values()]
        r2 = [x["w"][3] / x["w"][-1] for x in d.values() if x["w"][-1] > 0]
        print("| %s | %d | %.2f | %.2f | %d | %.2f | %.1f |" % (
            r, len(d), numpy.nanmedian(rat), numpy.nanmax(rat), sum(x["nev"] for x in d.values()), numpy.median(r2),
            numpy.nanmedian([x["hf"] for x in d.values()])))
    if ref:
        R = figs[ref]
        keys = [k for k in R if R[k]["w"][-1] > floor]
        print("\n| run, against %s | sample | %s |" % (ref, " | ".join("%g ms" % (1e3 * w) for w in WINDOWS)))
        print("|---|---|" + "---|" * len(WINDOWS))
        for r in runs:
            cols = []
            for j in range(1 + len(WINDOWS)):
                q = [figs[r][k]["w"][j] / R[k]["w"][j] for k in keys if k in figs[r] and R[k]["w"][j] > 0]
                cols.append("%.2f (%.2f-%.2f)" % (numpy.median(q), numpy.percentile(q, 25), numpy.percentile(q, 75))
                            if q else "")
            print("| %s | %s |" % (r, " | ".join(cols)))
        print("\n%s's own peaks, median over the %d sensors, Pa: %s" % (
            ref, len(keys), " / ".join("%.0f" % numpy.median([R[k]["w"][j] for k in keys])
                                       for j in range(1 + len(WINDOWS)))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
