/* fuzz_ckpt.c - structure-aware libFuzzer harness for the checkpoint reader, ckpt_read()
 * (solver/ckpt.c; schema at the top of solver/ckpt.h).
 *
 * Like fuzz_model.c: the input decides what the checkpoint holds, the harness writes it
 * through the raw HDF5 API (datasets chunked with Fletcher32, as ckpt_write makes them) and
 * ckpt_read() reads it from /dev/shm.  This file includes solver/ckpt.c itself, so that it
 * computes the record hash with the product's own rec_hash() and the /state table FIELDS:
 * inputs with a valid hash reach what lies below the hash check, and a change of the hash
 * or of the schema cannot leave the harness testing only the first check (an unspoilt file
 * must be read back, equal to what was written).
 * Input encoding (bytes past the end read as 0: a valid checkpoint):
 *   byte 0      bit 0: 3-D; bit 1: "huge": the attribute np claims HUGE[byte 4 % 4] particles
 *               and the particle datasets have that many rows but no data
 *   bytes 1-3   np (% 9), nprobe (% 4), nsamples (% 5)
 *   byte 4      the huge count's index
 *   byte 5      k: then k times (array, index, hostile value) changed BEFORE the record hash
 *               is computed, so the file verifies (type codes, ids, positions, ...)
 *   then        one op byte per attribute / dataset / group in write order (fuzzlib.h), the
 *               record hash last (op 0: the valid hash).
 * Invariants: ckpt_read fails with MF_EIO / MF_EINPUT and a one-line message, or returns
 * sizes in range with every array present and holding what the file holds; no HDF5
 * identifier stays open; no allocation beyond -malloc_limit_mb (run.sh): a checkpoint of a
 * few kB claiming 10^8 particles must be refused before it is allocated.
 * FUZZ_STRICT=1 in the environment adds the content checks ckpt_read does not make today
 * (type codes 0..3, ids a permutation of 0..np-1, finite positions, dim 2 or 3; see the
 * report in tests/fuzz/README.md); they are off in the smoke test.
 * `fuzz_ckpt --make-seeds DIR` writes the seed corpus. */
/* the product reads checkpoints through a seal over all their bytes (ckpt.h), which files written
 * through the raw HDF5 API do not carry: this harness reads them unsealed, the seal itself is
 * tested by tests/test_restart.sh's damaged checkpoints and fuzz_h5bytes */
#define FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION 1
#include "../../solver/ckpt.c"

#include <math.h>

#include "fuzzlib.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

#define MAXP 8
#define MAXPR 3
#define MAXS 4

static const int HUGE[4] = {1000000, 100000000, 700000000, 1000000000};

typedef struct gen {
    ckpt_ident id;
    ckpt_state st;
    int dim, np, nescaped, nprobe, nsamples, huge;
    double x[MAXP][3], v[MAXP][3], p[MAXP], X0[MAXP][3], xb[MAXP][3];
    signed char type[MAXP];
    unsigned char need[MAXP];
    int pid[MAXP], sid[MAXP];
    double time[MAXS], val[MAXS * MAXPR]; /* [nsamples][nprobe], packed */
} gen;

static const char *SPEC_TEXT = "[case]\nname = fz\ndim = 2\n[time]\nend = 1\n";

static void make_gen(fz *c, gen *g)
{
    memset(g, 0, sizeof *g);
    unsigned b0 = fz_u8(c);
    g->dim = b0 & 1 ? 3 : 2;
    g->huge = (b0 >> 1) & 1;
    g->np = (int)(fz_u8(c) % (MAXP + 1));
    g->nprobe = (int)(fz_u8(c) % (MAXPR + 1));
    g->nsamples = (int)(fz_u8(c) % (MAXS + 1));
    unsigned hsel = fz_u8(c) % 4;
    snprintf(g->id.case_name, sizeof g->id.case_name, "fz");
    snprintf(g->id.model, sizeof g->id.model, "/nonexistent/fz-model.h5");
    g->id.model_hash = 0x0123456789abcdefULL;
    g->id.spec_hash = ckpt_spec_hash(SPEC_TEXT);
    for (size_t k = 0; k < sizeof FIELDS / sizeof *FIELDS; k++) {
        char *p = (char *)&g->st + FIELDS[k].off;
        if (FIELDS[k].kind == 'd')
            *(double *)p = 0.125 * (double)(k + 1);
        else if (FIELDS[k].kind == 'i')
            *(int *)p = (int)k;
        else
            *(long long *)p = 1000 + (long long)k;
    }
    for (int i = 0; i < g->np; i++) {
        for (int a = 0; a < 3; a++) {
            g->x[i][a] = a < g->dim ? 0.1 * i + 0.01 * a : 0;
            g->v[i][a] = a < g->dim ? -0.5 * a : 0;
            g->X0[i][a] = g->xb[i][a] = g->x[i][a];
        }
        g->p[i] = 100.0 * i;
        g->type[i] = (signed char)(i % 3);
        g->need[i] = (unsigned char)(i & 1);
        g->pid[i] = g->np - 1 - i;
        g->sid[i] = -1;
    }
    for (int k = 0; k < g->nsamples; k++) {
        g->time[k] = 0.01 * k;
        for (int j = 0; j < g->nprobe; j++)
            g->val[k * g->nprobe + j] = k * 10.0 + j;
    }
    if (g->huge)
        g->np = HUGE[hsel];
    /* hostile values that the record hash will cover */
    int np = g->np < MAXP ? g->np : MAXP;
    for (unsigned n = fz_u8(c) % 8; n--;) {
        unsigned which = fz_u8(c) % 10, i = fz_u8(c);
        if (which >= 2 && !np)
            continue;
        i %= (unsigned)(np ? np : 1);
        switch (which) {
        case 0: g->nescaped = fz_hostile_int(c); break;
        case 1: {
            size_t k = fz_u8(c) % (sizeof FIELDS / sizeof *FIELDS);
            char *p = (char *)&g->st + FIELDS[k].off;
            if (FIELDS[k].kind == 'd')
                *(double *)p = fz_hostile_double(c);
            else if (FIELDS[k].kind == 'i')
                *(int *)p = fz_hostile_int(c);
            else
                *(long long *)p = (long long)fz_u64(c);
            break;
        }
        case 2: { unsigned a = fz_u8(c) % 3; g->x[i][a] = fz_hostile_double(c); break; }
        case 3: { unsigned a = fz_u8(c) % 3; g->v[i][a] = fz_hostile_double(c); break; }
        case 4: { unsigned a = fz_u8(c) % 3; g->X0[i][a] = fz_hostile_double(c); break; }
        case 5: g->type[i] = (signed char)fz_u8(c); break;
        case 6: g->need[i] = (unsigned char)fz_u8(c); break;
        case 7: g->pid[i] = fz_hostile_int(c); break;
        case 8: g->sid[i] = fz_hostile_int(c); break;
        default: g->p[i] = fz_hostile_double(c); break;
        }
    }
}

static uint64_t gen_hash(const gen *g)
{
    rec r = {.id = &g->id, .st = &g->st, .dim = g->dim, .np = g->np, .nescaped = g->nescaped, .nprobe = g->nprobe,
             .nsamples = g->nsamples, .x = &g->x[0][0], .v = &g->v[0][0], .p = g->p, .X0 = &g->X0[0][0],
             .xb = &g->xb[0][0], .type = g->type, .need = g->need, .pid = g->pid, .sid = g->sid, .time = g->time,
             .val = g->val, .spec = SPEC_TEXT, .ver = CKPT_SCHEMA_VERSION};
    return rec_hash(&r);
}

static void hex_attr(fz_h5 *h, hid_t f, const char *name, unsigned long long v)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%016llx", v);
    fz_h5_attr_string(h, f, name, buf);
}

static const char *build(gen *g, fz_h5 *h)
{
    hid_t f = fz_h5_create();
    if (f < 0)
        return NULL;
    h->spoilt += g->huge;
    int ver = CKPT_SCHEMA_VERSION;
    fz_h5_attr_string(h, f, "schema", CKPT_SCHEMA);
    fz_h5_attr_int(h, f, "schema_version", &ver, 1);
    fz_h5_attr_string(h, f, "mpsfem_version", MPSFEM_VERSION);
    fz_h5_attr_string(h, f, "case", g->id.case_name);
    fz_h5_attr_string(h, f, "model", g->id.model);
    hex_attr(h, f, "model_hash", g->id.model_hash);
    hex_attr(h, f, "spec_hash", g->id.spec_hash);
    int sizes[] = {g->dim, g->np, g->nprobe, g->nsamples};
    const char *snames[] = {"dim", "np", "nprobe", "nsamples"};
    for (int k = 0; k < 4; k++)
        fz_h5_attr_int(h, f, snames[k], &sizes[k], 1);
    fz_h5_string_dataset(h, f, "spec", SPEC_TEXT);
    hid_t gs = fz_h5_group(h, f, "state");
    if (gs >= 0) {
        for (size_t k = 0; k < sizeof FIELDS / sizeof *FIELDS; k++) {
            const char *p = (const char *)&g->st + FIELDS[k].off;
            if (FIELDS[k].kind == 'd') {
                fz_h5_attr_double(h, gs, FIELDS[k].name, (const double *)p, 1);
            } else if (FIELDS[k].kind == 'i') {
                fz_h5_attr_int(h, gs, FIELDS[k].name, (const int *)p, 1);
            } else if (fz_h5_op(h, FIELDS[k].name) == FZ_OP_VALID) { /* long long: valid, or missing */
                long long v;
                memcpy(&v, p, sizeof v);
                H5LTset_attribute_long_long(gs, ".", FIELDS[k].name, &v, 1);
            }
        }
        fz_h5_attr_int(h, gs, "nescaped", &g->nescaped, 1);
        fz_h5_group_close(gs);
    }
    hid_t gp = fz_h5_group(h, f, "particles");
    if (gp >= 0) {
        size_t n = (size_t)g->np;
        int d = !g->huge; /* huge: rows without data */
        fz_h5_dataset(h, gp, "position", H5T_NATIVE_DOUBLE, 8, n, 3, d ? g->x : NULL, 1);
        fz_h5_dataset(h, gp, "velocity", H5T_NATIVE_DOUBLE, 8, n, 3, d ? g->v : NULL, 1);
        fz_h5_dataset(h, gp, "pressure", H5T_NATIVE_DOUBLE, 8, n, 0, d ? g->p : NULL, 1);
        fz_h5_dataset(h, gp, "X0", H5T_NATIVE_DOUBLE, 8, n, 3, d ? g->X0 : NULL, 1);
        fz_h5_dataset(h, gp, "xb", H5T_NATIVE_DOUBLE, 8, n, 3, d ? g->xb : NULL, 1);
        fz_h5_dataset(h, gp, "type", H5T_NATIVE_SCHAR, 1, n, 0, d ? g->type : NULL, 1);
        fz_h5_dataset(h, gp, "need", H5T_NATIVE_UCHAR, 1, n, 0, d ? g->need : NULL, 1);
        fz_h5_dataset(h, gp, "id", H5T_NATIVE_INT, 4, n, 0, d ? g->pid : NULL, 1);
        fz_h5_dataset(h, gp, "sid", H5T_NATIVE_INT, 4, n, 0, d ? g->sid : NULL, 1);
        fz_h5_group_close(gp);
    }
    hid_t gr = fz_h5_group(h, f, "probes");
    if (gr >= 0) {
        fz_h5_dataset(h, gr, "time", H5T_NATIVE_DOUBLE, 8, (size_t)g->nsamples, 0, g->time, 1);
        if (g->nprobe) {
            fz_h5_dataset(h, gr, "values", H5T_NATIVE_DOUBLE, 8, (size_t)g->nsamples, (size_t)g->nprobe, g->val, 1);
        } else if (fz_h5_op(h, "values") == FZ_OP_VALID) { /* [nsamples][0], as ckpt_write makes it */
            hsize_t dims[2] = {(hsize_t)g->nsamples, 0};
            hid_t sp = H5Screate_simple(2, dims, NULL);
            hid_t ds = H5Dcreate2(gr, "values", H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            if (ds >= 0)
                H5Dclose(ds);
            H5Sclose(sp);
        }
        fz_h5_group_close(gr);
    }
    unsigned long long hash = g->huge ? 0x1234 : gen_hash(g);
    hex_attr(h, f, "record_hash", hash);
    return fz_h5_image(f, "ckpt");
}

static void check_ckpt(const ckpt_data *d, const gen *g, int strict)
{
    FZ_ASSERT(d->np >= 0 && d->nprobe >= 0 && d->nsamples >= 0 && d->dim >= 0, "negative sizes");
    FZ_ASSERT(d->np == g->np && d->nprobe == g->nprobe && d->nsamples == g->nsamples,
              "sizes %d/%d/%d, the file holds %d/%d/%d", d->np, d->nprobe, d->nsamples, g->np, g->nprobe, g->nsamples);
    FZ_ASSERT(d->x && d->v && d->p && d->X0 && d->xb && d->type && d->need && d->pid && d->sid && d->time && d->val &&
                  d->spec,
              "arrays missing");
    FZ_ASSERT(memchr(d->id.case_name, '\0', sizeof d->id.case_name) && memchr(d->id.model, '\0', sizeof d->id.model),
              "identity strings not terminated");
    size_t np = (size_t)d->np;
    FZ_ASSERT(!memcmp(d->x, g->x, 3 * np * sizeof(double)) && !memcmp(d->type, g->type, np) &&
                  !memcmp(d->pid, g->pid, np * sizeof(int)) && !memcmp(d->sid, g->sid, np * sizeof(int)),
              "particle arrays differ from the file's");
    if (!strict)
        return;
    FZ_ASSERT(d->dim == 2 || d->dim == 3, "strict: dim %d", d->dim);
    FZ_ASSERT(d->nescaped >= 0 && d->nescaped <= d->np, "strict: %d escaped of %d", d->nescaped, d->np);
    char *seen = calloc(np + 1, 1);
    FZ_ASSERT(seen, "out of memory");
    for (size_t i = 0; i < np; i++) {
        FZ_ASSERT(d->type[i] >= 0 && d->type[i] <= PT_ESCAPED, "strict: particle %zu has type %d", i, d->type[i]);
        FZ_ASSERT(d->pid[i] >= 0 && (size_t)d->pid[i] < np && !seen[d->pid[i]], "strict: particle %zu has id %d", i,
                  d->pid[i]);
        seen[d->pid[i]] = 1;
        FZ_ASSERT(d->sid[i] >= -1, "strict: particle %zu has structure %d", i, d->sid[i]);
        for (int a = 0; a < 3; a++)
            FZ_ASSERT(isfinite(d->x[3 * i + a]) && isfinite(d->X0[3 * i + a]), "strict: particle %zu not finite", i);
    }
    free(seen);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz c = {data, size, 0};
    fz_h5 h = {.c = &c};
    static gen g;
    make_gen(&c, &g);
    const char *path = build(&g, &h);
    if (!path)
        return 0;
    FZ_ASSERT(fz_h5_open_ids() == 0, "the harness left %ld HDF5 identifiers open", fz_h5_open_ids());
    ckpt_data d;
    mf_err e;
    mf_err_clear(&e);
    mf_status st = ckpt_read(path, &d, &e);
    fz_check_err(st, &e, 1u << MF_OK | 1u << MF_EINPUT | 1u << MF_EIO, "ckpt_read");
    unlink(path);
    if (getenv("FUZZ_VERBOSE"))
        fprintf(stderr, "ckpt_read: status %d, %d spoilt: %s\n", (int)st, h.spoilt, e.msg);
    FZ_ASSERT(fz_h5_open_ids() == 0, "ckpt_read left %ld HDF5 identifiers open (status %d: %s)", fz_h5_open_ids(),
              (int)st, e.msg);
    if (st == MF_OK)
        check_ckpt(&d, &g, getenv("FUZZ_STRICT") && atoi(getenv("FUZZ_STRICT")));
    if (h.spoilt == 0)
        FZ_ASSERT(st == MF_OK, "ckpt_read refused a valid checkpoint: %s", e.msg);
    ckpt_data_release(&d);
    return 0;
}

/* `fuzz_ckpt --make-seeds DIR`: valid checkpoints of several sizes (all ops 0). */
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    if (*argc < 3 || strcmp((*argv)[1], "--make-seeds"))
        return 0;
    static const uint8_t heads[][8] = {
        {0, 0, 0, 0}, {0, 4, 2, 3}, {1, 8, 3, 4}, {0, 3, 0, 2}, {1, 1, 1, 1}, {0, 8, 0, 0},
        {0, 6, 2, 2, 0, 2, 5, 0}, /* a hostile type code under a valid hash */
    };
    for (size_t k = 0; k < sizeof heads / sizeof *heads; k++) {
        uint8_t buf[1024] = {0};
        memcpy(buf, heads[k], sizeof heads[k]);
        /* as long as the decode reads: a one-byte mutation lands on an op byte or a size */
        static gen g;
        fz c = {buf, sizeof buf, 0};
        fz_h5 h = {.c = &c};
        make_gen(&c, &g);
        const char *path = build(&g, &h);
        if (path)
            unlink(path);
        char name[32];
        snprintf(name, sizeof name, "seed%02zu", k);
        if (fz_write_file((*argv)[2], name, buf, c.i)) {
            fprintf(stderr, "cannot write %s/%s\n", (*argv)[2], name);
            exit(3);
        }
    }
    exit(0);
}
