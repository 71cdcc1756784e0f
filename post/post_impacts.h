/* post_impacts.h - impacts of a pressure probe (mpsfem-post impacts; the paper's Fig. 22):
 * the pressure peaks of each roll cycle, a window around each as CSV for enlargements, and per
 * impact the peak, rise time and impulse.
 *
 * The detection rule (post_impacts_find; repeated in `mpsfem-post impacts --help`):
 *   Roll cycle c (numbered from 1, as scripts/cycle_stats.py does) is [(c-1) T, c T); only
 *   whole cycles count: those the record reaches to within half a mean sample spacing at both
 *   ends.  In each whole cycle, up to K impacts are taken, in decreasing order of height, from
 *   the samples i that
 *     (a) exceed the threshold: p_i > threshold (default: 10 % of the record's largest
 *         pressure, and at least 1 Pa);
 *     (b) are the largest sample within +-T/(2K) of themselves, over the whole record (not
 *         only the cycle) and always including both neighbours: p_i > p_j for the earlier and
 *         p_i >= p_j for the later samples j with |t_j - t_i| <= T/(2K) (ties: the earliest
 *         sample wins), so that the two tops of one impact, a spike beside it, or one impact
 *         straddling a cycle's end are not counted twice.  The record's first and last
 *         samples are never peaks (a maximum needs a sample on both sides).
 *   The impacts of a cycle are then reported in time order (index 1..K).  Two impacts found
 *   are more than T/(2K) apart.  Single-sample spikes are real signal (issue tracker) and are
 *   not filtered; the plateau peak below shows whether a peak is one sample.
 *
 * Per impact, with P the peak sample's pressure and L = 0.1 P:
 *   window    samples with t_peak - W/2 <= t <= t_peak + W/2 (clipped to the record; to within
 *             1e-6 of the mean sample spacing, so that rounded times keep a sample at +-W/2);
 *   plateau   the largest 3-sample running mean (p_{i-1} + p_i + p_{i+1}) / 3 over the window's
 *             samples i that have both neighbours in the record: close to P for a pulse
 *             several samples wide, about P / 3 above the pulse for a one-sample spike;
 *   stretch   the contiguous run of samples around the peak with p > L, extended at each end to
 *             the time where the line between the last sample inside and the first outside
 *             crosses L (so neither depends on where the samples fall);
 *   rise      t_peak minus the stretch's start: the last time before the peak where p
 *             crosses L (linear interpolation between the samples), s;
 *   impulse   the trapezoid integral of p over the stretch (its interpolated ends included,
 *             where p = L), Pa s;
 *   duration  the stretch's length, s.
 *   When the stretch reaches the record's first sample, rise, impulse and duration are NaN
 *   (not measurable: the record starts inside the impact); at its last sample impulse and
 *   duration are NaN.  Such impacts are counted in `nincomplete`.
 */
#ifndef MF_POST_IMPACTS_H
#define MF_POST_IMPACTS_H

#include "err.h"
#include "post_io.h"

#define POST_IMPACTS_K 2          /* default impacts per cycle: the paper's two peaks per period at P */
#define POST_IMPACTS_WINDOW 0.1   /* default window, s */
#define POST_IMPACTS_FRACTION 0.1 /* default threshold as a fraction of the largest pressure; also L / P */
#define POST_IMPACTS_MIN_THRESHOLD 1.0 /* Pa: the default threshold's floor */

typedef struct post_impact {
    int cycle;        /* from 1: cycle c is [(c-1) T, c T) */
    int index;        /* 1..K within the cycle, in time order */
    int ipeak;        /* sample of the peak */
    int i0, i1;       /* the window: samples i0..i1 */
    double t_peak;    /* s */
    double peak;      /* Pa, p[ipeak] */
    double plateau;   /* Pa, largest 3-sample running mean in the window */
    double rise;      /* s (NaN: the record starts inside the impact) */
    double impulse;   /* Pa s (NaN: the stretch reaches an end of the record) */
    double duration;  /* s (NaN as impulse) */
} post_impact;

typedef struct post_impacts_found {
    int n;            /* impacts, in time order */
    post_impact *imp; /* [n], malloc'd (NULL when n = 0) */
    int ncycles;      /* whole cycles in the record */
    int first_cycle;  /* number of the first whole cycle (when ncycles > 0) */
    int nincomplete;  /* impacts with NaN rise / impulse / duration */
    double threshold; /* the threshold used, Pa */
    double pmax;      /* the record's largest pressure, Pa */
} post_impacts_found;

/* The threshold used when none is given: max(0.1 max(p), 1 Pa). */
double post_impacts_default_threshold(const double *p, int n);

/* Find the impacts of the record t[n], p[n] (s, Pa) by the rule above.  period T > 0,
 * per_cycle K >= 1, window W > 0; threshold >= 0, or < 0 for the default.  MF_EINPUT when
 * n < 2, a parameter is out of range, a time is not finite or not increasing, or a pressure
 * is not finite (the message names the sample and its time); MF_ENOMEM on allocation failure.
 * A record without a whole cycle is no error: r->ncycles = r->n = 0.  On failure r is empty. */
mf_status post_impacts_find(const double *t, const double *p, int n, double period, int per_cycle, double threshold,
                            double window, post_impacts_found *r, mf_err *e);
void post_impacts_found_release(post_impacts_found *r);

/* ---- mpsfem-post impacts RUNDIR ------------------------------------------------------------ */

typedef struct post_impacts_opts {
    const char *probe;  /* NULL: the first pressure probe (in the case file's order) */
    double period;      /* <= 0: RUNDIR/spec.txt's [motion] period, when its type is roll */
    int per_cycle;      /* K */
    double window;      /* W, s */
    double threshold;   /* Pa; < 0: the default */
    const char *outdir; /* NULL: RUNDIR/impacts */
} post_impacts_opts;

typedef struct post_impacts_report {
    char probe[64];
    double period;
    int period_from_spec; /* 1: read from RUNDIR/spec.txt */
    double t0, t1;        /* the record's span, s */
    int nsamples;
    int nstale;           /* impact_NN.csv files of an earlier run removed */
    post_impacts_found found;
    char outdir[POST_PATH_MAX];
} post_impacts_report;

/* Read RUNDIR/probes.h5 (and RUNDIR/spec.txt for the period), find the impacts of one
 * pressure probe and write OUTDIR/impact_NN.csv (NN = 01.., one per impact: t_s, t_rel_s,
 * p_Pa over its window) and then OUTDIR/impacts.csv (one row per impact), each atomically;
 * impact_NN.csv files beyond the new count, left by an earlier run, are removed.  MF_EINPUT
 * for an unknown or non-pressure probe (the message lists the pressure probes), no period,
 * or bad values (post_impacts_find); MF_EIO for files.  The report r is filled (release
 * r->found with post_impacts_found_release, also after a failure). */
mf_status post_impacts_run(const char *rundir, const post_impacts_opts *o, post_impacts_report *r, mf_err *e);

#endif
