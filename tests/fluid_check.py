"""fluid_check.py - verification of fluid runs against references (used by test_fluid.sh).

Reads a run directory (snapshots, probes.h5) with h5py and prints PASS/FAIL lines plus '# '
lines with the measured numbers.  Run with Debian's /usr/bin/python3 (python3-h5py).

  hydro RUNDIR H L T0 TOL_L2 K_W     column at rest: over snapshots with t >= T0, the sensor pressure
                                      (probe estimator on a grid) and the pressures of the wall
                                      particles facing the fluid against rho g (H - y) (relative L2
                                      errors; the walls' within K_W l0 / H, their mean within half)
  dambreak RUNDIR A TOL HTOL [RTOL]   surge front x(t) / a against Martin & Moyce Table 2 (asserted within
                                      TOL; TOL = 0: reported), the residual column height against
                                      their Table 6 (asserted within HTOL) and, with RTOL, the front
                                      against an independent solution of the same ideal problem
                                      (OpenFOAM interFoam, tests/data/dambreak_interfoam.csv) at
                                      Table 2's times: asserted within RTOL
  slosh RUNDIR TOL T0 T1              first-mode period over T0..T1 (mode-1 surface amplitude from the
                                      snapshots, damped-sine fit) against linear theory on the model's
                                      effective geometry
  release RUNDIR T TOL_P TOL_U        a column released from rest (the dam break's first steps), at the
                                      snapshot nearest time T: the acting pressure against the exact
                                      incompressible solution at t = 0+ (relative L2, asserted within
                                      TOL_P) and the fluid's mean horizontal velocity against the exact
                                      impulse (asserted within TOL_U)
  contained RUNDIR X0 X1 Y0 MARGIN [MAXCORR]
                                      the run's own leak counters (summary.txt): status ok, no
                                      escaped particle and at most MAXCORR (default 0) wall-limit
                                      corrections, each a fluid particle the walls' hard limit put
                                      back (a leak the snapshots cannot show, since the limit acts
                                      before they are written); and every fluid particle of every
                                      snapshot within the tank

Bad usage (unknown mode, wrong argument count) exits 2; every check that cannot be evaluated
(no data, NaN) is a FAIL.
"""
import glob
import math
import sys

import h5py
import numpy as np

RHO, G = 998.0, 9.81


def snaps(run):
    for f in sorted(glob.glob(run + "/snap/snap_*.h5")):
        with h5py.File(f, "r") as h:
            yield (float(np.ravel(h.attrs["time"])[0]), h["position"][:], h["velocity"][:], h["pressure"][:],
                   h["type"][:], h["surface"][:])


def report(ok, name, detail):
    print(("PASS " if ok else "FAIL ") + name + ("" if ok else ": " + detail))


def worse(worst, e):
    """max(worst, e) that keeps a NaN (Python's max drops it when it comes second)."""
    return e if math.isnan(e) or e > worst else worst


def summary(run):
    """RUNDIR/summary.txt as {"key": "value"}."""
    out = {}
    for line in open(run + "/summary.txt"):
        if "=" in line and not line.startswith("#"):
            k, v = line.split("=", 1)
            out[k.strip()] = v.strip()
    return out


def run_spec(run):
    """The run's resolved spec (RUNDIR/spec.txt) as {"section.key": "value"}."""
    spec, sec = {}, ""
    for line in open(run + "/spec.txt"):
        line = line.split("#")[0].strip()
        if line.startswith("["):
            sec = line.strip("[]").split()[0]
        elif "=" in line:
            k, v = line.split("=", 1)
            spec[sec + "." + k.strip()] = v.strip()
    return spec


def kernel(r, re):
    return np.where(r < re, re / (0.85 * np.minimum(r, re) + 0.15 * re) - 1.0, 0.0)


def hydro(run, H, L, t0, tol_l2, k_w):
    """Column at rest, over the snapshots with t >= t0.
    Asserted:
      - the pressure a sensor reads (the solver's probe estimator: kernel mean over fluid
        particles within re_n) on a grid of points every 2 l0 inside the column, time-averaged,
        against rho g (H - y): relative L2 error < tol_l2;
      - the pressures of the wall particles that face the fluid (the innermost row of the
        floor and the innermost column of each side wall, below the top layer of the fluid),
        time-averaged per particle, against rho g (H - y) at their own height: relative L2 error
        < k_w l0 / H and their mean (the load they add up to) within k_w l0 / 2H.  These are the
        pressures eq. 21 turns into the loads on an elastic wall.  A wall particle's PPE row is
        one-sided (nothing solved beyond it: dummies carry no pressure), an error of first order
        in l0 / H; measured: 2-D at 30 layers L2 7.8 %, mean +4.1 % (l0 / H = 3.3 %),
        3-D at 10 layers L2 13.5 %, mean +7.1 % (l0 / H = 10 %), with an odd-even alternation of
        about +-10 % along the side walls.
    Reported: the particle-level pressure error (time-averaged per particle), the floor force
    from the solver's own pressure-gradient pair terms between fluid and floor particles
    (with the sum-form gradient the fluid-fluid terms cancel, so for a column at rest it is
    close to an identity and is not asserted), and the floor particles' pressures times their
    spacing."""
    spec = run_spec(run)
    sp = float(spec["fluid.spacing"])
    ren = float(spec["mps.re_number"]) * sp
    form, clamp = spec["mps.gradient"], spec["mps.clamp_negative"] == "yes"
    dim = int(spec["case.dim"])
    k = np.arange(-6, 7)
    A, B = np.meshgrid(k, k)
    rr = sp * np.hypot(A, B).ravel()
    n0 = float(kernel(rr[rr > 0], ren).sum())
    gx, gy = np.arange(2 * sp, L - 2 * sp + 1e-9, 2 * sp), np.arange(2 * sp, H - 3 * sp + 1e-9, 2 * sp)
    if dim == 3:  # the column's z extent from the fill box; grid points 2 l0 inside it
        z0, z1 = (float(spec["fill." + k].split()[2]) for k in ("min", "max"))
        gz = np.arange(z0 + 2 * sp, z1 - 2 * sp + 1e-9, 2 * sp)
        grid = np.array([(a, b, c) for c in gz for b in gy for a in gx])
    else:
        z0 = z1 = 0.0
        grid = np.array([(a, b) for b in gy for a in gx])
    sens, acc, wacc, wsel, n, forces, wallf = None, None, None, None, 0, [], []
    for t, x, v, p, ty, s in snaps(run):
        if t < t0:
            continue
        fl = np.nonzero(ty == 0)[0]
        x2 = x[:, :dim]
        w = np.concatenate([kernel(np.linalg.norm(g[:, None, :] - x2[None, fl, :], axis=2), ren)
                            for g in np.array_split(grid, max(1, len(grid) // 64))])
        ps = (w * p[fl][None, :]).sum(1) / np.maximum(w.sum(1), 1e-300)
        sens = ps if sens is None else sens + ps
        acc = p[fl].copy() if acc is None else acc + p[fl]
        y = x[fl, 1]
        if wsel is None:  # the wall particles facing the fluid (walls do not move here)
            X, Y, Z = x[:, 0], x[:, 1], x[:, 2]
            inx, iny = (X > 0) & (X < L), (Y > 0) & (Y < H - sp)
            inz = (Z > z0) & (Z < z1) if dim == 3 else np.ones_like(X, bool)
            floor = (ty == 1) & (Y < 0) & (Y > -sp) & inx & inz
            side = (ty == 1) & iny & inz & (((X < 0) & (X > -sp)) | ((X > L) & (X < L + sp)))
            if dim == 3:
                side |= (ty == 1) & iny & inx & (((Z < z0) & (Z > z0 - sp)) | ((Z > z1) & (Z < z1 + sp)))
            wsel = np.nonzero(floor | side)[0]
            wy = x[wsel, 1]
        wacc = p[wsel].copy() if wacc is None else wacc + p[wsel]
        n += 1
        if dim == 3:
            continue
        # floor reaction on the fluid: -l0^2 d/n0 sum over fluid i, floor j of phi_ij dy / r^2 W
        pe = np.maximum(p, 0) if clamp else p
        fw = np.nonzero((ty == 1) & (x[:, 1] < 0))[0]
        d = x2[None, fw, :] - x2[fl, None, :]
        r = np.linalg.norm(d, axis=2)
        wf = kernel(r, ren)
        if form == "sum":
            phi = pe[fl][:, None] + pe[fw][None, :]
        else:  # min: P_j - P_min of the fluid particle over all its live neighbours
            live = np.nonzero((ty == 0) | (ty == 1))[0]
            rl = np.linalg.norm(x2[None, live, :] - x2[fl, None, :], axis=2)
            pmin = np.minimum(pe[fl], np.where((rl < ren) & (rl > 0), pe[live][None, :], np.inf).min(1))
            phi = pe[fw][None, :] - pmin[:, None]
        forces.append(-(sp ** 2) * 2 / n0 * float((phi / np.where(r > 0, r ** 2, 1) * wf * d[:, :, 1]).sum()))
        wall = (ty == 1) & (x[:, 1] < 0) & (x[:, 1] > -sp) & (x[:, 0] > 0) & (x[:, 0] < L)
        wallf.append(p[wall].sum() * sp * H / (H + 0.5 * sp))  # wall rows sit at y = -l0/2
    if n == 0:
        report(False, "hydrostatic: settled snapshots", "none after t = %g" % t0)
        return
    ph_grid = RHO * G * (H - grid[:, 1])
    e_s = math.sqrt(np.mean((sens / n - ph_grid) ** 2) / np.mean(ph_grid ** 2))
    ph = RHO * G * (H - y)
    e_p = math.sqrt(np.mean((acc / n - ph) ** 2) / np.mean(ph ** 2))
    phw = RHO * G * (H - wy)
    pw = wacc / n
    e_w = math.sqrt(np.mean((pw - phw) ** 2) / np.mean(phw ** 2))
    fl_ = wy < 0
    e_wf = math.sqrt(np.mean((pw[fl_] - phw[fl_]) ** 2) / np.mean(phw[fl_] ** 2))
    e_ws = math.sqrt(np.mean((pw[~fl_] - phw[~fl_]) ** 2) / np.mean(phw[~fl_] ** 2))
    weight = RHO * G * H * L
    f, fw_ = (float(np.mean(forces)), float(np.mean(wallf))) if forces else (float("nan"), float("nan"))
    print("# hydrostatic: %d-D, %d snapshots with t >= %g s, gradient = %s" % (dim, n, t0, form))
    print("# hydrostatic: sensor pressure on %d points, time-averaged: relative L2 error %.4f" % (len(grid), e_s))
    print("# hydrostatic: particle pressure, time-averaged per particle: relative L2 error %.4f (reported)" % e_p)
    print("# hydrostatic: wall particles facing the fluid (%d: %d floor, %d side), time-averaged: relative L2 error "
          "%.4f (floor %.4f, sides %.4f), mean %+.2f %%" % (len(wsel), fl_.sum(), (~fl_).sum(), e_w, e_wf, e_ws,
                                                            100 * (pw.sum() / phw.sum() - 1)))
    if forces:
        print("# hydrostatic: floor reaction on the fluid %.3f N/m (spread %.2f %%), weight %.3f N/m: %+.2f %% (reported)"
              % (f, 100 * float(np.std(forces)) / weight, weight, 100 * (f / weight - 1)))
        print("# hydrostatic: floor particles' pressure times spacing %.3f N/m: %+.2f %% (reported)"
              % (fw_, 100 * (fw_ / weight - 1)))
    report(e_s < tol_l2, "hydrostatic sensor pressure L2 error < %g" % tol_l2, "%.4f" % e_s)
    rel = sp / H
    bias = pw.sum() / phw.sum() - 1
    report(len(wsel) > 0 and e_w < k_w * rel, "hydrostatic wall-particle pressures (floor and sides): L2 error < %g l0/H = %.3f"
           % (k_w, k_w * rel), "%.4f over %d particles" % (e_w, len(wsel)))
    report(len(wsel) > 0 and abs(bias) < 0.5 * k_w * rel, "hydrostatic wall-particle pressures: mean within %g l0/H = %.1f %%"
           % (0.5 * k_w, 100 * 0.5 * k_w * rel), "%+.2f %%" % (100 * bias))


_l0 = {}


def l0(x, ty):
    if "v" not in _l0:
        w = np.sort(np.unique(np.round(x[ty != 0, 1], 9)))
        _l0["v"] = float(np.min(np.diff(w)))
    return _l0["v"]


MM_CSV = sys.path[0] + "/data/martin_moyce_1952.csv"  # Martin & Moyce (1952), Tables 2 and 6
OF_CSV = sys.path[0] + "/data/dambreak_interfoam.csv"  # scripts/ref_dambreak_openfoam.sh


def interfoam_fronts():
    """The finest reference runs of OF_CSV: {sigma: (t, x)} for the largest N."""
    rows = [l for l in open(OF_CSV) if not l.startswith("#")]
    head = rows[0].strip().split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in rows[1:]])
    cols = {}
    for k, name in enumerate(head[1:], 1):
        n, sig = name[len("x_N"):].split("_s")
        cols.setdefault(int(n), {})[sig] = k
    n = max(cols)
    return n, {sig: (data[:, 0], data[:, k]) for sig, k in cols[n].items()}


def dambreak(run, a, tol, htol, rtol=0.0):
    tables = {"surge": [], "height": []}  # Table 2 (T, Z) and Table 6 (tau, H)
    for line in open(MM_CSV):
        name, *row = line.strip().split(",")
        if name in tables:
            tables[name].append(tuple(map(float, row)))
    ref, href = tables["surge"], tables["height"]
    ts, zs, taus, hs = [], [], [], []
    for t, x, v, p, ty, s in snaps(run):
        fl = ty == 0
        front = x[fl, 0].max()
        ts.append(t * math.sqrt(2 * G / a))
        zs.append(front / a)
        # residual column (Martin & Moyce's Table 6): the highest fluid particle centre within
        # one spacing of the back wall, as the front is the farthest centre
        back = fl & (x[:, 0] < l0(x, ty))
        taus.append(t * math.sqrt(G / a))
        hs.append(x[back, 1].max() / (2 * a) if back.any() else 0.0)
    hworst, hrows = 0.0, 0
    for tau, H in href:
        if tau > taus[-1]:
            continue
        hi = float(np.interp(tau, taus, hs))
        hworst = worse(hworst, abs(hi / H - 1))
        hrows += 1
        print("# dam break tau = %.2f: residual column H = %.3f (Martin & Moyce %.2f, %+.1f %%)"
              % (tau, hi, H, 100 * (hi / H - 1)))
    print("# dam break: residual column height within %.1f %% of Martin & Moyce" % (100 * hworst))
    report(hrows >= 8 and hworst < htol, "dam-break residual column height within %g %% of Martin & Moyce (Table 6)"
           % (100 * htol), "worst %.1f %% over %d rows" % (100 * hworst, hrows))
    worst, rows = 0.0, 0
    for T, Z in ref:
        if T > ts[-1]:
            continue
        zi = float(np.interp(T, ts, zs))
        worst = worse(worst, abs(zi / Z - 1))
        rows += 1
        print("# dam break T = %.2f: Z = %.3f (Martin & Moyce %.2f, %+.1f %%)" % (T, zi, Z, 100 * (zi / Z - 1)))
    if tol > 0:
        report(rows >= 10 and worst < tol, "dam-break surge front within %g %% of Martin & Moyce" % (100 * tol),
               "worst %.1f %% over %d rows" % (100 * worst, rows))
    else:
        print("# dam break: surge front within %.1f %% of Martin & Moyce over %d rows (reported)" % (100 * worst, rows))
    if rtol <= 0:
        return
    # the same ideal problem (instant release, 2-D) by finite volumes + VOF: without surface
    # tension (as the MPS model) asserted, with water's reported
    n, ofr = interfoam_fronts()
    rworst, rrows = 0.0, 0
    for T, Z in ref:
        t = T / math.sqrt(2 * G / a)
        if T > ts[-1] or t > ofr["0"][0][-1]:
            continue
        zi = float(np.interp(T, ts, zs))
        z0 = float(np.interp(t, *ofr["0"])) / a
        z7 = float(np.interp(t, *ofr["0.07"])) / a if "0.07" in ofr else float("nan")
        rworst = worse(rworst, abs(zi / z0 - 1))
        rrows += 1
        print("# dam break T = %.2f: Z = %.3f, interFoam (N = %d) %.3f without surface tension (%+.1f %%), "
              "%.3f with; Martin & Moyce %.2f (interFoam %+.1f %%)"
              % (T, zi, n, z0, 100 * (zi / z0 - 1), z7, Z, 100 * (z0 / Z - 1)))
    report(rrows >= 10 and rworst < rtol, "dam-break surge front within %g %% of an independent solution "
           "(interFoam, same ideal problem)" % (100 * rtol), "worst %.1f %% over %d rows" % (100 * rworst, rrows))


def sine_fit(t, w, periods):
    """Least-squares fit w = c + exp(-zeta 2 pi t / T) (a sin + b cos)(2 pi t / T): a grid over
    the period and the damping ratio, linear least squares for c, a, b.  Returns
    (T, zeta, amplitude at t[0], R^2)."""
    best = None
    tt = t - t[0]
    for zeta in np.linspace(0.0, 0.2, 41):
        for T in periods:
            om = 2 * math.pi / T
            env = np.exp(-zeta * om * tt)
            X = np.c_[env * np.sin(om * tt), env * np.cos(om * tt), np.ones_like(tt)]
            c, *_ = np.linalg.lstsq(X, w, rcond=None)
            r = float(((X @ c - w) ** 2).sum())
            if best is None or r < best[0]:
                best = (r, T, zeta, math.hypot(c[0], c[1]))
    r, T, zeta, amp = best
    r2 = 1 - r / float(((w - w.mean()) ** 2).sum())
    return T, zeta, amp, r2


def linear_period(run, nfluid):
    """First-mode period of linear theory, T1 = 2 pi / sqrt(g k tanh(k h)), k = pi / L, on the
    particle model's effective geometry: L the lattice's tank length (the spec's length snapped
    to whole spacings, as mpsfem-pre does) and h the mean depth, the fluid's area n l0^2 over L
    (2-D) or its volume n l0^3 over the floor's lattice area (3-D: sloshing along x, uniform in
    z).  Returns (T1, L, h)."""
    spec = run_spec(run)
    sp = float(spec["fluid.spacing"])
    size = [float(v) for v in spec["tank.size"].split()]
    L = math.floor(size[0] / sp + 0.5) * sp
    if int(spec["case.dim"]) == 3:  # a slice: the fluid's volume over the lattice's floor area
        h = nfluid * sp ** 3 / (L * math.floor(size[2] / sp + 0.5) * sp)
    else:
        h = nfluid * sp * sp / L
    k = math.pi / L
    return 2 * math.pi / math.sqrt(G * k * math.tanh(k * h)), L, h


def slosh(run, tol, t0, t1):
    """First-mode period over t0 <= t <= t1 (the tank at rest in its initial pose): the surface
    profile eta(x) of each snapshot (highest fluid particle in columns 2 l0 wide) projected on
    mode 1, a1 = 2 <(eta - <eta>) cos(pi x / L)>, and a damped sine fitted to a1(t) over periods
    0.5 to 1.5 T1; the fit must explain most of the signal (R^2 > 0.5) or the period means
    nothing.  T1 is linear theory on the model's effective geometry (linear_period).  The wave
    probe's own fit is reported (a single point is noisier)."""
    sp = float(run_spec(run)["fluid.spacing"])
    ts, a1, T1, L = [], [], None, None
    for t, x, v, p, ty, s in snaps(run):
        if t < t0 - 1e-9 or t > t1 + 1e-9:
            continue
        fl = ty == 0
        if T1 is None:
            T1, L, h = linear_period(run, int(fl.sum()))
        k = np.floor(x[fl, 0] / (2 * sp)).astype(int)
        cols = np.unique(k[(k >= 0) & (2 * sp * (k + 1) <= L + 1e-9)])
        eta = np.array([x[fl, 1][k == c].max() for c in cols])
        xc = (cols + 0.5) * 2 * sp
        ts.append(t)
        a1.append(2 * float(np.mean((eta - eta.mean()) * np.cos(math.pi * xc / L))))
    ts, a1 = np.array(ts), np.array(a1)
    if len(ts) < 10 or ts[-1] - ts[0] < 1.5 * T1:
        report(False, "sloshing period", "less than 1.5 periods of snapshots in t = %g..%g s" % (t0, t1))
        return
    periods = np.linspace(0.5 * T1, 1.5 * T1, 1001)
    T, zeta, amp, r2 = sine_fit(ts, a1, periods)
    print("# sloshing: effective tank length %.5f m, mean depth %.5f m: linear theory T1 = %.4f s" % (L, h, T1))
    print("# sloshing: mode-1 amplitude from %d snapshots, t = %g..%g s: period %.4f s (damped-sine fit, R^2 %.3f, "
          "amplitude %.4f m = %.2f l0, damping ratio %.3f); linear theory %.4f s: %+.2f %%"
          % (len(ts), ts[0], ts[-1], T, r2, amp, amp / sp, zeta, T1, 100 * (T / T1 - 1)))
    with h5py.File(run + "/probes.h5", "r") as h:
        t, w = h["time"][:], h["probes/W"][:]
    sel = (t >= t0) & (t <= t1)
    if sel.sum() > 10:
        Tw, zw, aw, rw = sine_fit(t[sel], w[sel], periods)
        print("# sloshing: wave probe W fit (reported): period %.4f s (%+.2f %%), R^2 %.3f, amplitude %.4f m"
              % (Tw, 100 * (Tw / T1 - 1), rw, aw))
    report(r2 > 0.5, "sloshing: the surface oscillates in the first mode (fit R^2 > 0.5)", "R^2 %.3f" % r2)
    report(abs(T / T1 - 1) < tol, "first-mode sloshing period within %g %% of linear theory" % (100 * tol),
           "%+.2f %%" % (100 * (T / T1 - 1)))


def release_exact(x, y, a, H, nterms=400):
    """The pressure p and horizontal acceleration a_x at t = 0+ of a column 0 <= x <= a, 0 <= y <= H,
    released from rest (back wall x = 0 and floor y = 0 rigid, face x = a and top y = H free).
    At t = 0+ the flow is at rest and incompressible, so p = rho g (H - y) + p~ with p~ harmonic,
    p~ = -rho g (H - y) on the face, p~ = 0 on the top, dp~/dn = 0 on the floor and the back wall:
    p~ = -(2 rho g / H) sum_n cos(k_n y) cosh(k_n x) / (k_n^2 cosh(k_n a)), k_n = (2n - 1) pi / (2H),
    a_x = -(1/rho) dp/dx (on the face (2 g / pi) ln cot(pi y / 4H) for a deep column: the log
    singularity at the toe).  Valid inside the column only (x <= a); the truncation error is
    below 2 rho g H / (pi^2 nterms) (0.6 Pa here)."""
    k = (2 * np.arange(1, nterms + 1) - 1) * np.pi / (2 * H)
    x, y = np.asarray(x, float)[:, None], np.asarray(y, float)[:, None]
    # cosh(k x) / cosh(k a) and sinh(k x) / cosh(k a) without overflow
    e1, e2 = np.exp(k * (x - a)), np.exp(-2 * k * x)
    den = 1 + np.exp(-2 * k * a)
    ch, sh = e1 * (1 + e2) / den, e1 * (1 - e2) / den
    c = np.cos(k * y)
    p = RHO * G * (H - y[:, 0]) - (2 * RHO * G / H) * (c * ch / k**2).sum(axis=1)
    ax = (2 * G / H) * (c * sh / k).sum(axis=1)
    return p, ax


def release(run, t_check, tol_p, tol_u):
    """The dam break's first steps against the exact t = 0+ solution (release_exact), at the
    snapshot nearest t_check (a few ms: the flow has moved far less than a spacing, so the
    t = 0+ field still holds to O(g t^2 / H)).
    Asserted:
      - the acting pressure (max(P, 0) under clamp_negative) of the fluid particles against
        the exact p: relative L2 error < tol_p;
      - the fluid's mean horizontal velocity against t times the exact mean a_x (the impulse
        of the back wall's pressure): relative error < tol_u."""
    spec = run_spec(run)
    if float(spec.get("mps.hydrostatic_split", "0")) != 0:
        report(False, "release: the run has no hydrostatic split", "mps.hydrostatic_split = " +
               spec["mps.hydrostatic_split"] + " (the snapshots' P is then P - R's model, not the acting pressure)")
        return
    lo, hi = (np.array(spec["fill." + k].split(), float) for k in ("min", "max"))
    a, H = hi[0] - lo[0], hi[1] - lo[1]
    clamp = spec.get("mps.clamp_negative", "yes") == "yes"
    best = None
    for t, x, v, p, ty, s in snaps(run):
        if t > 0 and (best is None or abs(t - t_check) < abs(best[0] - t_check)):
            best = (t, x, v, p, ty)
    if best is None:
        report(False, "release: a snapshot after the start", "none in " + run)
        return
    t, x, v, p, ty = best
    fl = ty == 0
    inside = fl & (x[:, 0] - lo[0] <= a)  # the exact field is defined inside the column only
    pe, _ = release_exact(x[inside, 0] - lo[0], x[inside, 1] - lo[1], a, H)
    pa = np.maximum(p[inside], 0) if clamp else p[inside]
    l2 = math.sqrt(((pa - pe) ** 2).sum() / (pe**2).sum())
    _, axe = release_exact(np.minimum(x[fl, 0] - lo[0], a), x[fl, 1] - lo[1], a, H)
    du = v[fl, 0].mean() / (t * axe.mean()) - 1
    print("# release t = %.4f s: pressure L2 error %.2f %% (%d particles, exact peak %.0f Pa); "
          "mean horizontal velocity %+.2f %% of the exact impulse" % (t, 100 * l2, inside.sum(), pe.max(), 100 * du))
    report(l2 < tol_p, "released column: pressure within %g %% (L2) of the exact t = 0+ field" % (100 * tol_p),
           "%.2f %%" % (100 * l2))
    report(abs(du) < tol_u, "released column: mean horizontal velocity within %g %% of the exact impulse"
           % (100 * tol_u), "%+.2f %%" % (100 * du))


def contained(run, x0, x1, y0, margin, maxcorr=0):
    sm = summary(run)
    corr, esc = int(sm.get("wall_corrections", -1)), int(sm.get("escaped", -1))
    print("# %s: status %s, %d wall-limit corrections, %d escaped, %s PPE solves above tolerance"
          % (run.rsplit("/", 1)[-1], sm.get("status"), corr, esc, sm.get("ppe_not_converged", "?")))
    report(sm.get("status") == "ok", "the run finished (summary status ok)", "status %s" % sm.get("status"))
    report(0 <= corr <= maxcorr, "no wall-limit correction%s (fluid put back inside a wall: a leak)"
           % ("" if maxcorr == 0 else " beyond %d" % maxcorr), "%d corrections" % corr)
    report(esc == 0, "no particle escaped the tank (summary)", "%d escaped" % esc)
    worst, n, count0, same = 0.0, 0, None, True
    for t, x, v, p, ty, s in snaps(run):
        fl = ty == 0
        count = len(ty)
        count0 = count if count0 is None else count0
        same &= count == count0 and (ty == 3).sum() == 0
        out = np.maximum.reduce([x0 - x[fl, 0], x[fl, 0] - x1, y0 - x[fl, 1]])
        worst = worse(worst, float(out.max()))
        n += 1
    if n == 0:
        report(False, "particle count constant, none escaped", "no snapshots in " + run)
        report(False, "no fluid particle leaks through a wall", "no snapshots in " + run)
        return
    report(same, "particle count constant, none escaped", "count or escapes changed")
    report(worst <= margin, "no fluid particle leaks through a wall", "%.4g m beyond the wall surface" % worst)


MODES = {  # mode: (function, least and most numeric arguments after RUNDIR)
    "hydro": (lambda *a: hydro(*a), 5, 5),
    "dambreak": (lambda *a: dambreak(*a), 3, 4),
    "slosh": (lambda *a: slosh(*a), 3, 3),
    "release": (lambda *a: release(*a), 3, 3),
    "contained": (lambda *a: contained(*a), 4, 5),
}

if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in MODES:
        sys.stderr.write("fluid_check.py: usage: fluid_check.py {%s} RUNDIR ARGS... (see the docstring)\n"
                         % "|".join(MODES))
        sys.exit(2)
    fn, lo, hi = MODES[sys.argv[1]]
    args = sys.argv[3:]
    if not lo <= len(args) <= hi:
        sys.stderr.write("fluid_check.py: %s takes %d..%d numbers after RUNDIR, got %d\n" % (sys.argv[1], lo, hi, len(args)))
        sys.exit(2)
    fn(sys.argv[2], *map(float, args))
