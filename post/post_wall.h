/* post_wall.h - each elastic structure at its largest deflection (mpsfem-post wall).
 *
 * Over every snapshot of a run (runio.h), for each structure with nodes: the snapshot where
 * max over the nodes of |deflection| is largest (finite values only; ties: the earliest), written
 * as OUTDIR/wall_<label>.csv in node order (node (i, j) = j (nu + 1) + i, mpsfem-pre's layout):
 *   plates  u_m,v_m,w_m   one row per node, a blank line after each row of constant v
 *                         (j), so that gnuplot's `splot 'wall_x.csv' with pm3d` draws a surface
 *   beams   u_m,w_m       one row per node
 * u, v are the node's coordinates in the plate's rest plane, measured from node 0 along the
 * mesh; w its deflection (m, %.9g).
 */
#ifndef MF_POST_WALL_H
#define MF_POST_WALL_H

#include "err.h"
#include "post_io.h"
#include "runio.h"

#define POST_WALL_MAX 63            /* structures per run (as post_vtk) */

typedef struct post_wall_item {
    char label[RUNIO_NAME_MAX];
    int nvert, nu, nv;              /* nv = 0 for a beam */
    double wmax;                    /* largest |w| over nodes and snapshots, m */
    double time;                    /* s, of that snapshot */
    int snap;                       /* its index (snap_NNNNNN.h5) */
    int nrows;                      /* data rows written (nodes) */
} post_wall_item;

typedef struct post_wall_report {
    int nsnap;                      /* snapshots read */
    int n;                          /* structures written */
    post_wall_item item[POST_WALL_MAX];
    char outdir[POST_PATH_MAX];
} post_wall_report;

/* Read every snapshot of rundir and write outdir/wall_<label>.csv (outdir NULL: RUNDIR/wall,
 * created if missing).  MF_EINPUT when the run has no snapshot or no structure with nodes, or a
 * mesh is not mpsfem-pre's structured grid (nothing written then); MF_EIO on read or write
 * failures. */
mf_status post_wall_run(const char *rundir, const char *outdir, post_wall_report *r, mf_err *e);

/* The mesh layout of s from its elements: nu, nv with node (i, j) = j (nu + 1) + i (nv = 0 for
 * beams).  MF_EINPUT when the elements are not that grid. */
mf_status post_wall_layout(const runio_structdata *s, int *nu, int *nv, mf_err *e);
/* In-plane coordinates of every node: u[n], v[n] (v NULL for a beam), m.  The stored positions
 * are R (X + w n) + d (rest position X, deflection w along the unit normal n, the tank's rigid
 * motion R, d), so between two nodes |dx|^2 = |dX|^2 + dw^2 whatever the roll: the rest
 * distance is sqrt(|dx|^2 - dw^2), summed along the mesh from node 0. */
void post_wall_coords(const runio_structdata *s, int nu, int nv, double *u, double *v);

#endif
