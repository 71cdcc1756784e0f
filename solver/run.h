/* run.h - one solver run: model file + run-time overrides -> run directory.
 *
 * RUNDIR/spec.txt      the resolved spec of the run (model spec + solver --set)
 * RUNDIR/probes.h5     probe histories (common/runio.h)
 * RUNDIR/snap/         particle snapshots (common/runio.h)
 * RUNDIR/summary.txt   "key = value" lines: status, steps, t_end_s, wall_s, dt_min_s, dt_max_s,
 *                      ppe_iter_mean, ppe_iter_max, particles, fluid_particles,
 *                      particle_steps_per_s, fluid_particle_steps_per_s, escaped, warnings,
 *                      neighbour_rebuilds
 */
#ifndef MF_RUN_H
#define MF_RUN_H

#include "err.h"

typedef struct run_opts {
    const char *model, *rundir;
    int threads;   /* 0: OpenMP default */
    int quiet;     /* no progress lines */
    int nset;
    char **sets;   /* run-time --set overrides */
} run_opts;

mf_status run_solver(const run_opts *o, mf_err *e);

#endif
