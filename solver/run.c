/* run.c - the solver's time loop: steps, probes, snapshots, checkpoints, progress and the
 * run summary; --resume.  See run.h and ckpt.h (when a checkpoint is taken, what it holds). */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700 /* realpath */
#include "run.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "case.h"
#include "ckpt.h"
#include "couple.h"
#include "model.h"
#include "motion.h"
#include "mps.h"
#include "plate.h"
#include "probe.h"
#include "runio.h"

typedef struct run_stats {
    long steps, rebuilds;
    double dt_min, dt_max;
    long ppe_sum;
    int ppe_max, warnings, ppe_warn; /* ppe_warn: solves that ended above mps.ppe_tol */
    double ppe_relres_max;       /* the worst relative residual a solve ended at */
    long wall_fixed;             /* wall-limit corrections */
    long dt_clamped;             /* adaptive steps taken at time.dt_min below the CFL step */
    long redone, over_accept;    /* time.step_accept: trial steps taken again; steps kept above the bound */
    double disp_max;             /* the largest dt^2 |a| / l0 of a step kept */
    double wall0, last_warn, last_warn_ppe, last_warn_dt, last_warn_wall, last_warn_acc; /* wall clock of the last warning of each kind */
    double tphase[MPS_NPHASE];   /* wall-clock seconds per phase of the fluid step */
    double tcouple, toutput;     /* the structural half of coupled steps; probes, snapshots, checkpoints */
    double wall_prev;            /* wall-clock seconds of the processes before this one (a resumed run) */
    int wall_known;              /* 0: resumed from a checkpoint without the accounting (schema 4) */
} run_stats;

/* Repeated warnings of one kind: the first, then at most one line per WARN_EVERY seconds of
 * wall time (each line gives the count so far; the summary has them all). */
#define WARN_EVERY 5.0

/* What run_fluid needs beyond the model and the case. */
typedef struct run_ctx {
    ckpt_ident id;              /* written into every checkpoint */
    const char *spec_text;      /* the run's resolved spec */
    const ckpt_data *from;      /* resume from this checkpoint; NULL: start at t = 0 */
    run_report *rep;
} run_ctx;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static mf_status write_text(const char *dir, const char *name, const char *text, mf_err *e)
{
    char path[1100], tmp[1200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f)
        return MF_ERR(e, MF_EIO, "cannot write %s: %s", tmp, strerror(errno));
    int bad = fputs(text, f) < 0;
    bad |= fflush(f) != 0 || fsync(fileno(f)) != 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path)) {
        unlink(tmp);
        return MF_ERR(e, MF_EIO, "cannot write %s (disk full?)", path);
    }
    return MF_OK;
}

/* The time of the probe sample after the one just taken at t: the next multiple of
 * time.output_interval beyond t, or with interval 0 (a sample at every step) a time just past t,
 * so that the next step boundary samples and a run resumed at t does not sample t again (the
 * checkpoint at a step boundary follows that boundary's outputs). */
static double next_sample(double interval, double next, double t, double eps)
{
    if (interval <= 0)
        return t + 2 * eps;
    next += interval;
    while (next <= t + eps)
        next += interval;
    return next;
}

static mf_status write_snapshot(const char *rundir, int index, const mps_sys *s, int step, double t, int nst,
                               const runio_struct *rst, mf_err *e)
{
    runio_snap sn = {.dim = s->par.dim, .step = step, .np = s->np, .time = t, .x = s->x, .v = s->v, .p = s->p,
                     .type = s->type, .surface = s->surf, .id = s->id, .nstruct = nst, .st = rst};
    return runio_write_snapshot(rundir, index, &sn, e);
}

/* the process's peak resident memory, MB (Linux reports ru_maxrss in KiB) */
static double peak_mb(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) ? 0.0 : ru.ru_maxrss / 1024.0;
}

static void fmt_eta(double s, char *buf, size_t n)
{
    if (!isfinite(s) || s < 0)
        snprintf(buf, n, "?");
    else if (s < 120)
        snprintf(buf, n, "%.0fs", s);
    else if (s < 7200)
        snprintf(buf, n, "%.0fm%02.0fs", floor(s / 60), fmod(s, 60));
    else
        snprintf(buf, n, "%.0fh%02.0fm", floor(s / 3600), fmod(s / 60, 60));
}

static mf_status write_summary(const char *rundir, const char *status, const run_stats *rs, double t, int np, int nfluid,
                               int nescaped, const char *extra, mf_err *e)
{
    /* wall_s and the time_* lines count every process of the run (a resumed run: the ones
     * before too, up to the checkpoint each one's successor resumed from); particle_steps_per_s
     * is steps over wall_s, so both cover the same work */
    double wall_this = now() - rs->wall0, wall = rs->wall_prev + wall_this;
    char buf[8192];
    snprintf(buf, sizeof buf,
             "# mpsfem-solver run summary\n"
             "status = %s\nsteps = %ld\nt_end_s = %.9g\nwall_s = %.3f\nwall_s_this_process = %.3f\n"
             "wall_s_complete = %s\ndt_min_s = %.6g\ndt_max_s = %.6g\n"
             "ppe_iter_mean = %.2f\nppe_iter_max = %d\nparticles = %d\nfluid_particles = %d\n"
             "particle_steps_per_s = %.6g\nfluid_particle_steps_per_s = %.6g\nescaped = %d\nwarnings = %d\n"
             "ppe_not_converged = %d\nppe_relres_max = %.6g\ndt_clamped = %ld\nneighbour_rebuilds = %ld\n"
             "wall_corrections = %ld\nsteps_redone = %ld\nsteps_over_accept = %ld\nstep_displacement_max_l0 = %.4g\n"
             "threads = %d\npeak_memory_mb = %.1f\n",
             status, rs->steps, t, wall, wall_this, rs->wall_known ? "yes" : "no", rs->steps ? rs->dt_min : 0, rs->dt_max, rs->steps ? (double)rs->ppe_sum / rs->steps : 0,
             rs->ppe_max, np, nfluid, wall > 0 ? np * (double)rs->steps / wall : 0,
             wall > 0 ? nfluid * (double)rs->steps / wall : 0, nescaped, rs->warnings, rs->ppe_warn, rs->ppe_relres_max,
             rs->dt_clamped, rs->rebuilds,
             rs->wall_fixed, rs->redone, rs->over_accept, rs->disp_max, omp_get_max_threads(), peak_mb());
    if (extra)
        snprintf(buf + strlen(buf), sizeof buf - strlen(buf), "%s", extra);
    /* where the wall time went (every process, as wall_s) */
    snprintf(buf + strlen(buf), sizeof buf - strlen(buf),
             "time_neighbours_s = %.3f\ntime_explicit_s = %.3f\ntime_density_surface_s = %.3f\n"
             "time_ppe_assembly_s = %.3f\ntime_ppe_solve_s = %.3f\ntime_correction_s = %.3f\n"
             "time_coupling_s = %.3f\ntime_output_s = %.3f\n",
             rs->tphase[MPS_PHASE_NBR], rs->tphase[MPS_PHASE_EXPLICIT], rs->tphase[MPS_PHASE_DENSITY],
             rs->tphase[MPS_PHASE_ASSEMBLE], rs->tphase[MPS_PHASE_SOLVE], rs->tphase[MPS_PHASE_CORRECT], rs->tcouple,
             rs->toutput);
    return write_text(rundir, "summary.txt", buf, e);
}

/* The explicit viscous term's step limit dt <= RUN_VISC_NUMBER l0^2 / nu (the diffusion
 * number of forward Euler; 1/4 is the 2-D bound of the 5-point Laplacian, 1/6 the 3-D one,
 * 0.2 as the code has always used). */
#define RUN_VISC_NUMBER 0.2

/* Next time step: fixed, or CFL-adaptive on the largest speed and pressure acceleration
 * (time.cfl_accel; gravity alone when 0).
 * No step is shortened to meet t_end: the run ends at the first step boundary at or after it,
 * so the steps, and the trajectory, do not depend on time.end (a run continued from its end to
 * a later one equals one run to that end; a last step shortened to land on t_end would also be
 * a sliver, and the PPE's density term scales as 1/dt^2).  *cfl gets the adaptive
 * limit before it is raised to time.dt_min (INFINITY for a fixed step): below dt_min the
 * step is clamped, a safety net the caller counts and refuses (time.dt_min_clamps). */
static double next_dt(const mf_case *c, const mps_step_stats *last, double *cfl)
{
    double dt = c->dt;
    *cfl = INFINITY;
    if (c->adaptive) {
        dt = c->dt_max;
        if (last->vmax > 0)
            dt = fmin(dt, c->cfl * c->l0 / last->vmax);
        if (c->cfl_accel > 0)
            dt = fmin(dt, c->cfl_accel * sqrt(c->l0 / (last->amax + c->g)));
        else
            dt = fmin(dt, c->cfl * sqrt(c->l0 / c->g));
        if (c->cfl_pressure > 0 && last->pmax > 0)
            dt = fmin(dt, c->cfl_pressure * c->l0 * sqrt(c->rho / last->pmax));
        if (c->nu > 0)
            dt = fmin(dt, RUN_VISC_NUMBER * c->l0 * c->l0 / c->nu);
        *cfl = dt;
        dt = fmax(dt, c->dt_min);
    }
    return dt;
}

static const char *signame(int sig)
{
    return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal";
}

/* The wall-clock accounting of the processes before this one, from the checkpoint resumed. */
static void wall_restore(run_stats *rs, const ckpt_state *k)
{
    rs->wall_prev = k->wall_s;
    memcpy(rs->tphase, k->twall, sizeof rs->tphase);
    rs->tcouple = k->twall[MPS_NPHASE], rs->toutput = k->twall[MPS_NPHASE + 1];
    rs->wall_known = k->wall_known;
}

/* Write the checkpoint of the loop state at a step boundary, then probes.h5 from the same
 * history (so both always agree). */
static mf_status checkpoint(const run_opts *o, const mf_case *c, run_ctx *x, const mps_sys *s, const runio_probes *pr,
                            const couple *cp, double *sbuf, int ns, const run_stats *rs, const mps_step_stats *last,
                            double t, long step, int snap, double next_out, double next_snap, mf_err *e)
{
    if (cp) /* a coupled run: the plates and the watch; a structure-only scene fills sbuf itself */
        couple_get_state(cp, sbuf), ns = (int)couple_state_len(cp);
    ckpt_state k = {.t = t, .next_out = next_out, .next_snap = next_snap, .step = step, .snap = snap, .last = *last,
                    .steps = rs->steps, .rebuilds = rs->rebuilds, .ppe_sum = rs->ppe_sum, .dt_min = rs->dt_min,
                    .dt_max = rs->dt_max, .ppe_max = rs->ppe_max, .warnings = rs->warnings, .ppe_warn = rs->ppe_warn,
                    .wall_fixed = rs->wall_fixed, .dt_clamped = rs->dt_clamped, .ppe_relres_max = rs->ppe_relres_max,
                    .redone = rs->redone, .over_accept = rs->over_accept, .disp_max = rs->disp_max,
                    .wall_s = rs->wall_prev + now() - rs->wall0, .wall_known = rs->wall_known};
    memcpy(k.twall, rs->tphase, sizeof rs->tphase);
    k.twall[MPS_NPHASE] = rs->tcouple, k.twall[MPS_NPHASE + 1] = rs->toutput;
    char path[CKPT_PATH_MAX + 64];
    MF_CHECK(e, ckpt_write(o->rundir, c->ckpt_keep, &x->id, &k, s, pr, sbuf, ns, x->spec_text, path, sizeof path, e));
    snprintf(x->rep->ckpt, sizeof x->rep->ckpt, "%s", path);
    MF_CHECK(e, runio_write_probes(o->rundir, pr, e));
    return MF_OK;
}

/* Is a checkpoint due at this step boundary: every time.checkpoint_steps steps, after
 * time.checkpoint_seconds of wall time, or on a signal; never twice at one step. */
static int ckpt_due(const mf_case *c, long step, int sig, long last_ckpt_step, double last_ckpt_wall)
{
    int due = (c->ckpt_steps > 0 && step > 0 && step % c->ckpt_steps == 0) ||
              (c->ckpt_seconds > 0 && now() - last_ckpt_wall >= c->ckpt_seconds);
    return (due || sig) && step != last_ckpt_step;
}

/* The fluid step from t, with time.step_accept: a step whose pressure correction moved a
 * fluid particle more than step_accept l0 (dt^2 |a|, mps_step_stats.amax) is taken again
 * from its start at half its length, up to time.step_redos times and not below time.dt_min;
 * then kept, counted and warned.  The step's length is chosen before its pressures are
 * known, from the last step's (next_dt), so a spike born within the step shows only in its
 * own statistics.  Each trial's phases count in the cost; a trial's wall-limit corrections
 * and escapes do not (its state is discarded).  *dt: the step taken. */
static mf_status accepted_step(const run_opts *o, const mf_case *c, mps_sys *s, const motion *mo, mps_saved *saved,
                               run_stats *rs, double t, long step, double *dt, mps_step_stats *last, mf_err *e)
{
    int on = c->adaptive && c->step_accept > 0;
    if (on)
        MF_CHECK(e, mps_save(s, saved, e));
    for (int redo = 0;; redo++) {
        MF_CHECK(e, mps_step(s, mo, t, *dt, last, e));
        for (int k = 0; k < MPS_NPHASE; k++)
            rs->tphase[k] += last->tphase[k];
        double d = *dt * *dt * last->amax / c->l0;
        if (!on || d <= c->step_accept) {
            rs->disp_max = fmax(rs->disp_max, d);
            return MF_OK;
        }
        if (redo >= c->step_redos || 0.5 * *dt < c->dt_min) { /* kept: counted and warned */
            rs->disp_max = fmax(rs->disp_max, d);
            rs->over_accept++;
            rs->warnings++;
            if (!o->quiet && now() - rs->last_warn_acc > WARN_EVERY && (rs->last_warn_acc = now()) > 0)
                fprintf(stderr, "mpsfem-solver: warning: step %ld (t = %.6g s, dt %.3g s) moved a fluid particle %.3g l0 "
                                "by its pressure acceleration %.3g m/s^2, above time.step_accept = %g, after %d "
                                "redo%s: kept; %ld such step%s\n",
                        step + 1, t, *dt, d, last->amax, c->step_accept, redo, redo == 1 ? "" : "s", rs->over_accept,
                        rs->over_accept == 1 ? "" : "s");
            return MF_OK;
        }
        MF_CHECK(e, mps_restore(s, saved, e));
        rs->redone++;
        *dt *= 0.5;
    }
}

static mf_status run_fluid(const run_opts *o, const mf_model *m, const mf_case *c, run_ctx *x, mf_err *e)
{
    motion mo;
    mps_sys s;
    runio_probes pr = {0};
    MF_CHECK(e, motion_init(&mo, c, &m->motion, e));
    mf_status st = mps_init(&s, m, c, e);
    if (st) {
        motion_release(&mo);
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    couple *cp = NULL; /* elastic structures: the coupling (couple.h) */
    st = couple_new(m, c, c->dt, &cp, e);
    if (!st && cp)
        couple_attach(cp, &s);
    int npl = couple_nplate(cp);
    size_t nmax = 0;
    for (int k = 0; k < npl; k++)
        nmax = (size_t)couple_model_structure(cp, k)->nnodes > nmax ? (size_t)couple_model_structure(cp, k)->nnodes : nmax;
    /* snapshot arrays per plate: node positions [3], velocity [1], moments [3]; work [3] */
    double *sbuf = malloc((couple_state_len(cp) + 1) * sizeof *sbuf), *sarr = calloc(7 * nmax * (size_t)npl + 3 * nmax + 1, sizeof *sarr);
    runio_struct *rst = calloc((size_t)npl + 1, sizeof *rst);
    double (*nrm)[3] = calloc((size_t)npl + 1, sizeof *nrm);
    if (!st)
        st = runio_probes_init(&pr, c->dim, c->nprobe, e);
    double *val = calloc((size_t)c->nprobe + 1, sizeof *val), *where = calloc(3 * (size_t)c->nprobe + 3, sizeof *where);
    if (!st && (!val || !where || !sbuf || !sarr || !rst || !nrm))
        st = MF_ERR(e, MF_ENOMEM, "out of memory");
    for (int k = 0; !st && k < npl; k++) {
        const model_structure *p = couple_model_structure(cp, k);
        double *b = sarr + 7 * nmax * (size_t)k;
        rst[k] = (runio_struct){.name = p->name, .nnodes = p->nnodes, .nelem = p->nelem, .nvert = p->nvert, .node = b,
                                .deflection = couple_nodal_deflection(cp, k), .elem = p->elem, .velocity = b + 3 * nmax,
                                .moment = b + 4 * nmax, .normal = nrm[k],
                                .pressure = couple_nodal_pressure(cp, k)};
    }
    for (int k = 0; !st && k < c->nprobe; k++) {
        snprintf(pr.name[k], sizeof pr.name[k], "%s", c->probe[k].name);
        pr.type[k] = c->probe[k].type;
        memcpy(pr.pos[k], c->probe[k].pos, sizeof pr.pos[k]);
    }
    run_stats rs = {.dt_min = INFINITY, .wall0 = now(), .wall_known = 1, .last_warn = -1e9, .last_warn_ppe = -1e9,
                    .last_warn_dt = -1e9, .last_warn_wall = -1e9, .last_warn_acc = -1e9};
    mps_saved saved = {0}; /* time.step_accept: the state at the start of the step */
    mps_step_stats last = {0};
    double t = 0, last_print = now(), tstart_wall = now();
    long step = 0;
    int snap = 0;
    double next_out = 0, next_snap = 0;
    const double eps = 1e-9 * c->dt;
    long last_ckpt_step = -1;
    if (!st && x->from) { /* continue at the step boundary of the checkpoint */
        const ckpt_state *k = &x->from->st;
        st = ckpt_restore(x->from, &s, &pr, e);
        if (!st && (x->from->nsstate > 0) != (cp != NULL))
            st = MF_ERR(e, MF_EINPUT, "checkpoint %s %s structure state, the model %s elastic structures", x->rep->ckpt,
                        x->from->nsstate > 0 ? "holds a" : "has no", cp ? "has" : "has no");
        if (!st && cp)
            st = couple_set_state(cp, x->from->sstate, (size_t)x->from->nsstate, e);
        t = k->t, step = (long)k->step, snap = k->snap, next_out = k->next_out, next_snap = k->next_snap;
        last = k->last;
        rs.steps = (long)k->steps, rs.rebuilds = (long)k->rebuilds, rs.ppe_sum = (long)k->ppe_sum;
        rs.dt_min = k->dt_min, rs.dt_max = k->dt_max;
        rs.ppe_max = k->ppe_max, rs.warnings = k->warnings, rs.ppe_warn = k->ppe_warn;
        rs.wall_fixed = (long)k->wall_fixed;
        rs.dt_clamped = (long)k->dt_clamped, rs.ppe_relres_max = k->ppe_relres_max;
        rs.redone = (long)k->redone, rs.over_accept = (long)k->over_accept, rs.disp_max = k->disp_max;
        wall_restore(&rs, k);
        last_ckpt_step = step;
        if (!st) /* the history of the checkpoint replaces whatever was written after it */
            st = runio_write_probes(o->rundir, &pr, e);
    } else {
        if (!st && cp)
            st = couple_static(cp, &s, e); /* structures with initial = static; the rest start at rest */
        mps_place_walls(&s, &mo, 0);
    }
    const long step0 = step;
    double last_ckpt_wall = now();
    int tty = isatty(2);
    while (!st) {
        double tw0 = now();
        if (t >= next_out - eps) {
            for (int q = 0; q < c->nprobe; q++) {
                couple_probe_point(cp, c->probe[q].pos, &where[3 * q]);
                if (c->probe[q].type == PROBE_DISPLACEMENT)
                    val[q] = couple_deflection_at(cp, c->probe[q].structure, c->probe[q].pos);
            }
            probe_sample(c, &s, &mo, t, where, val);
            st = runio_probes_append(&pr, t, val, e);
            next_out = next_sample(c->out_dt, next_out, t, eps);
        }
        if (!st && c->snap_dt > 0 && t >= next_snap - eps) {
            double R[9], d[3];
            motion_pose(&mo, t, R, d);
            for (int k = 0; k < npl; k++) {
                double *b = sarr + 7 * nmax * (size_t)k;
                couple_snapshot(cp, k, R, d, mo.a, b, b + 3 * nmax, b + 4 * nmax, sarr + 7 * nmax * (size_t)npl, nrm[k]);
            }
            st = write_snapshot(o->rundir, snap++, &s, (int)step, t, npl, rst, e);
            next_snap += c->snap_dt;
            while (next_snap <= t + eps)
                next_snap += c->snap_dt;
        }
        rs.toutput += now() - tw0;
        if (st || t >= c->t_end - eps)
            break;
        /* the step boundary: outputs for t written, the step from t not taken (ckpt.h) */
        int sig = o->stop ? (int)*o->stop : 0;
        if (ckpt_due(c, step, sig, last_ckpt_step, last_ckpt_wall)) {
            double tc0 = now();
            st = checkpoint(o, c, x, &s, &pr, cp, sbuf, 0, &rs, &last, t, step, snap, next_out, next_snap, e);
            if (st)
                break;
            last_ckpt_step = step;
            last_ckpt_wall = now();
            rs.toutput += last_ckpt_wall - tc0;
        }
        if (sig) {
            st = MF_ERR(e, MF_EINTR, "stopped by %s after step %ld (t = %.6g s); checkpoint %s", signame(sig), step, t,
                        x->rep->ckpt);
            break;
        }
        double cfl, dt = next_dt(c, &last, &cfl);
        if (cfl < c->dt_min) { /* clamped: counted, warned, refused beyond time.dt_min_clamps */
            if (rs.dt_clamped >= c->dt_min_clamps) {
                st = MF_ERR(e, MF_ENUM,
                            "the CFL step %.3g s is below time.dt_min = %g s at step %ld (t = %.6g s): largest speed "
                            "%.3g m/s, pressure acceleration %.3g m/s^2; %ld clamped step%s taken, time.dt_min_clamps = %d",
                            cfl, c->dt_min, step + 1, t, last.vmax, last.amax, rs.dt_clamped, rs.dt_clamped == 1 ? "" : "s",
                            c->dt_min_clamps);
                break;
            }
            rs.dt_clamped++;
            rs.warnings++;
            if (!o->quiet && now() - rs.last_warn_dt > WARN_EVERY && (rs.last_warn_dt = now()) > 0)
                fprintf(stderr, "mpsfem-solver: warning: the CFL step %.3g s is below time.dt_min = %g s at step %ld "
                                "(t = %.6g s): taken at dt_min; %ld clamped step%s of %d allowed\n",
                        cfl, c->dt_min, step + 1, t, rs.dt_clamped, rs.dt_clamped == 1 ? "" : "s", c->dt_min_clamps);
        }
        st = accepted_step(o, c, &s, &mo, &saved, &rs, t, step, &dt, &last, e);
        if (!st && cp) { /* the structural half: loads at t + dt, plate steps, wall offsets */
            double tc0 = now();
            st = couple_step(cp, &s, &mo, t + dt, dt, step + 1, last.vmax, e);
            rs.tcouple += now() - tc0;
            if (st)
                break;
        }
        if (st) {
            mf_err_frame(e, __FILE__, __LINE__, __func__);
            char where[64];
            snprintf(where, sizeof where, " at step %ld (t = %.6g s)", step + 1, t + dt);
            size_t len = strlen(e->msg);
            if (len + strlen(where) < sizeof e->msg)
                memcpy(e->msg + len, where, strlen(where) + 1);
            break;
        }
        step++;
        t = c->adaptive ? t + dt : step * c->dt;
        rs.steps = step;
        rs.dt_min = fmin(rs.dt_min, dt);
        rs.dt_max = fmax(rs.dt_max, dt);
        rs.ppe_sum += last.ppe_iter;
        rs.ppe_max = last.ppe_iter > rs.ppe_max ? last.ppe_iter : rs.ppe_max;
        rs.rebuilds += last.rebuilt;
        rs.wall_fixed += last.wall_fixed;
        rs.warnings += last.wall_fixed > 0; /* a step with corrections counts once, as the other nets */
        if (last.wall_fixed && !o->quiet && now() - rs.last_warn_wall > WARN_EVERY && (rs.last_warn_wall = now()) > 0)
            fprintf(stderr, "mpsfem-solver: warning: the wall limit put %d fluid particle%s back at step %ld (t = %.6g s; the "
                            "first at %.4g %.4g %.4g m in the tank frame); %ld corrections so far\n",
                    last.wall_fixed, last.wall_fixed == 1 ? "" : "s", step, t, last.wall_fixed_X[0], last.wall_fixed_X[1],
                    last.wall_fixed_X[2], rs.wall_fixed);
        if (last.nunknown > 0)
            rs.ppe_relres_max = fmax(rs.ppe_relres_max, last.ppe_relres);
        if (last.ppe_short) { /* above mps.ppe_tol, within mps.ppe_fail_residual (mps_step fails beyond) */
            rs.ppe_warn++;
            rs.warnings++;
            if (!o->quiet && now() - rs.last_warn_ppe > WARN_EVERY && (rs.last_warn_ppe = now()) > 0)
                fprintf(stderr, "mpsfem-solver: warning: pressure solve ended at relative residual %.3g > mps.ppe_tol = "
                                "%g after %d iterations at step %ld (t = %.6g s); %d such solve%s so far\n",
                        last.ppe_relres, c->ppe_tol, last.ppe_iter, step, t, rs.ppe_warn, rs.ppe_warn == 1 ? "" : "s");
        }
        if (last.escaped_now) {
            rs.warnings++;
            if (!o->quiet && now() - rs.last_warn > WARN_EVERY && (rs.last_warn = now()) > 0)
                fprintf(stderr, "mpsfem-solver: warning: %d particle%s left the tank at step %ld (t = %.6g s; particle %d at "
                                "%.4g %.4g %.4g m in the tank frame); %d in all\n",
                        last.escaped_now, last.escaped_now > 1 ? "s" : "", step, t, last.escaped_id, last.escaped_X[0],
                        last.escaped_X[1], last.escaped_X[2], s.nescaped);
            if (s.nescaped > c->escape_limit) { /* particles escaping: a numerical failure (README) */
                st = MF_ERR(e, MF_ENUM,
                            "%d particle%s left the tank by step %ld (t = %.6g s), more than mps.escape_limit = %d: the "
                            "walls did not hold the fluid",
                            s.nescaped, s.nescaped > 1 ? "s" : "", step, t, c->escape_limit);
                break;
            }
        }
        double w = now();
        if (!o->quiet && (w - last_print > (tty ? 0.5 : 10) || t >= c->t_end - eps)) {
            double rate = (step - step0) / (w - tstart_wall),
                   eta = fmax(c->t_end - t, 0) / ((t - (x->from ? x->from->st.t : 0)) / (w - tstart_wall));
            char es[32];
            fmt_eta(eta, es, sizeof es);
            fprintf(stderr, "%st = %.4f / %.4f s  step %ld  %.1f steps/s  dt %.3g s  PPE %d it  ETA %s%s", tty ? "\r" : "",
                    t, c->t_end, step, rate, dt, last.ppe_iter, es, tty ? "   " : "\n");
            last_print = w;
        }
    }
    if (!o->quiet && isatty(2))
        fputc('\n', stderr);
    /* outputs are written whatever happened: the history up to the failure is kept */
    mf_err e2;
    mf_err_clear(&e2);
    mf_status st2 = runio_write_probes(o->rundir, &pr, &e2);
    char extra[4096] = "";
    for (int k = 0; k < npl; k++) /* each structure's largest deflection and its energy now */
        snprintf(extra + strlen(extra), sizeof extra - strlen(extra), "structure_%s_wmax_m = %.6g\nstructure_%s_energy_J = %.6g\nstructure_%s_factorizations_this_process = %d\n",
                 couple_name(cp, k), couple_wmax(cp, k), couple_name(cp, k), couple_energy(cp, k), couple_name(cp, k),
                 couple_nfactor(cp, k));
    for (int k = 0; k < npl; k++)
        if (couple_newton_max(cp, k) >= 0) /* a co-rotational beam: each Newton iteration one factorization */
            snprintf(extra + strlen(extra), sizeof extra - strlen(extra), "structure_%s_newton_max_iterations_this_process = %d\n",
                     couple_name(cp, k), couple_newton_max(cp, k));
    for (int k = 0; k < npl; k++) {
        long nf, nt, nb;
        couple_membrane_counts(cp, k, &nf, &nt, &nb);
        if (nf > 0 || nt > 0)
            snprintf(extra + strlen(extra), sizeof extra - strlen(extra),
                     "structure_%s_membrane_factorizations_this_process = %ld\nstructure_%s_membrane_series_terms_this_process = %ld\n"
                     "structure_%s_membrane_fallbacks_this_process = %ld\n",
                     couple_name(cp, k), nf, couple_name(cp, k), nt, couple_name(cp, k), nb);
    }
    if (st && st != MF_EINTR) { /* why the run stopped, one line (newlines folded) */
        size_t n = strlen(extra);
        snprintf(extra + n, sizeof extra - n, "error = %s\n", e->msg);
        for (char *c = extra + n; *c && c[1]; c++)
            if (*c == '\n')
                *c = ' ';
    }
    if (!st2)
        st2 = write_summary(o->rundir, st == MF_EINTR ? "interrupted" : st ? "failed" : "ok", &rs, t, s.np, m->nfluid,
                            s.nescaped, extra, &e2);
    if (!st && st2)
        *e = e2, st = st2;
    if (!o->quiet && !st) {
        double wall = now() - rs.wall0;
        fprintf(stderr,
                "mpsfem-solver: done: %ld steps to t = %.6g s in %.1f s; dt %.3g..%.3g s; PPE %.1f it mean, %d max; "
                "%.3g particle-steps/s; %d escaped; %ld wall corrections; %d PPE solves above tolerance; "
                "%ld clamped steps; %ld steps redone, %ld kept above time.step_accept; %d warnings\n",
                rs.steps, t, wall, rs.steps ? rs.dt_min : 0, rs.dt_max, rs.steps ? (double)rs.ppe_sum / rs.steps : 0,
                rs.ppe_max, wall > 0 ? s.np * (double)(rs.steps - step0) / wall : 0, s.nescaped, rs.wall_fixed, rs.ppe_warn,
                rs.dt_clamped, rs.redone, rs.over_accept, rs.warnings);
    }
    if (!o->quiet && !st)
        for (int k = 0; k < npl; k++)
            fprintf(stderr, "mpsfem-solver: structure %s: largest deflection %.4g mm\n", couple_name(cp, k),
                    1e3 * couple_wmax(cp, k));
    mps_saved_release(&saved);
    free(val);
    free(where);
    free(sbuf);
    free(sarr);
    free(rst);
    free(nrm);
    couple_free(&cp);
    runio_probes_release(&pr);
    mps_release(&s);
    motion_release(&mo);
    return st;
}


/* ---- structure-only scenes ------------------------------------------------------------ */

/* Current node positions: rest position plus w along the outward normal. */
static void node_positions(const model_structure *p, const double *w, double *x)
{
    for (int n = 0; n < p->nnodes; n++) {
        memcpy(&x[3 * n], &p->node[3 * n], 3 * sizeof *x);
        x[3 * n + p->axis] += p->normal_sign * w[n];
    }
}

/* A scene with structures and no fluid: each plate under its uniform load_pressure, or in
 * free vibration from the static deflection (initial = static).  Only the FEM is run. */
static mf_status run_structures(const run_opts *o, const mf_model *m, const mf_case *c, run_ctx *x, mf_err *e)
{
    int ns = m->nstruct;
    plate **pl = calloc((size_t)ns, sizeof *pl);
    double **w = calloc((size_t)ns, sizeof *w), **pn = calloc((size_t)ns, sizeof *pn), **xn = calloc((size_t)ns, sizeof *xn);
    double **wd = calloc((size_t)ns, sizeof *wd), **mo = calloc((size_t)ns, sizeof *mo), *mtmp = NULL;
    runio_struct *rs_st = calloc((size_t)ns, sizeof *rs_st);
    runio_probes pr = {0};
    double *val = calloc((size_t)c->nprobe + 1, sizeof *val), *nrm0 = calloc(3 * (size_t)ns + 3, sizeof *nrm0);
    mf_status st = pl && w && pn && xn && wd && mo && rs_st && val && nrm0 ? MF_OK : MF_ERR(e, MF_ENOMEM, "out of memory");
    for (int k = 0; !st && k < ns; k++)
        if (c->st[k].geometry == CASE_GEOM_COROTATIONAL)
            st = MF_ERR(e, MF_EINPUT,
                        "structure %s: geometry = corotational runs coupled with a fluid; a scene without fluid runs "
                        "the linear beam (geometry = linear)",
                        c->st[k].name);
    for (int k = 0; !st && k < ns; k++) {
        const model_structure *p = &m->st[k];
        plate_desc d = couple_plate_desc(m, c, k);
        st = plate_new(&d, c->dt, &pl[k], e);
        w[k] = calloc((size_t)p->nnodes, sizeof *w[k]);
        pn[k] = calloc((size_t)p->nnodes, sizeof *pn[k]);
        xn[k] = calloc((size_t)p->nnodes * 3, sizeof *xn[k]);
        wd[k] = calloc((size_t)p->nnodes, sizeof *wd[k]);
        mo[k] = calloc((size_t)p->nnodes * 3, sizeof *mo[k]);
        if (!st && (!w[k] || !pn[k] || !xn[k] || !wd[k] || !mo[k]))
            st = MF_ERR(e, MF_ENOMEM, "out of memory");
        for (int n = 0; !st && n < p->nnodes; n++)
            pn[k][n] = p->load_pressure;
        if (!st && p->initial == STRUCT_STATIC) {
            st = plate_static(pl[k], NULL, pn[k], e);
            memset(pn[k], 0, (size_t)p->nnodes * sizeof *pn[k]); /* the load is released at t = 0 */
        }
        for (int c = 0; c < 3; c++)
            nrm0[3 * k + c] = c == p->axis ? p->normal_sign : 0.0;
        rs_st[k] = (runio_struct){.name = p->name, .nnodes = p->nnodes, .nelem = p->nelem, .nvert = p->nvert,
                                  .node = xn[k], .deflection = w[k], .elem = p->elem, .velocity = wd[k],
                                  .moment = mo[k], .normal = &nrm0[3 * k]};
    }
    int nmax = 0;
    for (int k = 0; k < ns; k++)
        nmax = m->st[k].nnodes > nmax ? m->st[k].nnodes : nmax;
    if (!st && !(mtmp = calloc((size_t)nmax * 3 + 1, sizeof *mtmp)))
        st = MF_ERR(e, MF_ENOMEM, "out of memory");
    if (!st)
        st = runio_probes_init(&pr, c->dim, c->nprobe, e);
    for (int k = 0; !st && k < c->nprobe; k++) {
        snprintf(pr.name[k], sizeof pr.name[k], "%s", c->probe[k].name);
        pr.type[k] = c->probe[k].type;
        memcpy(pr.pos[k], c->probe[k].pos, sizeof pr.pos[k]);
    }
    run_stats rs = {.dt_min = c->dt, .dt_max = c->dt, .wall0 = now(), .wall_known = 1};
    double t = 0, next_out = 0, next_snap = 0, eps = 1e-9 * c->dt, last_print = now();
    long step = 0, last_ckpt_step = -1;
    int snap = 0, tty = isatty(2);
    /* checkpoints: the plates' states one after the other, no particles (an empty system) */
    size_t nstate = 0;
    for (int k = 0; !st && k < ns; k++)
        nstate += plate_state_len(pl[k]);
    double *sbuf = malloc((nstate + 1) * sizeof *sbuf), zero[3] = {0, 0, 0};
    signed char zc[1] = {0};
    unsigned char zu[1] = {0};
    int zi[1] = {0};
    mps_sys s0;
    memset(&s0, 0, sizeof s0);
    s0.par.dim = m->dim;
    s0.x = s0.v = s0.p = s0.X0 = s0.xb = zero;
    s0.type = zc, s0.need = zu, s0.id = s0.sid = zi;
    mps_step_stats last = {0};
    if (!st && !sbuf)
        st = MF_ERR(e, MF_ENOMEM, "out of memory");
    if (!st && x->from) { /* continue at the checkpoint's step boundary */
        const ckpt_data *d = x->from;
        if (d->np != 0 || d->nsstate < 0 || (size_t)d->nsstate != nstate || d->nprobe != pr.nprobe)
            st = MF_ERR(e, MF_EINPUT, "checkpoint %s holds %d particles, %d structure values and %d probes; this "
                        "structure-only scene has 0, %zu and %d", x->rep->ckpt, d->np, d->nsstate, d->nprobe, nstate,
                        pr.nprobe);
        const double *b = d->sstate;
        for (int k = 0; !st && k < ns; k++) {
            st = plate_set_state(pl[k], b, e);
            b += plate_state_len(pl[k]);
        }
        runio_probes_truncate(&pr, 0);
        for (int k = 0; !st && k < d->nsamples; k++)
            st = runio_probes_append(&pr, d->time[k], d->val + (size_t)k * (size_t)d->nprobe, e);
        t = d->st.t, step = (long)d->st.step, snap = d->st.snap, next_out = d->st.next_out, next_snap = d->st.next_snap;
        rs.steps = (long)d->st.steps, rs.warnings = d->st.warnings;
        wall_restore(&rs, &d->st);
        last_ckpt_step = step;
        if (!st)
            st = runio_write_probes(o->rundir, &pr, e);
    }
    double last_ckpt_wall = now();
    while (!st) {
        for (int k = 0; k < ns; k++)
            plate_deflection(pl[k], w[k]);
        if (t >= next_out - eps) {
            for (int q = 0; q < c->nprobe; q++)
                val[q] = c->probe[q].type == PROBE_DISPLACEMENT
                             ? couple_interp_w(&m->st[c->probe[q].structure], m->dim, w[c->probe[q].structure], c->probe[q].pos)
                             : 0.0;
            st = runio_probes_append(&pr, t, val, e);
            next_out = next_sample(c->out_dt, next_out, t, eps);
        }
        if (!st && c->snap_dt > 0 && t >= next_snap - eps) {
            for (int k = 0; k < ns; k++) {
                int nn = m->st[k].nnodes;
                node_positions(&m->st[k], w[k], xn[k]);
                plate_velocity(pl[k], wd[k]);
                plate_moments(pl[k], mtmp, mtmp + nn, mtmp + 2 * nn); /* -> [nnodes][3] */
                for (int n = 0; n < nn; n++)
                    for (int q = 0; q < 3; q++)
                        mo[k][3 * n + q] = m->dim == 3 || q == 0 ? mtmp[q * nn + n] : 0.0;
            }
            runio_snap sn = {.dim = m->dim, .step = (int)step, .np = 0, .time = t, .nstruct = ns, .st = rs_st};
            st = runio_write_snapshot(o->rundir, snap++, &sn, e);
            next_snap += c->snap_dt;
        }
        if (st || t >= c->t_end - eps)
            break;
        int sig = o->stop ? (int)*o->stop : 0;
        if (ckpt_due(c, step, sig, last_ckpt_step, last_ckpt_wall)) {
            double *b = sbuf;
            for (int k = 0; k < ns; k++) {
                plate_get_state(pl[k], b);
                b += plate_state_len(pl[k]);
            }
            st = checkpoint(o, c, x, &s0, &pr, NULL, sbuf, (int)nstate, &rs, &last, t, step, snap, next_out, next_snap, e);
            if (st)
                break;
            last_ckpt_step = step;
            last_ckpt_wall = now();
        }
        if (sig) {
            st = MF_ERR(e, MF_EINTR, "stopped by %s after step %ld (t = %.6g s); checkpoint %s", signame(sig), step, t,
                        x->rep->ckpt);
            break;
        }
        for (int k = 0; !st && k < ns; k++)
            st = plate_step(pl[k], NULL, pn[k], e);
        step++;
        t = step * c->dt;
        rs.steps = step;
        double wt = now();
        if (!o->quiet && wt - last_print > (tty ? 0.5 : 10)) {
            fprintf(stderr, "%st = %.4f / %.4f s  step %ld  %.0f steps/s%s", tty ? "\r" : "", t, c->t_end, step,
                    step / (wt - rs.wall0), tty ? "   " : "\n");
            last_print = wt;
        }
    }
    if (!o->quiet && tty)
        fputc('\n', stderr);
    mf_err e2;
    mf_err_clear(&e2);
    mf_status st2 = runio_write_probes(o->rundir, &pr, &e2);
    if (!st2)
        st2 = write_summary(o->rundir, st == MF_EINTR ? "interrupted" : st ? "failed" : "ok", &rs, t, 0, 0, 0, NULL, &e2);
    if (!st && st2)
        *e = e2, st = st2;
    if (!st && !o->quiet) {
        double wall = now() - rs.wall0;
        int once = 0; /* plates whose Keff cholmod_factorize saw exactly once */
        for (int k = 0; k < ns; k++)
            once += plate_nfactor(pl[k]) == 1;
        fprintf(stderr, "mpsfem-solver: done: structure-only scene, %d plate%s, %ld steps to t = %.6g s in %.2f s "
                        "(%.1f ms per 1000 steps); Keff factored once per plate: %s\n",
                ns, ns == 1 ? "" : "s", step, t, wall, step ? 1e6 * wall / step : 0.0, once == ns ? "yes" : "no");
    }
    for (int k = 0; k < ns; k++) {
        if (pl)
            plate_free(&pl[k]);
        if (w)
            free(w[k]);
        if (pn)
            free(pn[k]);
        if (xn)
            free(xn[k]);
        if (wd)
            free(wd[k]);
        if (mo)
            free(mo[k]);
    }
    free(sbuf);
    free(nrm0);
    free(wd);
    free(mo);
    free(mtmp);
    free(pl);
    free(w);
    free(pn);
    free(xn);
    free(rs_st);
    free(val);
    runio_probes_release(&pr);
    return st;
}

/* Read a whole text file (malloc'd, NUL-terminated); NULL with errno on failure. */
static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t n = 0, cap = 4096;
    char *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - 1 - n, f);
        if (n < cap - 1)
            break;
        char *b = realloc(buf, cap *= 2);
        if (!b)
            free(buf);
        buf = b;
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        free(buf);
        errno = bad ? EIO : ENOMEM;
        return NULL;
    }
    buf[n] = '\0';
    return buf;
}

/* The newest checkpoint of rundir that reads back and verifies.  Unusable newer ones are
 * reported by name and renamed to *.corrupt (kept for inspection, out of the rotation).  One
 * that cannot be read for want of memory (its counts are checked against the file before
 * anything is allocated, ckpt_read) is reported and skipped but keeps its name: it is not
 * damaged, and an older one may still fit; when none can be read the error is that one. */
static mf_status find_checkpoint(const char *rundir, ckpt_data *d, char *path, size_t npath, mf_err *e)
{
    int n;
    long long *steps;
    MF_CHECK(e, ckpt_list(rundir, &n, &steps, e));
    if (n == 0)
        return MF_ERR(e, MF_EINPUT, "%s/ckpt holds no checkpoint: nothing to resume (start the run with -o %s)", rundir,
                      rundir);
    int nbad = 0, nmem = 0;
    mf_err emem;
    mf_status st = MF_EIO;
    for (int i = 0; i < n && st; i++) {
        ckpt_path(path, npath, rundir, steps[i]);
        mf_err e1;
        mf_err_clear(&e1);
        st = ckpt_read(path, d, &e1);
        if (st == MF_ENOMEM) {
            if (!nmem++)
                emem = e1;
            fprintf(stderr, "mpsfem-solver: warning: checkpoint %s cannot be read now: %s; %s\n", path, e1.msg,
                    i + 1 < n ? "trying the previous one" : "no older one");
        } else if (st) {
            char bad[sizeof ((run_report *)0)->ckpt + 16];
            snprintf(bad, sizeof bad, "%s.corrupt", path);
            int moved = !rename(path, bad);
            fprintf(stderr, "mpsfem-solver: warning: checkpoint %s is unusable: %s; %s%s\n", path, e1.msg,
                    moved ? "renamed to *.corrupt; " : "", i + 1 < n ? "trying the previous one" : "no older one");
            nbad++;
        }
    }
    free(steps);
    if (st && nmem) {
        *e = emem;
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    if (st == MF_EIO)
        return MF_ERR(e, MF_EIO, "no valid checkpoint in %s/ckpt (%d unusable)", rundir, nbad);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

/* Delete the temporary files ("NAME.tmpPID") of writes that a kill interrupted, in dir. */
static void remove_tmp_files(const char *dir)
{
    DIR *dp = opendir(dir);
    if (!dp)
        return;
    char path[CKPT_PATH_MAX + 300];
    struct dirent *de;
    while ((de = readdir(dp)))
        if (strstr(de->d_name, ".h5.tmp") || strstr(de->d_name, ".txt.tmp")) {
            snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
            unlink(path);
        }
    closedir(dp);
}

/* Delete the snapshots the resumed run writes again (index >= snap) and leftover temporary
 * files of the interrupted run. */
static mf_status trim_snapshots(const char *rundir, int snap, mf_err *e)
{
    char dir[CKPT_PATH_MAX];
    remove_tmp_files(rundir);
    snprintf(dir, sizeof dir, "%s/snap", rundir);
    if (access(dir, F_OK))
        return MF_OK;
    remove_tmp_files(dir);
    int n;
    char **paths;
    MF_CHECK(e, runio_list_snapshots(rundir, &n, &paths, e));
    mf_status st = MF_OK;
    for (int i = 0; i < n && !st; i++)
        if (runio_snapshot_index(paths[i]) >= snap && unlink(paths[i]))
            st = MF_ERR(e, MF_EIO, "cannot delete %s (written after the checkpoint): %s", paths[i], strerror(errno));
    runio_paths_free(n, &paths);
    return st;
}

mf_status run_solver(const run_opts *o, run_report *rep_, mf_err *e)
{
    run_report rep_local;
    run_report *rep = rep_ ? rep_ : &rep_local;
    rep->ckpt[0] = '\0';
    if (o->threads > 0)
        omp_set_num_threads(o->threads);
    run_ctx x = {.rep = rep};
    ckpt_data d = {0};
    char model_abs[CKPT_PATH_MAX], *resolved = NULL, *prev = NULL;
    const char *model = o->model;
    mf_model m;
    memset(&m, 0, sizeof m);
    spec s = {0};
    mf_case c;
    memset(&c, 0, sizeof c);
    mf_status st = MF_OK;
    if (o->resume) {
        for (int i = 0; i < o->nset; i++)
            if (!ckpt_resume_key_ok(o->sets[i]))
                return MF_ERR(e, MF_EINPUT,
                              "--set %s: on --resume only time.end, time.checkpoint_steps, time.checkpoint_seconds "
                              "and time.checkpoint_keep may change (other keys change the trajectory)",
                              o->sets[i]);
        MF_CHECK(e, find_checkpoint(o->rundir, &d, rep->ckpt, sizeof rep->ckpt, e));
        model = d.id.model;
        if ((st = model_read(&m, model, e))) {
            char msg[MF_ERR_MSG];
            snprintf(msg, sizeof msg, "%s", e->msg);
            st = MF_ERR(e, st, "cannot reopen the model of checkpoint %s: %s", rep->ckpt, msg);
            goto done;
        }
        if (m.hash != d.id.model_hash) {
            st = MF_ERR(e, MF_EINPUT,
                        "checkpoint %s belongs to model %s (hash %016llx), not to the file now there (hash %016llx): "
                        "the model was rebuilt or replaced",
                        rep->ckpt, model, d.id.model_hash, m.hash);
            goto done;
        }
        char sp[CKPT_PATH_MAX + 16];
        snprintf(sp, sizeof sp, "%s/spec.txt", o->rundir);
        if (!(prev = read_text(sp))) {
            st = MF_ERR(e, MF_EINPUT, "cannot read %s (the run's resolved spec): %s", sp, strerror(errno));
            goto done;
        }
        if (ckpt_spec_hash(prev) != d.id.spec_hash) {
            st = MF_ERR(e, MF_EINPUT,
                        "checkpoint %s belongs to another run (case %s, model %s, spec hash %016llx), not to %s "
                        "(spec hash %016llx)",
                        rep->ckpt, d.id.case_name, model, d.id.spec_hash, o->rundir, ckpt_spec_hash(prev));
            goto done;
        }
        st = case_load(&c, &s, model, prev, o->nset, o->sets, 1, e);
    } else {
        MF_CHECK(e, model_read(&m, o->model, e));
        st = case_load(&c, &s, o->model, m.spec_text, o->nset, o->sets, 1, e);
    }
    if (st) {
        spec_print_errors(&s, "mpsfem-solver");
        goto done;
    }
    resolved = spec_resolved_text(&s);
    if (!resolved) {
        st = MF_ERR(e, MF_ENOMEM, "out of memory");
        goto done;
    }
    if (o->resume) { /* keys a later build added stay out of the run's identity (ckpt_spec_keep) */
        int nnew = 0;
        char *kept = ckpt_spec_keep(resolved, prev, &nnew);
        if (!kept) {
            st = MF_ERR(e, MF_ENOMEM, "out of memory");
            goto done;
        }
        free(resolved);
        resolved = kept;
        if (ckpt_spec_hash(resolved) != d.id.spec_hash) { /* a backstop for ckpt_resume_key_ok */
            st = MF_ERR(e, MF_EINPUT, "the spec of the run in %s, resolved by this build, is not the one its checkpoints "
                                        "were written with: the --set overrides change it, or this build reads its keys "
                                        "differently (resume with the build that started the run): refused on --resume",
                        o->rundir);
            goto done;
        }
        if (nnew && !o->quiet)
            fprintf(stderr, "mpsfem-solver: note: this build has %d key%s the run's spec has not; %s default "
                            "(marked in %s/spec.txt)\n", nnew, nnew == 1 ? "" : "s", nnew == 1 ? "it takes its" : "each takes its",
                    o->rundir);
    }
    /* Every refusal (model, case, overrides, scene support, resume identity) is above: from
     * here on the run folder is written (spec.txt; a fresh run clears the checkpoints and
     * snapshots of an earlier one), so a refused run leaves a finished folder resumable. */
    if (!o->resume && mkdir(o->rundir, 0777) && errno != EEXIST) {
        st = MF_ERR(e, MF_EIO, "cannot create run directory %s: %s", o->rundir, strerror(errno));
        goto done;
    }
    st = write_text(o->rundir, "spec.txt", resolved, e);
    if (st)
        goto done;
    if (o->resume) {
        x.id = d.id;
        x.from = &d;
        ckpt_clear_tmp(o->rundir);
        if ((st = trim_snapshots(o->rundir, d.st.snap, e)))
            goto done;
    } else {
        ckpt_clear(o->rundir); /* a fresh run: the checkpoints and snapshots of an earlier run here are void */
        if ((st = trim_snapshots(o->rundir, 0, e)))
            goto done;
        snprintf(x.id.case_name, sizeof x.id.case_name, "%s", c.name);
        if (!realpath(o->model, model_abs))
            snprintf(model_abs, sizeof model_abs, "%s", o->model);
        snprintf(x.id.model, sizeof x.id.model, "%s", model_abs);
        x.id.model_hash = m.hash;
        x.id.spec_hash = ckpt_spec_hash(resolved);
    }
    x.spec_text = resolved;
    st = m.nfluid == 0 ? run_structures(o, &m, &c, &x, e) : run_fluid(o, &m, &c, &x, e);
done:
    free(resolved);
    free(prev);
    ckpt_data_release(&d);
    spec_release(&s);
    case_release(&c);
    model_release(&m);
    return st;
}
