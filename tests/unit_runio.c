/* unit_runio.c - the run directory files (runio.h): snapshots written from a permuted memory
 * order read back in ID order bitwise (2-D and 3-D, with and without structures), the probe
 * history round trip with growth, truncation and an empty history, the snapshot listing, and
 * the failures: unwritable folders (MF_EIO, nothing left behind), a bad ID permutation,
 * truncated and foreign files (a clear message, no crash).
 *
 * `unit_runio --make-run DIR [--dim 2]` instead writes a synthetic run folder (3 snapshots and
 * probes.h5) for tests/test_post.sh.  In it the pressure of the particle with ID i in snapshot
 * s is 1000 s + i Pa, so the ParaView files can be checked particle by particle. */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case.h"
#include "h5.h"
#include "model.h"
#include "post_vtk.h"
#include "runio.h"
#include "testlib.h"

/* ---- a synthetic snapshot ----------------------------------------------------------------- */

typedef struct synth {
    runio_snap s;                   /* points into the arrays below (memory order) */
    double *x, *v, *p;
    signed char *type, *surface;
    int *id;
    runio_struct st[2];
    char names[2][16];
    double *node[2], *defl[2];
    int *elem[2];
} synth;

static unsigned long long lcg = 12345;
static unsigned next_rand(void)
{
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return (unsigned)(lcg >> 33);
}

/* a plate of nu x nv quads on the wall x = x0 (3-D) or a beam of nu segments (2-D, nv = 0) */
static void make_structure(synth *y, int k, const char *name, double x0, int nu, int nv, int snap)
{
    runio_struct *t = &y->st[k];
    int nn = nv ? (nu + 1) * (nv + 1) : nu + 1, ne = nv ? nu * nv : nu, nvert = nv ? 4 : 2;
    snprintf(y->names[k], sizeof y->names[k], "%s", name);
    y->node[k] = calloc(3 * (size_t)nn, sizeof(double));
    y->defl[k] = calloc((size_t)nn, sizeof(double));
    y->elem[k] = calloc((size_t)ne * (size_t)nvert, sizeof(int));
    for (int j = 0; j <= nv; j++)
        for (int i = 0; i <= nu; i++) {
            int n = j * (nu + 1) + i;
            double w = 1e-4 * (snap + 1) * sin(M_PI * i / nu) * (nv ? sin(M_PI * j / nv) : 1.0);
            y->defl[k][n] = k ? -w : w;
            y->node[k][3 * n + 0] = x0 + y->defl[k][n];
            y->node[k][3 * n + 1] = 0.5 * i / nu;
            y->node[k][3 * n + 2] = nv ? -0.06 + 0.12 * j / nv : 0.0;
        }
    for (int j = 0; j < (nv ? nv : 1); j++)
        for (int i = 0; i < nu; i++) {
            int *el = y->elem[k] + (size_t)(j * nu + i) * (size_t)nvert, n0 = j * (nu + 1) + i;
            el[0] = n0;
            el[1] = n0 + 1;
            if (nv) {
                el[2] = n0 + nu + 2;
                el[3] = n0 + nu + 1;
            }
        }
    *t = (runio_struct){.name = y->names[k], .nnodes = nn, .nelem = ne, .nvert = nvert, .node = y->node[k],
                        .deflection = y->defl[k], .elem = y->elem[k]};
}

/* np particles in a random memory order; values are functions of the ID and the snapshot */
static void make_synth(synth *y, int dim, int np, int nstruct, int snap)
{
    memset(y, 0, sizeof *y);
    y->x = calloc(3 * (size_t)np, sizeof *y->x);
    y->v = calloc(3 * (size_t)np, sizeof *y->v);
    y->p = calloc((size_t)np, sizeof *y->p);
    y->type = calloc((size_t)np, 1);
    y->surface = calloc((size_t)np, 1);
    y->id = calloc((size_t)np, sizeof *y->id);
    for (int k = 0; k < np; k++)
        y->id[k] = k;
    for (int k = np - 1; k > 0; k--) { /* Fisher-Yates */
        int j = (int)(next_rand() % (unsigned)(k + 1)), t = y->id[k];
        y->id[k] = y->id[j];
        y->id[j] = t;
    }
    for (int k = 0; k < np; k++) {
        int i = y->id[k];
        double *x = y->x + 3 * k, *v = y->v + 3 * k, f = 1.0 + snap;
        x[0] = 0.9 * fmod(i * 0.6180339887498949, 1.0);
        x[1] = 0.5 * fmod(i * 0.4142135623730951, 1.0) + 0.01 * snap;
        x[2] = dim == 3 ? 0.12 * fmod(i * 0.7320508075688772, 1.0) - 0.06 : 0.0;
        v[0] = f * sin(i);
        v[1] = f * cos(0.5 * i);
        v[2] = dim == 3 ? 0.1 * f * sin(0.3 * i) : 0.0;
        y->p[k] = 1000.0 * snap + i;
        int t = i % 10;
        y->type[k] = (signed char)(t < 6 ? PT_FLUID : t < 8 ? PT_WALL : t < 9 ? PT_DUMMY : RUNIO_PT_ESCAPED);
        y->surface[k] = (signed char)(t < 6 && i % 7 == 0);
    }
    if (nstruct > 0)
        make_structure(y, 0, "left", 0.0, dim == 3 ? 4 : 6, dim == 3 ? 3 : 0, snap);
    if (nstruct > 1)
        make_structure(y, 1, "right", 0.9, dim == 3 ? 5 : 4, dim == 3 ? 2 : 0, snap);
    y->s = (runio_snap){dim, 50 * snap, np, 0.05 * snap, y->x, y->v, y->p, y->type, y->surface, y->id, nstruct, y->st};
}

static void free_synth(synth *y)
{
    free(y->x);
    free(y->v);
    free(y->p);
    free(y->type);
    free(y->surface);
    free(y->id);
    for (int k = 0; k < 2; k++) {
        free(y->node[k]);
        free(y->defl[k]);
        free(y->elem[k]);
    }
}

/* the read-back snapshot equals the synthetic one, in ID order, bitwise */
static int same_snap(const synth *y, const runio_snapdata *d, char *why, size_t nwhy)
{
    const runio_snap *s = &y->s;
    if (d->dim != s->dim || d->step != s->step || d->np != s->np || memcmp(&d->time, &s->time, sizeof d->time) ||
        d->nstruct != s->nstruct) {
        snprintf(why, nwhy, "header: dim %d step %d np %d nstruct %d", d->dim, d->step, d->np, d->nstruct);
        return 0;
    }
    for (int k = 0; k < s->np; k++) {
        int i = s->id[k];
        if (memcmp(d->x + 3 * i, s->x + 3 * k, 3 * sizeof(double)) || memcmp(d->v + 3 * i, s->v + 3 * k, 3 * sizeof(double)) ||
            memcmp(d->p + i, s->p + k, sizeof(double)) || d->type[i] != s->type[k] || d->surface[i] != s->surface[k]) {
            snprintf(why, nwhy, "particle ID %d (memory slot %d) differs", i, k);
            return 0;
        }
    }
    for (int k = 0; k < s->nstruct; k++) {
        const runio_struct *a = &s->st[k];
        const runio_structdata *b = &d->st[k];
        if (strcmp(a->name, b->name) || a->nnodes != b->nnodes || a->nelem != b->nelem || a->nvert != b->nvert ||
            memcmp(a->node, b->node, 3 * sizeof(double) * (size_t)a->nnodes) ||
            memcmp(a->deflection, b->deflection, sizeof(double) * (size_t)a->nnodes) ||
            memcmp(a->elem, b->elem, sizeof(int) * (size_t)a->nelem * (size_t)a->nvert)) {
            snprintf(why, nwhy, "structure %d (%s, read back as %s) differs", k, a->name, b->name);
            return 0;
        }
    }
    return 1;
}

/* ---- probes ------------------------------------------------------------------------------- */

/* P (pressure), W (wave), A (displacement): not in name order, so the index attribute matters */
static int make_probes(runio_probes *p, int dim, int n)
{
    mf_err e;
    mf_err_clear(&e);
    if (runio_probes_init(p, dim, 3, &e))
        return -1;
    const char *names[3] = {"P", "W", "A"};
    const int types[3] = {PROBE_PRESSURE, PROBE_WAVE, PROBE_DISPLACEMENT};
    const double pos[3][3] = {{0, 0.093, 0}, {0.005, 0, 0}, {0, 0.05, 0}};
    for (int j = 0; j < 3; j++) {
        snprintf(p->name[j], sizeof p->name[j], "%s", names[j]);
        p->type[j] = types[j];
        memcpy(p->pos[j], pos[j], sizeof pos[j]);
    }
    for (int k = 0; k < n; k++) {
        double v[3] = {100.0 * k + 0.5, 0.093 + 0.001 * k, -1e-5 * k};
        if (runio_probes_append(p, 0.0025 * k, v, &e))
            return -1;
    }
    return 0;
}

static int same_probes(const runio_probes *a, const runio_probes *b)
{
    if (a->dim != b->dim || a->nprobe != b->nprobe || a->n != b->n)
        return 0;
    for (int j = 0; j < a->nprobe; j++)
        if (strcmp(a->name[j], b->name[j]) || a->type[j] != b->type[j] || memcmp(a->pos[j], b->pos[j], sizeof a->pos[j]))
            return 0;
    return !memcmp(a->time, b->time, sizeof(double) * (size_t)a->n) &&
           !memcmp(a->val, b->val, sizeof(double) * (size_t)a->n * (size_t)a->nprobe);
}

/* ---- helpers ------------------------------------------------------------------------------ */

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

static void rm_tree(const char *dir)
{
    nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* number of entries (besides . and ..) in a folder, -1 if it cannot be read */
static int count_entries(const char *dir)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "ls -A '%s' 2>/dev/null | wc -l", dir);
    FILE *f = popen(cmd, "r");
    int n = -1;
    if (f) {
        if (fscanf(f, "%d", &n) != 1)
            n = -1;
        pclose(f);
    }
    return n;
}

static int copy_prefix(const char *from, const char *to, long nbytes)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    int ok = a && b;
    for (long i = 0; ok && i < nbytes; i++) {
        int c = fgetc(a);
        if (c == EOF)
            break;
        ok = fputc(c, b) != EOF;
    }
    if (a)
        fclose(a);
    if (b && fclose(b))
        ok = 0;
    return ok;
}

static long file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) ? -1 : (long)sb.st_size;
}

/* ---- --make-run: a synthetic run folder for tests/test_post.sh ------------------------------ */

static int make_run(const char *dir, int dim)
{
    mf_err e;
    mf_err_clear(&e);
    int np = dim == 3 ? 360 : 240;
    for (int s = 0; s < 3; s++) {
        synth y;
        make_synth(&y, dim, np, dim == 3 ? 2 : 1, s);
        mf_status st = runio_write_snapshot(dir, s, &y.s, &e);
        free_synth(&y);
        if (st) {
            mf_err_print(&e, "unit_runio");
            return 3;
        }
    }
    runio_probes p;
    if (make_probes(&p, dim, 41) || runio_write_probes(dir, &p, &e)) {
        mf_err_print(&e, "unit_runio");
        runio_probes_release(&p);
        return 3;
    }
    runio_probes_release(&p);
    printf("made %s: %d-D, 3 snapshots of %d particles (pressure of ID i in snapshot s: 1000 s + i Pa), "
           "probes P W A, 41 samples\n", dir, dim, np);
    return 0;
}

/* ---- the tests ---------------------------------------------------------------------------- */

static void test_snapshots(const char *tmp)
{
    static const struct {
        int dim, np, nstruct;
        const char *what;
    } cases[] = {{3, 300, 0, "3-D"}, {3, 417, 2, "3-D with plates"}, {2, 250, 0, "2-D"}, {2, 1, 1, "2-D one particle, beam"}};
    for (int c = 0; c < 4; c++) {
        char run[512], path[600], name[128], why[256] = "";
        snprintf(run, sizeof run, "%s/snaps%d", tmp, c);
        synth y;
        make_synth(&y, cases[c].dim, cases[c].np, cases[c].nstruct, c);
        mf_err e;
        mf_err_clear(&e);
        mf_status st = runio_write_snapshot(run, 7, &y.s, &e);
        runio_snapshot_path(path, sizeof path, run, 7);
        snprintf(name, sizeof name, "snapshot %s written", cases[c].what);
        TL_CHECK(!st && file_size(path) > 0, name, "%s", e.msg);
        runio_snapdata d;
        st = runio_read_snapshot(path, &d, &e);
        snprintf(name, sizeof name, "snapshot %s read back in ID order, bitwise", cases[c].what);
        TL_CHECK(!st && same_snap(&y, &d, why, sizeof why), name, "%s %s", st ? e.msg : "", why);
        runio_snapdata_release(&d);
        free_synth(&y);
    }

    /* a permutation with a repeated ID is refused before anything is written */
    synth y;
    make_synth(&y, 3, 100, 0, 0);
    y.id[5] = y.id[6];
    char run[512], path[600];
    snprintf(run, sizeof run, "%s/badid", tmp);
    mf_err e;
    mf_err_clear(&e);
    mf_status st = runio_write_snapshot(run, 0, &y.s, &e);
    runio_snapshot_path(path, sizeof path, run, 0);
    TL_CHECK(st == MF_ENOMEM && strstr(e.msg, "appears twice") && access(path, F_OK), "repeated particle ID refused",
             "status %d: %s", st, e.msg);
    y.id[5] = 100;
    st = runio_write_snapshot(run, 0, &y.s, &e);
    TL_CHECK(st == MF_ENOMEM && strstr(e.msg, "outside 0..99"), "out-of-range particle ID refused", "status %d: %s", st, e.msg);
    free_synth(&y);

    /* a rigid structure handed over (no nodes, no elements, no arrays) is left out; the
     * elastic ones around it are written with indices 0, 1 and read back in order */
    make_synth(&y, 3, 100, 2, 0);
    runio_struct three[3] = {y.st[0], {.name = "block", .nnodes = 0, .nelem = 0, .nvert = 4}, y.st[1]};
    y.s.nstruct = 3;
    y.s.st = three;
    snprintf(run, sizeof run, "%s/rigid", tmp);
    mf_err_clear(&e);
    st = runio_write_snapshot(run, 0, &y.s, &e);
    runio_snapshot_path(path, sizeof path, run, 0);
    runio_snapdata d;
    mf_status rs = st ? MF_EIO : runio_read_snapshot(path, &d, &e);
    TL_CHECK(!st && !rs && d.nstruct == 2 && !strcmp(d.st[0].name, "left") && !strcmp(d.st[1].name, "right") &&
                 d.st[1].nnodes == y.st[1].nnodes &&
                 !memcmp(d.st[1].node, y.st[1].node, 3 * sizeof(double) * (size_t)y.st[1].nnodes),
             "a rigid structure (no nodes) in a snapshot is left out, the others kept in order", "write %d read %d: %s",
             st, rs, e.msg);
    if (!rs)
        runio_snapdata_release(&d);
    /* a snapshot from another writer that kept it (an empty group): read, and post's VTK
     * conversion skips it (no .vtu for a structure without nodes) */
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT), g = -1;
    int two = 2, nv4 = 4;
    mf_status hs = f < 0 ? MF_EIO : h5_group(f, "structures/block", &g, &e);
    if (!hs)
        hs = h5_attr_put_int(g, ".", "index", &two, 1, &e);
    if (!hs)
        hs = h5_attr_put_int(g, ".", "nvert", &nv4, 1, &e);
    if (!hs)
        hs = h5_put_double(g, "nodes", 0, 3, NULL, "m", &e);
    if (!hs)
        hs = h5_put_double(g, "deflection", 0, 0, NULL, "m", &e);
    if (!hs)
        hs = h5_put_int(g, "elements", 0, 4, NULL, "node index", &e);
    if (g >= 0)
        H5Gclose(g);
    if (f >= 0)
        H5Fclose(f);
    rs = hs ? MF_EIO : runio_read_snapshot(path, &d, &e);
    TL_CHECK(!hs && !rs && d.nstruct == 3 && d.st[2].nnodes == 0 && d.st[2].nelem == 0,
             "a snapshot holding a structure without nodes reads", "edit %d read %d: %s", hs, rs, e.msg);
    if (!rs)
        runio_snapdata_release(&d);
    char vtk[600];
    snprintf(vtk, sizeof vtk, "%s/vtk", run);
    post_vtk_report vr;
    mf_err_clear(&e);
    rs = post_vtk_run(run, vtk, 0, &vr, &e);
    char vtu[700];
    snprintf(vtu, sizeof vtu, "%s/structure_block_000000.vtu", vtk);
    TL_CHECK(!rs && vr.nsnap == 1 && vr.nstructfiles == 2 && access(vtu, F_OK) != 0,
             "post vtk skips a structure without nodes", "status %d (%s), %d snapshots, %d structure files", rs, e.msg,
             vr.nsnap, vr.nstructfiles);
    free_synth(&y);
}

static void test_listing(const char *tmp)
{
    char run[512], path[700];
    snprintf(run, sizeof run, "%s/list", tmp);
    const int idx[3] = {10, 0, 2};
    mf_err e;
    mf_err_clear(&e);
    int ok = 1;
    for (int k = 0; k < 3; k++) {
        synth y;
        make_synth(&y, 2, 20, 0, k);
        ok &= !runio_write_snapshot(run, idx[k], &y.s, &e);
        free_synth(&y);
    }
    /* a temporary file, others, and a second file for index 10 (snap_000010.h5 wins) */
    const char *junk[] = {"snap_000003.h5.tmp4242", "notes.txt", "snap_.h5", "snap_00000x.h5", "snap_10.h5"};
    for (int k = 0; k < 5; k++) {
        snprintf(path, sizeof path, "%s/snap/%s", run, junk[k]);
        FILE *f = fopen(path, "w");
        if (f)
            fclose(f);
    }
    int n = 0;
    char **paths = NULL;
    mf_status st = runio_list_snapshots(run, &n, &paths, &e);
    TL_CHECK(ok && !st && n == 3 && runio_snapshot_index(paths[0]) == 0 && runio_snapshot_index(paths[1]) == 2 &&
                 runio_snapshot_index(paths[2]) == 10 && strstr(paths[2], "/snap/snap_000010.h5"),
             "snapshots listed in index order, one per index, other files ignored", "status %d, n %d: %s", st, n, e.msg);
    runio_paths_free(n, &paths);
    TL_CHECK(!paths && runio_snapshot_index("a/snap_1234567.h5") == 1234567 && runio_snapshot_index("snap_000001.h5.tmp9") == -1,
             "snapshot index from a file name", "wrong");
    snprintf(run, sizeof run, "%s/nothing-here", tmp);
    st = runio_list_snapshots(run, &n, &paths, &e);
    TL_CHECK(st == MF_EIO && strstr(e.msg, "nothing-here/snap") && strstr(e.msg, "No such file"),
             "listing a folder without snap/ is an I/O error", "status %d: %s", st, e.msg);
}

static void test_probes(const char *tmp)
{
    char run[512], path[600];
    snprintf(run, sizeof run, "%s/probes", tmp);
    mkdir(run, 0777);
    snprintf(path, sizeof path, "%s/probes.h5", run);
    runio_probes p, q;
    mf_err e;
    mf_err_clear(&e);
    int made = make_probes(&p, 3, 1000);
    TL_CHECK(!made && p.n == 1000 && p.cap >= 1000 && p.val[3 * 999 + 0] == 99900.5, "probe history grows past its first block",
             "n %d cap %d", p.n, p.cap);
    mf_status st = runio_write_probes(run, &p, &e);
    if (!st)
        st = runio_read_probes(path, &q, &e);
    TL_CHECK(!st && same_probes(&p, &q), "probes round trip (order, names, types, positions, values bitwise)", "%s", e.msg);
    if (!st) {
        int keep = runio_probes_count_upto(&q, 0.0025 * 399);
        runio_probes_truncate(&q, keep);
        double v[3] = {-1, -2, -3};
        st = runio_probes_append(&q, 1.0, v, &e);
        if (!st)
            st = runio_write_probes(run, &q, &e);
        runio_probes r;
        if (!st)
            st = runio_read_probes(path, &r, &e);
        TL_CHECK(!st && keep == 400 && r.n == 401 && !memcmp(r.val, p.val, 400 * 3 * sizeof(double)) && r.time[400] == 1.0 &&
                     r.val[3 * 400 + 2] == -3,
                 "probes truncated for a resume, appended, rewritten", "keep %d: %s", keep, e.msg);
        if (!st)
            runio_probes_release(&r);
        runio_probes_truncate(&q, 0);
        st = runio_write_probes(run, &q, &e);
        if (!st)
            st = runio_read_probes(path, &r, &e);
        TL_CHECK(!st && r.n == 0 && r.nprobe == 3 && !strcmp(r.name[2], "A") && r.type[2] == PROBE_DISPLACEMENT,
                 "empty probe history round trip", "%s", e.msg);
        if (!st)
            runio_probes_release(&r);
        runio_probes_release(&q);
    }
    /* a bad label is refused and the previous file stays intact */
    snprintf(p.name[1], sizeof p.name[1], "W/1");
    st = runio_write_probes(run, &p, &e);
    TL_CHECK(st == MF_ENOMEM && strstr(e.msg, "invalid label 'W/1'") && !runio_read_probes(path, &q, &e) && q.n == 0,
             "bad probe label refused, previous file intact", "status %d: %s", st, e.msg);
    runio_probes_release(&q);
    snprintf(p.name[1], sizeof p.name[1], "P");
    st = runio_write_probes(run, &p, &e);
    TL_CHECK(st == MF_ENOMEM && strstr(e.msg, "appears twice"), "repeated probe label refused", "status %d: %s", st, e.msg);
    runio_probes_release(&p);
}

static void test_failures(const char *tmp)
{
    synth y;
    make_synth(&y, 3, 200, 1, 0);
    mf_err e;
    mf_err_clear(&e);
    char file[512], run[600], path[700];

    /* a run folder under a regular file: cannot be created, even as root */
    snprintf(file, sizeof file, "%s/plainfile", tmp);
    FILE *f = fopen(file, "w");
    if (f)
        fclose(f);
    snprintf(run, sizeof run, "%s/run", file);
    mf_status st = runio_write_snapshot(run, 0, &y.s, &e);
    TL_CHECK(st == MF_EIO && strstr(e.msg, "cannot create folder") && strstr(e.msg, "plainfile/run"),
             "snapshot into an impossible folder: MF_EIO", "status %d: %s", st, e.msg);
    /* snap/ is a file: the temporary file cannot be created */
    snprintf(run, sizeof run, "%s/snapfile", tmp);
    mkdir(run, 0777);
    snprintf(path, sizeof path, "%s/snap", run);
    f = fopen(path, "w");
    if (f)
        fclose(f);
    st = runio_write_snapshot(run, 0, &y.s, &e);
    TL_CHECK(st == MF_EIO && strstr(e.msg, "a file of that name is in the way") && count_entries(run) == 1,
             "snapshot when snap/ is a file: MF_EIO, nothing left", "status %d, %d entries: %s", st, count_entries(run), e.msg);
    runio_probes p;
    make_probes(&p, 3, 10);
    snprintf(run, sizeof run, "%s/no/such/run", tmp);
    st = runio_write_probes(run, &p, &e);
    TL_CHECK(st == MF_EIO && strstr(e.msg, "no/such/run/probes.h5"), "probes into a missing folder: MF_EIO", "status %d: %s", st,
             e.msg);
    if (geteuid() != 0) {
        /* a read-only run folder and a read-only snap/ folder */
        snprintf(run, sizeof run, "%s/readonly", tmp);
        mkdir(run, 0555);
        st = runio_write_snapshot(run, 0, &y.s, &e);
        TL_CHECK(st == MF_EIO && strstr(e.msg, "Permission denied") && count_entries(run) == 0,
                 "snapshot into a read-only run folder: MF_EIO, nothing left", "status %d: %s", st, e.msg);
        snprintf(run, sizeof run, "%s/readonly-snap", tmp);
        mkdir(run, 0777);
        snprintf(path, sizeof path, "%s/snap", run);
        mkdir(path, 0555);
        st = runio_write_snapshot(run, 0, &y.s, &e);
        TL_CHECK(st == MF_EIO && strstr(e.msg, "cannot create") && count_entries(path) == 0,
                 "snapshot into a read-only snap/: MF_EIO, no file or tmp left", "status %d: %s", st, e.msg);
        chmod(path, 0755);
        snprintf(path, sizeof path, "%s/readonly", tmp);
        chmod(path, 0755);
    } else {
        printf("# running as root: the read-only folder checks are skipped (root writes anyway)\n");
    }
    runio_probes_release(&p);

    /* truncated copies of a good snapshot */
    snprintf(run, sizeof run, "%s/trunc", tmp);
    st = runio_write_snapshot(run, 3, &y.s, &e);
    runio_snapshot_path(path, sizeof path, run, 3);
    long size = file_size(path);
    const double cut[] = {0.5, 0.05, 0.9, -1};
    for (int k = 0; k < 4 && !st; k++) {
        char copy[800], name[96];
        long keep = cut[k] < 0 ? size - 1 : (long)(cut[k] * size);
        snprintf(copy, sizeof copy, "%s/cut%d.h5", run, k);
        copy_prefix(path, copy, keep);
        runio_snapdata d;
        mf_status rs = runio_read_snapshot(copy, &d, &e);
        snprintf(name, sizeof name, "snapshot cut to %ld of %ld bytes: clear MF_EIO", keep, size);
        TL_CHECK(rs == MF_EIO && strstr(e.msg, copy) && strstr(e.msg, "truncated") && !d.x, name, "status %d: %s", rs, e.msg);
    }
    /* a file that is HDF5 but not a snapshot */
    snprintf(run, sizeof run, "%s/probes/probes.h5", tmp);
    runio_snapdata d;
    st = runio_read_snapshot(run, &d, &e);
    TL_CHECK(st == MF_EINPUT && strstr(e.msg, "is not an mpsfem-snapshot file"), "probes file read as a snapshot: MF_EINPUT",
             "status %d: %s", st, e.msg);
    runio_probes q;
    snprintf(path, sizeof path, "%s/trunc/snap/snap_000003.h5", tmp);
    st = runio_read_probes(path, &q, &e);
    TL_CHECK(st == MF_EINPUT && strstr(e.msg, "is not an mpsfem-probes file"), "snapshot read as a probes file: MF_EINPUT",
             "status %d: %s", st, e.msg);
    st = runio_read_snapshot("/nonexistent/snap_000000.h5", &d, &e);
    TL_CHECK(st == MF_EIO && strstr(e.msg, "No such file"), "missing snapshot: MF_EIO", "status %d: %s", st, e.msg);
    free_synth(&y);
}

int main(int argc, char **argv)
{
    if (argc >= 3 && !strcmp(argv[1], "--make-run")) {
        int dim = argc >= 5 && !strcmp(argv[3], "--dim") ? atoi(argv[4]) : 3;
        if (dim != 2 && dim != 3) {
            fprintf(stderr, "usage: unit_runio [--make-run DIR [--dim 2|3]]\n");
            return 2;
        }
        return make_run(argv[2], dim);
    }
    char tmp[] = "/tmp/mpsfem-unit_runio.XXXXXX";
    if (!mkdtemp(tmp)) {
        printf("FAIL temporary folder: %s\n", strerror(errno));
        return 1;
    }
    test_snapshots(tmp);
    test_listing(tmp);
    test_probes(tmp);
    test_failures(tmp);
    rm_tree(tmp);
    return tl_finish();
}
