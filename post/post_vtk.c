/* post_vtk.c - snapshots -> VTK XML PolyData (particles), UnstructuredGrid (plates, beams) and
 * .pvd collections for ParaView.  Format: VTK XML file formats, version 1.0, "appended" raw
 * data: after "<AppendedData encoding="raw">" and an underscore, each array is a UInt64 byte
 * count followed by its bytes; a DataArray's offset counts from the byte after the underscore.
 * Cell offsets are the end of each cell in the connectivity array (version 1.0 convention). */
#define _POSIX_C_SOURCE 200809L
#include "post_vtk.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5.h"
#include "model.h"
#include "post_io.h"

enum { VTK_LINE_CELL = 3, VTK_QUAD_CELL = 9 };

/* where an array's values come from */
enum {
    SRC_GATHER, /* tuples of `tuple` bytes from data, tuple k = sel[k] (all when sel is NULL) */
    SRC_INT64,  /* int data widened to Int64 */
    SRC_IOTA64, /* Int64 a + b k */
    SRC_ID32,   /* Int32 sel[k] (k when sel is NULL): the particle ID in an ID-ordered snapshot */
    SRC_CONST8  /* UInt8 a */
};

typedef struct vtk_array {
    const char *name;               /* NULL: no Name attribute */
    const char *vtype;              /* VTK XML type name: Float64, Int64, ... */
    int ncomp, src;
    const void *data;
    size_t tuple;                   /* SRC_GATHER: bytes per tuple */
    const int *sel;
    size_t n;                       /* tuples written */
    long long a, b;
} vtk_array;

#define VTK_MAX_ARRAYS 16
#define MAX_SERIES 64               /* particles + up to 63 structures */

typedef struct vtk_doc {
    post_file pf;
    const char *kind;               /* PolyData / UnstructuredGrid */
    vtk_array arr[VTK_MAX_ARRAYS];
    int narr;
    uint64_t off;                   /* offset of the next array in the appended block */
} vtk_doc;

static const char *host_byte_order(void)
{
    const uint16_t one = 1;
    return *(const unsigned char *)&one ? "LittleEndian" : "BigEndian";
}

/* bytes per written tuple */
static size_t tuple_bytes(const vtk_array *a)
{
    switch (a->src) {
    case SRC_GATHER: return a->tuple;
    case SRC_INT64:
    case SRC_IOTA64: return 8;
    case SRC_ID32: return 4;
    default: return 1;
    }
}

/* The header, and the simulated time as field data TimeValue: ParaView shows it even when a
 * file is opened alone (the .pvd gives it too). */
static mf_status doc_open(vtk_doc *d, const char *path, const char *kind, double time, mf_err *e)
{
    memset(d, 0, sizeof *d);
    d->kind = kind;
    MF_CHECK(e, post_file_open(&d->pf, path, e));
    post_file_printf(&d->pf,
                     "<?xml version=\"1.0\"?>\n"
                     "<VTKFile type=\"%s\" version=\"1.0\" byte_order=\"%s\" header_type=\"UInt64\">\n"
                     "  <%s>\n"
                     "    <FieldData>\n"
                     "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">%.17g</DataArray>\n"
                     "    </FieldData>\n",
                     kind, host_byte_order(), kind, time);
    return MF_OK;
}

/* Declare an array (its XML element now, its data in the appended block later). */
static void doc_array(vtk_doc *d, const char *indent, vtk_array a)
{
    post_file_printf(&d->pf, "%s<DataArray type=\"%s\"", indent, a.vtype);
    if (a.name)
        post_file_printf(&d->pf, " Name=\"%s\"", a.name);
    if (a.ncomp > 1)
        post_file_printf(&d->pf, " NumberOfComponents=\"%d\"", a.ncomp);
    post_file_printf(&d->pf, " format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)d->off);
    d->off += 8 + (uint64_t)a.n * tuple_bytes(&a);
    d->arr[d->narr++] = a;
}

/* The byte count and the values of one array, converted through a 64 KiB buffer. */
static void emit(post_file *pf, const vtk_array *a)
{
    size_t tb = tuple_bytes(a);
    uint64_t nbytes = (uint64_t)a->n * tb;
    post_file_write(pf, &nbytes, sizeof nbytes);
    if (a->src == SRC_GATHER && !a->sel) {
        post_file_write(pf, a->data, (size_t)nbytes);
        return;
    }
    unsigned char buf[1 << 16];
    size_t per = sizeof buf / tb;
    for (size_t k0 = 0; k0 < a->n; k0 += per) {
        size_t m = a->n - k0 < per ? a->n - k0 : per;
        for (size_t j = 0; j < m; j++) {
            size_t k = k0 + j;
            unsigned char *out = buf + j * tb;
            switch (a->src) {
            case SRC_GATHER:
                memcpy(out, (const unsigned char *)a->data + (size_t)a->sel[k] * tb, tb);
                break;
            case SRC_INT64: {
                int64_t v = ((const int *)a->data)[k];
                memcpy(out, &v, 8);
                break;
            }
            case SRC_IOTA64: {
                int64_t v = a->a + a->b * (long long)k;
                memcpy(out, &v, 8);
                break;
            }
            case SRC_ID32: {
                int32_t v = a->sel ? a->sel[k] : (int32_t)k;
                memcpy(out, &v, 4);
                break;
            }
            default:
                *out = (unsigned char)a->a;
                break;
            }
        }
        post_file_write(pf, buf, m * tb);
    }
}

static mf_status doc_finish(vtk_doc *d, unsigned long long *bytes, mf_err *e)
{
    post_file_printf(&d->pf, "    </Piece>\n  </%s>\n  <AppendedData encoding=\"raw\">\n   _", d->kind);
    for (int i = 0; i < d->narr; i++)
        emit(&d->pf, &d->arr[i]);
    post_file_printf(&d->pf, "\n  </AppendedData>\n</VTKFile>\n");
    unsigned long long nb = d->pf.bytes;
    MF_CHECK(e, post_file_commit(&d->pf, e));
    if (bytes)
        *bytes += nb;
    return MF_OK;
}

mf_status post_vtk_particles(const char *path, const runio_snapdata *d, int fluid_only, long long *npoints,
                             unsigned long long *bytes, mf_err *e)
{
    int *sel = NULL;
    size_t n = (size_t)d->np;
    if (fluid_only) {
        sel = mf_calloc(e, (size_t)d->np, sizeof *sel, "particle selection");
        if (!sel)
            return mf_err_frame(e, __FILE__, __LINE__, __func__);
        n = 0;
        for (int i = 0; i < d->np; i++)
            if (d->type[i] != PT_WALL && d->type[i] != PT_DUMMY)
                sel[n++] = i;
    }
    vtk_doc doc;
    mf_status st = doc_open(&doc, path, "PolyData", d->time, e);
    if (st) {
        free(sel);
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    post_file_printf(&doc.pf,
                     "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                     "NumberOfPolys=\"0\">\n"
                     "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n",
                     n, n);
    const char *in = "        ";
    doc_array(&doc, in, (vtk_array){"pressure", "Float64", 1, SRC_GATHER, d->p, 8, sel, n, 0, 0});
    doc_array(&doc, in, (vtk_array){"velocity", "Float64", 3, SRC_GATHER, d->v, 24, sel, n, 0, 0});
    doc_array(&doc, in, (vtk_array){"type", "Int8", 1, SRC_GATHER, d->type, 1, sel, n, 0, 0});
    doc_array(&doc, in, (vtk_array){"surface", "Int8", 1, SRC_GATHER, d->surface, 1, sel, n, 0, 0});
    doc_array(&doc, in, (vtk_array){"id", "Int32", 1, SRC_ID32, NULL, 0, sel, n, 0, 0});
    post_file_printf(&doc.pf, "      </PointData>\n      <Points>\n");
    doc_array(&doc, in, (vtk_array){"Points", "Float64", 3, SRC_GATHER, d->x, 24, sel, n, 0, 0});
    post_file_printf(&doc.pf, "      </Points>\n      <Verts>\n");
    doc_array(&doc, in, (vtk_array){"connectivity", "Int64", 1, SRC_IOTA64, NULL, 0, NULL, n, 0, 1});
    doc_array(&doc, in, (vtk_array){"offsets", "Int64", 1, SRC_IOTA64, NULL, 0, NULL, n, 1, 1});
    post_file_printf(&doc.pf, "      </Verts>\n");
    st = doc_finish(&doc, bytes, e);
    free(sel);
    if (st)
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    if (npoints)
        *npoints += (long long)n;
    return MF_OK;
}

mf_status post_vtk_structure(const char *path, const runio_structdata *s, double time, unsigned long long *bytes, mf_err *e)
{
    vtk_doc doc;
    MF_CHECK(e, doc_open(&doc, path, "UnstructuredGrid", time, e));
    size_t nn = (size_t)s->nnodes, ne = (size_t)s->nelem;
    /* the deflection as a vector too (w along the outward normal), for ParaView's Warp By
     * Vector: the points are the deflected positions, so a scale factor k shows (1 + k) w */
    double *disp = s->has_normal ? malloc(3 * nn * sizeof *disp + 1) : NULL;
    if (s->has_normal && !disp) {
        post_file_abandon(&doc.pf);
        return MF_ERR(e, MF_ENOMEM, "out of memory");
    }
    for (size_t n = 0; disp && n < nn; n++)
        for (int q = 0; q < 3; q++)
            disp[3 * n + q] = s->deflection[n] * s->normal[q];
    post_file_printf(&doc.pf,
                     "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n"
                     "      <PointData Scalars=\"deflection\"%s>\n",
                     nn, ne, disp ? " Vectors=\"displacement\"" : "");
    const char *in = "        ";
    doc_array(&doc, in, (vtk_array){"deflection", "Float64", 1, SRC_GATHER, s->deflection, 8, NULL, nn, 0, 0});
    if (disp)
        doc_array(&doc, in, (vtk_array){"displacement", "Float64", 3, SRC_GATHER, disp, 24, NULL, nn, 0, 0});
    if (s->pressure) /* the fluid's load on the nodes (coupled runs) */
        doc_array(&doc, in, (vtk_array){"pressure", "Float64", 1, SRC_GATHER, s->pressure, 8, NULL, nn, 0, 0});
    post_file_printf(&doc.pf, "      </PointData>\n      <Points>\n");
    doc_array(&doc, in, (vtk_array){"Points", "Float64", 3, SRC_GATHER, s->node, 24, NULL, nn, 0, 0});
    post_file_printf(&doc.pf, "      </Points>\n      <Cells>\n");
    doc_array(&doc, in, (vtk_array){"connectivity", "Int64", 1, SRC_INT64, s->elem, 0, NULL, ne * (size_t)s->nvert, 0, 0});
    doc_array(&doc, in, (vtk_array){"offsets", "Int64", 1, SRC_IOTA64, NULL, 0, NULL, ne, s->nvert, s->nvert});
    doc_array(&doc, in,
              (vtk_array){"types", "UInt8", 1, SRC_CONST8, NULL, 0, NULL, ne, s->nvert == 4 ? VTK_QUAD_CELL : VTK_LINE_CELL, 0});
    post_file_printf(&doc.pf, "      </Cells>\n");
    mf_status st = doc_finish(&doc, bytes, e);
    free(disp);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

mf_status post_vtk_pvd(const char *path, int n, char *const *files, const double *t, mf_err *e)
{
    post_file pf;
    MF_CHECK(e, post_file_open(&pf, path, e));
    post_file_printf(&pf,
                     "<?xml version=\"1.0\"?>\n"
                     "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"%s\" header_type=\"UInt64\">\n"
                     "  <Collection>\n",
                     host_byte_order());
    for (int i = 0; i < n; i++)
        post_file_printf(&pf, "    <DataSet timestep=\"%.12g\" group=\"\" part=\"0\" file=\"%s\"/>\n", t[i], files[i]);
    post_file_printf(&pf, "  </Collection>\n</VTKFile>\n");
    MF_CHECK(e, post_file_commit(&pf, e));
    return MF_OK;
}

/* ---- the whole run ------------------------------------------------------------------------ */

typedef struct series {             /* one .pvd: files and times */
    char label[RUNIO_NAME_MAX];     /* "" for the particles */
    int n;
    char **file;                    /* [cap] names relative to the output folder */
    double *t;
} series;

static mf_status series_add(series *s, const char *file, double t, mf_err *e)
{
    s->file[s->n] = strdup(file);
    if (!s->file[s->n])
        return MF_ERR(e, MF_ENOMEM, "out of memory");
    s->t[s->n++] = t;
    return MF_OK;
}

static void series_free(series *s)
{
    if (!s->file)
        return;
    for (int i = 0; i < s->n; i++)
        free(s->file[i]);
    free(s->file);
    free(s->t);
}

static mf_status series_init(series *s, const char *label, int cap, mf_err *e)
{
    memset(s, 0, sizeof *s);
    snprintf(s->label, sizeof s->label, "%s", label);
    s->file = mf_calloc(e, (size_t)cap, sizeof *s->file, "file list");
    s->t = mf_calloc(e, (size_t)cap, sizeof *s->t, "time list");
    if (!s->file || !s->t) {
        series_free(s);
        memset(s, 0, sizeof *s);
        return MF_ENOMEM;
    }
    return MF_OK;
}

static int join(char *buf, size_t n, const char *dir, const char *name)
{
    return snprintf(buf, n, "%s/%s", dir, name) < (int)n;
}

/* Convert one snapshot; appends its files to ser[] (ser[0] = particles), adding series. */
static mf_status convert_one(const char *snap, const char *outdir, int fluid_only, series *ser, int *nser, int cap,
                             post_vtk_report *r, mf_err *e)
{
    int idx = runio_snapshot_index(snap);
    runio_snapdata d;
    MF_CHECK(e, runio_read_snapshot(snap, &d, e));
    char name[RUNIO_NAME_MAX + 64], path[POST_PATH_MAX];
    mf_status st = MF_OK;
    snprintf(name, sizeof name, "particles_%06d.vtp", idx);
    if (!join(path, sizeof path, outdir, name))
        st = MF_ERR(e, MF_EIO, "output path too long in %.200s...", outdir);
    if (!st)
        st = post_vtk_particles(path, &d, fluid_only, &r->npoints, &r->bytes, e);
    if (!st)
        st = series_add(&ser[0], name, d.time, e);
    for (int k = 0; k < d.nstruct && !st; k++) {
        const runio_structdata *s = &d.st[k];
        if (s->nnodes == 0) /* no mesh (a rigid structure, from a writer that kept it): nothing to draw */
            continue;
        int j = 1;
        while (j < *nser && strcmp(ser[j].label, s->name))
            j++;
        if (j == *nser) {
            if (*nser == MAX_SERIES)
                st = MF_ERR(e, MF_EINPUT, "%s: more than %d structures", snap, MAX_SERIES - 1);
            if (!st)
                st = series_init(&ser[j], s->name, cap, e);
            if (st)
                break;
            (*nser)++;
        }
        snprintf(name, sizeof name, "structure_%s_%06d.vtu", s->name, idx);
        if (!join(path, sizeof path, outdir, name))
            st = MF_ERR(e, MF_EIO, "output path too long in %.200s...", outdir);
        if (!st)
            st = post_vtk_structure(path, s, d.time, &r->bytes, e);
        if (!st)
            st = series_add(&ser[j], name, d.time, e);
        if (!st)
            r->nstructfiles++;
    }
    runio_snapdata_release(&d);
    if (st)
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    r->nsnap++;
    return MF_OK;
}

/* The simulated time of a snapshot, from its time attribute alone (runio.h schema): choosing
 * by time must not read the particles of the snapshots it then skips. */
static mf_status snap_time(const char *path, double *t, mf_err *e)
{
    hid_t f;
    h5_quiet();
    MF_CHECK(e, h5_open_ro(path, &f, e));
    mf_status st = h5_attr_get_double(f, ".", "time", t, 1, e);
    H5Fclose(f);
    if (st)
        return MF_ERR(e, MF_EINPUT, "%s has no time attribute: not an mpsfem snapshot", path);
    return MF_OK;
}

/* keep[i] = 1 for the snapshots sel selects; *nkeep of them.  Times are read only when sel
 * bounds them. */
static mf_status select_snaps(const char *rundir, int n, char **snaps, const post_vtk_select *sel, char *keep,
                              int *nkeep, mf_err *e)
{
    int timed = isfinite(sel->t0) || isfinite(sel->t1), inrange = 0;
    double tfirst = INFINITY, tlast = -INFINITY;
    *nkeep = 0;
    for (int i = 0; i < n; i++) {
        double t = 0;
        if (timed) {
            MF_CHECK(e, snap_time(snaps[i], &t, e));
            tfirst = t < tfirst ? t : tfirst;
            tlast = t > tlast ? t : tlast;
        }
        keep[i] = 0;
        if (timed && (t < sel->t0 - POST_VTK_TIME_TOL || t > sel->t1 + POST_VTK_TIME_TOL))
            continue;
        keep[i] = inrange++ % sel->every == 0; /* the first in range, then every K-th */
        *nkeep += keep[i];
    }
    if (!*nkeep) { /* only a time range can select nothing: every K keeps the first */
        char range[128];
        if (!isfinite(sel->t1))
            snprintf(range, sizeof range, "time >= %.9g s", sel->t0);
        else if (!isfinite(sel->t0))
            snprintf(range, sizeof range, "time <= %.9g s", sel->t1);
        else
            snprintf(range, sizeof range, "%.9g <= time <= %.9g s", sel->t0, sel->t1);
        return MF_ERR(e, MF_EINPUT, "no snapshot of %s has %s (its %d snapshot%s: %.9g .. %.9g s)", rundir, range, n,
                      n == 1 ? "" : "s", tfirst, tlast);
    }
    return MF_OK;
}

mf_status post_vtk_run(const char *rundir, const char *outdir, int fluid_only, post_vtk_report *r, mf_err *e)
{
    return post_vtk_run_select(rundir, outdir, fluid_only, NULL, r, e);
}

mf_status post_vtk_run_select(const char *rundir, const char *outdir, int fluid_only, const post_vtk_select *sel,
                              post_vtk_report *r, mf_err *e)
{
    const post_vtk_select all = {-INFINITY, INFINITY, 1};
    if (!sel)
        sel = &all;
    if (sel->every < 1 || !(sel->t0 <= sel->t1))
        return MF_ERR(e, MF_EINPUT, "bad snapshot selection: every %d, time %g .. %g s", sel->every, sel->t0, sel->t1);
    memset(r, 0, sizeof *r);
    if (outdir)
        snprintf(r->outdir, sizeof r->outdir, "%s", outdir);
    else if (!join(r->outdir, sizeof r->outdir, rundir, "vtk"))
        return MF_ERR(e, MF_EIO, "run folder name too long: %.200s...", rundir);
    int n, nkeep = 0;
    char **snaps;
    MF_CHECK(e, runio_list_snapshots(rundir, &n, &snaps, e));
    r->nsnap_run = n;
    series ser[MAX_SERIES];
    int nser = 0;
    mf_status st = MF_OK;
    char *keep = NULL;
    if (!n)
        st = MF_ERR(e, MF_EINPUT, "no snapshots in %s/snap (snap_NNNNNN.h5); is time.snapshot_interval 0?", rundir);
    if (!st && !(keep = mf_calloc(e, (size_t)n, 1, "snapshot selection")))
        st = MF_ENOMEM;
    if (!st)
        st = select_snaps(rundir, n, snaps, sel, keep, &nkeep, e);
    if (!st)
        st = post_mkdirs(r->outdir, e);
    if (!st && !(st = series_init(&ser[0], "", nkeep, e)))
        nser = 1;
    for (int i = 0; i < n && !st; i++)
        if (keep[i])
            st = convert_one(snaps[i], r->outdir, fluid_only, ser, &nser, nkeep, r, e);
    for (int j = 0; j < nser && !st; j++) {
        char name[RUNIO_NAME_MAX + 32], path[POST_PATH_MAX];
        if (j == 0)
            snprintf(name, sizeof name, "particles.pvd");
        else
            snprintf(name, sizeof name, "structure_%s.pvd", ser[j].label);
        if (!join(path, sizeof path, r->outdir, name))
            st = MF_ERR(e, MF_EIO, "output path too long in %.200s...", r->outdir);
        if (!st)
            st = post_vtk_pvd(path, ser[j].n, ser[j].file, ser[j].t, e);
    }
    for (int j = 0; j < nser; j++)
        series_free(&ser[j]);
    free(keep);
    runio_paths_free(n, &snaps);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}
