/* post_vtk.h - snapshots -> ParaView files (mpsfem-post vtk).
 *
 * For each RUNDIR/snap/snap_NNNNNN.h5 (runio.h):
 *   particles_NNNNNN.vtp           XML PolyData, one vertex cell per particle; point data
 *                                  pressure (Float64, Pa), velocity (Float64 x 3, m/s), type (Int8),
 *                                  surface (Int8), id (Int32: particle ID)
 *   structure_<label>_NNNNNN.vtu   XML UnstructuredGrid of each elastic structure in the snapshot:
 *                                  VTK_QUAD (9) plates or VTK_LINE (3) beams, point data deflection (m)
 *   particles.pvd, structure_<label>.pvd   collections with timestep = simulated time (s), so
 *                                  ParaView opens each series as one animation
 * Each .vtp/.vtu also carries the time as field data TimeValue.  All files are VTK XML version 1.0, header_type UInt64, raw binary appended data in the
 * host's byte order (LittleEndian on x86-64).
 *
 * Points are Float64: the snapshot's values go through unchanged, so what ParaView shows
 * (spreadsheet view, probe filters) is what the solver wrote, and tests can compare
 * exactly.  Float32 would save only 12 of ~78 bytes per particle; --fluid-only (skip wall
 * and dummy particles, often more than half of them) is the way to smaller files.
 */
#ifndef MF_POST_VTK_H
#define MF_POST_VTK_H

#include "err.h"
#include "runio.h"

/* Which snapshots to convert (mpsfem-post vtk --from/--to/--every): those with
 * t0 <= time <= t1 (within POST_VTK_TIME_TOL), and of those, in index order, the first and then
 * every `every`-th one (every >= 1). */
typedef struct post_vtk_select {
    double t0, t1;                  /* s; -INFINITY / INFINITY: no bound */
    int every;
} post_vtk_select;
/* Snapshot times are sums of time steps (0.1 may be stored as 0.09999999999999); a bound the
 * user copied from printed times must still include that snapshot. */
#define POST_VTK_TIME_TOL 1e-9

typedef struct post_vtk_report {
    int nsnap;                      /* snapshots converted */
    int nsnap_run;                  /* snapshots in the run (converted or not) */
    int nstructfiles;               /* .vtu files written */
    long long npoints;              /* particles written, all snapshots */
    unsigned long long bytes;       /* bytes written, all files */
    char outdir[4096];
} post_vtk_report;

/* Convert every snapshot of rundir into outdir (NULL: RUNDIR/vtk; created if missing).
 * MF_EINPUT when the run has no snapshot, MF_EIO on read/write failures. */
mf_status post_vtk_run(const char *rundir, const char *outdir, int fluid_only, post_vtk_report *r, mf_err *e);
/* The same for the snapshots sel selects (NULL: all).  MF_EINPUT, before anything is written,
 * when none is selected; only then are the times read (the time attribute alone, so
 * skipped snapshots cost no particle reads). */
mf_status post_vtk_run_select(const char *rundir, const char *outdir, int fluid_only, const post_vtk_select *sel,
                              post_vtk_report *r, mf_err *e);

/* One snapshot's particles as .vtp (fluid_only: types 0 and 3 only); *npoints, *bytes may be NULL. */
mf_status post_vtk_particles(const char *path, const runio_snapdata *d, int fluid_only, long long *npoints,
                             unsigned long long *bytes, mf_err *e);
/* One structure at simulated time `time` (s) as .vtu; *bytes may be NULL. */
mf_status post_vtk_structure(const char *path, const runio_structdata *s, double time, unsigned long long *bytes, mf_err *e);
/* A .pvd collection of n files (names relative to the .pvd's folder) at times t[] s. */
mf_status post_vtk_pvd(const char *path, int n, char *const *files, const double *t, mf_err *e);

#endif
