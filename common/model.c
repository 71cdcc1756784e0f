/* model.c - model file read/write with Fletcher32 datasets and a record hash (schema and
 * integrity rules in model.h; the checked-dataset and hash machinery is common/h5.c, shared
 * with the solver's checkpoints). */
#define _POSIX_C_SOURCE 200809L
#include "model.h"

#include <hdf5_hl.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5.h"
#include "spec.h"

#define MODEL_MAX_PARTICLES 1000000000 /* beyond this a count is damage, not a model */
#define MODEL_MAX_STRUCTURES 64

/* The fuzz build of tests/fuzz/fuzz_model.c (libFuzzer's convention) writes files through the raw
 * HDF5 API to reach the checks below the seal and the hashes: there, and only there, the seal
 * and the hashes are not checked.  Every other check is the product's. */
#if defined(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
#define MODEL_VERIFY 0
#else
#define MODEL_VERIFY 1
#endif
#define MODEL_MAX_MESH 100000          /* elements along one side of a plate */

/* ---- identity and record hashes ------------------------------------------------------- */

static uint64_t mix_structure(uint64_t h, const model_structure *p)
{
    h = h5_hash_mix(h, p->name, strlen(p->name));
    int ints[] = {p->kind, p->axis, p->uaxis, p->vaxis, p->normal_sign, p->nu, p->nv, p->initial, p->nedges,
                  p->nnodes, p->nelem, p->nvert};
    double dbl[] = {p->lu, p->lv, p->origin[0], p->origin[1], p->origin[2], p->thickness, p->E, p->poisson,
                    p->density, p->a1, p->a2, p->element_size, p->load_pressure};
    h = h5_hash_mix(h, ints, sizeof ints);
    h = h5_hash_mix(h, p->edge, (size_t)p->nedges * sizeof *p->edge);
    h = h5_hash_mix(h, dbl, sizeof dbl);
    h = h5_hash_mix(h, p->node, (size_t)p->nnodes * 3 * sizeof *p->node);
    return h5_hash_mix(h, p->elem, (size_t)p->nelem * (size_t)p->nvert * sizeof *p->elem);
}

unsigned long long model_identity(const mf_model *m)
{
    uint64_t h = H5_HASH_SEED;
    size_t np = (size_t)m->np;
    h = h5_hash_mix(h, m->spec_text, m->spec_text ? strlen(m->spec_text) : 0);
    int ints[] = {m->dim, m->ncell[0], m->ncell[1], m->ncell[2], m->roof, m->np, m->nfluid, m->nwall, m->ndummy,
                  m->nstruct, m->motion.n};
    double dbl[] = {m->l0, m->tank[0], m->tank[1], m->tank[2], m->tank_eff[0], m->tank_eff[1], m->tank_eff[2],
                    m->origin[0], m->origin[1], m->origin[2], m->wall_height};
    h = h5_hash_mix(h, ints, sizeof ints);
    h = h5_hash_mix(h, dbl, sizeof dbl);
    h = h5_hash_mix(h, m->x, 3 * np * sizeof *m->x);
    h = h5_hash_mix(h, m->type, np);
    h = h5_hash_mix(h, m->sid, np * sizeof *m->sid);
    for (int s = 0; s < m->nstruct; s++)
        h = mix_structure(h, &m->st[s]);
    return h5_hash_mix(h, m->motion.tab, (size_t)m->motion.n * MTABLE_COLS * sizeof *m->motion.tab);
}

/* The identity plus what is stored only for the record. */
static uint64_t record_hash(const mf_model *m, unsigned long long identity, const char *version)
{
    uint64_t h = h5_hash_mix(H5_HASH_SEED, &identity, sizeof identity);
    h = h5_hash_mix(h, version, strlen(version));
    h = h5_hash_mix(h, m->motion_source, strlen(m->motion_source));
    return h5_hash_mix(h, &m->motion_source_hash, sizeof m->motion_source_hash);
}

/* ---- write ---------------------------------------------------------------------------- */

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
    /* a rigid structure has no edges, and no attribute for them: H5LTget_attribute_info does
     * not report a zero-size attribute's extent (it leaves dims as they were), so an empty
     * "edges" would read back as whatever the reader's buffer held */
    if (!st && p->kind != STRUCT_KIND_RIGID)
        st = h5_attr_put_int(g, ".", "edges", p->edge, (size_t)p->nedges, e);
    if (!st)
        st = h5_put_checked(g, "nodes", H5T_NATIVE_DOUBLE, sizeof *p->node, (size_t)p->nnodes, 3, 2, p->node, "m", e);
    if (!st)
        st = h5_put_checked(g, "elements", H5T_NATIVE_INT, sizeof *p->elem, (size_t)p->nelem, (size_t)p->nvert, 2,
                            p->elem, "node index", e);
    H5Gclose(g);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

static mf_status write_body(hid_t f, const mf_model *m, mf_err *e)
{
    int ver = MODEL_SCHEMA_VERSION;
    unsigned long long id = model_identity(m);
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
    MF_CHECK(e, h5_attr_put_hex(f, "model_hash", id, e));
    MF_CHECK(e, h5_attr_put_hex(f, "record_hash", record_hash(m, id, MPSFEM_VERSION), e));
    MF_CHECK(e, h5_put_string(f, "spec", m->spec_text, e));
    char hex[32];
    snprintf(hex, sizeof hex, "%016llx", spec_hash(m->spec_text));
    MF_CHECK(e, h5_attr_put_string(f, "spec", "hash", hex, e));
    hid_t g;
    size_t np = (size_t)m->np;
    MF_CHECK(e, h5_group(f, "particles", &g, e));
    mf_status st = h5_put_checked(g, "position", H5T_NATIVE_DOUBLE, sizeof *m->x, np, 3, 2, m->x, "m", e);
    if (!st)
        st = h5_put_checked(g, "type", H5T_NATIVE_SCHAR, 1, np, 0, 1, m->type, "0 fluid, 1 wall, 2 dummy", e);
    if (!st)
        st = h5_put_checked(g, "structure", H5T_NATIVE_INT, sizeof *m->sid, np, 0, 1, m->sid, "structure index, -1 rigid",
                            e);
    H5Gclose(g);
    MF_CHECK(e, st);
    MF_CHECK(e, h5_group(f, "structures", &g, e));
    for (int i = 0; i < m->nstruct && !st; i++)
        st = write_structure(g, &m->st[i], i, e);
    H5Gclose(g);
    MF_CHECK(e, st);
    if (m->motion.n > 0) {
        MF_CHECK(e, h5_group(f, "motion", &g, e));
        st = h5_put_checked(g, "table", H5T_NATIVE_DOUBLE, sizeof *m->motion.tab, (size_t)m->motion.n, MTABLE_COLS, 2,
                            m->motion.tab, "t s, x y z m, rx ry rz rad", e);
        if (!st)
            st = h5_attr_put_string(g, ".", "source", m->motion_source, e);
        if (!st)
            st = h5_attr_put_hex(g, "source_hash", m->motion_source_hash, e);
        H5Gclose(g);
        MF_CHECK(e, st);
    }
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
    MF_CHECK(e, h5_commit_sealed(f, tmp, path, e));
    return MF_OK;
}

/* ---- read ----------------------------------------------------------------------------- */

/* A reader: the open file, and whether the failure so far is a checksum mismatch (reported
 * as "fails its checksum") rather than a damaged or inconsistent structure. */
typedef struct reader {
    hid_t f;
    int checksum;
    mf_err *e;
} reader;

/* Read dataset `name` (a path from the file's root: messages name it; [n] or [n][m] of
 * esize-byte elements) into a new array: its extent must be what the header says (checked
 * before allocating), its chunks must pass Fletcher32. */
static mf_status read_array(reader *r, const char *name, hid_t type, size_t esize, size_t n, size_t m, int rank,
                            void **out)
{
    mf_err *e = r->e;
    size_t dims[2], want = rank == 2 ? m : 1;
    *out = NULL;
    MF_CHECK(e, h5_extent(r->f, name, rank, esize, dims, e));
    if (dims[0] != n || dims[1] != want)
        return MF_ERR(e, MF_EIO, "dataset %s is %zu x %zu, the header says %zu x %zu", name, dims[0], dims[1], n, want);
    *out = malloc(n * want * esize + 1);
    if (!*out)
        return MF_ERR(e, MF_ENOMEM, "out of memory for %s (%zu values)", name, n * want);
    if (h5_get_checked(r->f, name, type, n, m, rank, *out, e)) {
        r->checksum = 1;
        return MF_ERR(e, MF_EIO, "dataset %s", name);
    }
    return MF_OK;
}

static mf_status read_structure(reader *r, hid_t grp, const char *name, model_structure *p, int dim)
{
    mf_err *e = r->e;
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
    int rigid = p->kind == STRUCT_KIND_RIGID, block = rigid && p->axis == -1;
    p->nedges = rigid ? 0 : 2 * (dim - 1);
    if (!st && !rigid)
        st = h5_attr_get_int(g, ".", "edges", p->edge, (size_t)p->nedges, e);
    /* a rigid wall has a plane (axis, in-plane axes) and no mesh; a rigid block neither */
    if (!st && (rigid ? p->nu != 0 || p->nv != 0
                      : p->nu < 1 || p->nu > MODEL_MAX_MESH || (dim == 3 ? p->nv < 1 : p->nv != 0) || p->nv > MODEL_MAX_MESH))
        st = MF_ERR(e, MF_EIO, "structure %s: implausible mesh %d x %d for kind %d", name, p->nu, p->nv, p->kind);
    if (!st && (block ? p->uaxis != -1 || p->vaxis != -1
                      : p->axis < 0 || p->axis >= dim || p->uaxis < 0 || p->uaxis >= dim || p->vaxis < (dim == 3 ? 0 : -1) ||
                            p->vaxis >= dim || (p->normal_sign != 1 && p->normal_sign != -1)))
        st = MF_ERR(e, MF_EIO, "structure %s: implausible mesh %d x %d or axes %d, %d, %d", name, p->nu, p->nv, p->axis,
                    p->uaxis, p->vaxis);
    p->nvert = dim == 3 ? 4 : 2;
    /* node and element arrays index as int: refuse a mesh whose [nnodes][3] would not (found by
     * fuzz_model: 100001 x 100001 overflowed) */
    if (!st && (dim == 3 ? ((double)p->nu + 1) * ((double)p->nv + 1) : (double)p->nu + 1) * 4 > (double)INT_MAX)
        st = MF_ERR(e, MF_EIO, "structure %s: implausible mesh %d x %d", name, p->nu, p->nv);
    p->nnodes = st || rigid ? 0 : dim == 3 ? (p->nu + 1) * (p->nv + 1) : p->nu + 1;
    p->nelem = st || rigid ? 0 : dim == 3 ? p->nu * p->nv : p->nu;
    char full[160];
    void *buf;
    if (!st) {
        snprintf(full, sizeof full, "/structures/%s/nodes", name);
        st = read_array(r, full, H5T_NATIVE_DOUBLE, sizeof *p->node, (size_t)p->nnodes, 3, 2, &buf);
        p->node = buf;
    }
    if (!st) {
        snprintf(full, sizeof full, "/structures/%s/elements", name);
        st = read_array(r, full, H5T_NATIVE_INT, sizeof *p->elem, (size_t)p->nelem, (size_t)p->nvert, 2, &buf);
        p->elem = buf;
    }
    H5Gclose(g);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}

typedef struct name_list {
    int n, toolong; /* toolong: a name of 64 characters or more (it would be truncated) */
    char names[MODEL_MAX_STRUCTURES + 1][64];
} name_list;

static herr_t collect(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g;
    (void)info;
    name_list *l = data;
    l->toolong |= strlen(name) >= 64;
    if (l->n <= MODEL_MAX_STRUCTURES)
        snprintf(l->names[l->n], 64, "%s", name);
    l->n++;
    return 0;
}

/* What the solver indexes with stored values, checked after the hashes (so that a file built
 * by another tool, with matching hashes, still never makes the solver index out of range). */
static int finite3(const double *v)
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static mf_status check_ranges(const mf_model *m, mf_err *e)
{
    if (!finite3(m->tank) || !finite3(m->tank_eff) || !finite3(m->origin) || !isfinite(m->wall_height))
        return MF_ERR(e, MF_EIO, "implausible geometry (tank %g x %g x %g m)", m->tank[0], m->tank[1], m->tank[2]);
    int count[3] = {0, 0, 0};
    for (int p = 0; p < m->np; p++) {
        if (m->type[p] < PT_FLUID || m->type[p] > PT_DUMMY)
            return MF_ERR(e, MF_EIO, "particle %d has type %d", p, m->type[p]);
        count[m->type[p]]++;
        if (m->sid[p] < -1 || m->sid[p] >= m->nstruct)
            return MF_ERR(e, MF_EIO, "particle %d rides on structure %d of %d", p, m->sid[p], m->nstruct);
        if (m->sid[p] >= 0 && m->st[m->sid[p]].kind == STRUCT_KIND_RIGID) /* it has no mesh to ride on */
            return MF_ERR(e, MF_EIO, "particle %d rides on structure %s, which is rigid", p, m->st[m->sid[p]].name);
        for (int a = 0; a < 3; a++)
            if (!isfinite(m->x[3 * p + a]))
                return MF_ERR(e, MF_EIO, "particle %d has a non-finite position", p);
    }
    if (count[0] != m->nfluid || count[1] != m->nwall || count[2] != m->ndummy)
        return MF_ERR(e, MF_EIO, "particle types count %d fluid, %d wall, %d dummy; the header says %d, %d, %d", count[0],
                      count[1], count[2], m->nfluid, m->nwall, m->ndummy);
    for (int s = 0; s < m->nstruct; s++) {
        const model_structure *p = &m->st[s];
        int block = p->kind == STRUCT_KIND_RIGID && p->axis == -1;
        int axes_ok = block ? p->uaxis == -1 && p->vaxis == -1
                            : p->uaxis != p->axis && (m->dim == 2 ? p->vaxis == -1 : p->vaxis != p->axis && p->vaxis != p->uaxis);
        double v[] = {p->lu, p->lv, p->thickness, p->E, p->poisson, p->density, p->a1, p->a2, p->element_size,
                      p->load_pressure, p->origin[0], p->origin[1], p->origin[2]};
        int finite = 1;
        for (size_t k = 0; k < sizeof v / sizeof *v; k++)
            finite &= isfinite(v[k]) != 0;
        /* a rigid structure: particles only, so no mesh (read_structure) and no initial state */
        int rigid_ok = p->kind != STRUCT_KIND_RIGID || (p->nnodes == 0 && p->nelem == 0 && p->initial == 0);
        if (!axes_ok || !finite || p->kind < 0 || p->kind > STRUCT_KIND_RIGID || !rigid_ok ||
            (p->initial != 0 && p->initial != 1) || (!block && !(p->lu > 0)) || (!block && m->dim == 3 && !(p->lv > 0)))
            return MF_ERR(e, MF_EIO, "structure %s is corrupt (kind %d, initial %d, axes %d %d %d, size %g x %g m)",
                          p->name, p->kind, p->initial, p->axis, p->uaxis, p->vaxis, p->lu, p->lv);
        for (int k = 0; k < p->nnodes; k++)
            if (!finite3(&p->node[3 * k]))
                return MF_ERR(e, MF_EIO, "structure %s: node %d is not finite", p->name, k);
        for (int k = 0; k < p->nelem * p->nvert; k++)
            if (p->elem[k] < 0 || p->elem[k] >= p->nnodes)
                return MF_ERR(e, MF_EIO, "structure %s: element node %d outside 0..%d", p->name, p->elem[k], p->nnodes - 1);
    }
    const double *t = m->motion.tab;
    for (int k = 0; k < m->motion.n; k++) {
        for (int c = 0; c < MTABLE_COLS; c++)
            if (!isfinite(t[MTABLE_COLS * k + c]))
                return MF_ERR(e, MF_EIO, "/motion/table row %d is not finite", k);
        if (k > 0 && !(t[MTABLE_COLS * k] > t[MTABLE_COLS * (k - 1)]))
            return MF_ERR(e, MF_EIO, "/motion/table: time does not increase at row %d", k);
    }
    return MF_OK;
}

static mf_status read_body(reader *r, mf_model *m, const char *path)
{
    hid_t f = r->f;
    mf_err *e = r->e;
    char schema[64];
    int ver;
    if (h5_attr_get_string(f, ".", "schema", schema, sizeof schema, e) || strcmp(schema, "mpsfem-model"))
        return MF_ERR(e, MF_EINPUT, "%s is not an mpsfem model file (no schema attribute 'mpsfem-model')", path);
    MF_CHECK(e, h5_attr_get_int(f, ".", "schema_version", &ver, 1, e));
    if (ver != MODEL_SCHEMA_VERSION)
        return MF_ERR(e, MF_EINPUT,
                      "model file %s has schema version %d, this build reads version %d (checksums, the motion table "
                      "bound in): rebuild it with mpsfem-pre",
                      path, ver, MODEL_SCHEMA_VERSION);
    char version[64];
    unsigned long long want_id, want_rec;
    MF_CHECK(e, h5_attr_get_string(f, ".", "mpsfem_version", version, sizeof version, e));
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
    want_id = want_rec = 0;
    if (MODEL_VERIFY) {
        MF_CHECK(e, h5_attr_get_hex(f, "model_hash", &want_id, e));
        MF_CHECK(e, h5_attr_get_hex(f, "record_hash", &want_rec, e));
    }
    long long np = (long long)m->nfluid + m->nwall + m->ndummy;
    if (m->dim < 2 || m->dim > 3 || m->nfluid < 0 || m->nwall < 0 || m->ndummy < 0 || np > MODEL_MAX_PARTICLES ||
        !(m->l0 > 0) || !isfinite(m->l0))
        return MF_ERR(e, MF_EIO, "implausible header (dim %d, %d fluid + %d wall + %d dummy particles, spacing %g m)",
                      m->dim, m->nfluid, m->nwall, m->ndummy, m->l0);
    m->np = (int)np;
    MF_CHECK(e, h5_get_string(f, "spec", &m->spec_text, e));
    void *buf;
    MF_CHECK(e, read_array(r, "/particles/position", H5T_NATIVE_DOUBLE, sizeof *m->x,
                           (size_t)np, 3, 2, &buf));
    m->x = buf;
    MF_CHECK(e, read_array(r, "/particles/type", H5T_NATIVE_SCHAR, 1, (size_t)np, 0, 1, &buf));
    m->type = buf;
    MF_CHECK(e, read_array(r, "/particles/structure", H5T_NATIVE_INT, sizeof *m->sid,
                           (size_t)np, 0, 1, &buf));
    m->sid = buf;
    hid_t g = H5Gopen2(f, "structures", H5P_DEFAULT);
    if (g < 0)
        return MF_ERR(e, MF_EIO, "missing group /structures");
    name_list *names = calloc(1, sizeof *names);
    if (!names) {
        H5Gclose(g);
        return MF_ERR(e, MF_ENOMEM, "out of memory");
    }
    mf_status st = MF_OK;
    if (H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, NULL, collect, names) < 0)
        st = MF_ERR(e, MF_EIO, "cannot list /structures");
    else if (names->toolong)
        st = MF_ERR(e, MF_EIO, "/structures holds a name of 64 characters or more");
    else if (names->n > MODEL_MAX_STRUCTURES)
        st = MF_ERR(e, MF_EIO, "/structures holds %d groups, at most %d expected", names->n, MODEL_MAX_STRUCTURES);
    m->nstruct = st ? 0 : names->n;
    m->st = st ? NULL : calloc((size_t)names->n + 1, sizeof *m->st);
    if (!st && !m->st)
        st = MF_ERR(e, MF_ENOMEM, "out of memory");
    for (int i = 0; i < m->nstruct && !st; i++) {
        int idx;
        st = h5_attr_get_int(g, names->names[i], "index", &idx, 1, e);
        if (!st && (idx < 0 || idx >= names->n || m->st[idx].name[0]))
            st = MF_ERR(e, MF_EIO, "structure %s has a bad index %d", names->names[i], idx);
        if (!st)
            st = read_structure(r, g, names->names[i], &m->st[idx], m->dim);
    }
    free(names);
    H5Gclose(g);
    MF_CHECK(e, st);
    if (H5Lexists(f, "motion", H5P_DEFAULT) > 0) {
        size_t dims[2];
        MF_CHECK(e, h5_extent(f, "/motion/table", 2, sizeof(double), dims, e));
        if (dims[0] < 2 || dims[0] > MTABLE_MAX_ROWS || dims[1] != MTABLE_COLS)
            return MF_ERR(e, MF_EIO, "dataset /motion/table is %zu x %zu, expected 2..%d rows of %d", dims[0], dims[1],
                          MTABLE_MAX_ROWS, MTABLE_COLS);
        MF_CHECK(e, read_array(r, "/motion/table", H5T_NATIVE_DOUBLE, sizeof(double), dims[0],
                               MTABLE_COLS, 2, &buf));
        m->motion.tab = buf;
        m->motion.n = (int)dims[0];
        MF_CHECK(e, h5_attr_get_string(f, "motion", "source", m->motion_source, sizeof m->motion_source, e));
        if ((g = H5Gopen2(f, "motion", H5P_DEFAULT)) < 0)
            return MF_ERR(e, MF_EIO, "cannot open group /motion");
        st = h5_attr_get_hex(g, "source_hash", &m->motion_source_hash, e);
        H5Gclose(g);
        MF_CHECK(e, st);
    }
    m->hash = model_identity(m);
    unsigned long long got = MODEL_VERIFY ? record_hash(m, m->hash, version) : want_rec;
    if (!MODEL_VERIFY)
        want_id = m->hash;
    if (got != want_rec) {
        r->checksum = 1;
        return MF_ERR(e, MF_EIO, "record hash: stored %016llx, computed %016llx", want_rec, got);
    }
    if (m->hash != want_id) {
        r->checksum = 1;
        return MF_ERR(e, MF_EIO, "model_hash: stored %016llx, computed %016llx", want_id, m->hash);
    }
    MF_CHECK(e, check_ranges(m, e));
    return MF_OK;
}

mf_status model_read(mf_model *m, const char *path, mf_err *e)
{
    memset(m, 0, sizeof *m);
    h5_quiet();
    int bad_seal;
    reader r = {.f = -1, .checksum = 0, .e = e};
    mf_status st;
    if (MODEL_VERIFY) {
        st = h5_open_sealed(path, &r.f, &bad_seal, e);
    } else {
        bad_seal = 0;
        r.f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
        st = r.f < 0 ? MF_ERR(e, MF_EIO, "cannot open %s", path) : MF_OK;
    }
    if (st == MF_EIO || st == MF_ENOMEM) /* "cannot read PATH: reason" */
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    if (st && bad_seal == 2)
        return MF_ERR(e, MF_EINPUT,
                      "model file %s carries no checksum seal (a version-1 model, or not written by mpsfem-pre): "
                      "rebuild it with mpsfem-pre",
                      path);
    if (st == MF_EINPUT) {
        r.checksum = bad_seal;
        st = MF_EIO; /* reported below with the others */
    } else if (!st) {
        st = read_body(&r, m, path);
        H5Fclose(r.f);
    }
    if (!st)
        return MF_OK;
    model_release(m);
    if (st == MF_EIO) { /* the file read, but its content is not what mpsfem-pre wrote: bad input */
        char msg[MF_ERR_MSG];
        snprintf(msg, sizeof msg, "%s", e->msg);
        return MF_ERR(e, MF_EINPUT, "model file %s %s (%s): rebuild it with mpsfem-pre", path,
                      r.checksum ? "fails its checksum" : "is damaged", msg);
    }
    return mf_err_frame(e, __FILE__, __LINE__, __func__);
}

void model_release(mf_model *m)
{
    if (!m)
        return;
    for (int i = 0; m->st && i < m->nstruct; i++) {
        free(m->st[i].node);
        free(m->st[i].elem);
    }
    free(m->st);
    free(m->x);
    free(m->type);
    free(m->sid);
    free(m->spec_text);
    mtable_release(&m->motion);
    memset(m, 0, sizeof *m);
}
