/* post_main.c - mpsfem-post: a run directory (runio.h) -> ParaView files, probe CSVs and
 * summaries; the last stage of every pipeline.  One table of subcommands (CMDS below): each
 * entry parses its own options and calls the post_* library, which never prints.
 * Exit codes: 0 ok, 2 bad input or usage, 3 I/O failure, 5 out of memory / internal. */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "post_impacts.h"
#include "post_info.h"
#include "post_io.h"
#include "post_probes.h"
#include "post_vtk.h"
#include "post_wall.h"
#include "runio.h"

static const char *PROG = "mpsfem-post";

typedef struct post_cmd {
    const char *name;
    const char *synopsis;           /* arguments after the name */
    const char *summary;            /* one line for the command list */
    const char *help;               /* the rest of `mpsfem-post NAME --help` */
    int (*run)(int argc, char **argv); /* argv[0] is the command name; returns the exit code */
} post_cmd;

static int cmd_vtk(int argc, char **argv);
static int cmd_probes(int argc, char **argv);
static int cmd_info(int argc, char **argv);
static int cmd_impacts(int argc, char **argv);
static int cmd_wall(int argc, char **argv);

static const post_cmd CMDS[] = {
    {"vtk", "RUNDIR [-o OUTDIR] [--fluid-only] [--from T0] [--to T1] [--every K]",
     "ParaView files of the snapshots (default OUTDIR: RUNDIR/vtk)",
     "Writes particles_NNNNNN.vtp (points with pressure, velocity, type, surface, id),\n"
     "structure_<label>_NNNNNN.vtu (plate or beam mesh with deflection) and the collections\n"
     "particles.pvd and structure_<label>.pvd: open a .pvd in ParaView to play the run.\n"
     "Every snapshot by default; --from/--to/--every choose a subset (the .pvd files list\n"
     "exactly the files written; files of an earlier conversion in OUTDIR are left alone).\n"
     "  -o, --output OUTDIR   output folder (created if missing)\n"
     "      --fluid-only      leave out wall and dummy particles (smaller files)\n"
     "      --from T0         only snapshots at simulated time >= T0 s (default: the first)\n"
     "      --to T1           only snapshots at time <= T1 s (default: the last); a snapshot\n"
     "                        within 1e-9 s of a bound counts as inside\n"
     "      --every K         of the snapshots in range, the first and every K-th after it\n"
     "                        (K a whole number >= 1, default 1)\n",
     cmd_vtk},
    {"probes", "RUNDIR [-o FILE.csv]", "probe history as CSV (default FILE: RUNDIR/probes.csv)",
     "Writes one column per probe (header name_unit, e.g. time_s,P_Pa,W_m,A_m), one row per sample.\n"
     "  -o, --output FILE     output file\n",
     cmd_probes},
    {"info", "SNAPSHOT.h5...", "summary of snapshots: time, particle counts, value ranges",
     "Prints, for each snapshot file: time and step, particles by type, the ranges of pressure,\n"
     "speed and type, and each structure's mesh and deflection range.\n",
     cmd_info},
    {"impacts", "RUNDIR [--probe NAME] [--period T] [--per-cycle K] [--window W] [--threshold PA] [-o OUTDIR]",
     "pressure impacts per roll cycle: peak, rise, impulse, windows (RUNDIR/impacts)",
     "Finds the impacts of one pressure probe in RUNDIR/probes.h5 and writes OUTDIR/impacts.csv\n"
     "(cycle,index,t_peak_s,peak_Pa,plateau_Pa,rise_s,impulse_Pa_s,duration_s: one row per impact)\n"
     "and OUTDIR/impact_NN.csv per impact (t_s,t_rel_s,p_Pa over its window, t_rel = t - t_peak),\n"
     "removing impact_NN.csv files an earlier run left beyond the new count.\n"
     "Rule: cycle c (from 1) is [(c-1) T, c T); only whole cycles in the record count.  In each,\n"
     "up to K samples are taken, highest first, that (a) exceed the threshold and (b) are the\n"
     "largest sample within +-T/(2K) of themselves over the whole record (ties: the earliest;\n"
     "the record's first and last samples are never peaks); reported in time order (index 1..K).\n"
     "One-sample spikes count (they are real signal); plateau_Pa, the largest 3-sample running\n"
     "mean in the window, shows whether a peak is one sample.  With P the peak and L = 0.1 P:\n"
     "rise = t_peak minus the last time before it where p crosses L (linear interpolation);\n"
     "impulse = trapezoid integral of p over the contiguous stretch around the peak where p > L,\n"
     "its ends interpolated to p = L; duration = that stretch's length.  NaN when the stretch\n"
     "reaches an end of the record.  A record with no whole cycle gives no impacts and a warning.\n"
     "  --probe NAME        pressure probe (default: the first pressure probe)\n"
     "  --period T          roll period, s (default: [motion] period of RUNDIR/spec.txt, a roll)\n"
     "  --per-cycle K       impacts per cycle, at most (default 2: the paper's two peaks at P)\n"
     "  --window W          window centred on each peak, s (default 0.1), clipped to the record\n"
     "  --threshold PA      a peak must exceed it (default: 10 % of the record's largest\n"
     "                      pressure, at least 1 Pa)\n"
     "  -o, --output OUTDIR output folder (created if missing)\n",
     cmd_impacts},
    {"wall", "RUNDIR [-o OUTDIR]", "each elastic structure at its largest deflection, CSV (RUNDIR/wall)",
     "For every structure with a mesh, finds the snapshot where the largest |deflection| over its\n"
     "nodes is greatest (ties: the earliest) and writes OUTDIR/wall_<label>.csv, one row per\n"
     "node in node order (node (i, j) = j (nu + 1) + i):\n"
     "  plates  u_m,v_m,w_m  with a blank line after each row of constant v, so that gnuplot's\n"
     "                       splot 'wall_<label>.csv' using 1:2:3 with pm3d draws the surface\n"
     "  beams   u_m,w_m\n"
     "u, v: the node's place in the rest plane, from node 0 along the mesh (whatever the roll);\n"
     "w: its deflection.  Prints one line per structure: the largest |w|, its time and snapshot.\n"
     "  -o, --output OUTDIR   output folder (created if missing)\n",
     cmd_wall},
};
#define NCMDS ((int)(sizeof CMDS / sizeof CMDS[0]))

static void usage(FILE *f)
{
    fprintf(f, "usage: %s COMMAND [options] ARGS\n       %s COMMAND --help\n\ncommands:\n", PROG, PROG);
    for (int i = 0; i < NCMDS; i++) {
        char line[256];
        snprintf(line, sizeof line, "%s %s", CMDS[i].name, CMDS[i].synopsis);
        if (strlen(line) > 40) /* a long synopsis: the summary on a line of its own */
            fprintf(f, "  %s\n  %-40s %s\n", line, "", CMDS[i].summary);
        else
            fprintf(f, "  %-40s %s\n", line, CMDS[i].summary);
    }
    fprintf(f, "\nReads the run folder written by mpsfem-solver (snap/snap_NNNNNN.h5, probes.h5).\n"
               "Exit codes: 0 ok, 2 bad input or usage, 3 I/O failure, 5 out of memory.\n");
}

static void cmd_usage(const post_cmd *c, FILE *f)
{
    fprintf(f, "usage: %s %s %s\n%s\n%s", PROG, c->name, c->synopsis, c->summary, c->help);
}

static const post_cmd *find_cmd(const char *name)
{
    for (int i = 0; i < NCMDS; i++)
        if (!strcmp(CMDS[i].name, name))
            return &CMDS[i];
    return NULL;
}

static int usage_error(const post_cmd *c, const char *what)
{
    fprintf(stderr, "%s: error: %s: %s\n", PROG, c->name, what);
    fprintf(stderr, "usage: %s %s %s  (see %s %s --help)\n", PROG, c->name, c->synopsis, PROG, c->name);
    return MF_EINPUT;
}

static int fail(const mf_err *e)
{
    mf_err_print(e, PROG);
    return mf_err_exit_code(e);
}

/* Common option parsing: -o/--output (when out != NULL), --fluid-only (when fluid != NULL),
 * --help.  Returns -1 to go on, else the exit code. */
static int parse(const post_cmd *c, int argc, char **argv, const char **out, int *fluid)
{
    static const struct option opts[] = {
        {"output", required_argument, 0, 'o'}, {"fluid-only", no_argument, 0, 'f'}, {"help", no_argument, 0, 'h'}, {0, 0, 0, 0}};
    int ch;
    char msg[160];
    optind = 0; /* glibc: full re-initialisation for the subcommand's argv */
    opterr = 0; /* our own messages: getopt would name the command, not the program */
    while ((ch = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        if (ch == 'h') {
            cmd_usage(c, stdout);
            return 0;
        } else if (ch == 'o' && out) {
            *out = optarg;
        } else if (ch == 'f' && fluid) {
            *fluid = 1;
        } else {
            snprintf(msg, sizeof msg, ch == ':' ? "option %s needs a value" : "unknown option %s", argv[optind - 1]);
            return usage_error(c, msg);
        }
    }
    return -1;
}

/* a number option: the whole text a finite number; else a usage error (returns 0 on success) */
static int number_opt(const post_cmd *c, const char *opt, const char *text, double *v, int *rc)
{
    char *end, msg[200];
    *v = strtod(text, &end);
    if (end == text || *end || !isfinite(*v)) {
        snprintf(msg, sizeof msg, "option %s: '%s' is not a number", opt, text);
        *rc = usage_error(c, msg);
        return 1;
    }
    return 0;
}

static int cmd_vtk(int argc, char **argv)
{
    const post_cmd *c = find_cmd("vtk");
    static const struct option opts[] = {{"output", required_argument, 0, 'o'}, {"fluid-only", no_argument, 0, 'f'},
                                         {"from", required_argument, 0, 'a'},   {"to", required_argument, 0, 'b'},
                                         {"every", required_argument, 0, 'K'},  {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *out = NULL;
    int fluid = 0, ch, rc = 0;
    post_vtk_select sel = {-INFINITY, INFINITY, 1};
    double v;
    char msg[200];
    optind = 0;
    opterr = 0;
    while ((ch = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        const char *opt = argv[optind - 1];
        switch (ch) {
        case 'h': cmd_usage(c, stdout); return 0;
        case 'o': out = optarg; break;
        case 'f': fluid = 1; break;
        case 'a':
            if (number_opt(c, "--from", optarg, &sel.t0, &rc))
                return rc;
            break;
        case 'b':
            if (number_opt(c, "--to", optarg, &sel.t1, &rc))
                return rc;
            break;
        case 'K':
            if (number_opt(c, "--every", optarg, &v, &rc))
                return rc;
            if (v != floor(v) || v < 1 || v > 1e9)
                return usage_error(c, "--every must be a whole number >= 1");
            sel.every = (int)v;
            break;
        default:
            snprintf(msg, sizeof msg, ch == ':' ? "option %s needs a value" : "unknown option %s", opt);
            return usage_error(c, msg);
        }
    }
    if (sel.t1 < sel.t0) { /* checked after all options: --to may come before --from */
        snprintf(msg, sizeof msg, "--to %.9g is before --from %.9g", sel.t1, sel.t0);
        return usage_error(c, msg);
    }
    if (optind != argc - 1)
        return usage_error(c, "expected one run folder");
    mf_err e;
    mf_err_clear(&e);
    post_vtk_report r;
    if (post_vtk_run_select(argv[optind], out, fluid, &sel, &r, &e))
        return fail(&e);
    printf("wrote %d snapshot%s", r.nsnap, r.nsnap == 1 ? "" : "s");
    if (r.nsnap < r.nsnap_run)
        printf(" of %d", r.nsnap_run);
    printf(" (%lld particles%s) and %d structure file%s to %s (%.3g MB); open %s/%s\n", r.npoints,
           fluid ? ", fluid only" : "", r.nstructfiles, r.nstructfiles == 1 ? "" : "s", r.outdir, (double)r.bytes / 1e6,
           r.outdir, r.npoints == 0 && r.nstructfiles > 0 ? "structure_*.pvd (no particles in this run)" : "particles.pvd");
    return 0;
}

static int cmd_probes(int argc, char **argv)
{
    const post_cmd *c = find_cmd("probes");
    const char *out = NULL;
    int rc = parse(c, argc, argv, &out, NULL);
    if (rc >= 0)
        return rc;
    if (optind != argc - 1)
        return usage_error(c, "expected one run folder");
    mf_err e;
    mf_err_clear(&e);
    int nrows, nprobe;
    char path[POST_PATH_MAX];
    if (post_probes_run(argv[optind], out, &nrows, &nprobe, path, &e))
        return fail(&e);
    printf("wrote %s: %d probe%s, %d sample%s\n", path, nprobe, nprobe == 1 ? "" : "s", nrows, nrows == 1 ? "" : "s");
    return 0;
}

static int cmd_impacts(int argc, char **argv)
{
    const post_cmd *c = find_cmd("impacts");
    static const struct option opts[] = {{"probe", required_argument, 0, 'p'},     {"period", required_argument, 0, 'T'},
                                         {"per-cycle", required_argument, 0, 'K'}, {"window", required_argument, 0, 'W'},
                                         {"threshold", required_argument, 0, 't'}, {"output", required_argument, 0, 'o'},
                                         {"help", no_argument, 0, 'h'},            {0, 0, 0, 0}};
    post_impacts_opts o = {NULL, 0, POST_IMPACTS_K, POST_IMPACTS_WINDOW, -1, NULL};
    int ch, rc = 0;
    double v;
    char msg[200];
    optind = 0;
    opterr = 0;
    while ((ch = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        const char *opt = argv[optind - 1];
        switch (ch) {
        case 'h': cmd_usage(c, stdout); return 0;
        case 'o': o.outdir = optarg; break;
        case 'p': o.probe = optarg; break;
        case 'T':
            if (number_opt(c, "--period", optarg, &o.period, &rc))
                return rc;
            if (!(o.period > 0))
                return usage_error(c, "--period must be > 0");
            break;
        case 'K':
            if (number_opt(c, "--per-cycle", optarg, &v, &rc))
                return rc;
            if (v != floor(v) || v < 1 || v > 1000)
                return usage_error(c, "--per-cycle must be a whole number 1..1000");
            o.per_cycle = (int)v;
            break;
        case 'W':
            if (number_opt(c, "--window", optarg, &o.window, &rc))
                return rc;
            if (!(o.window > 0))
                return usage_error(c, "--window must be > 0");
            break;
        case 't':
            if (number_opt(c, "--threshold", optarg, &o.threshold, &rc))
                return rc;
            if (!(o.threshold >= 0))
                return usage_error(c, "--threshold must be >= 0");
            break;
        default:
            snprintf(msg, sizeof msg, ch == ':' ? "option %s needs a value" : "unknown option %s", opt);
            return usage_error(c, msg);
        }
    }
    if (optind != argc - 1)
        return usage_error(c, "expected one run folder");
    mf_err e;
    mf_err_clear(&e);
    post_impacts_report r;
    if (post_impacts_run(argv[optind], &o, &r, &e)) {
        post_impacts_found_release(&r.found);
        return fail(&e);
    }
    const post_impacts_found *f = &r.found;
    if (f->ncycles == 0)
        fprintf(stderr, "%s: warning: impacts: the record of %s (%.9g .. %.9g s, %d samples) holds no whole roll "
                        "cycle of %.9g s: no impacts\n", PROG, r.probe, r.t0, r.t1, r.nsamples, r.period);
    if (f->nincomplete)
        fprintf(stderr, "%s: warning: impacts: %d impact%s of %s reach%s an end of the record: rise, impulse or "
                        "duration is nan\n", PROG, f->nincomplete, f->nincomplete == 1 ? "" : "s", r.probe,
                f->nincomplete == 1 ? "es" : "");
    printf("wrote %d impact%s of probe %s (%d whole cycle%s of %.9g s%s, threshold %.9g Pa, largest %.9g Pa) to %s",
           f->n, f->n == 1 ? "" : "s", r.probe, f->ncycles, f->ncycles == 1 ? "" : "s", r.period,
           r.period_from_spec ? " from spec.txt" : "", f->threshold, f->pmax, r.outdir);
    printf(f->n ? ": impacts.csv, impact_01.csv .. impact_%02d.csv" : ": impacts.csv", f->n);
    if (r.nstale)
        printf("; removed %d impact_NN.csv of an earlier run", r.nstale);
    printf("\n");
    post_impacts_found_release(&r.found);
    return 0;
}

static int cmd_wall(int argc, char **argv)
{
    const post_cmd *c = find_cmd("wall");
    const char *out = NULL;
    int rc = parse(c, argc, argv, &out, NULL);
    if (rc >= 0)
        return rc;
    if (optind != argc - 1)
        return usage_error(c, "expected one run folder");
    mf_err e;
    mf_err_clear(&e);
    post_wall_report *r = malloc(sizeof *r);
    if (!r) {
        fprintf(stderr, "%s: error: out of memory\n", PROG);
        return MF_ENOMEM;
    }
    if (post_wall_run(argv[optind], out, r, &e)) {
        free(r);
        return fail(&e);
    }
    for (int k = 0; k < r->n; k++) {
        const post_wall_item *it = &r->item[k];
        printf("wall %s: largest |w| = %.9g m at t = %.9g s (snapshot %d); %s/wall_%s.csv, ", it->label, it->wmax,
               it->time, it->snap, r->outdir, it->label);
        if (it->nv)
            printf("%d x %d nodes\n", it->nu + 1, it->nv + 1);
        else
            printf("%d nodes\n", it->nu + 1);
    }
    free(r);
    return 0;
}

/* "+ 0.0" everywhere below turns -0 into 0 */
static void print_range(const char *what, post_range r, const char *unit)
{
    if (r.min > r.max)
        printf("%-11s none\n", what);
    else
        printf("%-11s %.9g .. %.9g%s%s\n", what, r.min + 0.0, r.max + 0.0, unit[0] ? " " : "", unit);
}

static void print_info(const char *path, const runio_snapdata *d)
{
    post_snap_stats s;
    post_snap_stats_of(d, &s);
    printf("snapshot    %s\n", path);
    printf("time        %.9g s, step %d, %d-D\n", d->time, d->step, d->dim);
    printf("particles   %d: %d fluid, %d wall, %d dummy, %d escaped", d->np, s.count[0], s.count[1], s.count[2], s.count[3]);
    if (s.nother)
        printf(", %d of unknown type", s.nother);
    printf("; %d on the free surface\n", s.nsurface);
    if (s.nonfinite)
        printf("non-finite  %d particles with NaN or Inf (left out of the ranges)\n", s.nonfinite);
    print_range("pressure", s.pressure, "Pa");
    print_range("speed", s.speed, "m/s");
    print_range("type", s.type, "");
    for (int k = 0; k < d->nstruct; k++) {
        const runio_structdata *t = &d->st[k];
        if (t->nnodes == 0) { /* a rigid structure (runio writes none; another writer might) */
            printf("structure   %s: no nodes, no elements (rigid)\n", t->name);
            continue;
        }
        post_range r = post_range_of(t->deflection, (size_t)t->nnodes, 1);
        printf("structure   %s: %d nodes, %d %s, deflection %.9g .. %.9g m\n", t->name, t->nnodes, t->nelem,
               t->nvert == 4 ? "quads" : "segments", r.min + 0.0, r.max + 0.0);
    }
}

static int cmd_info(int argc, char **argv)
{
    const post_cmd *c = find_cmd("info");
    int rc = parse(c, argc, argv, NULL, NULL);
    if (rc >= 0)
        return rc;
    if (optind >= argc)
        return usage_error(c, "expected at least one snapshot file");
    for (int i = optind; i < argc; i++) {
        mf_err e;
        mf_err_clear(&e);
        runio_snapdata d;
        if (runio_read_snapshot(argv[i], &d, &e))
            return fail(&e);
        print_info(argv[i], &d);
        runio_snapdata_release(&d);
    }
    return 0;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, 0, 'h'}, {"version", no_argument, 0, 'V'}, {0, 0, 0, 0}};
    int ch;
    opterr = 0;
    /* "+": stop at the command name; what follows belongs to the command */
    while ((ch = getopt_long(argc, argv, "+hV", opts, NULL)) != -1) {
        switch (ch) {
        case 'h': usage(stdout); return 0;
        case 'V': printf("%s %s\n", PROG, MPSFEM_VERSION); return 0;
        default:
            fprintf(stderr, "%s: error: unknown option %s (see %s --help)\n", PROG, argv[optind - 1], PROG);
            return 2;
        }
    }
    if (optind >= argc) {
        fprintf(stderr, "%s: error: expected a command\n", PROG);
        usage(stderr);
        return 2;
    }
    const post_cmd *c = find_cmd(argv[optind]);
    if (!c) {
        fprintf(stderr, "%s: error: unknown command '%s' (commands:", PROG, argv[optind]);
        for (int i = 0; i < NCMDS; i++)
            fprintf(stderr, " %s", CMDS[i].name);
        fprintf(stderr, ")\n");
        return 2;
    }
    return c->run(argc - optind, argv + optind);
}
