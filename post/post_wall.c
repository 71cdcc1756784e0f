/* post_wall.c - each elastic structure at the snapshot of its largest deflection, as a CSV for
 * gnuplot (mpsfem-post wall).  See post_wall.h. */
#define _POSIX_C_SOURCE 200809L
#include "post_wall.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

mf_status post_wall_layout(const runio_structdata *s, int *nu, int *nv, mf_err *e)
{
    const int *q = s->elem;
    int ok = s->nnodes > 1 && s->nelem > 0;
    if (ok && s->nvert == 2) { /* beam: segment i = (i, i + 1) */
        *nu = s->nelem;
        *nv = 0;
        ok = s->nnodes == s->nelem + 1;
        for (int i = 0; ok && i < s->nelem; i++)
            ok = q[2 * i] == i && q[2 * i + 1] == i + 1;
    } else if (ok && s->nvert == 4) { /* plate: quad (i, j) = (n0, n0 + 1, n0 + nu + 2, n0 + nu + 1) */
        *nu = q[3] - 1;            /* quad (0, 0)'s last node is (0, 1) = nu + 1 */
        ok = *nu >= 1 && s->nnodes % (*nu + 1) == 0;
        *nv = ok ? s->nnodes / (*nu + 1) - 1 : 0;
        ok = ok && *nv >= 1 && s->nelem == *nu * *nv;
        for (int j = 0; ok && j < *nv; j++)
            for (int i = 0; ok && i < *nu; i++) {
                const int *c = &q[4 * (j * *nu + i)], n0 = j * (*nu + 1) + i;
                ok = c[0] == n0 && c[1] == n0 + 1 && c[2] == n0 + *nu + 2 && c[3] == n0 + *nu + 1;
            }
    } else {
        ok = 0;
    }
    if (!ok)
        return MF_ERR(e, MF_EINPUT,
                      "structure %s: %d nodes, %d elements of %d nodes are not mpsfem-pre's grid "
                      "(node (i, j) = j (nu + 1) + i)", s->name, s->nnodes, s->nelem, s->nvert);
    return MF_OK;
}

/* rest distance between nodes a and b: the deflection difference taken out (post_wall.h) */
static double rest_dist(const runio_structdata *s, int a, int b)
{
    double d2 = 0;
    for (int c = 0; c < 3; c++) {
        double dx = s->node[3 * b + c] - s->node[3 * a + c];
        d2 += dx * dx;
    }
    double dw = s->deflection[b] - s->deflection[a];
    d2 -= dw * dw;
    return d2 > 0 ? sqrt(d2) : 0; /* < 0 only by rounding, for coincident nodes */
}

void post_wall_coords(const runio_structdata *s, int nu, int nv, double *u, double *v)
{
    /* along row 0 and column 0: the rest mesh is a regular grid, so node (i, j) lies at
     * (u of (i, 0), v of (0, j)); every row then has the same u, as pm3d wants */
    double ui = 0;
    for (int i = 0; i <= nu; i++) {
        if (i)
            ui += rest_dist(s, i - 1, i);
        for (int j = 0; j <= nv; j++)
            u[j * (nu + 1) + i] = ui;
    }
    if (!v)
        return;
    double vj = 0;
    for (int j = 0; j <= nv; j++) {
        if (j)
            vj += rest_dist(s, (j - 1) * (nu + 1), j * (nu + 1));
        for (int i = 0; i <= nu; i++)
            v[j * (nu + 1) + i] = vj;
    }
}

/* ---- the whole run ------------------------------------------------------------------------ */

typedef struct best {               /* one structure's snapshot of largest |w| so far (a copy) */
    post_wall_item it;
    runio_structdata s;
} best;

static void best_release(best *b)
{
    free(b->s.node);
    free(b->s.deflection);
    free(b->s.elem);
    memset(&b->s, 0, sizeof b->s);
}

static mf_status best_take(best *b, const runio_structdata *s, double wmax, double time, int snap, mf_err *e)
{
    size_t nn = (size_t)s->nnodes, ne = (size_t)s->nelem * (size_t)s->nvert;
    best_release(b);
    b->s = *s;
    b->s.node = malloc(3 * nn * sizeof *b->s.node);
    b->s.deflection = malloc(nn * sizeof *b->s.deflection);
    b->s.elem = malloc((ne ? ne : 1) * sizeof *b->s.elem);
    if (!b->s.node || !b->s.deflection || !b->s.elem) {
        best_release(b);
        return MF_ERR(e, MF_ENOMEM, "out of memory (structure %s, %zu nodes)", s->name, nn);
    }
    memcpy(b->s.node, s->node, 3 * nn * sizeof *b->s.node);
    memcpy(b->s.deflection, s->deflection, nn * sizeof *b->s.deflection);
    memcpy(b->s.elem, s->elem, ne * sizeof *b->s.elem);
    snprintf(b->it.label, sizeof b->it.label, "%s", s->name);
    b->it.nvert = s->nvert;
    b->it.wmax = wmax;
    b->it.time = time;
    b->it.snap = snap;
    return MF_OK;
}

/* largest finite |w| of a structure; -1 when it has none (a NaN run: never the largest) */
static double wmax_of(const runio_structdata *s)
{
    double m = -1;
    for (int n = 0; n < s->nnodes; n++)
        if (isfinite(s->deflection[n]) && fabs(s->deflection[n]) > m)
            m = fabs(s->deflection[n]);
    return m;
}

/* Fold one snapshot into the bests. */
static mf_status scan_one(const char *path, best *b, int *nb, mf_err *e)
{
    runio_snapdata d;
    MF_CHECK(e, runio_read_snapshot(path, &d, e));
    mf_status st = MF_OK;
    for (int k = 0; k < d.nstruct && !st; k++) {
        const runio_structdata *s = &d.st[k];
        if (s->nnodes == 0) /* rigid: no mesh, nothing deflects */
            continue;
        int j = 0;
        while (j < *nb && strcmp(b[j].it.label, s->name))
            j++;
        if (j == *nb) {
            if (*nb == POST_WALL_MAX) {
                st = MF_ERR(e, MF_EINPUT, "%s: more than %d structures", path, POST_WALL_MAX);
                break;
            }
            memset(&b[j], 0, sizeof b[j]);
            b[j].it.wmax = -INFINITY;
            (*nb)++;
        }
        double w = wmax_of(s);
        if (w > b[j].it.wmax) /* strictly: a tie keeps the earlier snapshot */
            st = best_take(&b[j], s, w, d.time, runio_snapshot_index(path), e);
    }
    runio_snapdata_release(&d);
    return st;
}

static mf_status write_csv(const char *path, const best *b, int nu, int nv, mf_err *e)
{
    const runio_structdata *s = &b->s;
    double *u = malloc((size_t)s->nnodes * sizeof *u), *v = nv ? malloc((size_t)s->nnodes * sizeof *v) : NULL;
    if (!u || (nv && !v)) {
        free(u);
        free(v);
        return MF_ERR(e, MF_ENOMEM, "out of memory (structure %s)", s->name);
    }
    post_wall_coords(s, nu, nv, u, v);
    post_file pf;
    mf_status st = post_file_open(&pf, path, e);
    if (!st) {
        post_file_printf(&pf, nv ? "u_m,v_m,w_m\n" : "u_m,w_m\n");
        for (int j = 0; j <= nv; j++) {
            if (j) /* gnuplot: a blank line ends a scan line of the surface */
                post_file_printf(&pf, "\n");
            for (int i = 0; i <= nu; i++) {
                int n = j * (nu + 1) + i;
                if (nv) /* "+ 0.0" turns -0 into 0 */
                    post_file_printf(&pf, "%.9g,%.9g,%.9g\n", u[n] + 0.0, v[n] + 0.0, s->deflection[n] + 0.0);
                else
                    post_file_printf(&pf, "%.9g,%.9g\n", u[n] + 0.0, s->deflection[n] + 0.0);
            }
        }
        st = post_file_commit(&pf, e);
    }
    free(u);
    free(v);
    return st;
}

mf_status post_wall_run(const char *rundir, const char *outdir, post_wall_report *r, mf_err *e)
{
    memset(r, 0, sizeof *r);
    if (snprintf(r->outdir, sizeof r->outdir, outdir ? "%s" : "%s/wall", outdir ? outdir : rundir) >= (int)sizeof r->outdir)
        return MF_ERR(e, MF_EIO, "output folder name too long: %.200s...", outdir ? outdir : rundir);
    int n;
    char **snaps;
    MF_CHECK(e, runio_list_snapshots(rundir, &n, &snaps, e));
    best *b = calloc(POST_WALL_MAX, sizeof *b);
    int nb = 0, lay[POST_WALL_MAX][2];
    mf_status st = b ? MF_OK : MF_ERR(e, MF_ENOMEM, "out of memory");
    if (!st && !n)
        st = MF_ERR(e, MF_EINPUT, "no snapshots in %s/snap (snap_NNNNNN.h5); is time.snapshot_interval 0?", rundir);
    for (int i = 0; i < n && !st; i++, r->nsnap++)
        st = scan_one(snaps[i], b, &nb, e);
    if (!st && !nb)
        st = MF_ERR(e, MF_EINPUT, "no elastic structure in the %d snapshot%s of %s (a rigid one has no mesh)", n,
                    n == 1 ? "" : "s", rundir);
    for (int k = 0; k < nb && !st; k++) {
        if (!(b[k].it.wmax >= 0))
            st = MF_ERR(e, MF_EINPUT, "structure %s: no finite deflection in any snapshot of %s", b[k].it.label, rundir);
        else
            st = post_wall_layout(&b[k].s, &lay[k][0], &lay[k][1], e);
    }
    /* everything checked: only now the folder and the files */
    if (!st)
        st = post_mkdirs(r->outdir, e);
    for (int k = 0; k < nb && !st; k++) {
        char path[POST_PATH_MAX];
        if (snprintf(path, sizeof path, "%s/wall_%s.csv", r->outdir, b[k].it.label) >= (int)sizeof path)
            st = MF_ERR(e, MF_EIO, "output path too long in %.200s...", r->outdir);
        if (!st)
            st = write_csv(path, &b[k], lay[k][0], lay[k][1], e);
        if (!st) {
            r->item[k] = b[k].it;
            r->item[k].nu = lay[k][0];
            r->item[k].nv = lay[k][1];
            r->item[k].nrows = b[k].s.nnodes;
            r->n = k + 1;
        }
    }
    for (int k = 0; b && k < nb; k++)
        best_release(&b[k]);
    free(b);
    runio_paths_free(n, &snaps);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}
