/* fuzzlib.c - shared helpers of the fuzz harnesses.  See fuzzlib.h. */
#define _POSIX_C_SOURCE 200809L
#include "fuzzlib.h"
#include "model.h"

#include <fcntl.h>
#include <hdf5_hl.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void fz_fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "fuzz invariant broken at %s:%d: ", file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    abort();
}

void fz_check_err(mf_status st, const mf_err *e, unsigned allowed, const char *what)
{
    FZ_ASSERT((unsigned)st < 32 && (allowed >> st & 1u), "%s returned status %d (not allowed here): %s", what, (int)st,
              e->msg);
    if (st == MF_OK)
        return;
    FZ_ASSERT(e->code == st, "%s returned %d but its mf_err holds code %d", what, (int)st, (int)e->code);
    FZ_ASSERT(e->msg[0], "%s failed (%d) with an empty message", what, (int)st);
    FZ_ASSERT(!strchr(e->msg, '\n'), "%s: the message is not one line: %s", what, e->msg);
}

/* ---- what a model read back must satisfy (fuzz_model.c, fuzz_h5bytes.c) ---------------------- */

void fz_check_model(const mf_model *m)
{
    FZ_ASSERT(m->dim == 2 || m->dim == 3, "dim %d", m->dim);
    FZ_ASSERT(m->nfluid >= 0 && m->nwall >= 0 && m->ndummy >= 0 && m->np >= 0, "negative counts %d %d %d", m->nfluid,
              m->nwall, m->ndummy);
    FZ_ASSERT((long long)m->nfluid + m->nwall + m->ndummy == m->np, "np %d != %d + %d + %d", m->np, m->nfluid, m->nwall,
              m->ndummy);
    FZ_ASSERT(isfinite(m->l0) && m->l0 > 0, "spacing %g", m->l0);
    for (int a = 0; a < 3; a++)
        FZ_ASSERT(isfinite(m->tank[a]) && isfinite(m->tank_eff[a]) && isfinite(m->origin[a]), "tank sizes not finite");
    FZ_ASSERT(isfinite(m->wall_height), "wall height %g", m->wall_height);
    FZ_ASSERT(m->spec_text, "no spec text");
    FZ_ASSERT(m->np == 0 || (m->x && m->type && m->sid), "particle arrays missing");
    int count[3] = {0, 0, 0};
    for (int i = 0; i < m->np; i++) {
        for (int a = 0; a < 3; a++)
            FZ_ASSERT(isfinite(m->x[3 * i + a]), "particle %d: position not finite", i);
        FZ_ASSERT(m->type[i] >= 0 && m->type[i] <= 2, "particle %d: type %d", i, m->type[i]);
        count[m->type[i]]++;
        FZ_ASSERT(m->sid[i] >= -1 && m->sid[i] < m->nstruct, "particle %d: structure %d of %d", i, m->sid[i],
                  m->nstruct);
    }
    FZ_ASSERT(count[0] == m->nfluid && count[1] == m->nwall && count[2] == m->ndummy,
              "types %d/%d/%d, header %d/%d/%d", count[0], count[1], count[2], m->nfluid, m->nwall, m->ndummy);
    FZ_ASSERT(m->nstruct >= 0 && (m->nstruct == 0 || m->st), "structures missing");
    for (int s = 0; s < m->nstruct; s++) {
        const model_structure *p = &m->st[s];
        FZ_ASSERT(p->name[0] && memchr(p->name, '\0', sizeof p->name), "structure %d: no name", s);
        for (int t = 0; t < s; t++)
            FZ_ASSERT(strcmp(p->name, m->st[t].name), "structures %d and %d are both named '%s'", t, s, p->name);
        FZ_ASSERT(p->kind == 0 || p->kind == 1, "structure %s: kind %d", p->name, p->kind);
        FZ_ASSERT(p->initial == 0 || p->initial == 1, "structure %s: initial %d", p->name, p->initial);
        FZ_ASSERT(p->normal_sign == 1 || p->normal_sign == -1, "structure %s: normal_sign %d", p->name, p->normal_sign);
        FZ_ASSERT(p->axis >= 0 && p->axis < m->dim && p->uaxis >= 0 && p->uaxis < m->dim && p->uaxis != p->axis,
                  "structure %s: axis %d, uaxis %d", p->name, p->axis, p->uaxis);
        FZ_ASSERT(m->dim == 2 ? p->vaxis == -1
                              : p->vaxis >= 0 && p->vaxis < 3 && p->vaxis != p->axis && p->vaxis != p->uaxis,
                  "structure %s: vaxis %d", p->name, p->vaxis);
        FZ_ASSERT(p->nu >= 1 && (m->dim == 3 ? p->nv >= 1 : p->nv == 0), "structure %s: mesh %d x %d", p->name, p->nu,
                  p->nv);
        long long nn = m->dim == 3 ? (long long)(p->nu + 1) * (p->nv + 1) : p->nu + 1;
        long long ne = m->dim == 3 ? (long long)p->nu * p->nv : p->nu;
        FZ_ASSERT(p->nnodes == nn && p->nelem == ne && p->nvert == (m->dim == 3 ? 4 : 2),
                  "structure %s: %d nodes, %d elements of %d for a %d x %d mesh", p->name, p->nnodes, p->nelem, p->nvert,
                  p->nu, p->nv);
        FZ_ASSERT(p->nedges == 2 * (m->dim - 1), "structure %s: %d edges", p->name, p->nedges);
        FZ_ASSERT(p->node && p->elem, "structure %s: mesh arrays missing", p->name);
        const double dv[] = {p->lu, p->lv, p->thickness, p->E, p->poisson, p->density, p->a1, p->a2, p->element_size,
                             p->load_pressure, p->origin[0], p->origin[1], p->origin[2]};
        for (size_t k = 0; k < sizeof dv / sizeof *dv; k++)
            FZ_ASSERT(isfinite(dv[k]), "structure %s: value %zu not finite", p->name, k);
        FZ_ASSERT(p->lu > 0 && (m->dim == 2 || p->lv > 0), "structure %s: size %g x %g", p->name, p->lu, p->lv);
        for (int k = 0; k < 3 * p->nnodes; k++)
            FZ_ASSERT(isfinite(p->node[k]), "structure %s: node coordinate %d not finite", p->name, k);
        for (int k = 0; k < p->nelem * p->nvert; k++)
            FZ_ASSERT(p->elem[k] >= 0 && p->elem[k] < p->nnodes, "structure %s: element node %d of %d", p->name,
                      p->elem[k], p->nnodes);
    }
}

/* ---- the input cursor ---------------------------------------------------------------------- */

unsigned fz_u8(fz *c)
{
    return c->i < c->n ? c->p[c->i++] : 0;
}

uint32_t fz_u32(fz *c)
{
    uint32_t v = 0;
    for (int k = 0; k < 4; k++)
        v |= (uint32_t)fz_u8(c) << (8 * k);
    return v;
}

uint64_t fz_u64(fz *c)
{
    uint64_t lo = fz_u32(c);
    return lo | (uint64_t)fz_u32(c) << 32;
}

int fz_hostile_int(fz *c)
{
    static const int T[] = {0, -1, 1, 2, 3, 4, -2, INT_MAX, INT_MIN, INT_MAX - 1, 1000000000, 1000000001,
                            46341 /* squared > INT_MAX */, 65536, 100000, 100001, 99999, 255, 256, 127, -128};
    unsigned k = fz_u8(c);
    if (k < sizeof T / sizeof *T)
        return T[k];
    if (k < 200)
        return (int)(k % 16) - 4;
    return (int)fz_u32(c);
}

double fz_hostile_double(fz *c)
{
    static const double T[] = {0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, 5e-324, 1e300, -1e300, DBL_MAX, -DBL_MAX,
                               2147483648.0, -2147483649.0, 1e10, 1e-10, 3.0, 2.0, 1e20};
    unsigned k = fz_u8(c);
    if (k == 250)
        return NAN;
    if (k == 251)
        return INFINITY;
    if (k == 252)
        return -INFINITY;
    if (k < sizeof T / sizeof *T)
        return T[k];
    if (k < 200)
        return (double)((int)k - 100) * 0.25;
    uint64_t bits = fz_u64(c);
    double d;
    memcpy(&d, &bits, sizeof d);
    return d;
}

/* ---- HDF5 file images ------------------------------------------------------------------- */

hid_t fz_h5_create(void)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0)
        return -1;
    if (H5Pset_fapl_core(fapl, 64 << 10, 0) < 0) {
        H5Pclose(fapl);
        return -1;
    }
    char name[64];
    snprintf(name, sizeof name, "fz-mem-%ld.h5", (long)getpid());
    hid_t f = H5Fcreate(name, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    return f;
}

const char *fz_h5_image(hid_t fid, const char *tag)
{
    static char path[1200];
    ssize_t size = H5Fflush(fid, H5F_SCOPE_GLOBAL) < 0 ? -1 : H5Fget_file_image(fid, NULL, 0);
    void *img = size > 0 ? malloc((size_t)size) : NULL;
    int ok = img && H5Fget_file_image(fid, img, (size_t)size) == size;
    H5Fclose(fid);
    if (!ok) {
        free(img);
        return NULL;
    }
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    snprintf(path, sizeof path, "%s/mpsfem-fuzz-%s-%ld.h5", dir, tag, (long)getpid());
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ok = fd >= 0 && write(fd, img, (size_t)size) == size;
    if (fd >= 0)
        close(fd);
    free(img);
    return ok ? path : NULL;
}

long fz_h5_open_ids(void)
{
    return (long)H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
}

unsigned fz_h5_op(fz_h5 *h, const char *name)
{
    fz_trace *t = h->trace;
    if (t && t->n < FZ_TRACE_MAX) {
        t->e[t->n].pos = h->c->i;
        snprintf(t->e[t->n].name, sizeof t->e[t->n].name, "%s", name);
        t->n++;
    }
    unsigned o = fz_u8(h->c) % FZ_NOPS;
    h->spoilt += o != FZ_OP_VALID;
    return o;
}

hid_t fz_h5_group(fz_h5 *h, hid_t loc, const char *name)
{
    unsigned o = fz_h5_op(h, name);
    if (o == FZ_OP_MISSING)
        return -1;
    if (o == FZ_OP_TYPE || o == FZ_OP_STRING) { /* a dataset where the group should be */
        int v = 1;
        hsize_t d = 1;
        hid_t sp = H5Screate_simple(1, &d, NULL);
        hid_t ds = H5Dcreate2(loc, name, H5T_NATIVE_INT, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (ds >= 0) {
            H5Dwrite(ds, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v);
            H5Dclose(ds);
        }
        H5Sclose(sp);
        return -1;
    }
    return H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

void fz_h5_group_close(hid_t g)
{
    if (g >= 0)
        H5Gclose(g);
}

/* An attribute of rank (0: scalar) and dims from buf of memory type t. */
static void put_attr(hid_t loc, const char *name, hid_t t, int rank, const hsize_t *dims, const void *buf)
{
    hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
    hid_t a = sp < 0 ? -1 : H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) {
        H5Awrite(a, t, buf);
        H5Aclose(a);
    }
    if (sp >= 0)
        H5Sclose(sp);
}

static hid_t str_type(size_t size, H5T_str_t pad)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, size ? size : 1);
    H5Tset_strpad(t, pad);
    return t;
}

/* A fixed-length string attribute of len bytes (no terminator counted), scalar or [count]. */
static void put_str_attr(hid_t loc, const char *name, const char *text, size_t len, H5T_str_t pad, size_t count)
{
    size_t size = pad == H5T_STR_NULLTERM ? len + 1 : len;
    hid_t t = str_type(size, pad);
    char *buf = calloc(count * (size ? size : 1) + 1, 1);
    for (size_t k = 0; buf && k < count; k++)
        memcpy(buf + k * size, text, len);
    hsize_t d = count;
    if (buf)
        put_attr(loc, name, t, count == 1 ? 0 : 1, &d, buf);
    free(buf);
    H5Tclose(t);
}

/* A count for a spoilt shape: small neighbours of n, zero, or huge (rows without data). */
static size_t hostile_count(fz *c, size_t n)
{
    switch (fz_u8(c) % 8) {
    case 0: return 0;
    case 1: return n + 1;
    case 2: return n ? n - 1 : 2;
    case 3: return 2 * n + 1;
    case 4: return (size_t)INT_MAX;
    case 5: return 1000000000u;
    case 6: return (size_t)1 << 32;
    default: return (size_t)(fz_u8(c) % 64);
    }
}

void fz_h5_attr_int(fz_h5 *h, hid_t loc, const char *name, const int *v, size_t n)
{
    unsigned o = fz_h5_op(h, name);
    int buf[8] = {0};
    double dbl[8];
    size_t cnt = n < 8 ? n : 8;
    memcpy(buf, v, cnt * sizeof *v);
    hsize_t d[2] = {cnt, 1};
    switch (o) {
    case FZ_OP_MISSING: return;
    case FZ_OP_VALUES:
        for (unsigned k = fz_u8(h->c) % 4 + 1; k-- && cnt;)
            { unsigned at = fz_u8(h->c) % cnt; buf[at] = fz_hostile_int(h->c); }
        break;
    case FZ_OP_VALUE:
        if (cnt)
            { unsigned at = fz_u8(h->c) % cnt; buf[at] = fz_hostile_int(h->c); }
        break;
    case FZ_OP_COUNT:
        d[0] = hostile_count(h->c, cnt) % 9; /* attributes hold at most 8 here */
        break;
    case FZ_OP_TYPE:
        for (size_t k = 0; k < cnt; k++)
            dbl[k] = buf[k] + (fz_u8(h->c) & 1 ? 0.5 : 0.0);
        if (cnt && fz_u8(h->c) & 1)
            dbl[0] = fz_hostile_double(h->c);
        put_attr(loc, name, H5T_NATIVE_DOUBLE, 1, d, dbl);
        return;
    case FZ_OP_RANK:
        put_attr(loc, name, H5T_NATIVE_INT, cnt == 1 && fz_u8(h->c) & 1 ? 0 : 2, d, buf);
        return;
    case FZ_OP_STRING:
        put_str_attr(loc, name, "7", 1, H5T_STR_NULLTERM, 1);
        return;
    }
    put_attr(loc, name, H5T_NATIVE_INT, 1, d, buf);
}

void fz_h5_attr_double(fz_h5 *h, hid_t loc, const char *name, const double *v, size_t n)
{
    unsigned o = fz_h5_op(h, name);
    double buf[8] = {0};
    int ints[8];
    size_t cnt = n < 8 ? n : 8;
    memcpy(buf, v, cnt * sizeof *v);
    hsize_t d[2] = {cnt, 1};
    switch (o) {
    case FZ_OP_MISSING: return;
    case FZ_OP_VALUES:
        for (unsigned k = fz_u8(h->c) % 4 + 1; k-- && cnt;)
            { unsigned at = fz_u8(h->c) % cnt; buf[at] = fz_hostile_double(h->c); }
        break;
    case FZ_OP_VALUE:
        if (cnt)
            { unsigned at = fz_u8(h->c) % cnt; buf[at] = fz_hostile_double(h->c); }
        break;
    case FZ_OP_COUNT:
        d[0] = hostile_count(h->c, cnt) % 9;
        break;
    case FZ_OP_TYPE:
        for (size_t k = 0; k < cnt; k++)
            ints[k] = isfinite(buf[k]) && fabs(buf[k]) < 1e9 ? (int)buf[k] : 0;
        put_attr(loc, name, H5T_NATIVE_INT, 1, d, ints);
        return;
    case FZ_OP_RANK:
        put_attr(loc, name, H5T_NATIVE_DOUBLE, cnt == 1 && fz_u8(h->c) & 1 ? 0 : 2, d, buf);
        return;
    case FZ_OP_STRING:
        put_str_attr(loc, name, "1.5", 3, H5T_STR_NULLTERM, 1);
        return;
    }
    put_attr(loc, name, H5T_NATIVE_DOUBLE, 1, d, buf);
}

void fz_h5_attr_string(fz_h5 *h, hid_t loc, const char *name, const char *v)
{
    unsigned o = fz_h5_op(h, name);
    char text[1300];
    size_t len;
    switch (o) {
    case FZ_OP_MISSING: return;
    case FZ_OP_VALUE: /* fuzz bytes (NUL and all) */
    case FZ_OP_VALUES:
        len = fz_u8(h->c) % 96;
        for (size_t k = 0; k < len; k++)
            text[k] = (char)fz_u8(h->c);
        put_str_attr(loc, name, text, len, o == FZ_OP_VALUE ? H5T_STR_NULLTERM : H5T_STR_NULLPAD, 1);
        return;
    case FZ_OP_COUNT: /* long, or an array of strings */
        if (fz_u8(h->c) & 1) {
            len = 1000 + fz_u8(h->c);
            memset(text, 'x', len);
            put_str_attr(loc, name, text, len, H5T_STR_NULLTERM, 1);
        } else {
            put_str_attr(loc, name, v, strlen(v), H5T_STR_NULLTERM, 2 + fz_u8(h->c) % 3);
        }
        return;
    case FZ_OP_TYPE: {
        int one = 1;
        hsize_t d = 1;
        put_attr(loc, name, H5T_NATIVE_INT, 1, &d, &one);
        return;
    }
    case FZ_OP_RANK: /* the text with no terminator at all */
        put_str_attr(loc, name, v, strlen(v), H5T_STR_NULLPAD, 1);
        return;
    case FZ_OP_STRING: { /* variable-length string */
        hid_t t = H5Tcopy(H5T_C_S1);
        H5Tset_size(t, H5T_VARIABLE);
        const char *p = v;
        put_attr(loc, name, t, 0, NULL, &p);
        H5Tclose(t);
        return;
    }
    }
    put_str_attr(loc, name, v, strlen(v), H5T_STR_NULLTERM, 1);
}

static void set_hostile(fz *c, hid_t type, void *data, size_t k)
{
    if (H5Tequal(type, H5T_NATIVE_DOUBLE) > 0) {
        ((double *)data)[k] = fz_hostile_double(c);
    } else if (H5Tequal(type, H5T_NATIVE_INT) > 0) {
        ((int *)data)[k] = fz_hostile_int(c);
    } else {
        unsigned char b = (unsigned char)fz_u8(c);
        memcpy((char *)data + k, &b, 1);
    }
}

/* Create dataset name [dims] of type; write buf when it is not NULL.  Large extents are
 * chunked and left without data (HDF5 returns the fill value): a file of a few kB can
 * declare a billion rows. */
static void put_ds(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *buf,
                   int chunked_f32)
{
    hid_t sp = H5Screate_simple(rank, dims, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    hsize_t total = 1;
    for (int r = 0; r < rank; r++)
        total *= dims[r];
    if (total > 0 && (chunked_f32 || !buf)) {
        hsize_t chunk[2] = {dims[0] < 1024 ? (dims[0] ? dims[0] : 1) : 1024, rank == 2 ? (dims[1] ? dims[1] : 1) : 1};
        if (chunk[1] > 1024)
            chunk[1] = 1024;
        H5Pset_chunk(dcpl, rank, chunk);
        if (chunked_f32)
            H5Pset_fletcher32(dcpl);
    }
    hid_t ds = sp < 0 ? -1 : H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (ds >= 0) {
        if (buf && total > 0)
            H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
        H5Dclose(ds);
    }
    H5Pclose(dcpl);
    if (sp >= 0)
        H5Sclose(sp);
}

void fz_h5_dataset(fz_h5 *h, hid_t loc, const char *name, hid_t type, size_t esize, size_t n, size_t m,
                   const void *data, int chunked_f32)
{
    unsigned o = fz_h5_op(h, name);
    if (!data && o != FZ_OP_MISSING)
        o = FZ_OP_VALID; /* rows without data: only present or absent */
    size_t w = m ? m : 1, total = n * w;
    hsize_t dims[2] = {n, m};
    int rank = m ? 2 : 1;
    void *buf = NULL;
    switch (o) {
    case FZ_OP_MISSING: return;
    case FZ_OP_VALUE:
    case FZ_OP_VALUES:
        buf = malloc(total * esize + 1);
        if (!buf)
            return;
        memcpy(buf, data, total * esize);
        for (unsigned k = o == FZ_OP_VALUE ? 1 : fz_u8(h->c) % 8 + 1; k-- && total;)
            { size_t at = fz_u8(h->c) % total; set_hostile(h->c, type, buf, at); }
        put_ds(loc, name, type, rank, dims, buf, chunked_f32);
        free(buf);
        return;
    case FZ_OP_COUNT: {
        if (m && fz_u8(h->c) & 1) {
            unsigned k = fz_u8(h->c) % 4;
            dims[1] = k == 0 ? m - 1 : m + k; /* m - 1, m + 1, m + 2 or m + 3 columns */
        } else
            dims[0] = hostile_count(h->c, n);
        size_t want = (size_t)dims[0] * (size_t)(m ? dims[1] : 1);
        if (dims[0] <= 65536 && want * esize <= (64u << 20)) { /* small: real rows (data, then zeros) */
            buf = calloc(want + 1, esize);
            if (!buf)
                return;
            memcpy(buf, data, (want < total ? want : total) * esize);
        }
        put_ds(loc, name, type, rank, dims, buf, chunked_f32);
        free(buf);
        return;
    }
    case FZ_OP_TYPE: { /* double <-> int, small ints -> double */
        int to_int = H5Tequal(type, H5T_NATIVE_DOUBLE) > 0;
        buf = malloc(total * 8 + 1);
        if (!buf)
            return;
        for (size_t k = 0; k < total; k++) {
            if (to_int) {
                double v = ((const double *)data)[k];
                ((int *)buf)[k] = isfinite(v) && fabs(v) < 1e9 ? (int)v : 0;
            } else if (H5Tequal(type, H5T_NATIVE_INT) > 0) {
                ((double *)buf)[k] = ((const int *)data)[k] + 0.25 * (fz_u8(h->c) & 1);
            } else {
                ((double *)buf)[k] = ((const unsigned char *)data)[k];
            }
        }
        put_ds(loc, name, to_int ? H5T_NATIVE_INT : H5T_NATIVE_DOUBLE, rank, dims, buf, chunked_f32);
        free(buf);
        return;
    }
    case FZ_OP_RANK:
        if (m) {
            dims[0] = total;
            put_ds(loc, name, type, 1, dims, data, chunked_f32);
        } else {
            dims[1] = 1;
            put_ds(loc, name, type, 2, dims, data, chunked_f32);
        }
        return;
    case FZ_OP_STRING:
        put_str_attr(loc, ".", "x", 1, H5T_STR_NULLTERM, 1); /* harmless clutter on the group */
        H5LTmake_dataset_string(loc, name, "1 2 3");
        return;
    }
    put_ds(loc, name, type, rank, dims, data, chunked_f32);
}

void fz_h5_string_dataset(fz_h5 *h, hid_t loc, const char *name, const char *text)
{
    unsigned o = fz_h5_op(h, name);
    switch (o) {
    case FZ_OP_MISSING: return;
    case FZ_OP_VALUE:
    case FZ_OP_VALUES: { /* fuzz bytes, NUL-padded or not */
        char buf[256];
        size_t len = fz_u8(h->c) % sizeof buf;
        for (size_t k = 0; k < len; k++)
            buf[k] = (char)fz_u8(h->c);
        hid_t t = str_type(len, o == FZ_OP_VALUE ? H5T_STR_NULLPAD : H5T_STR_NULLTERM);
        hid_t sp = H5Screate(H5S_SCALAR);
        hid_t ds = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (ds >= 0) {
            if (len)
                H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
            H5Dclose(ds);
        }
        H5Sclose(sp);
        H5Tclose(t);
        return;
    }
    case FZ_OP_COUNT: { /* an array of strings, or a huge declared string without data */
        size_t len = strlen(text);
        hsize_t d = 2 + fz_u8(h->c) % 3;
        int huge = fz_u8(h->c) & 1;
        hid_t t = str_type(huge ? (size_t)1 << 30 : len + 1, H5T_STR_NULLTERM);
        char *buf = huge ? NULL : calloc(d, len + 1);
        for (hsize_t k = 0; buf && k < d; k++)
            memcpy(buf + k * (len + 1), text, len);
        hid_t sp = H5Screate_simple(1, &d, NULL);
        hid_t ds = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (ds >= 0) {
            if (buf)
                H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
            H5Dclose(ds);
        }
        H5Sclose(sp);
        H5Tclose(t);
        free(buf);
        return;
    }
    case FZ_OP_TYPE:
    case FZ_OP_RANK: {
        int v[2] = {1, 2};
        hsize_t d = 2;
        put_ds(loc, name, H5T_NATIVE_INT, 1, &d, v, 0);
        return;
    }
    case FZ_OP_STRING: { /* variable-length */
        hid_t t = H5Tcopy(H5T_C_S1);
        H5Tset_size(t, H5T_VARIABLE);
        hid_t sp = H5Screate(H5S_SCALAR);
        hid_t ds = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (ds >= 0) {
            H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text);
            H5Dclose(ds);
        }
        H5Sclose(sp);
        H5Tclose(t);
        return;
    }
    }
    H5LTmake_dataset_string(loc, name, text);
}

int fz_write_file(const char *dir, const char *name, const void *p, size_t n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    size_t w = fwrite(p, 1, n, f);
    return fclose(f) || w != n ? -1 : 0;
}

/* Every harness: an allocation above 256 MiB is an error.  The inputs are files of a few kB,
 * so a reader asking for more allocated from a count it had not checked against the file
 * (libFuzzer's own -malloc_limit_mb does not see these with clang 14's runtime). */
const char *__asan_default_options(void);
const char *__asan_default_options(void)
{
    return "max_allocation_size_mb=256:allocator_may_return_null=0:detect_leaks=1";
}

size_t fz_trace_pos(const fz_h5 *h, const char *name, int nth)
{
    for (int k = 0; h->trace && k < h->trace->n; k++)
        if (!strcmp(h->trace->e[k].name, name) && nth-- == 0)
            return h->trace->e[k].pos;
    fprintf(stderr, "fuzz: no item '%s' in the input encoding\n", name);
    exit(2);
}
