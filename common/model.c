/* model.c - model file read/write (schema in model.h). */
#define _POSIX_C_SOURCE 200809L
#include "model.h"

#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5.h"
#include "spec.h"

static mf_status write_structure(hid_t grp, const model_structure *p, int index, mf_err *e)
{
    hid_t g;
    MF_CHECK(e, h5_group(grp, p->name, &g, e));
    mf_status st = MF_OK;
    int ints[][1] = {{index}, {p->kind}, {p->axis}, {p->uaxis}, {p->vaxis}, {p->normal_sign}, {p->nu}, {p->nv}, {p->initial}};
    const char *inames[] = {"index", "kind", "axis", "uaxis", "vaxis", "normal_sign", "nu", "nv", "initial"};
    for (int i = 0; i < 9 && !st; i++)
        st = h5_attr_put_int(g, ".", inames[i], ints[i], 1, e);
    double dbl[] = {p->lu, p->lv, p->thickness, p->E, p->poisson, p->density, p->a1, p->a2, p->element_size, p->load_pressure};
    const char *dnames[] = {"lu", "lv", "thickness", "youngs_modulus", "poisson", "density", "rayleigh_a1",
                            "rayleigh_a2", "element_size", "load_pressure"};
    for (int i = 0; i < 10 && !st; i++)
        st = h5_attr_put_double(g, ".", dnames[i], &dbl[i], 1, e);
    if (!st)
        st = h5_attr_put_double(g, ".", "origin", p->origin, 3, e);
    if (!st)
        st = h5_attr_put_int(g, ".", "edges", p->edge, (size_t)p->nedges, e);
    if (!st)
        st = h5_put_double(g, "nodes", (size_t)p->nnodes, 3, p->node, "m", e);
    if (!st)
        st = h5_put_int(g, "elements", (size_t)p->nelem, (size_t)p->nvert, p->elem, "node index", e);
    H5Gclose(g);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

static mf_status write_body(hid_t f, const mf_model *m, mf_err *e)
{
    int ver = MODEL_SCHEMA_VERSION;
    MF_CHECK(e, h5_attr_put_string(f, ".", "schema", "mpsfem-model", e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "schema_version", &ver, 1, e));
    MF_CHECK(e, h5_attr_put_string(f, ".", "mpsfem_version", MPSFEM_VERSION, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "dim", &m->dim, 1, e));
    MF_CHECK(e, h5_attr_put_double(f, ".", "spacing", &m->l0, 1, e));
    MF_CHECK(e, h5_attr_put_double(f, ".", "tank_size", m->tank, 3, e));
    MF_CHECK(e, h5_attr_put_double(f, ".", "tank_effective", m->tank_eff, 3, e));
    MF_CHECK(e, h5_attr_put_double(f, ".", "lattice_origin", m->origin, 3, e));
    MF_CHECK(e, h5_attr_put_double(f, ".", "wall_height", &m->wall_height, 1, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "ncell", m->ncell, 3, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "roof", &m->roof, 1, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "nfluid", &m->nfluid, 1, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "nwall", &m->nwall, 1, e));
    MF_CHECK(e, h5_attr_put_int(f, ".", "ndummy", &m->ndummy, 1, e));
    MF_CHECK(e, h5_put_string(f, "spec", m->spec_text, e));
    char hex[32];
    snprintf(hex, sizeof hex, "%016llx", m->hash);
    MF_CHECK(e, h5_attr_put_string(f, "spec", "hash", hex, e));
    hid_t g;
    MF_CHECK(e, h5_group(f, "particles", &g, e));
    mf_status st = h5_put_double(g, "position", (size_t)m->np, 3, m->x, "m", e);
    if (!st)
        st = h5_put_char(g, "type", (size_t)m->np, m->type, "0 fluid, 1 wall, 2 dummy", e);
    if (!st)
        st = h5_put_int(g, "structure", (size_t)m->np, 0, m->sid, "structure index, -1 rigid", e);
    H5Gclose(g);
    MF_CHECK(e, st);
    MF_CHECK(e, h5_group(f, "structures", &g, e));
    for (int i = 0; i < m->nstruct && !st; i++)
        st = write_structure(g, &m->st[i], i, e);
    H5Gclose(g);
    MF_CHECK(e, st);
    return MF_OK;
}

mf_status model_write(const mf_model *m, const char *path, mf_err *e)
{
    char tmp[1100];
    hid_t f;
    h5_quiet();
    MF_CHECK(e, h5_create_tmp(path, tmp, sizeof tmp, &f, e));
    if (write_body(f, m, e)) {
        h5_abandon(f, tmp);
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    MF_CHECK(e, h5_commit(f, tmp, path, e));
    return MF_OK;
}

static mf_status read_structure(hid_t grp, const char *name, model_structure *p, int dim, mf_err *e)
{
    hid_t g = H5Gopen2(grp, name, H5P_DEFAULT);
    if (g < 0)
        return MF_ERR(e, MF_EIO, "cannot open structure group %s", name);
    snprintf(p->name, sizeof p->name, "%s", name);
    mf_status st = MF_OK;
    int *ints[] = {&p->kind, &p->axis, &p->uaxis, &p->vaxis, &p->normal_sign, &p->nu, &p->nv, &p->initial};
    const char *inames[] = {"kind", "axis", "uaxis", "vaxis", "normal_sign", "nu", "nv", "initial"};
    for (int i = 0; i < 8 && !st; i++)
        st = h5_attr_get_int(g, ".", inames[i], ints[i], 1, e);
    double *dbl[] = {&p->lu, &p->lv, &p->thickness, &p->E, &p->poisson, &p->density, &p->a1, &p->a2, &p->element_size,
                     &p->load_pressure};
    const char *dnames[] = {"lu", "lv", "thickness", "youngs_modulus", "poisson", "density", "rayleigh_a1",
                            "rayleigh_a2", "element_size", "load_pressure"};
    for (int i = 0; i < 10 && !st; i++)
        st = h5_attr_get_double(g, ".", dnames[i], dbl[i], 1, e);
    if (!st)
        st = h5_attr_get_double(g, ".", "origin", p->origin, 3, e);
    p->nedges = 2 * (dim - 1);
    if (!st)
        st = h5_attr_get_int(g, ".", "edges", p->edge, (size_t)p->nedges, e);
    p->nvert = dim == 3 ? 4 : 2;
    /* the mesh's nodes (24 bytes) and elements (4 per vertex) must fit in the file */
    hsize_t fsize = 0;
    hid_t fid = H5Iget_file_id(g);
    if (fid >= 0) {
        H5Fget_filesize(fid, &fsize);
        H5Fclose(fid);
    }
    double nn = dim == 3 ? ((double)p->nu + 1) * ((double)p->nv + 1) : (double)p->nu + 1;
    double ne = dim == 3 ? (double)p->nu * p->nv : p->nu;
    if (!st && (p->nu < 1 || p->nu > 100000 || (dim == 3 ? p->nv < 1 || p->nv > 100000 : p->nv != 0) ||
                nn * 24 + ne * p->nvert * 4 > (double)fsize))
        st = MF_ERR(e, MF_EINPUT, "structure %s: implausible mesh %d x %d (file of %llu bytes)", name, p->nu, p->nv,
                    (unsigned long long)fsize);
    if (!st) {
        p->nnodes = dim == 3 ? (p->nu + 1) * (p->nv + 1) : p->nu + 1;
        p->nelem = dim == 3 ? p->nu * p->nv : p->nu;
    }
    if (!st) {
        p->node = mf_calloc(e, (size_t)p->nnodes * 3, sizeof *p->node, "plate nodes");
        p->elem = mf_calloc(e, (size_t)p->nelem * (size_t)p->nvert, sizeof *p->elem, "plate elements");
        st = p->node && p->elem ? MF_OK : MF_ENOMEM;
    }
    if (!st)
        st = h5_get_double(g, "nodes", (size_t)p->nnodes, 3, p->node, e);
    if (!st)
        st = h5_get_int(g, "elements", (size_t)p->nelem, (size_t)p->nvert, p->elem, e);
    H5Gclose(g);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

typedef struct name_list {
    int n, bad; /* bad: more than 64 structures, or a name of 64 characters or more */
    char names[64][64];
} name_list;

static herr_t collect(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g;
    (void)info;
    name_list *l = data;
    if (l->n < 64 && strlen(name) < 64)
        snprintf(l->names[l->n++], 64, "%s", name);
    else
        l->bad = 1;
    return 0;
}

static int finite3(const double *v)
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* The checks the readers of a model rely on: finite geometry, type codes and their counts,
 * structure indices, axes and element node indices in range. */
static mf_status validate(const mf_model *m, const char *path, mf_err *e)
{
    if (!(isfinite(m->l0) && m->l0 > 0) || !finite3(m->tank) || !finite3(m->tank_eff) || !finite3(m->origin) ||
        !isfinite(m->wall_height))
        return MF_ERR(e, MF_EINPUT, "%s: implausible geometry (spacing %g m)", path, m->l0);
    int count[3] = {0, 0, 0};
    for (int i = 0; i < m->np; i++) {
        if (!finite3(&m->x[3 * i]) || m->type[i] < PT_FLUID || m->type[i] > PT_DUMMY || m->sid[i] < -1 ||
            m->sid[i] >= m->nstruct)
            return MF_ERR(e, MF_EINPUT, "%s: particle %d is corrupt (position %g %g %g m, type %d, structure %d of %d)",
                          path, i, m->x[3 * i], m->x[3 * i + 1], m->x[3 * i + 2], m->type[i], m->sid[i], m->nstruct);
        count[m->type[i]]++;
    }
    if (count[0] != m->nfluid || count[1] != m->nwall || count[2] != m->ndummy)
        return MF_ERR(e, MF_EINPUT, "%s: %d fluid, %d wall, %d dummy particles, the header says %d, %d, %d", path,
                      count[0], count[1], count[2], m->nfluid, m->nwall, m->ndummy);
    for (int s = 0; s < m->nstruct; s++) {
        const model_structure *p = &m->st[s];
        int axes_ok = p->axis >= 0 && p->axis < m->dim && p->uaxis >= 0 && p->uaxis < m->dim && p->uaxis != p->axis &&
                      (m->dim == 2 ? p->vaxis == -1
                                   : p->vaxis >= 0 && p->vaxis < 3 && p->vaxis != p->axis && p->vaxis != p->uaxis);
        double v[] = {p->lu, p->lv, p->thickness, p->E, p->poisson, p->density, p->a1, p->a2, p->element_size,
                      p->load_pressure, p->origin[0], p->origin[1], p->origin[2]};
        int finite = 1;
        for (size_t k = 0; k < sizeof v / sizeof *v; k++)
            finite &= isfinite(v[k]) != 0;
        if (!axes_ok || !finite || (p->kind != 0 && p->kind != 1) || (p->initial != 0 && p->initial != 1) ||
            (p->normal_sign != 1 && p->normal_sign != -1) || !(p->lu > 0) || (m->dim == 3 && !(p->lv > 0)))
            return MF_ERR(e, MF_EINPUT, "%s: structure %s is corrupt (kind %d, axes %d %d %d, size %g x %g m)", path,
                          p->name, p->kind, p->axis, p->uaxis, p->vaxis, p->lu, p->lv);
        for (int k = 0; k < p->nnodes; k++)
            if (!finite3(&p->node[3 * k]))
                return MF_ERR(e, MF_EINPUT, "%s: structure %s: node %d is not finite", path, p->name, k);
        for (int k = 0; k < p->nelem * p->nvert; k++)
            if (p->elem[k] < 0 || p->elem[k] >= p->nnodes)
                return MF_ERR(e, MF_EINPUT, "%s: structure %s: element %d names node %d of %d", path, p->name,
                              k / p->nvert, p->elem[k], p->nnodes);
    }
    return MF_OK;
}

static mf_status read_body(hid_t f, mf_model *m, const char *path, mf_err *e)
{
    char schema[64];
    int ver;
    if (h5_attr_get_string(f, ".", "schema", schema, sizeof schema, e) || strcmp(schema, "mpsfem-model"))
        return MF_ERR(e, MF_EINPUT, "%s is not an mpsfem model file (no schema attribute 'mpsfem-model')", path);
    MF_CHECK(e, h5_attr_get_int(f, ".", "schema_version", &ver, 1, e));
    if (ver != MODEL_SCHEMA_VERSION)
        return MF_ERR(e, MF_EINPUT, "%s has model schema version %d, this build reads %d: re-run mpsfem-pre", path, ver,
                      MODEL_SCHEMA_VERSION);
    MF_CHECK(e, h5_attr_get_int(f, ".", "dim", &m->dim, 1, e));
    MF_CHECK(e, h5_attr_get_double(f, ".", "spacing", &m->l0, 1, e));
    MF_CHECK(e, h5_attr_get_double(f, ".", "tank_size", m->tank, 3, e));
    MF_CHECK(e, h5_attr_get_double(f, ".", "tank_effective", m->tank_eff, 3, e));
    MF_CHECK(e, h5_attr_get_double(f, ".", "lattice_origin", m->origin, 3, e));
    MF_CHECK(e, h5_attr_get_double(f, ".", "wall_height", &m->wall_height, 1, e));
    MF_CHECK(e, h5_attr_get_int(f, ".", "ncell", m->ncell, 3, e));
    MF_CHECK(e, h5_attr_get_int(f, ".", "roof", &m->roof, 1, e));
    MF_CHECK(e, h5_attr_get_int(f, ".", "nfluid", &m->nfluid, 1, e));
    MF_CHECK(e, h5_attr_get_int(f, ".", "nwall", &m->nwall, 1, e));
    MF_CHECK(e, h5_attr_get_int(f, ".", "ndummy", &m->ndummy, 1, e));
    MF_CHECK(e, h5_get_string(f, "spec", &m->spec_text, e));
    m->hash = spec_hash(m->spec_text);
    /* a particle takes at least 29 bytes of the file (position 24, type 1, structure 4, stored
     * uncompressed): counts beyond that are refused before anything is allocated */
    hsize_t fsize = 0;
    long long np = (long long)m->nfluid + m->nwall + m->ndummy;
    if (H5Fget_filesize(f, &fsize) < 0 || m->dim < 2 || m->dim > 3 || m->nfluid < 0 || m->nwall < 0 ||
        m->ndummy < 0 || np > INT_MAX || (double)np * 29 > (double)fsize)
        return MF_ERR(e, MF_EINPUT, "%s: implausible header (dim %d, %d + %d + %d particles in %llu bytes)", path, m->dim,
                      m->nfluid, m->nwall, m->ndummy, (unsigned long long)fsize);
    m->np = (int)np;
    m->x = mf_calloc(e, (size_t)m->np * 3, sizeof *m->x, "positions");
    m->type = mf_calloc(e, (size_t)m->np, sizeof *m->type, "types");
    m->sid = mf_calloc(e, (size_t)m->np, sizeof *m->sid, "structure ids");
    if (!m->x || !m->type || !m->sid)
        return MF_ENOMEM;
    hid_t g = H5Gopen2(f, "particles", H5P_DEFAULT);
    if (g < 0)
        return MF_ERR(e, MF_EIO, "%s: missing group /particles", path);
    mf_status st = h5_get_double(g, "position", (size_t)m->np, 3, m->x, e);
    if (!st)
        st = h5_get_char(g, "type", (size_t)m->np, m->type, e);
    if (!st)
        st = h5_get_int(g, "structure", (size_t)m->np, 0, m->sid, e);
    H5Gclose(g);
    MF_CHECK(e, st);
    g = H5Gopen2(f, "structures", H5P_DEFAULT);
    if (g < 0)
        return MF_ERR(e, MF_EIO, "%s: missing group /structures", path);
    name_list names = {0};
    H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, NULL, collect, &names);
    if (names.bad) {
        H5Gclose(g);
        return MF_ERR(e, MF_EINPUT, "%s: more than 64 structures, or a structure name of 64 characters or more", path);
    }
    m->nstruct = names.n;
    m->st = calloc((size_t)names.n + 1, sizeof *m->st);
    if (!m->st) {
        H5Gclose(g);
        return MF_ERR(e, MF_ENOMEM, "out of memory");
    }
    for (int i = 0; i < names.n && !st; i++) {
        int idx;
        st = h5_attr_get_int(g, names.names[i], "index", &idx, 1, e);
        if (!st && (idx < 0 || idx >= names.n || m->st[idx].name[0]))
            st = MF_ERR(e, MF_EIO, "%s: structure %s has a bad index %d", path, names.names[i], idx);
        if (!st)
            st = read_structure(g, names.names[i], &m->st[idx], m->dim, e);
    }
    H5Gclose(g);
    MF_CHECK(e, st);
    MF_CHECK(e, validate(m, path, e));
    return MF_OK;
}

mf_status model_read(mf_model *m, const char *path, mf_err *e)
{
    hid_t f;
    memset(m, 0, sizeof *m);
    h5_quiet();
    MF_CHECK(e, h5_open_ro(path, &f, e));
    mf_status st = read_body(f, m, path, e);
    H5Fclose(f);
    if (st) {
        model_release(m);
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    return MF_OK;
}

void model_release(mf_model *m)
{
    if (!m)
        return;
    for (int i = 0; i < m->nstruct; i++) {
        free(m->st[i].node);
        free(m->st[i].elem);
    }
    free(m->st);
    free(m->x);
    free(m->type);
    free(m->sid);
    free(m->spec_text);
    memset(m, 0, sizeof *m);
}
