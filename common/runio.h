/* runio.h - the run directory: particle snapshots and the probe history, written by the
 * solver and read by mpsfem-post (and by the solver itself on --resume, for the probes).
 *
 * Run directory schema, version RUNIO_SCHEMA_VERSION (1):
 *
 *   RUNDIR/snap/snap_NNNNNN.h5    one particle snapshot, NNNNNN = snapshot index (%06d, from 0)
 *     /                           attributes: schema = "mpsfem-snapshot", schema_version = 1,
 *                                 mpsfem_version, time (double, s), step (int), dim (int, 2 or 3)
 *     /position                   [N][3] double, m, earth frame (z = 0 in 2-D)
 *     /velocity                   [N][3] double, m/s, earth frame (z = 0 in 2-D)
 *     /pressure                   [N] double, Pa, gauge
 *     /type                       [N] int8: 0 fluid, 1 wall, 2 dummy, 3 escaped (PT_* of model.h,
 *                                 RUNIO_PT_ESCAPED)
 *     /surface                    [N] int8: 1 = on the free surface, 0 otherwise
 *     /structures/<label>         optional, one group per elastic structure (one handed over with no
 *                                 nodes and no elements, a rigid one, is left out: its particles are
 *                                 the record); attributes index (int, the order of the structures
 *                                 written, from 0), nvert (int: 4 = quads, 2 = beam segments);
 *                                 datasets nodes [Nn][3] double m (current earth-frame node
 *                                 positions), deflection [Nn] double m, elements [Ne][nvert] int,
 *                                 attribute normal (3 doubles, optional: the outward unit normal
 *                                 along which w is measured, earth frame)
 *                                 (node indices from 0)
 *   Every particle dataset is in particle-ID order: row i is the particle whose ID is i, whatever
 *   the solver's memory order was.  Every dataset has a "units" attribute.
 *
 *   RUNDIR/probes.h5              the whole probe history (rewritten at checkpoints and at the end)
 *     /                           attributes: schema = "mpsfem-probes", schema_version = 1,
 *                                 mpsfem_version, dim
 *     /time                       [n] double, s
 *     /probes/<name>              [n] double, one dataset per probe; attributes type (string:
 *                                 "pressure" | "wave" | "displacement"), units ("Pa" | "m"),
 *                                 position (3 doubles, m, tank frame), index (int: the probe's
 *                                 column, 0..nprobe-1, order of the case file)
 *
 * Labels (structure and probe names) follow the case-spec rule: 1..63 characters of
 * [A-Za-z0-9_-].  Both files are written under a temporary name and renamed into place
 * (h5_create_tmp + h5_commit), so a killed run never leaves a half file under the final name
 * and never damages the previous probes.h5.
 */
#ifndef MF_RUNIO_H
#define MF_RUNIO_H

#include <stddef.h>

#include "err.h"

#define RUNIO_SCHEMA_VERSION 1
#define RUNIO_NAME_MAX 64

enum { RUNIO_PT_ESCAPED = 3 }; /* particle type beyond model.h's PT_FLUID/PT_WALL/PT_DUMMY */

/* ---- snapshots: writer -------------------------------------------------------------------- */

typedef struct runio_struct {       /* one elastic structure in a snapshot (optional); with
                                     * nnodes = nelem = 0 (a rigid structure) it is not written */
    const char *name;               /* label, [A-Za-z0-9_-]{1,63} */
    int nnodes, nelem, nvert;       /* nvert: 4 (plate quads) or 2 (beam segments) */
    const double *node;             /* [nnodes][3] current earth-frame positions, m */
    const double *deflection;       /* [nnodes] m */
    const int *elem;                /* [nelem][nvert] node indices from 0 */
    const double *velocity;         /* optional [nnodes] m/s (dataset "velocity") */
    const double *moment;           /* optional [nnodes][3] N m/m: m_u, m_v, m_uv (beams: m_u, 0, 0)
                                     * (dataset "moment") */
    const double *normal;           /* optional [3]: the outward unit normal now, earth frame, along
                                     * which w is measured (attribute "normal") */
    const double *pressure;         /* optional [nnodes] Pa: the fluid's load on each node as a
                                     * pressure (the coupling's kernel mean; dataset "pressure") */
} runio_struct;

typedef struct runio_snap {         /* what the solver hands over; nothing is kept */
    int dim, step, np;
    double time;                    /* s */
    const double *x, *v, *p;        /* [np][3] m, [np][3] m/s, [np] Pa, in memory order */
    const signed char *type;        /* [np] PT_* / RUNIO_PT_ESCAPED */
    const signed char *surface;     /* [np] 1 on the free surface */
    const int *id;                  /* [np] id[i] = ID of the particle at memory slot i; a
                                     * permutation of 0..np-1 (checked) */
    int nstruct;
    const runio_struct *st;         /* [nstruct], may be NULL when nstruct = 0 */
} runio_snap;

/* Path of snapshot `index` of a run: RUNDIR/snap/snap_NNNNNN.h5.  Returns the length the
 * path needs (as snprintf), so a result >= nbuf means it did not fit. */
int runio_snapshot_path(char *buf, size_t nbuf, const char *rundir, int index);

/* Write RUNDIR/snap/snap_NNNNNN.h5 atomically, creating RUNDIR and RUNDIR/snap if needed.
 * Scatters the arrays to ID order through one scratch buffer of 24 bytes per particle.
 * MF_EIO on file system / HDF5 failure (nothing left under the final name), MF_ENOMEM on
 * allocation failure or an inconsistent snapshot (id not a permutation, bad label). */
mf_status runio_write_snapshot(const char *rundir, int index, const runio_snap *s, mf_err *e);

/* ---- snapshots: reader -------------------------------------------------------------------- */

typedef struct runio_structdata {
    char name[RUNIO_NAME_MAX];
    int nnodes, nelem, nvert;
    double *node;                   /* [nnodes][3] m */
    double *deflection;             /* [nnodes] m */
    int *elem;                      /* [nelem][nvert], checked to lie in 0..nnodes-1 */
    double *pressure;               /* [nnodes] Pa, the fluid load at the nodes; NULL when not stored */
    int has_normal;                 /* the snapshot stored the normal below */
    double normal[3];               /* outward unit normal, earth frame (displacement = w normal) */
} runio_structdata;

typedef struct runio_snapdata {     /* a snapshot read back; owns its arrays, ID order */
    int dim, step, np;
    double time;                    /* s */
    double *x, *v, *p;              /* [np][3], [np][3], [np] */
    signed char *type, *surface;    /* [np] */
    int nstruct;
    runio_structdata *st;           /* [nstruct] in index order */
} runio_snapdata;

/* Read one snapshot file.  MF_EIO when it cannot be opened or a dataset is missing or has
 * the wrong size (a truncated file says so), MF_EINPUT when it is not an mpsfem snapshot or
 * has another schema version.  On failure d is released (all NULL). */
mf_status runio_read_snapshot(const char *path, runio_snapdata *d, mf_err *e);
void runio_snapdata_release(runio_snapdata *d);

/* List the snapshot files of a run (RUNDIR/snap/snap_<digits>.h5, temporary files ignored)
 * in index order.  *paths is a malloc'd array of *n malloc'd strings (free with
 * runio_paths_free); *n = 0 with *paths non-NULL when the folder is empty.  MF_EIO when
 * RUNDIR/snap cannot be read. */
mf_status runio_list_snapshots(const char *rundir, int *n, char ***paths, mf_err *e);
void runio_paths_free(int n, char ***paths);
/* Index of a snapshot from its file name (snap_000012.h5 -> 12), -1 when it is not one. */
int runio_snapshot_index(const char *path);

/* ---- probes ------------------------------------------------------------------------------- */

typedef struct runio_probes {
    int dim, nprobe;
    int n, cap;                     /* samples stored, samples allocated */
    char (*name)[RUNIO_NAME_MAX];   /* [nprobe] labels */
    int *type;                      /* [nprobe] PROBE_PRESSURE / PROBE_WAVE / PROBE_DISPLACEMENT (case.h) */
    double (*pos)[3];               /* [nprobe] m, tank frame */
    double *time;                   /* [n] s */
    double *val;                    /* [n][nprobe] row-major: Pa for pressure, m otherwise */
} runio_probes;

/* Allocate for nprobe probes (nprobe >= 0); the caller fills name, type and pos. */
mf_status runio_probes_init(runio_probes *p, int dim, int nprobe, mf_err *e);
/* Append one sample (values[nprobe]; may be NULL when nprobe = 0); grows by doubling. */
mf_status runio_probes_append(runio_probes *p, double t, const double *values, mf_err *e);
/* Keep the first n samples (for --resume); n outside 0..p->n is clamped. */
void runio_probes_truncate(runio_probes *p, int n);
/* Number of leading samples with time <= t (what to keep when resuming from time t). */
int runio_probes_count_upto(const runio_probes *p, double t);
/* Write RUNDIR/probes.h5 whole and atomically (RUNDIR must exist).  MF_EIO on failure,
 * MF_ENOMEM when a name is not a valid label or names repeat. */
mf_status runio_write_probes(const char *rundir, const runio_probes *p, mf_err *e);
/* Read a probes file (e.g. RUNDIR/probes.h5) into p (initialised here; cap = n). */
mf_status runio_read_probes(const char *path, runio_probes *p, mf_err *e);
void runio_probes_release(runio_probes *p);

/* "pressure" / "wave" / "displacement" and the unit ("Pa" / "m") of a probe type; NULL if unknown. */
const char *runio_probe_type_name(int type);
const char *runio_probe_units(int type);

#endif
