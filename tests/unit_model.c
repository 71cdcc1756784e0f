/* unit_model.c - the model file's integrity (schema 2, common/model.h), also run under
 * ASan/UBSan: the identity hash covers what changes a trajectory (spec, particles, structure
 * meshes, the motion table); the table-motion CSV is bound into the model and read back; damaged
 * copies (1-20 bytes changed at pseudo-random offsets, MPSFEM_FLIPS copies, 200 by default) are
 * each refused with a message naming the file, or read back identical to the original: never
 * different data, never a sanitizer report. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case.h"
#include "model.h"
#include "motion.h"
#include "mtable.h"
#include "pre_build.h"
#include "testlib.h"

static int build(const char *path, int nset, char **sets, mf_case *c, mf_model *m)
{
    spec s = {0};
    mf_err e;
    pre_report r;
    mf_err_clear(&e);
    memset(c, 0, sizeof *c);
    if (case_load(c, &s, path, NULL, nset, sets, 0, &e)) {
        spec_print_errors(&s, "unit_model");
        spec_release(&s);
        return -1;
    }
    char *text = spec_resolved_text(&s);
    int st = pre_build(c, text, m, &r, &e);
    if (st)
        fprintf(stderr, "unit_model: %s\n", e.msg);
    free(text);
    spec_release(&s);
    return st;
}

/* Same content, value by value (what the solver reads). */
static int same_model(const mf_model *a, const mf_model *b)
{
    size_t np = (size_t)a->np;
    if (a->dim != b->dim || a->l0 != b->l0 || a->np != b->np || a->nfluid != b->nfluid || a->nstruct != b->nstruct ||
        a->hash != b->hash || strcmp(a->spec_text, b->spec_text) || memcmp(a->x, b->x, 3 * np * sizeof *a->x) ||
        memcmp(a->type, b->type, np) || memcmp(a->sid, b->sid, np * sizeof *a->sid) || a->motion.n != b->motion.n ||
        (a->motion.n && memcmp(a->motion.tab, b->motion.tab, (size_t)a->motion.n * MTABLE_COLS * sizeof(double))) ||
        strcmp(a->motion_source, b->motion_source) || a->motion_source_hash != b->motion_source_hash)
        return 0;
    for (int s = 0; s < a->nstruct; s++)
        if (a->st[s].nnodes != b->st[s].nnodes ||
            memcmp(a->st[s].node, b->st[s].node, 3 * (size_t)a->st[s].nnodes * sizeof(double)))
            return 0;
    return 1;
}

static unsigned char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    *n = (size_t)ftell(f);
    rewind(f);
    unsigned char *b = malloc(*n);
    if (b && fread(b, 1, *n, f) != *n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

int main(void)
{
    mf_case c;
    mf_model m, m2;
    mf_err e;
    char path[64], bad[80];
    snprintf(path, sizeof path, "/tmp/mpsfem_unit_model_%ld.h5", (long)getpid());
    snprintf(bad, sizeof bad, "%s.bad", path);

    /* ---- identity: every trajectory-changing value moves the hash */
    char *sets[] = {"fluid.spacing=0.02"};
    TL_CHECK(build("cases/tank2d_e20.spec", 1, sets, &c, &m) == 0 && m.nstruct > 0, "2-D tank with beams built", "%s",
             "pre_build failed");
    unsigned long long h0 = model_identity(&m);
    TL_CHECK(h0 == m.hash, "pre_build sets the identity hash", "%016llx vs %016llx", h0, m.hash);
    m.x[3 * 7 + 1] += 1e-12;
    TL_CHECK(model_identity(&m) != h0, "identity covers particle positions", "unchanged");
    m.x[3 * 7 + 1] -= 1e-12;
    m.type[3] ^= 1;
    TL_CHECK(model_identity(&m) != h0, "identity covers particle types", "unchanged");
    m.type[3] ^= 1;
    m.st[0].node[4] += 1e-9;
    TL_CHECK(model_identity(&m) != h0, "identity covers structure meshes", "unchanged");
    m.st[0].node[4] -= 1e-9;
    m.st[0].E *= 2;
    TL_CHECK(model_identity(&m) != h0, "identity covers structure properties", "unchanged");
    m.st[0].E /= 2;
    m.spec_text[0] ^= 1;
    TL_CHECK(model_identity(&m) != h0, "identity covers the spec text", "unchanged");
    m.spec_text[0] ^= 1;
    TL_CHECK(model_identity(&m) == h0, "identity restored with the values", "changed");
    model_release(&m);
    case_release(&c);

    /* ---- the table motion: bound at pre time, identical after the round trip, drives motion */
    char *sets2[] = {"fluid.spacing=0.02"};
    int st = build("cases/slosh2d.spec", 1, sets2, &c, &m);
    size_t ncsv;
    unsigned char *csv = slurp("cases/slosh2d_pulse.csv", &ncsv);
    mtable t = {0};
    mf_err_clear(&e);
    int pt = csv ? (int)mtable_parse("csv", (const char *)csv, ncsv, &t, &e) : -1;
    TL_CHECK(st == 0 && pt == 0 && m.motion.n == t.n && t.n > 2 &&
                 !memcmp(m.motion.tab, t.tab, (size_t)t.n * MTABLE_COLS * sizeof(double)) && strstr(m.motion_source, "slosh2d_pulse.csv"),
             "mpsfem-pre binds the parsed CSV into the model", "st %d parse %d rows %d / %d", st, pt, m.motion.n, t.n);
    unsigned long long hm = m.hash;
    m.motion.tab[7 * 5 + 6] += 1e-9;
    TL_CHECK(model_identity(&m) != hm, "identity covers the motion table", "unchanged");
    m.motion.tab[7 * 5 + 6] -= 1e-9;
    mf_err_clear(&e);
    int w = model_write(&m, path, &e);
    int rd = w ? -1 : (int)model_read(&m2, path, &e);
    TL_CHECK(w == 0 && rd == 0 && same_model(&m, &m2), "round trip with the motion table", "write %d read %d: %s", w, rd, e.msg);
    motion mo;
    mf_err_clear(&e);
    if (rd == 0) {
        int mi = (int)motion_init(&mo, &c, &m2.motion, &e);
        double R[9], d[3];
        if (!mi)
            motion_pose(&mo, t.tab[7 * 10], R, d);
        TL_CHECK(mi == 0 && mo.n == t.n && R[3] == sin(t.tab[7 * 10 + 6]), "the solver's motion comes from the model's table",
                 "init %d: %s", mi, e.msg);
        if (!mi)
            motion_release(&mo);
        model_release(&m2);
    }
    mtable empty = {0};
    mf_err_clear(&e);
    TL_CHECK(motion_init(&mo, &c, &empty, &e) == MF_EINPUT && strstr(e.msg, "rebuild it with mpsfem-pre"),
             "a table case without a table in the model is refused", "%s", e.msg);
    free(csv);
    mtable_release(&t);
    model_release(&m);
    case_release(&c);

    /* ---- a rigid structure (kind 2: no mesh, zero-row node and element datasets, no edges):
     * read back as written; the indices the solver uses are checked after the hashes, so a
     * file with valid hashes whose particle rides on the rigid structure, or whose rigid
     * structure claims a mesh, or a structure of an unknown kind, is refused */
    TL_CHECK(build("cases/dambreak2d_obstacle.spec", 0, NULL, &c, &m) == 0 && m.nstruct == 1 && m.st[0].kind == 2 &&
                 m.st[0].nnodes == 0,
             "dam break with a rigid block built", "%s", "pre_build failed");
    mf_err_clear(&e);
    w = model_write(&m, path, &e);
    rd = w ? -1 : (int)model_read(&m2, path, &e);
    TL_CHECK(w == 0 && rd == 0 && same_model(&m, &m2) && m2.st[0].kind == 2 && m2.st[0].axis == -1 && m2.st[0].nedges == 0,
             "round trip with a rigid structure (no mesh)", "write %d read %d: %s", w, rd, e.msg);
    if (rd == 0)
        model_release(&m2);
    int pw = 0;
    while (pw < m.np && m.type[pw] != PT_WALL)
        pw++;
    m.sid[pw] = 0;
    mf_err_clear(&e);
    w = model_write(&m, path, &e);
    rd = w ? -1 : (int)model_read(&m2, path, &e);
    TL_CHECK(w == 0 && rd == MF_EINPUT && strstr(e.msg, "rides on structure block, which is rigid"),
             "a particle riding on a rigid structure refused", "write %d read %d: %s", w, rd, e.msg);
    m.sid[pw] = -1;
    m.st[0].kind = 3;
    m.st[0].nedges = 2; /* an edges attribute, as a kind other than rigid has */
    mf_err_clear(&e);
    w = model_write(&m, path, &e);
    rd = w ? -1 : (int)model_read(&m2, path, &e);
    TL_CHECK(w == 0 && rd == MF_EINPUT && strstr(e.msg, "structure block") && strstr(e.msg, "kind 3"),
             "a structure of unknown kind refused", "write %d read %d: %s", w, rd, e.msg);
    m.st[0].kind = 2;
    m.st[0].nedges = 0;
    m.st[0].nu = 4;
    mf_err_clear(&e);
    w = model_write(&m, path, &e);
    rd = w ? -1 : (int)model_read(&m2, path, &e);
    TL_CHECK(w == 0 && rd == MF_EINPUT && strstr(e.msg, "implausible mesh 4 x 0 for kind 2"),
             "a rigid structure claiming a mesh refused", "write %d read %d: %s", w, rd, e.msg);
    unlink(path);
    model_release(&m);
    case_release(&c);

    /* ---- damaged copies: refused naming the file, or identical */
    char *sets3[] = {"fluid.spacing=0.01"};
    TL_CHECK(build("cases/dambreak2d.spec", 1, sets3, &c, &m) == 0, "dam break built", "failed");
    mf_err_clear(&e);
    TL_CHECK(model_write(&m, path, &e) == 0, "model written", "%s", e.msg);
    size_t n;
    unsigned char *orig = slurp(path, &n), *cp = orig ? malloc(n) : NULL;
    int ncopies = getenv("MPSFEM_FLIPS") ? atoi(getenv("MPSFEM_FLIPS")) : 200, refused = 0, harmless = 0, nbad = 0;
    unsigned long long rng = 88172645463325252ULL;
    for (int k = 0; cp && k < ncopies; k++) {
        memcpy(cp, orig, n);
        rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
        int nflip = 1 + (int)(rng % 20);
        for (int j = 0; j < nflip; j++) {
            rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
            cp[(rng >> 8) % n] += (unsigned char)(1 + rng % 255);
        }
        FILE *f = fopen(bad, "wb");
        fwrite(cp, 1, n, f);
        fclose(f);
        mf_err_clear(&e);
        mf_status r = model_read(&m2, bad, &e);
        if (r == MF_OK) {
            harmless += same_model(&m, &m2);
            nbad += !same_model(&m, &m2);
            model_release(&m2);
        } else if ((r == MF_EINPUT || r == MF_EIO) && strstr(e.msg, bad)) {
            refused++;
        } else {
            nbad++;
            fprintf(stderr, "unit_model: copy %d: status %d: %s\n", k, r, e.msg);
        }
    }
    printf("# %d damaged models: %d refused, %d harmless, %d bad\n", ncopies, refused, harmless, nbad);
    TL_CHECK(cp && nbad == 0 && refused > 0, "damaged models: refused naming the file, or read back identical", "%d bad", nbad);
    free(orig);
    free(cp);
    unlink(bad);
    unlink(path);
    model_release(&m);
    case_release(&c);
    return tl_finish();
}
