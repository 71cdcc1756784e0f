/* runio.c - run directory files: particle snapshots and the probe history (schema in runio.h).
 * Written by the solver, read by mpsfem-post and by the solver on resume. */
#define _POSIX_C_SOURCE 200809L
#include "runio.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "case.h"
#include "h5.h"
#include "model.h"

#define PATH_LEN 4096

static const char SNAP_SCHEMA[] = "mpsfem-snapshot";
static const char PROBE_SCHEMA[] = "mpsfem-probes";

/* the case-spec label rule (spec.c): 1..63 of [A-Za-z0-9_-]; also a safe HDF5 and file name */
static int valid_label(const char *l)
{
    if (!l || !*l || strlen(l) >= RUNIO_NAME_MAX)
        return 0;
    for (; *l; l++)
        if (!((*l >= 'a' && *l <= 'z') || (*l >= 'A' && *l <= 'Z') || (*l >= '0' && *l <= '9') || *l == '_' || *l == '-'))
            return 0;
    return 1;
}

/* mkdir that accepts an existing folder */
static mf_status ensure_dir(const char *path, mf_err *e)
{
    if (!mkdir(path, 0777))
        return MF_OK;
    int err = errno;
    struct stat sb;
    if (err == EEXIST && !stat(path, &sb) && S_ISDIR(sb.st_mode))
        return MF_OK;
    if (err == EEXIST)
        return MF_ERR(e, MF_EIO, "cannot create folder %s: a file of that name is in the way", path);
    return MF_ERR(e, MF_EIO, "cannot create folder %s: %s", path, strerror(err));
}

/* Prefix the error message with the file it concerns, unless it names it already. */
static mf_status in_file(mf_err *e, const char *path, const char *file, int line, const char *func)
{
    if (e && e->code != MF_OK && !strstr(e->msg, path)) {
        char msg[MF_ERR_MSG];
        if (snprintf(msg, sizeof msg, "%s: %s", path, e->msg) >= 0) /* truncation is fine */
            memcpy(e->msg, msg, sizeof msg);
    }
    return mf_err_frame(e, file, line, func);
}
#define IN_FILE(e, path) in_file((e), (path), __FILE__, __LINE__, __func__)

/* ---- names of the members of a group ------------------------------------------------------ */

typedef struct name_list {
    int n, cap, bad;
    char (*v)[RUNIO_NAME_MAX];
    char first_bad[RUNIO_NAME_MAX];
} name_list;

static herr_t collect(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g;
    (void)info;
    name_list *l = data;
    if (strlen(name) >= RUNIO_NAME_MAX) {
        if (!l->bad++)
            snprintf(l->first_bad, sizeof l->first_bad, "%.40s...", name);
        return 0;
    }
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 16;
        void *v = realloc(l->v, (size_t)cap * sizeof *l->v);
        if (!v)
            return -1;
        l->v = v;
        l->cap = cap;
    }
    snprintf(l->v[l->n++], RUNIO_NAME_MAX, "%s", name);
    return 0;
}

static mf_status list_group(hid_t g, const char *what, name_list *l, mf_err *e)
{
    memset(l, 0, sizeof *l);
    if (H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, NULL, collect, l) < 0) {
        mf_free(&l->v);
        return MF_ERR(e, MF_EIO, "cannot list the members of %s", what);
    }
    if (l->bad) {
        mf_free(&l->v);
        return MF_ERR(e, MF_EINPUT, "%s has a member name longer than %d characters (%s)", what, RUNIO_NAME_MAX - 1,
                      l->first_bad);
    }
    return MF_OK;
}

/* ---- snapshots: writer -------------------------------------------------------------------- */

int runio_snapshot_path(char *buf, size_t nbuf, const char *rundir, int index)
{
    return snprintf(buf, nbuf, "%s/snap/snap_%06d.h5", rundir, index);
}

/* The writer's contract with the solver; a breach is a bug, reported as an internal error. */
static mf_status check_snap(const runio_snap *s, mf_err *e)
{
    if (s->dim != 2 && s->dim != 3)
        return MF_ERR(e, MF_ENOMEM, "internal error: snapshot with dim = %d", s->dim);
    if (s->np < 0)
        return MF_ERR(e, MF_ENOMEM, "internal error: snapshot with %d particles", s->np);
    if (s->np > 0 && (!s->x || !s->v || !s->p || !s->type || !s->surface || !s->id)) /* 0: structure-only scene */
        return MF_ERR(e, MF_ENOMEM, "internal error: snapshot with a NULL particle array");
    if (s->nstruct < 0 || (s->nstruct > 0 && !s->st))
        return MF_ERR(e, MF_ENOMEM, "internal error: snapshot with %d structures and no array", s->nstruct);
    for (int k = 0; k < s->nstruct; k++) {
        const runio_struct *t = &s->st[k];
        if (!valid_label(t->name))
            return MF_ERR(e, MF_ENOMEM, "internal error: structure %d has an invalid label '%s'", k,
                          t->name ? t->name : "(null)");
        for (int j = 0; j < k; j++)
            if (!strcmp(s->st[j].name, t->name))
                return MF_ERR(e, MF_ENOMEM, "internal error: structure label %s appears twice", t->name);
        if (t->nnodes == 0 && t->nelem == 0) /* a rigid structure: nothing to write (write_structures) */
            continue;
        if (t->nnodes < 1 || t->nelem < 1 || (t->nvert != 2 && t->nvert != 4) || !t->node || !t->deflection || !t->elem)
            return MF_ERR(e, MF_ENOMEM, "internal error: structure %s: %d nodes, %d elements of %d nodes", t->name,
                          t->nnodes, t->nelem, t->nvert);
        for (size_t i = 0; i < (size_t)t->nelem * (size_t)t->nvert; i++)
            if (t->elem[i] < 0 || t->elem[i] >= t->nnodes)
                return MF_ERR(e, MF_ENOMEM, "internal error: structure %s: element %zu names node %d of %d", t->name,
                              i / (size_t)t->nvert, t->elem[i], t->nnodes);
    }
    return MF_OK;
}

/* mark[] (np bytes) is scratch: checks that id is a permutation of 0..np-1 */
static mf_status check_ids(const int *id, int np, signed char *mark, mf_err *e)
{
    memset(mark, 0, (size_t)np);
    for (int i = 0; i < np; i++) {
        if (id[i] < 0 || id[i] >= np)
            return MF_ERR(e, MF_ENOMEM, "internal error: particle at slot %d has ID %d, outside 0..%d", i, id[i], np - 1);
        if (mark[id[i]])
            return MF_ERR(e, MF_ENOMEM, "internal error: particle ID %d appears twice (second at slot %d)", id[i], i);
        mark[id[i]] = 1;
    }
    return MF_OK;
}

static void scatter3(const double *src, const int *id, int np, double *dst)
{
    for (int i = 0; i < np; i++) {
        double *d = dst + 3 * (size_t)id[i];
        const double *s = src + 3 * (size_t)i;
        d[0] = s[0];
        d[1] = s[1];
        d[2] = s[2];
    }
}

static void scatter1(const double *src, const int *id, int np, double *dst)
{
    for (int i = 0; i < np; i++)
        dst[id[i]] = src[i];
}

static void scatter_char(const signed char *src, const int *id, int np, signed char *dst)
{
    for (int i = 0; i < np; i++)
        dst[id[i]] = src[i];
}

static mf_status write_structures(hid_t f, const runio_snap *s, mf_err *e)
{
    hid_t grp;
    MF_CHECK(e, h5_group(f, "structures", &grp, e));
    mf_status st = MF_OK;
    int index = 0; /* of the structures written: the reader wants 0 .. n - 1 */
    for (int k = 0; k < s->nstruct && !st; k++) {
        const runio_struct *t = &s->st[k];
        if (t->nnodes == 0 && t->nelem == 0) /* rigid: its particles are in the particle datasets */
            continue;
        hid_t g;
        st = h5_group(grp, t->name, &g, e);
        if (st)
            break;
        st = h5_attr_put_int(g, ".", "index", &index, 1, e);
        index++;
        if (!st)
            st = h5_attr_put_int(g, ".", "nvert", &t->nvert, 1, e);
        if (!st)
            st = h5_put_double(g, "nodes", (size_t)t->nnodes, 3, t->node, "m", e);
        if (!st)
            st = h5_put_double(g, "deflection", (size_t)t->nnodes, 0, t->deflection, "m", e);
        if (!st && t->velocity)
            st = h5_put_double(g, "velocity", (size_t)t->nnodes, 0, t->velocity, "m/s", e);
        if (!st && t->moment)
            st = h5_put_double(g, "moment", (size_t)t->nnodes, 3, t->moment, "N m/m (m_u, m_v, m_uv)", e);
        if (!st && t->normal)
            st = h5_attr_put_double(g, ".", "normal", t->normal, 3, e);
        if (!st && t->pressure)
            st = h5_put_double(g, "pressure", (size_t)t->nnodes, 0, t->pressure, "Pa", e);
        if (!st)
            st = h5_put_int(g, "elements", (size_t)t->nelem, (size_t)t->nvert, t->elem, "node index", e);
        H5Gclose(g);
    }
    H5Gclose(grp);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

/* dbl: scratch of 3 np doubles, chr: scratch of np bytes */
static mf_status write_snap_body(hid_t f, const runio_snap *s, double *dbl, signed char *chr, mf_err *e)
{
    int ver = RUNIO_SCHEMA_VERSION;
    MF_CHECK(e, h5_attr_put_string(f, ".", "schema", SNAP_SCHEMA, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "schema_version", &ver, 1, e));
    MF_CHECK(e, h5_attr_put_string(f, ".", "mpsfem_version", MPSFEM_VERSION, e));
    MF_CHECK(e, h5_attr_put_double(f, ".", "time", &s->time, 1, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "step", &s->step, 1, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "dim", &s->dim, 1, e));
    size_t np = (size_t)s->np;
    scatter3(s->x, s->id, s->np, dbl);
    MF_CHECK(e, h5_put_double(f, "position", np, 3, dbl, "m", e));
    scatter3(s->v, s->id, s->np, dbl);
    MF_CHECK(e, h5_put_double(f, "velocity", np, 3, dbl, "m/s", e));
    scatter1(s->p, s->id, s->np, dbl);
    MF_CHECK(e, h5_put_double(f, "pressure", np, 0, dbl, "Pa", e));
    scatter_char(s->type, s->id, s->np, chr);
    MF_CHECK(e, h5_put_char(f, "type", np, chr, "0 fluid, 1 wall, 2 dummy, 3 escaped", e));
    scatter_char(s->surface, s->id, s->np, chr);
    MF_CHECK(e, h5_put_char(f, "surface", np, chr, "1 = on the free surface", e));
    if (s->nstruct > 0)
        MF_CHECK(e, write_structures(f, s, e));
    return MF_OK;
}

mf_status runio_write_snapshot(const char *rundir, int index, const runio_snap *s, mf_err *e)
{
    if (index < 0)
        return MF_ERR(e, MF_ENOMEM, "internal error: snapshot index %d", index);
    MF_CHECK(e, check_snap(s, e));
    char dir[PATH_LEN], path[PATH_LEN], tmp[PATH_LEN + 32];
    if (snprintf(dir, sizeof dir, "%s/snap", rundir) >= (int)sizeof dir ||
        runio_snapshot_path(path, sizeof path, rundir, index) >= (int)sizeof path)
        return MF_ERR(e, MF_EIO, "run folder name too long: %.200s...", rundir);
    signed char *chr = mf_calloc(e, (size_t)s->np, 1, "snapshot scratch");
    double *dbl = chr ? mf_calloc(e, 3 * (size_t)s->np, sizeof *dbl, "snapshot scratch") : NULL;
    mf_status st = dbl ? MF_OK : MF_ENOMEM;
    if (!st)
        st = check_ids(s->id, s->np, chr, e);
    if (!st)
        st = ensure_dir(rundir, e);
    if (!st)
        st = ensure_dir(dir, e);
    hid_t f = -1;
    h5_quiet();
    if (!st)
        st = h5_create_tmp(path, tmp, sizeof tmp, &f, e);
    if (!st) {
        st = write_snap_body(f, s, dbl, chr, e);
        if (st)
            h5_abandon(f, tmp);
        else
            st = h5_commit(f, tmp, path, e);
        if (st)
            IN_FILE(e, path);
    }
    free(dbl);
    free(chr);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

/* ---- snapshots: reader -------------------------------------------------------------------- */

void runio_snapdata_release(runio_snapdata *d)
{
    if (!d)
        return;
    for (int k = 0; k < d->nstruct && d->st; k++) {
        free(d->st[k].node);
        free(d->st[k].deflection);
        free(d->st[k].pressure);
        free(d->st[k].elem);
    }
    free(d->st);
    free(d->x);
    free(d->v);
    free(d->p);
    free(d->type);
    free(d->surface);
    memset(d, 0, sizeof *d);
}

/* check the schema and version attributes of a run file */
static mf_status check_schema(hid_t f, const char *want, const char *path, mf_err *e)
{
    char schema[64];
    int ver;
    if (h5_attr_get_string(f, ".", "schema", schema, sizeof schema, e) || strcmp(schema, want))
        return MF_ERR(e, MF_EINPUT, "%s is not an %s file (no schema attribute '%s')", path, want, want);
    MF_CHECK(e, h5_attr_get_int(f, ".", "schema_version", &ver, 1, e));
    if (ver != RUNIO_SCHEMA_VERSION)
        return MF_ERR(e, MF_EINPUT, "%s has %s schema version %d, this build reads version %d", path, want, ver,
                      RUNIO_SCHEMA_VERSION);
    return MF_OK;
}

/* number of rows of a dataset of n x m values (m = 1 for rank 1) */
static mf_status rows_of(hid_t loc, const char *name, size_t m, int *rows, mf_err *e)
{
    size_t len;
    MF_CHECK(e, h5_len(loc, name, &len, e));
    if (len % m)
        return MF_ERR(e, MF_EIO, "dataset %s has %zu values, not a multiple of %zu", name, len, m);
    if (len / m > INT_MAX)
        return MF_ERR(e, MF_EIO, "dataset %s has %zu rows, more than this build handles", name, len / m);
    *rows = (int)(len / m);
    return MF_OK;
}

static mf_status read_structure(hid_t grp, const char *name, runio_structdata *t, mf_err *e)
{
    hid_t g = H5Gopen2(grp, name, H5P_DEFAULT);
    if (g < 0)
        return MF_ERR(e, MF_EIO, "cannot open group /structures/%s", name);
    snprintf(t->name, sizeof t->name, "%s", name);
    mf_status st = h5_attr_get_int(g, ".", "nvert", &t->nvert, 1, e);
    if (!st && t->nvert != 2 && t->nvert != 4)
        st = MF_ERR(e, MF_EIO, "structure %s: nvert = %d, expected 4 (quads) or 2 (beam segments)", name, t->nvert);
    if (!st)
        st = rows_of(g, "nodes", 3, &t->nnodes, e);
    if (!st)
        st = rows_of(g, "elements", (size_t)t->nvert, &t->nelem, e);
    if (!st) {
        t->node = mf_calloc(e, 3 * (size_t)t->nnodes, sizeof *t->node, "structure nodes");
        t->deflection = mf_calloc(e, (size_t)t->nnodes, sizeof *t->deflection, "structure deflection");
        t->elem = mf_calloc(e, (size_t)t->nelem * (size_t)t->nvert, sizeof *t->elem, "structure elements");
        if (!t->node || !t->deflection || !t->elem)
            st = MF_ENOMEM;
    }
    if (!st)
        st = h5_get_double(g, "nodes", (size_t)t->nnodes, 3, t->node, e);
    if (!st)
        st = h5_get_double(g, "deflection", (size_t)t->nnodes, 0, t->deflection, e);
    if (!st)
        st = h5_get_int(g, "elements", (size_t)t->nelem, (size_t)t->nvert, t->elem, e);
    if (!st && H5Lexists(g, "pressure", H5P_DEFAULT) > 0) { /* optional: coupled runs' nodal loads */
        t->pressure = mf_calloc(e, (size_t)t->nnodes + 1, sizeof *t->pressure, "structure pressure");
        st = t->pressure ? h5_get_double(g, "pressure", (size_t)t->nnodes, 0, t->pressure, e) : MF_ENOMEM;
    }
    if (!st && H5Aexists(g, "normal") > 0) { /* optional: written by solvers since the coupling */
        st = h5_attr_get_double(g, ".", "normal", t->normal, 3, e);
        double n2 = t->normal[0] * t->normal[0] + t->normal[1] * t->normal[1] + t->normal[2] * t->normal[2];
        if (!st && !(fabs(n2 - 1) < 1e-9))
            st = MF_ERR(e, MF_EIO, "structure %s: its normal is not a unit vector", name);
        t->has_normal = !st;
    }
    for (size_t i = 0; !st && i < (size_t)t->nelem * (size_t)t->nvert; i++)
        if (t->elem[i] < 0 || t->elem[i] >= t->nnodes)
            st = MF_ERR(e, MF_EIO, "structure %s: element %zu names node %d, outside 0..%d", name, i / (size_t)t->nvert,
                        t->elem[i], t->nnodes - 1);
    H5Gclose(g);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

static mf_status read_structures(hid_t f, runio_snapdata *d, mf_err *e)
{
    htri_t has = H5Lexists(f, "structures", H5P_DEFAULT);
    if (has < 0)
        return MF_ERR(e, MF_EIO, "cannot look up /structures");
    if (!has)
        return MF_OK;
    hid_t g = H5Gopen2(f, "structures", H5P_DEFAULT);
    if (g < 0)
        return MF_ERR(e, MF_EIO, "cannot open group /structures");
    name_list names;
    mf_status st = list_group(g, "/structures", &names, e);
    if (!st) {
        d->st = mf_calloc(e, (size_t)names.n, sizeof *d->st, "structures");
        st = d->st ? MF_OK : MF_ENOMEM;
    }
    if (!st)
        d->nstruct = names.n;
    for (int i = 0; i < names.n && !st; i++) {
        int idx;
        st = h5_attr_get_int(g, names.v[i], "index", &idx, 1, e);
        if (!st && (idx < 0 || idx >= names.n || d->st[idx].name[0]))
            st = MF_ERR(e, MF_EIO, "structure %s has index %d: not a distinct index in 0..%d", names.v[i], idx,
                        names.n - 1);
        if (!st)
            st = read_structure(g, names.v[i], &d->st[idx], e);
    }
    free(names.v);
    H5Gclose(g);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

static mf_status read_snap_body(hid_t f, const char *path, runio_snapdata *d, mf_err *e)
{
    MF_CHECK(e, check_schema(f, SNAP_SCHEMA, path, e));
    MF_CHECK(e, h5_attr_get_double(f, ".", "time", &d->time, 1, e));
    MF_CHECK(e, h5_attr_get_int(f, ".", "step", &d->step, 1, e));
    MF_CHECK(e, h5_attr_get_int(f, ".", "dim", &d->dim, 1, e));
    if (d->dim != 2 && d->dim != 3)
        return MF_ERR(e, MF_EINPUT, "%s: dim = %d, expected 2 or 3", path, d->dim);
    MF_CHECK(e, rows_of(f, "position", 3, &d->np, e));
    size_t np = (size_t)d->np;
    d->x = mf_calloc(e, 3 * np, sizeof *d->x, "positions");
    d->v = mf_calloc(e, 3 * np, sizeof *d->v, "velocities");
    d->p = mf_calloc(e, np, sizeof *d->p, "pressures");
    d->type = mf_calloc(e, np, 1, "particle types");
    d->surface = mf_calloc(e, np, 1, "surface flags");
    if (!d->x || !d->v || !d->p || !d->type || !d->surface)
        return MF_ENOMEM;
    MF_CHECK(e, h5_get_double(f, "position", np, 3, d->x, e));
    MF_CHECK(e, h5_get_double(f, "velocity", np, 3, d->v, e));
    MF_CHECK(e, h5_get_double(f, "pressure", np, 0, d->p, e));
    MF_CHECK(e, h5_get_char(f, "type", np, d->type, e));
    MF_CHECK(e, h5_get_char(f, "surface", np, d->surface, e));
    MF_CHECK(e, read_structures(f, d, e));
    return MF_OK;
}

mf_status runio_read_snapshot(const char *path, runio_snapdata *d, mf_err *e)
{
    memset(d, 0, sizeof *d);
    h5_quiet();
    hid_t f;
    MF_CHECK(e, h5_open_ro(path, &f, e));
    mf_status st = read_snap_body(f, path, d, e);
    H5Fclose(f);
    if (st) {
        runio_snapdata_release(d);
        return IN_FILE(e, path);
    }
    return MF_OK;
}

/* ---- snapshot listing --------------------------------------------------------------------- */

/* index of "snap_<digits>.h5", -1 otherwise */
static int snap_name_index(const char *name)
{
    if (strncmp(name, "snap_", 5))
        return -1;
    const char *c = name + 5;
    long idx = 0;
    int nd = 0;
    for (; *c >= '0' && *c <= '9'; c++, nd++) {
        idx = 10 * idx + (*c - '0');
        if (idx > INT_MAX)
            return -1;
    }
    return nd > 0 && !strcmp(c, ".h5") ? (int)idx : -1;
}

int runio_snapshot_index(const char *path)
{
    const char *slash = strrchr(path, '/');
    return snap_name_index(slash ? slash + 1 : path);
}

typedef struct snap_entry {
    int index;
    char *path;
} snap_entry;

static int by_index(const void *a, const void *b)
{
    const snap_entry *x = a, *y = b;
    if (x->index != y->index)
        return x->index < y->index ? -1 : 1;
    return strcmp(x->path, y->path);
}

void runio_paths_free(int n, char ***paths)
{
    if (!paths || !*paths)
        return;
    for (int i = 0; i < n; i++)
        free((*paths)[i]);
    mf_free(paths);
}

mf_status runio_list_snapshots(const char *rundir, int *n, char ***paths, mf_err *e)
{
    *n = 0;
    *paths = NULL;
    char dir[PATH_LEN];
    if (snprintf(dir, sizeof dir, "%s/snap", rundir) >= (int)sizeof dir)
        return MF_ERR(e, MF_EIO, "run folder name too long: %.200s...", rundir);
    DIR *dp = opendir(dir);
    if (!dp)
        return MF_ERR(e, MF_EIO, "cannot read the snapshot folder %s: %s", dir, strerror(errno));
    snap_entry *list = NULL;
    int cnt = 0, cap = 0;
    mf_status st = MF_OK;
    struct dirent *de;
    while (!st && (de = readdir(dp))) {
        int idx = snap_name_index(de->d_name);
        if (idx < 0)
            continue;
        if (cnt == cap) {
            cap = cap ? 2 * cap : 64;
            snap_entry *l = realloc(list, (size_t)cap * sizeof *l);
            if (!l) {
                st = MF_ERR(e, MF_ENOMEM, "out of memory listing %s", dir);
                break;
            }
            list = l;
        }
        size_t len = strlen(dir) + strlen(de->d_name) + 2;
        list[cnt].index = idx;
        list[cnt].path = malloc(len);
        if (!list[cnt].path) {
            st = MF_ERR(e, MF_ENOMEM, "out of memory listing %s", dir);
            break;
        }
        snprintf(list[cnt].path, len, "%s/%s", dir, de->d_name);
        cnt++;
    }
    closedir(dp);
    if (!st) {
        *paths = mf_calloc(e, (size_t)cnt, sizeof **paths, "snapshot list");
        st = *paths ? MF_OK : MF_ENOMEM;
    }
    if (st) {
        for (int i = 0; i < cnt; i++)
            free(list[i].path);
        free(list);
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    if (cnt)
        qsort(list, (size_t)cnt, sizeof *list, by_index);
    int m = 0; /* one file per index: snap_000001.h5 wins over snap_1.h5 (name order) */
    for (int i = 0; i < cnt; i++) {
        if (m && list[i].index == list[i - 1].index)
            free(list[i].path);
        else
            (*paths)[m++] = list[i].path;
    }
    free(list);
    *n = m;
    return MF_OK;
}

/* ---- probes ------------------------------------------------------------------------------- */

const char *runio_probe_type_name(int type)
{
    switch (type) {
    case PROBE_PRESSURE: return "pressure";
    case PROBE_WAVE: return "wave";
    case PROBE_DISPLACEMENT: return "displacement";
    default: return NULL;
    }
}

const char *runio_probe_units(int type)
{
    switch (type) {
    case PROBE_PRESSURE: return "Pa";
    case PROBE_WAVE:
    case PROBE_DISPLACEMENT: return "m";
    default: return NULL;
    }
}

void runio_probes_release(runio_probes *p)
{
    if (!p)
        return;
    free(p->name);
    free(p->type);
    free(p->pos);
    free(p->time);
    free(p->val);
    memset(p, 0, sizeof *p);
}

/* allocate names and columns for nprobe probes and cap samples */
static mf_status probes_alloc(runio_probes *p, int dim, int nprobe, int cap, mf_err *e)
{
    memset(p, 0, sizeof *p);
    if (nprobe < 0 || cap < 1)
        return MF_ERR(e, MF_ENOMEM, "internal error: %d probes, %d samples", nprobe, cap);
    p->dim = dim;
    p->nprobe = nprobe;
    p->cap = cap;
    p->name = mf_calloc(e, (size_t)nprobe, sizeof *p->name, "probe names");
    p->type = mf_calloc(e, (size_t)nprobe, sizeof *p->type, "probe types");
    p->pos = mf_calloc(e, (size_t)nprobe, sizeof *p->pos, "probe positions");
    p->time = mf_calloc(e, (size_t)cap, sizeof *p->time, "probe times");
    p->val = mf_calloc(e, (size_t)cap * (size_t)(nprobe ? nprobe : 1), sizeof *p->val, "probe history");
    if (!p->name || !p->type || !p->pos || !p->time || !p->val) {
        runio_probes_release(p);
        return MF_ENOMEM;
    }
    return MF_OK;
}

mf_status runio_probes_init(runio_probes *p, int dim, int nprobe, mf_err *e)
{
    MF_CHECK(e, probes_alloc(p, dim, nprobe, 256, e));
    return MF_OK;
}

mf_status runio_probes_append(runio_probes *p, double t, const double *values, mf_err *e)
{
    size_t w = (size_t)(p->nprobe ? p->nprobe : 1);
    if (p->n == p->cap) {
        if (p->cap > INT_MAX / 2)
            return MF_ERR(e, MF_ENOMEM, "probe history full (%d samples)", p->n);
        int cap = 2 * p->cap;
        double *tm = realloc(p->time, (size_t)cap * sizeof *tm);
        if (!tm)
            return MF_ERR(e, MF_ENOMEM, "out of memory growing the probe history to %d samples", cap);
        p->time = tm;
        double *v = realloc(p->val, (size_t)cap * w * sizeof *v);
        if (!v)
            return MF_ERR(e, MF_ENOMEM, "out of memory growing the probe history to %d samples", cap);
        p->val = v;
        p->cap = cap;
    }
    p->time[p->n] = t;
    if (p->nprobe)
        memcpy(p->val + (size_t)p->n * w, values, w * sizeof *values);
    p->n++;
    return MF_OK;
}

void runio_probes_truncate(runio_probes *p, int n)
{
    if (n < 0)
        n = 0;
    if (n < p->n)
        p->n = n;
}

int runio_probes_count_upto(const runio_probes *p, double t)
{
    int k = 0;
    while (k < p->n && p->time[k] <= t)
        k++;
    return k;
}

static mf_status check_probes(const runio_probes *p, mf_err *e)
{
    if (p->nprobe < 0 || p->n < 0 || p->n > p->cap)
        return MF_ERR(e, MF_ENOMEM, "internal error: probe history with %d probes, %d of %d samples", p->nprobe, p->n,
                      p->cap);
    for (int j = 0; j < p->nprobe; j++) {
        if (!valid_label(p->name[j]))
            return MF_ERR(e, MF_ENOMEM, "internal error: probe %d has an invalid label '%s'", j, p->name[j]);
        if (!runio_probe_type_name(p->type[j]))
            return MF_ERR(e, MF_ENOMEM, "internal error: probe %s has type %d", p->name[j], p->type[j]);
        for (int k = 0; k < j; k++)
            if (!strcmp(p->name[k], p->name[j]))
                return MF_ERR(e, MF_ENOMEM, "internal error: probe label %s appears twice", p->name[j]);
    }
    return MF_OK;
}

static mf_status write_probes_body(hid_t f, const runio_probes *p, double *col, mf_err *e)
{
    int ver = RUNIO_SCHEMA_VERSION;
    MF_CHECK(e, h5_attr_put_string(f, ".", "schema", PROBE_SCHEMA, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "schema_version", &ver, 1, e));
    MF_CHECK(e, h5_attr_put_string(f, ".", "mpsfem_version", MPSFEM_VERSION, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "dim", &p->dim, 1, e));
    MF_CHECK(e, h5_put_double(f, "time", (size_t)p->n, 0, p->time, "s", e));
    hid_t g;
    MF_CHECK(e, h5_group(f, "probes", &g, e));
    mf_status st = MF_OK;
    for (int j = 0; j < p->nprobe && !st; j++) {
        for (int k = 0; k < p->n; k++)
            col[k] = p->val[(size_t)k * (size_t)p->nprobe + (size_t)j];
        const char *name = p->name[j];
        st = h5_put_double(g, name, (size_t)p->n, 0, col, runio_probe_units(p->type[j]), e);
        if (!st)
            st = h5_attr_put_string(g, name, "type", runio_probe_type_name(p->type[j]), e);
        if (!st)
            st = h5_attr_put_double(g, name, "position", p->pos[j], 3, e);
        if (!st)
            st = h5_attr_put_int(g, name, "index", &j, 1, e);
    }
    H5Gclose(g);
    MF_CHECK(e, st);
    return MF_OK;
}

mf_status runio_write_probes(const char *rundir, const runio_probes *p, mf_err *e)
{
    MF_CHECK(e, check_probes(p, e));
    char path[PATH_LEN], tmp[PATH_LEN + 32];
    if (snprintf(path, sizeof path, "%s/probes.h5", rundir) >= (int)sizeof path)
        return MF_ERR(e, MF_EIO, "run folder name too long: %.200s...", rundir);
    double *col = mf_calloc(e, (size_t)p->n, sizeof *col, "probe column");
    if (!col)
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    hid_t f;
    h5_quiet();
    mf_status st = h5_create_tmp(path, tmp, sizeof tmp, &f, e);
    if (!st) {
        st = write_probes_body(f, p, col, e);
        if (st)
            h5_abandon(f, tmp);
        else
            st = h5_commit(f, tmp, path, e);
        if (st)
            IN_FILE(e, path);
    }
    free(col);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

static int probe_type_of(const char *s)
{
    for (int t = 0; runio_probe_type_name(t); t++)
        if (!strcmp(s, runio_probe_type_name(t)))
            return t;
    return -1;
}

static mf_status read_probes_body(hid_t f, const char *path, runio_probes *p, mf_err *e)
{
    MF_CHECK(e, check_schema(f, PROBE_SCHEMA, path, e));
    int dim, n;
    MF_CHECK(e, h5_attr_get_int(f, ".", "dim", &dim, 1, e));
    MF_CHECK(e, rows_of(f, "time", 1, &n, e));
    hid_t g = H5Gopen2(f, "probes", H5P_DEFAULT);
    if (g < 0)
        return MF_ERR(e, MF_EIO, "missing group /probes");
    name_list names;
    mf_status st = list_group(g, "/probes", &names, e);
    double *col = NULL;
    int *seen = NULL;
    if (!st)
        st = probes_alloc(p, dim, names.n, n ? n : 1, e);
    if (!st) {
        p->n = n;
        col = mf_calloc(e, (size_t)n, sizeof *col, "probe column");
        seen = mf_calloc(e, (size_t)names.n, sizeof *seen, "probe indices");
        st = col && seen ? MF_OK : MF_ENOMEM;
    }
    if (!st)
        st = h5_get_double(f, "time", (size_t)n, 0, p->time, e);
    for (int i = 0; i < names.n && !st; i++) {
        const char *name = names.v[i];
        int idx;
        char type[32];
        st = h5_attr_get_int(g, name, "index", &idx, 1, e);
        if (!st && (idx < 0 || idx >= names.n || seen[idx]))
            st = MF_ERR(e, MF_EIO, "probe %s has index %d: not a distinct index in 0..%d", name, idx, names.n - 1);
        if (!st) {
            seen[idx] = 1;
            snprintf(p->name[idx], RUNIO_NAME_MAX, "%s", name);
            st = h5_attr_get_string(g, name, "type", type, sizeof type, e);
        }
        if (!st && (p->type[idx] = probe_type_of(type)) < 0)
            st = MF_ERR(e, MF_EIO, "probe %s has an unknown type '%s'", name, type);
        if (!st)
            st = h5_attr_get_double(g, name, "position", p->pos[idx], 3, e);
        if (!st)
            st = h5_get_double(g, name, (size_t)n, 0, col, e);
        for (int k = 0; !st && k < n; k++)
            p->val[(size_t)k * (size_t)names.n + (size_t)idx] = col[k];
    }
    free(col);
    free(seen);
    free(names.v);
    H5Gclose(g);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

mf_status runio_read_probes(const char *path, runio_probes *p, mf_err *e)
{
    memset(p, 0, sizeof *p);
    h5_quiet();
    hid_t f;
    MF_CHECK(e, h5_open_ro(path, &f, e));
    mf_status st = read_probes_body(f, path, p, e);
    H5Fclose(f);
    if (st) {
        runio_probes_release(p);
        return IN_FILE(e, path);
    }
    return MF_OK;
}
