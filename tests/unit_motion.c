/* unit_motion.c - the tank's prescribed motion (solver/motion.c) against closed forms computed
 * here, independently of motion.c's own formulas:
 *   - roll (docs/method.md section 4, the paper's law as motion.h states it):
 *     theta(t) = alpha(t) theta0 sin(2 pi t / T), alpha = 0.5 (1 + tanh(2 pi t / T - pi)) for
 *     t < T, 1 after; a tank point X is at x = R(theta) (X - a) + a and moves at
 *     v = theta'(t) ez x (x - a), theta' differentiated by hand;
 *   - table: translation and angles (R = Rz Ry Rx) interpolated linearly between rows, so
 *     between rows d' and the angles' rates are the rows' slopes, v = d' + R' (X - a) with R'
 *     by the product rule; before the first and after the last row the pose is held (v = 0).
 * Both of motion.c's paths are checked against the closed form: motion_point (per point,
 * used by the wall limit) and motion_frame_at + motion_frame_point (poses once per step,
 * used to place the walls).  Comparing the two paths with each other proves nothing, since
 * motion_point is those two calls.
 *
 * Tolerances.  Positions: a few roundings of theta or the interpolated angles, of cos/sin, of
 * a 3-term product and the sum with a, each below eps of |X - a| + |a| + |d|: 16 eps of that.
 * Velocities: motion.c differentiates the pose by a central difference over h = POSE_H =
 * 1e-7 s, error <= h^2/6 max|x'''| (truncation) + the round-off of the two positions divided
 * by 2 h, about eps (|X - a| + |a| + |d|) / h each: tolerance h^2/6 M3 + 8 eps (...) / h,
 * M3 a bound on |x'''| (below).  The round-off term dominates, about 2e-8 m/s for points a
 * metre from the origin, against speeds of 0.1-1 m/s: a wrong sign, factor, rate or axis
 * shows by orders of magnitude. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "case.h"
#include "motion.h"
#include "testlib.h"

#define PI 3.14159265358979323846
#define H 1e-7 /* s: motion.c's POSE_H, the central difference of the pose */

/* 3x3 row-major product C = A B */
static void mul3(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* elementary rotation by angle q about axis ax (0 x, 1 y, 2 z), and its derivative d/dq */
static void rot_axis(int ax, double q, double R[9], double dR[9])
{
    double c = cos(q), s = sin(q);
    int u = (ax + 1) % 3, w = (ax + 2) % 3; /* the rotation turns u towards w */
    memset(R, 0, 9 * sizeof *R);
    memset(dR, 0, 9 * sizeof *dR);
    R[4 * ax] = 1;
    R[3 * u + u] = c, R[3 * u + w] = -s, R[3 * w + u] = s, R[3 * w + w] = c;
    dR[3 * u + u] = -s, dR[3 * u + w] = -c, dR[3 * w + u] = c, dR[3 * w + w] = -s;
}

static double norm3(const double a[3]) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

/* largest |got - want| over the 3 components */
static double diff3(const double a[3], const double b[3])
{
    return fmax(fabs(a[0] - b[0]), fmax(fabs(a[1] - b[1]), fabs(a[2] - b[2])));
}

typedef struct worst {
    double err, tol, ratio; /* the error and its tolerance at the worst ratio */
    int n, bad;
} worst;

static void note(worst *w, double err, double tol)
{
    w->n++;
    w->bad += !(err <= tol);
    if (err / tol > w->ratio || w->n == 1)
        w->ratio = err / tol, w->err = err, w->tol = tol;
}

/* test points: a tank-sized cloud around the axis, the axis point itself, and a far point */
static void test_point(int k, double X[3])
{
    unsigned long long s = 0xC0FFEEULL + 7919ULL * (unsigned long long)k;
    X[0] = 1.2 * tl_urand(&s) - 0.15;
    X[1] = 0.6 * tl_urand(&s) - 0.05;
    X[2] = 0.2 * tl_urand(&s) - 0.1;
    if (k == 0)
        X[0] = 0.45, X[1] = 0, X[2] = 0.03;
}
#define NPOINT 40

static void roll(void)
{
    motion m = {0};
    m.type = MOTION_ROLL;
    m.ramp = RAMP_TANH;
    m.a[0] = 0.45, m.a[1] = 0, m.a[2] = 0; /* docs/method.md section 4: the floor centre */
    m.theta0 = 4 * PI / 180;
    m.T = 1.6312;
    const double w = 2 * PI / m.T, th0 = m.theta0;
    /* |x'''| <= |X - a| (|theta'''| + 3 |theta'| |theta''| + |theta'|^3); each derivative of
     * alpha (|alpha^(k)| <= w^k for k <= 3) and of sin brings at most a factor w, so
     * |theta^(k)| <= 2^k th0 w^k: M3 <= (8 th0 w^3 + 3 8 th0^2 w^3 + 8 th0^3 w^3) |X - a| */
    const double M3 = 8 * th0 * w * w * w * (1 + 3 * th0 + th0 * th0);
    worst wx = {0}, wv = {0}, wxf = {0}, wvf = {0};
    double vmax = 0, thmax = 0;
    /* the ramp (t < T) and the steady roll; none within 2 h of T, where alpha jumps from
     * 0.5 (1 + tanh pi) = 0.9963 to 1 and theta' with it */
    const double ts[] = {0.0, 0.05, 0.13, 0.54, 0.8156, 0.95, 1.36, 1.6311, 1.6313, 1.77, 2.59, 3.3, 7.77};
    for (size_t q = 0; q < sizeof ts / sizeof ts[0]; q++) {
        double t = ts[q], th, thd;
        if (t < m.T) {
            double u = w * t - PI, al = 0.5 * (1 + tanh(u)), ald = 0.5 * w / (cosh(u) * cosh(u));
            th = al * th0 * sin(w * t);
            thd = th0 * (ald * sin(w * t) + al * w * cos(w * t));
        } else {
            th = th0 * sin(w * t);
            thd = th0 * w * cos(w * t);
        }
        thmax = fmax(thmax, fabs(th));
        double c = cos(th), s = sin(th);
        motion_frame f;
        motion_frame_at(&m, t, &f);
        for (int k = 0; k < NPOINT; k++) {
            double X[3], r[3], x[3], v[3], xe[3], ve[3], xf[3], vf[3];
            test_point(k, X);
            for (int i = 0; i < 3; i++)
                r[i] = X[i] - m.a[i];
            xe[0] = c * r[0] - s * r[1] + m.a[0];
            xe[1] = s * r[0] + c * r[1] + m.a[1];
            xe[2] = X[2];
            ve[0] = -thd * (xe[1] - m.a[1]); /* theta' ez x (x - a) */
            ve[1] = thd * (xe[0] - m.a[0]);
            ve[2] = 0;
            vmax = fmax(vmax, norm3(ve));
            motion_point(&m, t, X, x, v);
            motion_frame_point(&f, X, xf, vf);
            double scale = norm3(r) + norm3(m.a);
            double tx = 16 * DBL_EPSILON * scale, tv = H * H / 6 * M3 * norm3(r) + 8 * DBL_EPSILON * scale / H;
            note(&wx, diff3(x, xe), tx);
            note(&wv, diff3(v, ve), tv);
            note(&wxf, diff3(xf, xe), tx);
            note(&wvf, diff3(vf, ve), tv);
        }
    }
    printf("# roll: |theta| up to %.4f rad, speeds up to %.3f m/s; worst errors x %.3g m (tol %.3g), "
           "v %.3g m/s (tol %.3g)\n", thmax, vmax, wx.err, wx.tol, wv.err, wv.tol);
    TL_CHECK(!wx.bad, "roll: motion_point position = R(theta(t)) (X - a) + a of the paper's law",
             "%d of %d points off, worst %.3g m against %.3g m", wx.bad, wx.n, wx.err, wx.tol);
    TL_CHECK(!wv.bad, "roll: motion_point velocity = theta'(t) ez x (x - a), theta' analytic",
             "%d of %d points off, worst %.3g m/s against %.3g m/s", wv.bad, wv.n, wv.err, wv.tol);
    TL_CHECK(!wxf.bad && !wvf.bad, "roll: the per-step frame (motion_frame_point) gives the same closed form",
             "positions %d, velocities %d of %d off (worst %.3g m, %.3g m/s)", wxf.bad, wvf.bad, wxf.n, wxf.err,
             wvf.err);
}

/* a table: t, x, y, z, rx, ry, rz (s, m, rad) */
static double tab[] = {
    0.2, 0.00, 0.000, 0.00, 0.00, 0.00, 0.00,
    0.7, 0.03, -0.010, 0.02, 0.05, -0.02, 0.10,
    1.1, -0.02, 0.015, 0.00, -0.04, 0.03, -0.06,
    2.0, 0.05, 0.000, -0.01, 0.02, 0.06, 0.08,
};
#define NROW ((int)(sizeof tab / sizeof tab[0] / 7))

static void table(void)
{
    motion m = {0};
    m.type = MOTION_TABLE;
    m.a[0] = 0.45, m.a[1] = 0.1, m.a[2] = -0.02;
    m.n = NROW;
    m.tab = tab; /* not owned: no motion_release */
    worst wx = {0}, wv = {0}, wxf = {0}, wvf = {0};
    int held = 0, nheld = 0;
    double vmax = 0;
    /* inside each interval (not within 2 h of a row), then outside the table's span */
    const double ts[] = {0.21, 0.45, 0.69, 0.71, 0.9, 1.09, 1.1001, 1.5, 1.99, 0.0, 0.1999, 2.0001, 5.0};
    for (size_t q = 0; q < sizeof ts / sizeof ts[0]; q++) {
        double t = ts[q], p[7], dp[7] = {0};
        int lo = -1;
        for (int k = 0; k + 1 < NROW; k++)
            if (tab[7 * k] < t && t < tab[7 * (k + 1)])
                lo = k;
        if (lo < 0) { /* held at the first or the last row */
            memcpy(p, t < tab[0] ? tab : &tab[7 * (NROW - 1)], sizeof p);
        } else {
            const double *a = &tab[7 * lo], *b = &tab[7 * lo + 7];
            double dt = b[0] - a[0], s = (t - a[0]) / dt;
            for (int i = 1; i < 7; i++) {
                p[i] = a[i] + s * (b[i] - a[i]);
                dp[i] = (b[i] - a[i]) / dt;
            }
        }
        /* R = Rz Ry Rx, R' = Rz' Ry Rx rz' + Rz Ry' Rx ry' + Rz Ry Rx' rx' */
        double Rx[9], Ry[9], Rz[9], dRx[9], dRy[9], dRz[9], T1[9], R[9], Rd[9] = {0}, A[9];
        rot_axis(0, p[4], Rx, dRx);
        rot_axis(1, p[5], Ry, dRy);
        rot_axis(2, p[6], Rz, dRz);
        mul3(Ry, Rx, T1);
        mul3(Rz, T1, R);
        mul3(dRz, T1, A);
        for (int i = 0; i < 9; i++)
            Rd[i] += A[i] * dp[6];
        mul3(dRy, Rx, T1);
        mul3(Rz, T1, A);
        for (int i = 0; i < 9; i++)
            Rd[i] += A[i] * dp[5];
        mul3(Ry, dRx, T1);
        mul3(Rz, T1, A);
        for (int i = 0; i < 9; i++)
            Rd[i] += A[i] * dp[4];
        /* |x'''| <= |X - a| Om^3, Om = |rx'| + |ry'| + |rz'|: constant rates, each factor's
         * third derivative bounded by its rate cubed (the translation is linear) */
        double Om = fabs(dp[4]) + fabs(dp[5]) + fabs(dp[6]);
        motion_frame f;
        motion_frame_at(&m, t, &f);
        for (int k = 0; k < NPOINT; k++) {
            double X[3], r[3], x[3], v[3], xe[3], ve[3], xf[3], vf[3];
            test_point(k, X);
            for (int i = 0; i < 3; i++)
                r[i] = X[i] - m.a[i];
            for (int i = 0; i < 3; i++) {
                xe[i] = R[3 * i] * r[0] + R[3 * i + 1] * r[1] + R[3 * i + 2] * r[2] + m.a[i] + p[1 + i];
                ve[i] = Rd[3 * i] * r[0] + Rd[3 * i + 1] * r[1] + Rd[3 * i + 2] * r[2] + dp[1 + i];
            }
            vmax = fmax(vmax, norm3(ve));
            motion_point(&m, t, X, x, v);
            motion_frame_point(&f, X, xf, vf);
            double scale = norm3(r) + norm3(m.a) + norm3(&p[1]);
            double tx = 16 * DBL_EPSILON * scale, tv = H * H / 6 * Om * Om * Om * norm3(r) + 8 * DBL_EPSILON * scale / H;
            note(&wx, diff3(x, xe), tx);
            note(&wv, diff3(v, ve), tv);
            note(&wxf, diff3(xf, xe), tx);
            note(&wvf, diff3(vf, ve), tv);
            if (lo < 0) { /* the held pose: both poses of the difference are the same bits */
                nheld++;
                held += v[0] == 0 && v[1] == 0 && v[2] == 0;
            }
        }
    }
    printf("# table: speeds up to %.3f m/s; worst errors x %.3g m (tol %.3g), v %.3g m/s (tol %.3g)\n", vmax, wx.err,
           wx.tol, wv.err, wv.tol);
    TL_CHECK(!wx.bad, "table: motion_point position = Rz Ry Rx (X - a) + a + d of the interpolated row values",
             "%d of %d points off, worst %.3g m against %.3g m", wx.bad, wx.n, wx.err, wx.tol);
    TL_CHECK(!wv.bad, "table: motion_point velocity = d' + R' (X - a) from the rows' slopes",
             "%d of %d points off, worst %.3g m/s against %.3g m/s", wv.bad, wv.n, wv.err, wv.tol);
    TL_CHECK(!wxf.bad && !wvf.bad, "table: the per-step frame (motion_frame_point) gives the same closed form",
             "positions %d, velocities %d of %d off (worst %.3g m, %.3g m/s)", wxf.bad, wvf.bad, wxf.n, wxf.err,
             wvf.err);
    TL_CHECK(nheld > 0 && held == nheld, "table: outside the rows' span the pose is held, velocity exactly 0",
             "%d of %d points moving", nheld - held, nheld);
}

int main(void)
{
    roll();
    table();
    return tl_finish();
}
