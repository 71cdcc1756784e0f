/* post_impacts.c - impacts of a pressure probe: detection, measures, CSV files.  The rule and
 * the measures are stated in post_impacts.h. */
#define _POSIX_C_SOURCE 200809L
#include "post_impacts.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case.h"
#include "runio.h"
#include "spec.h"

double post_impacts_default_threshold(const double *p, int n)
{
    double pmax = -INFINITY;
    for (int i = 0; i < n; i++)
        pmax = fmax(pmax, p[i]);
    return fmax(POST_IMPACTS_FRACTION * pmax, POST_IMPACTS_MIN_THRESHOLD);
}

void post_impacts_found_release(post_impacts_found *r)
{
    free(r->imp);
    memset(r, 0, sizeof *r);
}

/* dom[i] = 1 when sample i satisfies rule (b): the earliest largest sample of the samples j
 * with |t_j - t_i| <= h, the neighbours i-1 and i+1 always included.  Both ends of that window
 * only move forward with i, so a sliding-window maximum (a deque of indices with decreasing
 * pressures; equal pressures stay, so its front is the earliest maximum) does it in O(n). */
static void dominant(const double *t, const double *p, int n, double h, int *dq, char *dom)
{
    int head = 0, tail = 0; /* dq[head..tail-1] */
    int next = 0;           /* first sample not yet pushed */
    for (int i = 0; i < n; i++) {
        /* the window [lo, hi]: lo = min(i - 1, first j with t_j >= t_i - h), hi = max(i + 1,
         * last j with t_j <= t_i + h) */
        while (next < n && (next <= i + 1 || t[next] <= t[i] + h)) {
            while (tail > head && p[dq[tail - 1]] < p[next])
                tail--;
            dq[tail++] = next++;
        }
        while (dq[head] < i - 1 && t[dq[head]] < t[i] - h) /* never empties: the last sample pushed (>= i) stays */
            head++;
        dom[i] = dq[head] == i;
    }
}

/* the time where the line from (ta, pa) to (tb, pb) crosses level L (pa <= L < pb or reversed) */
static double cross(double ta, double pa, double tb, double pb, double L)
{
    return ta + (L - pa) / (pb - pa) * (tb - ta);
}

/* the measures of the impact whose peak is sample ip (post_impacts.h) */
static void measure(const double *t, const double *p, int n, int ip, double window, post_impact *m)
{
    double P = p[ip], L = POST_IMPACTS_FRACTION * P;
    m->ipeak = ip;
    m->t_peak = t[ip];
    m->peak = P;
    /* +-W/2 with a slack of 1e-6 of the mean spacing: a sample at exactly t_peak +- W/2 (1 ms
     * samples, W = 0.1 s) is not lost to the rounding of the times */
    double half = 0.5 * window + 1e-6 * (t[n - 1] - t[0]) / (n - 1);
    int i0 = ip, i1 = ip;
    while (i0 > 0 && t[i0 - 1] >= t[ip] - half)
        i0--;
    while (i1 < n - 1 && t[i1 + 1] <= t[ip] + half)
        i1++;
    m->i0 = i0;
    m->i1 = i1;
    m->plateau = -INFINITY;
    for (int i = i0 > 1 ? i0 : 1; i <= i1 && i < n - 1; i++)
        m->plateau = fmax(m->plateau, (p[i - 1] + p[i] + p[i + 1]) / 3.0);
    if (!(m->plateau > -INFINITY)) /* no window sample with two neighbours (n = 2 only) */
        m->plateau = P;

    int a = ip, b = ip; /* the stretch: samples a..b, all > L */
    while (a > 0 && p[a - 1] > L)
        a--;
    while (b < n - 1 && p[b + 1] > L)
        b++;
    double tup = a > 0 ? cross(t[a - 1], p[a - 1], t[a], p[a], L) : NAN;
    double tdn = b < n - 1 ? cross(t[b], p[b], t[b + 1], p[b + 1], L) : NAN;
    double J = 0.5 * (L + p[a]) * (t[a] - tup) + 0.5 * (p[b] + L) * (tdn - t[b]);
    for (int i = a; i < b; i++)
        J += 0.5 * (p[i] + p[i + 1]) * (t[i + 1] - t[i]);
    m->rise = t[ip] - tup; /* NaN propagates */
    m->impulse = J;
    m->duration = tdn - tup;
}

typedef struct cand {
    double p;
    int i;
} cand;

static int by_height(const void *a, const void *b) /* decreasing pressure, then earlier */
{
    const cand *x = a, *y = b;
    if (x->p != y->p)
        return x->p > y->p ? -1 : 1;
    return (x->i > y->i) - (x->i < y->i);
}

static int by_time(const void *a, const void *b)
{
    const cand *x = a, *y = b;
    return (x->i > y->i) - (x->i < y->i);
}

mf_status post_impacts_find(const double *t, const double *p, int n, double period, int per_cycle, double threshold,
                            double window, post_impacts_found *r, mf_err *e)
{
    memset(r, 0, sizeof *r);
    if (n < 2)
        return MF_ERR(e, MF_EINPUT, "the record has %d sample%s: impacts need at least 2", n, n == 1 ? "" : "s");
    if (!(period > 0) || !isfinite(period))
        return MF_ERR(e, MF_EINPUT, "roll period %g s: must be > 0", period);
    if (per_cycle < 1)
        return MF_ERR(e, MF_EINPUT, "impacts per cycle %d: must be >= 1", per_cycle);
    if (!(window > 0) || !isfinite(window))
        return MF_ERR(e, MF_EINPUT, "window %g s: must be > 0", window);
    if (isnan(threshold) || isinf(threshold))
        return MF_ERR(e, MF_EINPUT, "threshold %g Pa: must be a finite number", threshold);
    for (int i = 0; i < n; i++) {
        if (!isfinite(t[i]))
            return MF_ERR(e, MF_EINPUT, "sample %d: time is %g", i, t[i]);
        if (i > 0 && !(t[i] > t[i - 1]))
            return MF_ERR(e, MF_EINPUT, "sample %d: time %.9g s does not increase (previous %.9g s)", i, t[i], t[i - 1]);
        if (!isfinite(p[i]))
            return MF_ERR(e, MF_EINPUT, "pressure is %g at t = %.9g s (sample %d)", p[i], t[i], i);
    }
    double pmax = -INFINITY;
    for (int i = 0; i < n; i++)
        pmax = fmax(pmax, p[i]);
    r->pmax = pmax;
    r->threshold = threshold < 0 ? post_impacts_default_threshold(p, n) : threshold;

    /* whole cycles k (cycle number k + 1): k T > t0 - dt/2 and (k + 1) T < t1 + dt/2, dt the
     * mean sample spacing (a record of 0 .. 5 T whose last time is 5 T - 1e-12 has 5 cycles) */
    double half = 0.5 * (t[n - 1] - t[0]) / (n - 1);
    double kfirst = floor((t[0] - half) / period) + 1, klast = ceil((t[n - 1] + half) / period) - 2;
    if (kfirst < -1e9 || klast > 1e9)
        return MF_ERR(e, MF_EINPUT, "roll period %g s: the record (%.9g .. %.9g s) would have over 1e9 cycles", period,
                      t[0], t[n - 1]);
    r->ncycles = klast >= kfirst ? (int)(klast - kfirst) + 1 : 0;
    r->first_cycle = (int)kfirst + 1;
    if (r->ncycles == 0)
        return MF_OK;

    int *dq = malloc(sizeof *dq * (size_t)n);
    char *dom = malloc((size_t)n);
    cand *c = malloc(sizeof *c * (size_t)n);
    post_impact *imp = NULL;
    if (!dq || !dom || !c) {
        free(dq), free(dom), free(c);
        return MF_ERR(e, MF_ENOMEM, "out of memory finding the impacts of %d samples", n);
    }
    dominant(t, p, n, period / (2.0 * per_cycle), dq, dom);
    int nc = 0; /* candidates (a) and (b) in whole cycles, time order */
    for (int i = 1; i < n - 1; i++) {
        double k = floor(t[i] / period);
        if (dom[i] && p[i] > r->threshold && k >= kfirst && k <= klast)
            c[nc++] = (cand){p[i], i};
    }
    free(dq);
    free(dom);
    int nimp = 0; /* the K highest of each cycle, in time order, compacted to the front of c */
    for (int g = 0; g < nc;) {
        double k = floor(t[c[g].i] / period);
        int h = g;
        while (h < nc && floor(t[c[h].i] / period) == k)
            h++;
        qsort(c + g, (size_t)(h - g), sizeof *c, by_height);
        int take = h - g < per_cycle ? h - g : per_cycle;
        qsort(c + g, (size_t)take, sizeof *c, by_time);
        memmove(c + nimp, c + g, sizeof *c * (size_t)take);
        nimp += take;
        g = h;
    }
    if (nimp > 0 && !(imp = calloc((size_t)nimp, sizeof *imp))) {
        free(c);
        return MF_ERR(e, MF_ENOMEM, "out of memory for %d impacts", nimp);
    }
    for (int j = 0; j < nimp; j++) {
        post_impact *m = &imp[j];
        measure(t, p, n, c[j].i, window, m);
        m->cycle = (int)floor(t[c[j].i] / period) + 1;
        m->index = j > 0 && imp[j - 1].cycle == m->cycle ? imp[j - 1].index + 1 : 1;
        if (isnan(m->rise) || isnan(m->impulse))
            r->nincomplete++;
    }
    free(c);
    r->n = nimp;
    r->imp = imp;
    return MF_OK;
}

/* ---- mpsfem-post impacts RUNDIR ------------------------------------------------------------ */

/* ", P, Q" -> "P, Q" of the pressure probes, "none" when there are none */
static void pressure_list(const runio_probes *pr, char *buf, size_t nbuf)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int j = 0; j < pr->nprobe && len < nbuf; j++)
        if (pr->type[j] == PROBE_PRESSURE)
            len += (size_t)snprintf(buf + len, nbuf - len, "%s%s", len ? ", " : "", pr->name[j]);
    if (!buf[0])
        snprintf(buf, nbuf, "none");
}

/* The roll period of a run from RUNDIR/spec.txt (the run's resolved spec): [motion] period when
 * [motion] type = roll; any other motion has no period to use. */
static mf_status spec_period(const char *rundir, double *period, mf_err *e)
{
    char path[POST_PATH_MAX];
    if (snprintf(path, sizeof path, "%s/spec.txt", rundir) >= (int)sizeof path)
        return MF_ERR(e, MF_EIO, "run folder name too long: %.200s...", rundir);
    if (access(path, F_OK))
        return MF_ERR(e, MF_EINPUT, "no roll period: %s not found (give --period T)", path);
    spec s;
    memset(&s, 0, sizeof s);
    mf_status st = spec_parse_file(&s, path, e);
    if (st == MF_EINPUT && s.nerr) {
        st = MF_ERR(e, MF_EINPUT, "no roll period: %s (give --period T)", s.errs[0]);
    } else if (st == MF_OK) {
        const spec_section *m = spec_nth(&s, "motion", 0);
        const spec_value *ty = spec_get(&s, m, "type"), *T = spec_get(&s, m, "period");
        if (!ty || strcmp(ty->text, "roll") || !T)
            st = MF_ERR(e, MF_EINPUT, "no roll period: the motion in %s is %s, not a roll (give --period T)", path,
                        ty ? ty->text : "none");
        else
            *period = T->v[0];
    }
    spec_release(&s);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

static mf_status write_window(const char *path, const double *t, const double *p, const post_impact *m, mf_err *e)
{
    post_file pf;
    MF_CHECK(e, post_file_open(&pf, path, e));
    post_file_printf(&pf, "t_s,t_rel_s,p_Pa\n");
    for (int i = m->i0; i <= m->i1; i++)
        post_file_printf(&pf, "%.9g,%.9g,%.9g\n", t[i], t[i] - m->t_peak + 0.0, p[i]);
    MF_CHECK(e, post_file_commit(&pf, e));
    return MF_OK;
}

static mf_status write_table(const char *path, const post_impacts_found *f, mf_err *e)
{
    post_file pf;
    MF_CHECK(e, post_file_open(&pf, path, e));
    post_file_printf(&pf, "cycle,index,t_peak_s,peak_Pa,plateau_Pa,rise_s,impulse_Pa_s,duration_s\n");
    for (int j = 0; j < f->n; j++) {
        const post_impact *m = &f->imp[j];
        post_file_printf(&pf, "%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", m->cycle, m->index, m->t_peak, m->peak,
                         m->plateau, m->rise, m->impulse, m->duration);
    }
    MF_CHECK(e, post_file_commit(&pf, e));
    return MF_OK;
}

/* remove the files OUTDIR/impact_<digits>.csv that this run did not write (an earlier run's:
 * a number above n, or another spelling of a number such as impact_001.csv) */
static int remove_stale(const char *dir, int n)
{
    DIR *d = opendir(dir);
    int removed = 0;
    if (!d)
        return 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        const char *s = de->d_name;
        if (strncmp(s, "impact_", 7))
            continue;
        char *end;
        errno = 0;
        long k = strtol(s + 7, &end, 10);
        char mine[32];
        snprintf(mine, sizeof mine, "impact_%02ld.csv", k);
        if (end == s + 7 || strcmp(end, ".csv") || s[7] < '0' || s[7] > '9' || errno || (k >= 1 && k <= n && !strcmp(s, mine)))
            continue;
        char path[POST_PATH_MAX + 300];
        snprintf(path, sizeof path, "%s/%s", dir, s);
        removed += unlink(path) == 0;
    }
    closedir(d);
    return removed;
}

mf_status post_impacts_run(const char *rundir, const post_impacts_opts *o, post_impacts_report *r, mf_err *e)
{
    memset(r, 0, sizeof *r);
    char in[POST_PATH_MAX], list[1024];
    if (snprintf(in, sizeof in, "%s/probes.h5", rundir) >= (int)sizeof in ||
        snprintf(r->outdir, sizeof r->outdir, "%s/impacts", rundir) >= (int)sizeof r->outdir)
        return MF_ERR(e, MF_EIO, "run folder name too long: %.200s...", rundir);
    if (o->outdir && snprintf(r->outdir, sizeof r->outdir, "%s", o->outdir) >= (int)sizeof r->outdir)
        return MF_ERR(e, MF_EIO, "output folder name too long: %.200s...", o->outdir);
    runio_probes pr;
    MF_CHECK(e, runio_read_probes(in, &pr, e));
    mf_status st = MF_OK;
    double *t = pr.time, *p = NULL;
    int col = -1;
    pressure_list(&pr, list, sizeof list);
    for (int j = 0; j < pr.nprobe && col < 0; j++)
        if (o->probe ? !strcmp(pr.name[j], o->probe) : pr.type[j] == PROBE_PRESSURE)
            col = j;
    if (col < 0 && o->probe)
        st = MF_ERR(e, MF_EINPUT, "no probe '%s' in %s (pressure probes: %s)", o->probe, in, list);
    else if (col < 0)
        st = MF_ERR(e, MF_EINPUT, "no pressure probe in %s", in);
    else if (pr.type[col] != PROBE_PRESSURE)
        st = MF_ERR(e, MF_EINPUT, "probe '%s' is a %s probe, not a pressure probe (pressure probes: %s)", pr.name[col],
                    runio_probe_type_name(pr.type[col]) ? runio_probe_type_name(pr.type[col]) : "unknown", list);
    if (st)
        goto done;
    snprintf(r->probe, sizeof r->probe, "%s", pr.name[col]);
    r->nsamples = pr.n;
    r->t0 = pr.n ? t[0] : 0;
    r->t1 = pr.n ? t[pr.n - 1] : 0;
    r->period = o->period;
    if (!(o->period > 0)) {
        if ((st = spec_period(rundir, &r->period, e)))
            goto done;
        r->period_from_spec = 1;
    }
    if (!(p = malloc(sizeof *p * (size_t)(pr.n ? pr.n : 1)))) {
        st = MF_ERR(e, MF_ENOMEM, "out of memory for %d samples", pr.n);
        goto done;
    }
    for (int k = 0; k < pr.n; k++)
        p[k] = pr.val[(size_t)k * (size_t)pr.nprobe + (size_t)col];
    if ((st = post_impacts_find(t, p, pr.n, r->period, o->per_cycle, o->threshold, o->window, &r->found, e))) {
        /* name the probe and the file: the reason alone ("pressure is nan at t = ...") is not enough */
        char why[MF_ERR_MSG];
        snprintf(why, sizeof why, "%s", e->msg);
        st = MF_ERR(e, st, "probe '%s' of %s: %s", r->probe, in, why);
        goto done;
    }
    if ((st = post_mkdirs(r->outdir, e)))
        goto done;
    /* the windows first, the table last: a complete impacts.csv means complete windows */
    for (int j = 0; j < r->found.n && !st; j++) {
        char path[POST_PATH_MAX + 32];
        snprintf(path, sizeof path, "%s/impact_%02d.csv", r->outdir, j + 1);
        st = write_window(path, t, p, &r->found.imp[j], e);
    }
    if (!st) {
        char path[POST_PATH_MAX + 32];
        snprintf(path, sizeof path, "%s/impacts.csv", r->outdir);
        st = write_table(path, &r->found, e);
    }
    if (!st)
        r->nstale = remove_stale(r->outdir, r->found.n);
done:
    free(p);
    runio_probes_release(&pr);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}
