/* fuzz_model.c - structure-aware libFuzzer harness for the model reader, model_read()
 * (common/model.c; schema at the top of common/model.h).
 *
 * Byte-mutating an HDF5 file mostly exercises libhdf5's own parser (fuzz_h5bytes.c does a
 * little of that).  Here the input decides what the file holds and the harness writes it
 * through the raw HDF5 API into an in-memory file (fuzzlib.c), then model_read() reads it
 * from /dev/shm.  Input encoding (every byte past the end reads as 0, so a short input
 * decodes to a valid model):
 *   byte 0      bit 0: 3-D (else 2-D); bit 1: "huge": the header claims HUGE[byte 5 % 4]
 *               fluid particles and the particle datasets have that many rows but no data
 *   bytes 1-3   fluid, wall, dummy particles (each % 9)
 *   byte 4      structures (% 4)
 *   byte 5      the huge count's index
 *   then        per structure: nu - 1 (% 3), nv - 1 (% 3, 3-D only)
 *   then        one op byte per attribute, dataset and group in write order (fuzzlib.h:
 *               0 valid, else missing / hostile value / wrong count / wrong type / wrong
 *               rank / string), each followed by the bytes that op consumes; the structure
 *               groups' names take an op byte too (0: "s<i>", else long or odd names).
 * Invariants checked (check_model):
 *   - model_read fails with MF_EINPUT or MF_EIO and a one-line message, or returns a model
 *     whose fields agree: counts >= 0 and np = nfluid + nwall + ndummy, arrays present, type
 *     codes 0..2 in the header's numbers, structure indices -1..nstruct-1, finite positions
 *     and sizes, structure axes in range and distinct, mesh sizes matching nu/nv, element
 *     node indices in range, structure names non-empty and distinct;
 *   - a file no op spoilt is read back, equal to what was written (so the harness cannot
 *     decay into testing only the first check: a schema change or a record hash it does not
 *     compute makes every input fail this, and the smoke test fails);
 *   - no HDF5 identifier stays open after model_read (a leak on an error path);
 *   - no allocation beyond libFuzzer's -malloc_limit_mb (run.sh): a file of a few kB must
 *     not make the reader allocate gigabytes.
 * `fuzz_model --make-seeds DIR` writes the seed corpus (valid models of several shapes).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzzlib.h"
#include "model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

#define MAXP 24
#define MAXS 3
#define MAXN 16 /* nodes of a structure: (3 + 1) * (3 + 1) */

static const int HUGE[4] = {1000000, 100000000, 700000000, 2147483647};

/* The valid model the header describes (small fixed-size arrays). */
typedef struct gen {
    int dim, nfluid, nwall, ndummy, np, nstruct, huge;
    double x[MAXP][3];
    signed char type[MAXP];
    int sid[MAXP];
    struct {
        char name[128];
        int ints[9]; /* index kind axis uaxis vaxis normal_sign nu nv initial */
        double dbl[10], origin[3];
        int edge[4], nedges, nnodes, nelem, nvert;
        double node[MAXN][3];
        int elem[9][4];
    } st[MAXS];
} gen;

static void make_gen(fz *c, gen *g)
{
    memset(g, 0, sizeof *g);
    unsigned b0 = fz_u8(c);
    g->dim = b0 & 1 ? 3 : 2;
    g->huge = (b0 >> 1) & 1;
    g->nfluid = (int)(fz_u8(c) % 9);
    g->nwall = (int)(fz_u8(c) % 9);
    g->ndummy = (int)(fz_u8(c) % 9);
    g->nstruct = (int)(fz_u8(c) % 4);
    unsigned hsel = fz_u8(c) % 4;
    if (g->huge)
        g->nfluid = HUGE[hsel] - g->nwall - g->ndummy;
    g->np = g->huge ? HUGE[hsel] : g->nfluid + g->nwall + g->ndummy;
    for (int i = 0; i < MAXP && i < g->np; i++) {
        g->x[i][0] = 0.05 + 0.1 * (i % 10);
        g->x[i][1] = 0.05 + 0.1 * (i / 10);
        g->x[i][2] = g->dim == 3 ? 0.05 * (i % 3) : 0;
        g->type[i] = i < g->nfluid ? PT_FLUID : i < g->nfluid + g->nwall ? PT_WALL : PT_DUMMY;
        g->sid[i] = g->type[i] == PT_FLUID || !g->nstruct ? -1 : i % g->nstruct;
    }
    for (int s = 0; s < g->nstruct; s++) {
        int nu = 1 + (int)(fz_u8(c) % 3), nv = g->dim == 3 ? 1 + (int)(fz_u8(c) % 3) : 0;
        snprintf(g->st[s].name, sizeof g->st[s].name, "s%d", s);
        int ints[9] = {s, s % 2, 0, 1, g->dim == 3 ? 2 : -1, -1, nu, nv, s % 2};
        double dbl[10] = {0.5, g->dim == 3 ? 0.4 : 0, 0.004, 2e7, 0.3, 1800, 0.0128, 5e-7, 0.5 / nu, 10.0 * s};
        memcpy(g->st[s].ints, ints, sizeof ints);
        memcpy(g->st[s].dbl, dbl, sizeof dbl);
        g->st[s].origin[0] = 0.1 * s;
        g->st[s].nedges = 2 * (g->dim - 1);
        g->st[s].nvert = g->dim == 3 ? 4 : 2;
        g->st[s].nnodes = g->dim == 3 ? (nu + 1) * (nv + 1) : nu + 1;
        g->st[s].nelem = g->dim == 3 ? nu * nv : nu;
        for (int k = 0; k < g->st[s].nnodes; k++) {
            int iu = g->dim == 3 ? k % (nu + 1) : k, iv = g->dim == 3 ? k / (nu + 1) : 0;
            g->st[s].node[k][0] = g->st[s].origin[0];
            g->st[s].node[k][1] = 0.5 * iu / nu;
            g->st[s].node[k][2] = g->dim == 3 ? 0.4 * iv / nv : 0;
        }
        for (int k = 0; k < g->st[s].nelem; k++) {
            if (g->dim == 3) {
                int iu = k % nu, iv = k / nu, n0 = iv * (nu + 1) + iu;
                int q[4] = {n0, n0 + 1, n0 + nu + 2, n0 + nu + 1};
                memcpy(g->st[s].elem[k], q, sizeof q);
            } else {
                g->st[s].elem[k][0] = k;
                g->st[s].elem[k][1] = k + 1;
            }
        }
    }
}

/* The product's model files carry a seal over all their bytes and two hashes over their values
 * (model.h): files written through the raw HDF5 API by this harness carry neither, and reach the
 * checks below them because fuzz_model links model.c built with
 * FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION (fuzz.mk), which skips exactly those.  The seal and
 * the hashes are tested by tests/test_model_integrity.sh and tests/unit_model.c. */
static void seal(hid_t f, fz_h5 *h)
{
    (void)f;
    (void)h;
}

static const char *SPEC_TEXT = "[case]\nname = fz\ndim = 2\n";

/* Write the file the input describes; returns its path or NULL. */
static const char *build(fz *c, gen *g, fz_h5 *h)
{
    hid_t f = fz_h5_create();
    if (f < 0)
        return NULL;
    h->spoilt += g->huge;
    int ver = MODEL_SCHEMA_VERSION, roof = 0, ncell[3] = {10, 5, g->dim == 3 ? 4 : 0};
    double l0 = 0.1, tank[3] = {1, 0.5, g->dim == 3 ? 0.4 : 0}, origin[3] = {-0.35, -0.35, g->dim == 3 ? -0.55 : 0},
           wall_height = 0.5;
    fz_h5_attr_string(h, f, "schema", "mpsfem-model");
    fz_h5_attr_int(h, f, "schema_version", &ver, 1);
    fz_h5_attr_string(h, f, "mpsfem_version", MPSFEM_VERSION);
    fz_h5_attr_int(h, f, "dim", &g->dim, 1);
    fz_h5_attr_double(h, f, "spacing", &l0, 1);
    fz_h5_attr_double(h, f, "tank_size", tank, 3);
    fz_h5_attr_double(h, f, "tank_effective", tank, 3);
    fz_h5_attr_double(h, f, "lattice_origin", origin, 3);
    fz_h5_attr_double(h, f, "wall_height", &wall_height, 1);
    fz_h5_attr_int(h, f, "ncell", ncell, 3);
    fz_h5_attr_int(h, f, "roof", &roof, 1);
    fz_h5_attr_int(h, f, "nfluid", &g->nfluid, 1);
    fz_h5_attr_int(h, f, "nwall", &g->nwall, 1);
    fz_h5_attr_int(h, f, "ndummy", &g->ndummy, 1);
    fz_h5_string_dataset(h, f, "spec", SPEC_TEXT);
    hid_t g1 = fz_h5_group(h, f, "particles");
    if (g1 >= 0) {
        if (g->huge) { /* rows without data: the extent the header claims, nothing stored */
            size_t n = (size_t)g->np;
            fz_h5_dataset(h, g1, "position", H5T_NATIVE_DOUBLE, 8, n, 3, NULL, 0);
            fz_h5_dataset(h, g1, "type", H5T_NATIVE_SCHAR, 1, n, 0, NULL, 0);
            fz_h5_dataset(h, g1, "structure", H5T_NATIVE_INT, 4, n, 0, NULL, 0);
        } else {
            size_t n = (size_t)g->np;
            fz_h5_dataset(h, g1, "position", H5T_NATIVE_DOUBLE, 8, n, 3, g->x, 0);
            fz_h5_dataset(h, g1, "type", H5T_NATIVE_SCHAR, 1, n, 0, g->type, 0);
            fz_h5_dataset(h, g1, "structure", H5T_NATIVE_INT, 4, n, 0, g->sid, 0);
        }
        fz_h5_group_close(g1);
    }
    hid_t g2 = fz_h5_group(h, f, "structures");
    static const char *inames[] = {"index", "kind", "axis", "uaxis", "vaxis", "normal_sign", "nu", "nv", "initial"};
    static const char *dnames[] = {"lu", "lv", "thickness", "youngs_modulus", "poisson", "density", "rayleigh_a1",
                                   "rayleigh_a2", "element_size", "load_pressure"};
    for (int s = 0; g2 >= 0 && s < g->nstruct; s++) {
        unsigned nop = fz_h5_op(h, "structure name");
        if (nop) { /* odd names: long (63, 64, 100 characters sharing a prefix), spaces, dots */
            static const char *odd[] = {"a b", ".", "s0", "x.y", "0"};
            if (nop <= 3) {
                size_t len = nop == 1 ? 63 : nop == 2 ? 64 : 100;
                memset(g->st[s].name, 'n', len);
                g->st[s].name[len] = '\0';
                g->st[s].name[len - 1] = (char)('0' + s);
            } else {
                snprintf(g->st[s].name, sizeof g->st[s].name, "%s", odd[fz_u8(c) % 5]);
            }
        }
        hid_t gs = fz_h5_group(h, g2, g->st[s].name);
        if (gs < 0)
            continue;
        for (int k = 0; k < 9; k++)
            fz_h5_attr_int(h, gs, inames[k], &g->st[s].ints[k], 1);
        for (int k = 0; k < 10; k++)
            fz_h5_attr_double(h, gs, dnames[k], &g->st[s].dbl[k], 1);
        fz_h5_attr_double(h, gs, "origin", g->st[s].origin, 3);
        fz_h5_attr_int(h, gs, "edges", g->st[s].edge, (size_t)g->st[s].nedges);
        double node[MAXN][3];
        int elem[9 * 4];
        memcpy(node, g->st[s].node, sizeof node);
        for (int k = 0; k < g->st[s].nelem; k++)
            memcpy(elem + k * g->st[s].nvert, g->st[s].elem[k], (size_t)g->st[s].nvert * sizeof(int));
        fz_h5_dataset(h, gs, "nodes", H5T_NATIVE_DOUBLE, 8, (size_t)g->st[s].nnodes, 3, node, 0);
        fz_h5_dataset(h, gs, "elements", H5T_NATIVE_INT, 4, (size_t)g->st[s].nelem, (size_t)g->st[s].nvert, elem, 0);
        fz_h5_group_close(gs);
    }
    fz_h5_group_close(g2);
    seal(f, h);
    return fz_h5_image(f, "model");
}

/* An unspoilt file reads back as written. */
static void check_same(const mf_model *m, const gen *g)
{
    FZ_ASSERT(m->dim == g->dim && m->np == g->np && m->nfluid == g->nfluid && m->nstruct == g->nstruct,
              "read back another model (dim %d, np %d, %d structures)", m->dim, m->np, m->nstruct);
    FZ_ASSERT(!strcmp(m->spec_text, SPEC_TEXT), "spec text differs");
    for (int i = 0; i < g->np; i++)
        FZ_ASSERT(!memcmp(&m->x[3 * i], g->x[i], sizeof g->x[i]) && m->type[i] == g->type[i] && m->sid[i] == g->sid[i],
                  "particle %d differs", i);
    for (int s = 0; s < g->nstruct; s++) {
        const model_structure *p = &m->st[s];
        FZ_ASSERT(!strcmp(p->name, g->st[s].name) && p->nu == g->st[s].ints[6] && p->nv == g->st[s].ints[7] &&
                      p->thickness == g->st[s].dbl[2],
                  "structure %d differs", s);
        for (int k = 0; k < p->nnodes; k++)
            FZ_ASSERT(!memcmp(&p->node[3 * k], g->st[s].node[k], 3 * sizeof(double)), "structure %d node %d", s, k);
        for (int k = 0; k < p->nelem; k++)
            FZ_ASSERT(!memcmp(&p->elem[p->nvert * k], g->st[s].elem[k], (size_t)p->nvert * sizeof(int)),
                      "structure %d element %d", s, k);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz c = {data, size, 0};
    fz_h5 h = {.c = &c};
    static gen g;
    make_gen(&c, &g);
    const char *path = build(&c, &g, &h);
    if (!path)
        return 0;
    FZ_ASSERT(fz_h5_open_ids() == 0, "the harness left %ld HDF5 identifiers open", fz_h5_open_ids());
    mf_model m;
    mf_err e;
    mf_err_clear(&e);
    mf_status st = model_read(&m, path, &e);
    fz_check_err(st, &e, 1u << MF_OK | 1u << MF_EINPUT | 1u << MF_EIO, "model_read");
    unlink(path);
    if (getenv("FUZZ_VERBOSE"))
        fprintf(stderr, "model_read: status %d, %d spoilt: %s\n", (int)st, h.spoilt, e.msg);
    FZ_ASSERT(fz_h5_open_ids() == 0, "model_read left %ld HDF5 identifiers open (status %d: %s)", fz_h5_open_ids(),
              (int)st, e.msg);
    if (st == MF_OK)
        fz_check_model(&m);
    if (h.spoilt == 0) {
        FZ_ASSERT(st == MF_OK, "model_read refused a valid model: %s", e.msg);
        check_same(&m, &g);
    }
    model_release(&m);
    return 0;
}

/* Decode buf with tracing on (fills h->trace); returns the bytes the decode consumed. */
static size_t traced(const uint8_t *buf, size_t n, fz_h5 *h)
{
    static fz c;
    static gen g;
    c = (fz){buf, n, 0};
    static fz_trace t;
    t.n = 0;
    *h = (fz_h5){.c = &c, .trace = &t};
    make_gen(&c, &g);
    const char *path = build(&c, &g, h);
    if (path)
        unlink(path);
    return c.i;
}

static void put(const char *dir, const char *name, const uint8_t *buf, size_t n)
{
    if (fz_write_file(dir, name, buf, n)) {
        fprintf(stderr, "cannot write %s/%s\n", dir, name);
        exit(3);
    }
}

/* Valid models of several shapes (all ops 0), exactly as long as the decode reads, so that
 * a one-byte mutation lands on an op byte or a size. */
static void make_seeds(const char *dir)
{
    static const uint8_t heads[][16] = {
        {0, 4, 2, 2, 0},       {0, 8, 4, 4, 2, 0, 2},  {1, 6, 3, 3, 1, 0, 1, 2}, {1, 2, 8, 8, 3, 0, 0, 1, 2, 0, 1, 1},
        {0, 0, 0, 0, 1, 0, 2}, {0, 3, 0, 0, 0},        {1, 0, 4, 4, 2, 0, 2, 2, 0, 0}, {0, 4, 2, 2, 1, 0, 2},
    };
    for (size_t k = 0; k < sizeof heads / sizeof *heads; k++) {
        uint8_t buf[1024] = {0};
        static fz_h5 h;
        memcpy(buf, heads[k], sizeof heads[k]);
        size_t n = traced(buf, sizeof buf, &h);
        char name[32];
        snprintf(name, sizeof name, "seed%02zu", k);
        put(dir, name, buf, n);
    }
}

/* Inputs that break one check of model_read each (made from the encoding, not found by
 * fuzzing; each fails against the reader before the fix of validate() in model.c). */
typedef struct mod {
    const char *item;
    int nth;
    uint8_t bytes[4]; /* op and its payload, written at the item's op byte */
} mod;
static const struct {
    const char *file;
    uint8_t head[8];
    mod m[2];
} REGRESS[] = {
    {"elements-node-int-max", {0, 4, 2, 2, 1, 0, 2}, {{"elements", 0, {FZ_OP_VALUE, 1, 7}}}},
    {"elements-node-negative", {1, 4, 2, 2, 1, 0, 1, 1}, {{"elements", 0, {FZ_OP_VALUE, 3, 1}}}},
    {"sid-int-max", {0, 4, 2, 2, 1, 0, 0}, {{"structure", 0, {FZ_OP_VALUE, 5, 7}}}},
    {"sid-in-range-of-none", {0, 4, 2, 2, 0, 0}, {{"structure", 0, {FZ_OP_VALUE, 6, 2}}}},
    {"type-code-7", {0, 4, 2, 2, 0, 0}, {{"type", 0, {FZ_OP_VALUE, 0, 7}}}},
    {"type-counts-differ", {0, 4, 2, 2, 0, 0}, {{"type", 0, {FZ_OP_VALUE, 0, 1}}}},
    {"position-nan", {0, 4, 2, 2, 0, 0}, {{"position", 0, {FZ_OP_VALUE, 4, 250}}}},
    {"spacing-zero", {0, 4, 2, 2, 0, 0}, {{"spacing", 0, {FZ_OP_VALUE, 0, 0}}}},
    {"axis-int-max", {0, 4, 2, 2, 1, 0, 0}, {{"axis", 0, {FZ_OP_VALUE, 0, 7}}}},
    {"vaxis-in-2d", {0, 4, 2, 2, 1, 0, 0}, {{"vaxis", 0, {FZ_OP_VALUE, 0, 2}}}},
    {"nv-in-2d", {0, 4, 2, 2, 1, 0, 1}, {{"nv", 0, {FZ_OP_VALUE, 0, 4}}}},
    {"mesh-size-overflow", {1, 4, 2, 2, 1, 0, 0, 0}, {{"nu", 0, {FZ_OP_VALUE, 0, 14}}, {"nv", 0, {FZ_OP_VALUE, 0, 14}}}},
    {"np-int-overflow", {0, 4, 2, 2, 0, 0}, {{"nfluid", 0, {FZ_OP_VALUE, 0, 7}}}},
    {"lu-zero", {0, 4, 2, 2, 1, 0, 0}, {{"lu", 0, {FZ_OP_VALUE, 0, 0}}}},
    {"normal-sign-zero", {0, 4, 2, 2, 1, 0, 0}, {{"normal_sign", 0, {FZ_OP_VALUE, 0, 0}}}},
};

static void make_regress(const char *dir)
{
    for (size_t k = 0; k < sizeof REGRESS / sizeof *REGRESS; k++) {
        uint8_t buf[1024] = {0};
        static fz_h5 h;
        memcpy(buf, REGRESS[k].head, sizeof REGRESS[k].head);
        for (int j = 0; j < 2 && REGRESS[k].m[j].item; j++) {
            traced(buf, sizeof buf, &h); /* positions move once a payload is in */
            size_t at = fz_trace_pos(&h, REGRESS[k].m[j].item, REGRESS[k].m[j].nth);
            memmove(buf + at + 3, buf + at + 1, sizeof buf - at - 3);
            memcpy(buf + at, REGRESS[k].m[j].bytes, 3);
        }
        size_t n = traced(buf, sizeof buf, &h);
        put(dir, REGRESS[k].file, buf, n);
    }
}

/* `fuzz_model --make-seeds DIR`, `fuzz_model --make-regress DIR` (make fuzz-seeds). */
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    if (*argc < 3)
        return 0;
    if (!strcmp((*argv)[1], "--make-seeds"))
        make_seeds((*argv)[2]);
    else if (!strcmp((*argv)[1], "--make-regress"))
        make_regress((*argv)[2]);
    else
        return 0;
    exit(0);
}
