/* unit_impacts.c - the impact detection of mpsfem-post impacts (post_impacts_find) on synthetic
 * records with known pulses:
 *   1. two Gaussian pulses per roll cycle over 5 cycles, on a slow hydrostatic offset with
 *      small noise: all 10 found at the right sample, peaks exact, impulse, rise time and
 *      duration against the exact values of the noise-free signal (and the rise against
 *      sigma sqrt(2 ln 10), the Gaussian's 10 %-to-peak time);
 *   2. a one-sample spike beside a pulse: counted once, its plateau peak shows it;
 *   3. a cycle with one pulse above the threshold: one impact there; three pulses in a cycle
 *      with K = 2: the two highest, in time order; a record starting inside a pulse: NaN
 *      rise and impulse; a record shorter than one cycle: no impacts, no error;
 *   4. bad input: NaN (the message names the sample time), period <= 0, n < 2, K < 1,
 *      time not increasing.
 *
 * `unit_impacts --make-run DIR SPEC [--nan]` instead writes a synthetic run folder for
 * tests/test_post.sh: DIR/spec.txt (SPEC resolved, as the solver writes it) and DIR/probes.h5
 * (through the solver's writer) with probes W (wave), P and Q (pressure) over 3.5 roll
 * periods T of SPEC sampled every 1 ms: P has pulses of 1000 c Pa at (c - 1 + 0.3) T and
 * 500 Pa at (c - 1 + 0.7) T in cycle c (sigma 5 ms, on the sample), one of 2500 Pa in the
 * half cycle after the third; Q one pulse of 800 Pa per cycle at 0.5 T.  --nan: P is NaN
 * at sample 1234. */
#define _XOPEN_SOURCE 700 /* M_PI */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "case.h"
#include "post_impacts.h"
#include "runio.h"
#include "spec.h"
#include "testlib.h"

static double gauss(double t, double c, double A, double sigma)
{
    double x = (t - c) / sigma;
    return A * exp(-0.5 * x * x);
}

/* ---- 1. two Gaussian pulses per cycle over 5 cycles --------------------------------------- */

#define T1 1.6          /* s, roll period */
#define SIG1 0.01       /* s, pulse width */
#define DT1 0.0025      /* s = sigma / 4 */
#define NCYC1 5
#define NPULSE1 (2 * NCYC1)

typedef struct model1 {
    double c[NPULSE1], A[NPULSE1]; /* centres (between samples), heights */
} model1;

static double offset1(double t) { return 20 + 10 * sin(2 * M_PI * t / T1); } /* the slow hydrostatic part */

static double signal1(const model1 *m, double t) /* noise-free */
{
    double s = offset1(t);
    for (int j = 0; j < NPULSE1; j++)
        s += gauss(t, m->c[j], m->A[j], SIG1);
    return s;
}

/* the exact integral of signal1 over [a, b]: the offset's and the Gaussians' in closed form */
static double integral1(const model1 *m, double a, double b)
{
    double w = 2 * M_PI / T1;
    double J = 20 * (b - a) - 10 / w * (cos(w * b) - cos(w * a));
    for (int j = 0; j < NPULSE1; j++)
        J += m->A[j] * SIG1 * sqrt(M_PI / 2) * (erf((b - m->c[j]) / (SIG1 * M_SQRT2)) - erf((a - m->c[j]) / (SIG1 * M_SQRT2)));
    return J;
}

/* where signal1 crosses level L between a (below) and b (above), or reversed: bisection */
static double crossing1(const model1 *m, double a, double b, double L)
{
    double fa = signal1(m, a) - L;
    for (int it = 0; it < 200; it++) {
        double x = 0.5 * (a + b), fx = signal1(m, x) - L;
        if ((fx < 0) == (fa < 0))
            a = x, fa = fx;
        else
            b = x;
    }
    return 0.5 * (a + b);
}

static void test_gaussians(void)
{
    model1 m;
    unsigned long long rng = 0x9e3779b97f4a7c15ULL;
    for (int k = 0; k < NCYC1; k++) {
        /* centres 0.35 T and 0.8 T into the cycle, moved off the sample grid by up to 0.45 dt */
        m.c[2 * k] = (k + 0.35) * T1 + 0.9 * (tl_urand(&rng) - 0.5) * DT1;
        m.c[2 * k + 1] = (k + 0.8) * T1 + 0.9 * (tl_urand(&rng) - 0.5) * DT1;
        m.A[2 * k] = 3000 + 100 * k;
        m.A[2 * k + 1] = 2000 - 50 * k;
    }
    int n = (int)lround(NCYC1 * T1 / DT1) + 1;
    double *t = malloc(sizeof *t * (size_t)n), *p = malloc(sizeof *p * (size_t)n);
    for (int i = 0; i < n; i++) {
        t[i] = i * DT1;
        p[i] = signal1(&m, t[i]) + 2 * (tl_urand(&rng) - 0.5); /* noise: uniform +-1 Pa */
    }
    post_impacts_found r;
    mf_err e;
    mf_err_clear(&e);
    mf_status st = post_impacts_find(t, p, n, T1, 2, -1, 0.1, &r, &e);
    TL_CHECK(!st && r.n == NPULSE1 && r.ncycles == NCYC1 && r.first_cycle == 1 && r.nincomplete == 0,
             "gaussians: all 10 impacts of 5 whole cycles found", "status %d (%s), %d impacts, %d cycles from %d, %d incomplete",
             st, e.msg, r.n, r.ncycles, r.first_cycle, r.nincomplete);
    TL_CHECK(fabs(r.threshold - 0.1 * r.pmax) < 1e-9 * r.pmax && r.pmax > 3400,
             "gaussians: default threshold is 10 % of the largest pressure", "threshold %g, largest %g", r.threshold, r.pmax);
    int bad_order = 0, bad_time = 0, bad_peak = 0, bad_plateau = 0, bad_window = 0;
    double worst_J = 0, worst_rise = 0, worst_rise_a = 0, worst_dur = 0, worst_Jg = 0;
    for (int j = 0; j < r.n && j < NPULSE1; j++) {
        const post_impact *q = &r.imp[j];
        if (q->cycle != j / 2 + 1 || q->index != j % 2 + 1)
            bad_order++;
        /* the peak is the sample nearest the centre (the noise, +-1 Pa, is far below the 4 Pa
         * or more by which the second-nearest sample is lower), exactly its value */
        int near = (int)lround(m.c[j] / DT1);
        if (q->ipeak != near || fabs(q->t_peak - m.c[j]) > DT1)
            bad_time++;
        if (q->peak != p[q->ipeak] || q->t_peak != t[q->ipeak])
            bad_peak++;
        /* the 3-sample mean at the top of a pulse 4 samples wide (sigma): within 3 % */
        if (!(q->plateau <= q->peak && q->plateau > 0.97 * q->peak))
            bad_plateau++;
        /* W/2 = 0.05 s = 20 dt: the samples at exactly +-W/2 included, despite rounded times */
        if (q->ipeak - q->i0 != 20 || q->i1 - q->ipeak != 20)
            bad_window++;
        /* the exact values: the noise-free signal's stretch above L = 0.1 P (P as found) */
        double L = 0.1 * q->peak;
        double up = crossing1(&m, m.c[j] - 5 * SIG1, m.c[j], L), dn = crossing1(&m, m.c[j], m.c[j] + 5 * SIG1, L);
        double J = integral1(&m, up, dn);
        worst_J = fmax(worst_J, fabs(q->impulse / J - 1));
        worst_rise = fmax(worst_rise, fabs(q->rise - (q->t_peak - up)) / DT1);
        worst_rise_a = fmax(worst_rise_a, fabs(q->rise - SIG1 * sqrt(2 * log(10))) / DT1);
        worst_dur = fmax(worst_dur, fabs(q->duration - (dn - up)) / DT1);
        /* what the Gaussian alone gives above 10 % of its own peak: A sigma sqrt(2 pi) erf(sqrt(ln 10)) */
        worst_Jg = fmax(worst_Jg, fabs(q->impulse / (m.A[j] * SIG1 * sqrt(2 * M_PI) * erf(sqrt(log(10)))) - 1));
    }
    TL_CHECK(!bad_order, "gaussians: cycles 1..5, index 1, 2 in time order", "%d out of order", bad_order);
    TL_CHECK(!bad_time, "gaussians: each peak at the sample nearest the pulse's centre (within one sample)",
             "%d misplaced", bad_time);
    TL_CHECK(!bad_peak, "gaussians: peak and t_peak are exactly the peak sample's", "%d differ", bad_peak);
    TL_CHECK(!bad_plateau, "gaussians: plateau peak within 3 % below the peak (pulses several samples wide)",
             "%d off", bad_plateau);
    TL_CHECK(!bad_window, "gaussians: window = the 41 samples within +-W/2 of the peak", "%d off", bad_window);
    /* The trapezoid rule's error over the stretch is about (dt^2 / 12) (p'(a) - p'(b)); for a
     * Gaussian cut at 10 % (p' = 0.1 A c / sigma^2 at c = sigma sqrt(2 ln 10)) that is
     * (dt / sigma)^2 * 0.015 of the integral: 9e-4 at dt = sigma / 4.  The linear ends add the
     * same order; the noise (uniform +-1 Pa over ~17 samples) about 1e-4.  Asserted 0.3 %. */
    printf("# gaussians: impulse vs the exact integral of the noise-free signal over its stretch: worst %.3g %%; "
           "vs A sigma sqrt(2 pi) erf(sqrt(ln 10)) = %.5f of the Gaussian's total (no offset): worst %.3g %%\n",
           100 * worst_J, erf(sqrt(log(10))), 100 * worst_Jg);
    TL_CHECK(worst_J < 3e-3, "gaussians: impulse within 0.3 % of the exact integral", "worst %.3g %%", 100 * worst_J);
    /* linear interpolation of the 10 % crossing: the Gaussian's curvature there,
     * p'' / p' = (2 ln 10 - 1) / (sigma sqrt(2 ln 10)), moves it by up to p''/p' (dt/2)^2 / 2 =
     * 0.05 dt at dt = sigma / 4.  Asserted 0.1 dt. */
    printf("# gaussians: rise vs t_peak - exact crossing: worst %.3g dt; vs sigma sqrt(2 ln 10): worst %.3g dt; "
           "duration vs exact: worst %.3g dt\n", worst_rise, worst_rise_a, worst_dur);
    TL_CHECK(worst_rise < 0.1, "gaussians: rise time within 0.1 dt of t_peak minus the exact 10 % crossing",
             "worst %.3g dt", worst_rise);
    /* the peak sample is up to dt/2 from the centre; the offset moves the crossing by
     * 0.9 x 30 Pa / p' ~ 0.2 dt: the analytic 10 %-to-peak time within one sample */
    TL_CHECK(worst_rise_a < 1.0, "gaussians: rise time within one sample of sigma sqrt(2 ln 10)", "worst %.3g dt",
             worst_rise_a);
    TL_CHECK(worst_dur < 0.2, "gaussians: duration within 0.2 dt of the exact stretch", "worst %.3g dt", worst_dur);
    post_impacts_found_release(&r);
    free(t);
    free(p);
}

/* ---- 2. 3. pulses put where a rule matters ------------------------------------------------- */

typedef struct pulse {
    double c, A;
} pulse;

/* t[n] every dt from 0, p = sum of Gaussians of width sigma at the given centres, no noise */
static void pulses(double *t, double *p, int n, double dt, double sigma, const pulse *q, int nq)
{
    for (int i = 0; i < n; i++) {
        t[i] = i * dt;
        p[i] = 0;
        for (int j = 0; j < nq; j++)
            p[i] += gauss(t[i], q[j].c, q[j].A, sigma);
    }
}

#define T2 1.6
#define DT2 0.0025
#define SIG2 0.01

static void test_spike(void)
{
    pulse q[6];
    for (int k = 0; k < 3; k++) {
        q[2 * k] = (pulse){(k + 0.3) * T2, 2000};
        q[2 * k + 1] = (pulse){(k + 0.75) * T2, 1500};
    }
    int n = (int)lround(3 * T2 / DT2) + 1;
    double t[2000], p[2000];
    pulses(t, p, n, DT2, SIG2, q, 6);
    int top = (int)lround(q[2].c / DT2), spike = top + 3; /* a one-sample spike 3 samples after cycle 2's first top */
    p[spike] += 3000;
    post_impacts_found r;
    mf_err e;
    mf_err_clear(&e);
    mf_status st = post_impacts_find(t, p, n, T2, 2, -1, 0.1, &r, &e);
    int in2 = 0;
    for (int j = 0; j < r.n; j++)
        in2 += r.imp[j].cycle == 2;
    TL_CHECK(!st && r.n == 6 && in2 == 2 && r.imp[2].ipeak == spike && r.imp[3].ipeak == (int)lround(q[3].c / DT2),
             "spike: counted once (the pulse's own top beside it is not a second impact)",
             "status %d, %d impacts, %d in cycle 2, its first at sample %d (spike %d, top %d)", st, r.n, in2,
             r.n > 2 ? r.imp[2].ipeak : -1, spike, top);
    if (r.n == 6) {
        const post_impact *s = &r.imp[2];
        printf("# spike: peak %.1f Pa, plateau %.1f Pa; the smooth pulses' plateau/peak %.4f\n", s->peak, s->plateau,
               r.imp[0].plateau / r.imp[0].peak);
        /* the largest of the three 3-sample means holding the spike (spike / 3 + the pulse
         * there) is the window's largest */
        double m3 = 0;
        for (int i = spike - 1; i <= spike + 1; i++)
            m3 = fmax(m3, (p[i - 1] + p[i] + p[i + 1]) / 3.0);
        TL_CHECK(s->peak == p[spike] && s->plateau == m3 &&
                     s->plateau < 0.7 * s->peak && r.imp[0].plateau > 0.97 * r.imp[0].peak,
                 "spike: its plateau peak is well below the peak (one sample), a smooth pulse's is not",
                 "spike peak %g plateau %g; smooth %g %g", s->peak, s->plateau, r.imp[0].peak, r.imp[0].plateau);
    }
    post_impacts_found_release(&r);
}

static void test_counts(void)
{
    double t[3000], p[3000];
    mf_err e;
    mf_err_clear(&e);
    post_impacts_found r;
    int n = (int)lround(4 * T2 / DT2) + 1;

    /* two pulses per cycle, but in cycle 3 the second is 100 Pa, below 10 % of 3000 Pa */
    pulse q[8];
    for (int k = 0; k < 4; k++) {
        q[2 * k] = (pulse){(k + 0.3) * T2, 3000};
        q[2 * k + 1] = (pulse){(k + 0.7) * T2, k == 2 ? 100 : 1200};
    }
    pulses(t, p, n, DT2, SIG2, q, 8);
    mf_status st = post_impacts_find(t, p, n, T2, 2, -1, 0.1, &r, &e);
    int in3 = 0;
    for (int j = 0; j < r.n; j++)
        in3 += r.imp[j].cycle == 3;
    TL_CHECK(!st && r.n == 7 && in3 == 1 && r.imp[4].cycle == 3 && r.imp[4].index == 1 && r.imp[5].cycle == 4 &&
                 r.imp[5].index == 1,
             "one pulse above the threshold in cycle 3: one impact there", "status %d, %d impacts, %d in cycle 3", st, r.n,
             in3);
    post_impacts_found_release(&r);
    /* ... and with an explicit threshold of 50 Pa the small one counts */
    st = post_impacts_find(t, p, n, T2, 2, 50, 0.1, &r, &e);
    TL_CHECK(!st && r.n == 8 && r.threshold == 50, "--threshold 50 Pa: the 100 Pa pulse counts", "status %d, %d impacts",
             st, r.n);
    post_impacts_found_release(&r);

    /* three pulses in each cycle, K = 2: the two highest (3000, 2000 Pa), in time order */
    pulse q3[12];
    for (int k = 0; k < 4; k++) {
        q3[3 * k] = (pulse){(k + 0.2) * T2, 1000};
        q3[3 * k + 1] = (pulse){(k + 0.5) * T2, 3000};
        q3[3 * k + 2] = (pulse){(k + 0.8) * T2, 2000};
    }
    pulses(t, p, n, DT2, SIG2, q3, 12);
    st = post_impacts_find(t, p, n, T2, 2, -1, 0.1, &r, &e);
    int bad = st || r.n != 8;
    for (int j = 0; !bad && j < r.n; j++)
        bad = r.imp[j].index != j % 2 + 1 || fabs(r.imp[j].peak - (j % 2 ? 2000 : 3000)) > 1 ||
              fabs(r.imp[j].t_peak - q3[3 * (j / 2) + 1 + j % 2].c) > DT2;
    TL_CHECK(!bad, "three pulses a cycle, K = 2: the two highest, reported in time order",
             "status %d, %d impacts, first %g Pa at %g s", st, r.n, r.n ? r.imp[0].peak : 0, r.n ? r.imp[0].t_peak : 0);
    post_impacts_found_release(&r);
    st = post_impacts_find(t, p, n, T2, 3, -1, 0.1, &r, &e);
    TL_CHECK(!st && r.n == 12 && r.imp[0].peak < 1001 && r.imp[0].index == 1 && r.imp[2].index == 3,
             "three pulses a cycle, K = 3: all three", "status %d, %d impacts", st, r.n);
    post_impacts_found_release(&r);

    /* a record that starts inside a pulse (p(0) = 13.5 % of its peak): rise and impulse NaN */
    pulse q0[2] = {{0.02, 3000}, {0.5 * T2, 2000}};
    int n2 = (int)lround(2 * T2 / DT2) + 1;
    pulses(t, p, n2, DT2, SIG2, q0, 2);
    st = post_impacts_find(t, p, n2, T2, 2, -1, 0.1, &r, &e);
    TL_CHECK(!st && r.n == 2 && r.nincomplete == 1 && isnan(r.imp[0].rise) && isnan(r.imp[0].impulse) &&
                 isnan(r.imp[0].duration) && !isnan(r.imp[1].impulse),
             "a record starting inside an impact: its rise, impulse and duration are NaN", "status %d, %d impacts, %d incomplete",
             st, r.n, r.nincomplete);
    post_impacts_found_release(&r);

    /* a flat top of two equal samples is one impact, at the earlier */
    double tt[21], pt[21] = {0};
    for (int i = 0; i < 21; i++)
        tt[i] = 0.1 * i;
    pt[5] = pt[6] = 100;
    st = post_impacts_find(tt, pt, 21, 1.0, 2, -1, 0.1, &r, &e);
    TL_CHECK(!st && r.n == 1 && r.imp[0].ipeak == 5, "a flat top of two equal samples: one impact, at the earlier",
             "status %d, %d impacts, the first at sample %d", st, r.n, r.n ? r.imp[0].ipeak : -1);
    post_impacts_found_release(&r);

    /* shorter than one cycle: no whole cycle, no impacts, no error */
    st = post_impacts_find(t, p, (int)lround(0.9 * T2 / DT2), T2, 2, -1, 0.1, &r, &e);
    TL_CHECK(!st && r.ncycles == 0 && r.n == 0 && !r.imp, "a record shorter than one cycle: no impacts, no error",
             "status %d, %d cycles, %d impacts", st, r.ncycles, r.n);
    post_impacts_found_release(&r);
    /* exactly one cycle (0 .. T, the last sample at T): one whole cycle */
    st = post_impacts_find(t, p, (int)lround(T2 / DT2) + 1, T2, 2, -1, 0.1, &r, &e);
    TL_CHECK(!st && r.ncycles == 1, "a record of exactly one period: one whole cycle", "status %d, %d cycles", st,
             r.ncycles);
    post_impacts_found_release(&r);
}

/* ---- 4. bad input ------------------------------------------------------------------------- */

static void test_bad(void)
{
    double t[200], p[200];
    for (int i = 0; i < 200; i++)
        t[i] = 0.01 * i, p[i] = 100 * sin(i);
    post_impacts_found r;
    mf_err e;
    mf_err_clear(&e);
    p[57] = NAN;
    mf_status st = post_impacts_find(t, p, 200, 0.5, 2, -1, 0.1, &r, &e);
    TL_CHECK(st == MF_EINPUT && strstr(e.msg, "pressure is nan at t = 0.57 s (sample 57)") && !r.imp && r.n == 0,
             "NaN pressure refused, naming the sample time", "status %d: %s", st, e.msg);
    p[57] = INFINITY;
    st = post_impacts_find(t, p, 200, 0.5, 2, -1, 0.1, &r, &e);
    TL_CHECK(st == MF_EINPUT && strstr(e.msg, "at t = 0.57 s"), "infinite pressure refused", "status %d: %s", st, e.msg);
    p[57] = 0;
    st = post_impacts_find(t, p, 200, 0, 2, -1, 0.1, &r, &e);
    mf_status st2 = post_impacts_find(t, p, 200, -1, 2, -1, 0.1, &r, &e);
    mf_status st3 = post_impacts_find(t, p, 200, NAN, 2, -1, 0.1, &r, &e);
    TL_CHECK(st == MF_EINPUT && st2 == MF_EINPUT && st3 == MF_EINPUT && strstr(e.msg, "period"),
             "period 0, -1 and NaN refused", "status %d %d %d: %s", st, st2, st3, e.msg);
    st = post_impacts_find(t, p, 1, 0.5, 2, -1, 0.1, &r, &e);
    st2 = post_impacts_find(t, p, 0, 0.5, 2, -1, 0.1, &r, &e);
    TL_CHECK(st == MF_EINPUT && st2 == MF_EINPUT && strstr(e.msg, "0 samples"), "n = 1 and n = 0 refused",
             "status %d %d: %s", st, st2, e.msg);
    st = post_impacts_find(t, p, 200, 0.5, 0, -1, 0.1, &r, &e);
    st2 = post_impacts_find(t, p, 200, 0.5, 2, -1, 0, &r, &e);
    TL_CHECK(st == MF_EINPUT && st2 == MF_EINPUT, "K = 0 and window 0 refused", "status %d %d", st, st2);
    t[100] = t[99];
    st = post_impacts_find(t, p, 200, 0.5, 2, -1, 0.1, &r, &e);
    TL_CHECK(st == MF_EINPUT && strstr(e.msg, "sample 100: time 0.99 s does not increase"),
             "a time that does not increase refused", "status %d: %s", st, e.msg);
    /* n = 2 is a record, if one without peaks (a peak needs a sample on each side) */
    st = post_impacts_find((double[]){0, 1}, (double[]){5, 7}, 2, 0.5, 2, -1, 0.1, &r, &e);
    TL_CHECK(!st && r.n == 0 && r.ncycles == 2, "n = 2: two whole cycles, no peaks", "status %d, %d impacts, %d cycles",
             st, r.n, r.ncycles);
    post_impacts_found_release(&r);
}

/* ---- --make-run DIR SPEC [--nan] ----------------------------------------------------------- */

static int make_run(const char *dir, const char *specfile, int nan)
{
    mf_err e;
    mf_err_clear(&e);
    spec s;
    memset(&s, 0, sizeof s);
    if (spec_parse_file(&s, specfile, &e)) {
        fprintf(stderr, "unit_impacts: cannot parse %s\n", specfile);
        return 2;
    }
    spec_finish(&s);
    const spec_value *T = spec_get(&s, spec_nth(&s, "motion", 0), "period");
    char *text = spec_resolved_text(&s);
    double period = T ? T->v[0] : 0;
    spec_release(&s);
    char path[1024];
    snprintf(path, sizeof path, "%s/spec.txt", dir);
    FILE *f = fopen(path, "w");
    if (!f || !text || !(period > 0) || fputs(text, f) < 0 || fclose(f)) {
        fprintf(stderr, "unit_impacts: cannot write %s\n", path);
        free(text);
        return 3;
    }
    free(text);
    runio_probes pr;
    if (runio_probes_init(&pr, 2, 3, &e))
        goto fail;
    const char *names[3] = {"W", "P", "Q"};
    int types[3] = {PROBE_WAVE, PROBE_PRESSURE, PROBE_PRESSURE};
    for (int j = 0; j < 3; j++) {
        snprintf(pr.name[j], sizeof pr.name[j], "%s", names[j]);
        pr.type[j] = types[j];
        pr.pos[j][0] = 0.1 * j, pr.pos[j][1] = pr.pos[j][2] = 0;
    }
    int n = (int)lround(3.5 * period / 0.001) + 1;
    for (int i = 0; i < n; i++) {
        double t = 0.001 * i, v[3] = {0.01 * sin(2 * M_PI * t / period), 0, 0};
        for (int c = 1; c <= 3; c++) {
            /* centres on the sample grid (rounded to ms), so the shell test can name them */
            double c1 = 0.001 * lround(1000 * (c - 1 + 0.3) * period), c2 = 0.001 * lround(1000 * (c - 1 + 0.7) * period);
            v[1] += gauss(t, c1, 1000.0 * c, 0.005) + gauss(t, c2, 500, 0.005);
            v[2] += gauss(t, 0.001 * lround(1000 * (c - 1 + 0.5) * period), 800, 0.005);
        }
        v[1] += gauss(t, 0.001 * lround(1000 * 3.3 * period), 2500, 0.005); /* the half cycle: not whole */
        if (nan && i == 1234)
            v[1] = NAN;
        if (runio_probes_append(&pr, t, v, &e))
            goto fail;
    }
    if (runio_write_probes(dir, &pr, &e))
        goto fail;
    runio_probes_release(&pr);
    printf("made %s: spec.txt of %s (period %.9g s), probes W P Q, %d samples every 1 ms%s\n", dir, specfile, period, n,
           nan ? ", P NaN at sample 1234" : "");
    return 0;
fail:
    mf_err_print(&e, "unit_impacts");
    runio_probes_release(&pr);
    return 3;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "--make-run")) {
        if (argc < 4 || (argc == 5 && strcmp(argv[4], "--nan")) || argc > 5) {
            fprintf(stderr, "usage: unit_impacts [--make-run DIR SPEC [--nan]]\n");
            return 2;
        }
        return make_run(argv[2], argv[3], argc == 5);
    }
    test_gaussians();
    test_spike();
    test_counts();
    test_bad();
    return tl_finish();
}
