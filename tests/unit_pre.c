/* unit_pre.c - preprocessor and model file: lattice counts of the paper's tank at the three
 * spacings (printed beside the paper's totals), plate meshes and wall-particle mapping, 2-D
 * beams, and an exact write/read round trip of the model file. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case.h"
#include "model.h"
#include "pre_build.h"
#include "testlib.h"

#define PLATE_EDGE_FREE 1 /* edges choice index: clamped|free|pinned */

static int build(const char *path, int nset, char **sets, mf_case *c, mf_model *m, pre_report *r)
{
    spec s = {0};
    mf_err e;
    mf_err_clear(&e);
    memset(c, 0, sizeof *c);
    if (case_load(c, &s, path, NULL, nset, sets, 0, &e)) {
        spec_print_errors(&s, "unit_pre");
        spec_release(&s);
        return -1;
    }
    char *text = spec_resolved_text(&s);
    int st = pre_build(c, text, m, r, &e);
    free(text);
    spec_release(&s);
    return st;
}

/* Two particles at one lattice site (positions equal to 1e-9 l0)?  Sorted copy, lexicographic. */
static const double *cmp_l0;
static int cmp_site(const void *pa, const void *pb)
{
    const double *x = pa, *y = pb;
    for (int a = 0; a < 3; a++)
        if (fabs(x[a] - y[a]) > 1e-9 * *cmp_l0)
            return x[a] < y[a] ? -1 : 1;
    return 0;
}

static int duplicate_sites(const mf_model *m)
{
    double *x = malloc(3 * sizeof *x * (size_t)m->np + 1);
    memcpy(x, m->x, 3 * sizeof *x * (size_t)m->np);
    cmp_l0 = &m->l0;
    qsort(x, (size_t)m->np, 3 * sizeof *x, cmp_site);
    int dup = 0;
    for (int p = 1; p < m->np; p++)
        dup += cmp_site(&x[3 * (p - 1)], &x[3 * p]) == 0;
    free(x);
    return dup;
}

static int same_model(const mf_model *a, const mf_model *b)
{
    if (a->dim != b->dim || a->l0 != b->l0 || a->np != b->np || a->nfluid != b->nfluid || a->nwall != b->nwall ||
        a->ndummy != b->ndummy || a->nstruct != b->nstruct || a->roof != b->roof || a->hash != b->hash ||
        memcmp(a->tank_eff, b->tank_eff, sizeof a->tank_eff) || memcmp(a->ncell, b->ncell, sizeof a->ncell) ||
        strcmp(a->spec_text, b->spec_text))
        return 0;
    if (memcmp(a->x, b->x, 3 * sizeof *a->x * (size_t)a->np) || memcmp(a->type, b->type, (size_t)a->np) ||
        memcmp(a->sid, b->sid, sizeof *a->sid * (size_t)a->np))
        return 0;
    for (int s = 0; s < a->nstruct; s++) {
        const model_structure *p = &a->st[s], *q = &b->st[s];
        if (strcmp(p->name, q->name) || p->kind != q->kind || p->axis != q->axis || p->uaxis != q->uaxis ||
            p->vaxis != q->vaxis || p->nnodes != q->nnodes || p->nelem != q->nelem || p->nedges != q->nedges ||
            p->lu != q->lu || p->lv != q->lv || memcmp(p->origin, q->origin, sizeof p->origin) ||
            p->nu != q->nu || p->nv != q->nv || p->E != q->E || p->thickness != q->thickness ||
            p->normal_sign != q->normal_sign || p->a2 != q->a2 || memcmp(p->edge, q->edge, sizeof p->edge) ||
            memcmp(p->node, q->node, sizeof *p->node * 3 * (size_t)p->nnodes) ||
            memcmp(p->elem, q->elem, sizeof *p->elem * (size_t)p->nvert * (size_t)p->nelem))
            return 0;
    }
    return 1;
}

int main(void)
{
    mf_case c;
    mf_model m, m2;
    pre_report r;
    mf_err e;
    char name[128];

    /* the paper's tank at its three spacings (Table 1: 49,633 / 108,180 / 229,816 in total) */
    static const double l0s[] = {0.01, 0.007, 0.005};
    static const int paper_total[] = {49633, 108180, 229816}, paper_fluid[] = {10044, 29283, 80352};
    for (int i = 0; i < 3; i++) {
        char set[64];
        snprintf(set, sizeof set, "fluid.spacing=%g", l0s[i]);
        char *sets[] = {set};
        int st = build("cases/tank3d_e40.spec", 1, sets, &c, &m, &r);
        /* lattice rule: cells whose centre lies inside the fill box, n = round(extent / l0) */
        int nx = (int)floor(0.9 / l0s[i] + 0.5), ny = (int)floor(0.093 / l0s[i] + 0.5),
            nz = (int)floor(0.12 / l0s[i] + 0.5);
        snprintf(name, sizeof name, "fluid count is the lattice's at l0 = %g", l0s[i]);
        TL_CHECK(st == 0 && m.nfluid == nx * ny * nz, name, "%d fluid, lattice %d x %d x %d", m.nfluid, nx, ny, nz);
        printf("# l0 = %g m: fluid %d (paper about %d), depth %d layers = %.4g m; total %d (paper %d): "
               "%d wall, %d dummy in a closed tank\n",
               l0s[i], m.nfluid, paper_fluid[i], r.fill_layers[0][1], r.fill_extent[0][1], m.np, paper_total[i], m.nwall,
               m.ndummy);
        if (i == 0) {
            TL_CHECK(r.fill_layers[0][1] == 9 && fabs(r.fill_extent[0][1] - 0.09) < 1e-12, "0.093 m at l0 = 0.01 is 9 layers",
                     "%d layers", r.fill_layers[0][1]);
            /* plates: 600 elements (50 x 12) per wall at 0.01 m */
            int ok = m.nstruct == 2;
            for (int s = 0; s < m.nstruct; s++)
                ok &= m.st[s].nelem == 600 && m.st[s].nu == 50 && m.st[s].nv == 12 && m.st[s].nnodes == 51 * 13 &&
                      m.st[s].nvert == 4;
            TL_CHECK(ok, "600 elements (50 x 12) per elastic lateral wall", "nstruct %d", m.nstruct);
            TL_CHECK(m.st[0].normal_sign == -1 && m.st[1].normal_sign == 1, "outward normals", "%d %d", m.st[0].normal_sign,
                     m.st[1].normal_sign);
            /* every wall/dummy particle behind an elastic wall, within its rectangle, is mapped to it;
             * nothing else is */
            int wrong = 0, mapped[2] = {0, 0};
            for (int p = 0; p < m.np; p++) {
                const double *x = &m.x[3 * p];
                int want = -1;
                if (m.type[p] != PT_FLUID && x[1] >= 0 && x[1] <= 0.5 && fabs(x[2]) <= 0.06)
                    want = x[0] < 0 ? 0 : (x[0] > m.tank_eff[0] ? 1 : -1);
                wrong += m.sid[p] != want;
                if (m.sid[p] >= 0)
                    mapped[m.sid[p]]++;
            }
            TL_CHECK(wrong == 0 && mapped[0] == 50 * 12 * 4 && mapped[1] == mapped[0], "wall particles mapped to their plate",
                     "%d wrong, mapped %d %d", wrong, mapped[0], mapped[1]);
            /* node (i, j) = j (nu + 1) + i lies at origin + i du e_y + j dv e_z */
            const model_structure *p = &m.st[0];
            const double *n = &p->node[3 * (5 * 51 + 7)];
            TL_CHECK(fabs(n[0]) < 1e-15 && fabs(n[1] - 0.07) < 1e-12 && fabs(n[2] - (-0.06 + 0.05)) < 1e-12, "node ordering",
                     "node (7,5) at %g %g %g", n[0], n[1], n[2]);
            /* write and read back: exactly what was written */
            char path[] = "/tmp/mpsfem_unit_pre.h5";
            mf_err_clear(&e);
            int w = model_write(&m, path, &e);
            int rd = w ? -1 : (int)model_read(&m2, path, &e);
            TL_CHECK(w == 0 && rd == 0 && same_model(&m, &m2), "model file round trip (3-D)", "write %d read %d: %s", w, rd,
                     e.msg);
            if (rd == 0)
                model_release(&m2);
            TL_CHECK(access("/tmp/mpsfem_unit_pre.h5.tmp", F_OK) != 0, "no temporary file left", "tmp exists");
            unlink(path);
            mf_err_clear(&e);
            TL_CHECK(model_write(&m, "/nonexistent-dir/x.h5", &e) == MF_EIO && strstr(e.msg, "/nonexistent-dir/x.h5"),
                     "unwritable output reported", "%s", e.msg);
        }
        model_release(&m);
        case_release(&c);
    }

    /* 2-D: beams, and the round trip */
    int st = build("cases/tank2d_e20.spec", 0, NULL, &c, &m, &r);
    int ok = st == 0 && m.nstruct == 2 && m.st[0].nvert == 2 && m.st[0].nelem == 50 && m.st[0].nnodes == 51 && m.st[0].nv == 0;
    TL_CHECK(ok, "2-D case gets beams (50 two-node elements per wall)", "st %d", st);
    int nmapped = 0;
    for (int p = 0; p < m.np; p++)
        nmapped += m.sid[p] == 0;
    TL_CHECK(nmapped == 4 * (int)floor(0.5 / 0.004 + 0.5), "2-D wall particles mapped", "%d mapped", nmapped);
    mf_err_clear(&e);
    int w = model_write(&m, "/tmp/mpsfem_unit_pre2.h5", &e);
    int rd = w ? -1 : (int)model_read(&m2, "/tmp/mpsfem_unit_pre2.h5", &e);
    TL_CHECK(w == 0 && rd == 0 && same_model(&m, &m2), "model file round trip (2-D)", "%s", e.msg);
    if (rd == 0)
        model_release(&m2);
    unlink("/tmp/mpsfem_unit_pre2.h5");
    model_release(&m);
    case_release(&c);

    /* open tank: no particle above wall_height, and no roof */
    char *open_[] = {"tank.wall_height=0.2"};
    st = build("cases/tank2d_rigid.spec", 1, open_, &c, &m, &r);
    double ymax = -1;
    for (int p = 0; p < m.np; p++)
        ymax = m.x[3 * p + 1] > ymax ? m.x[3 * p + 1] : ymax;
    TL_CHECK(st == 0 && !m.roof && ymax < 0.2, "wall_height trims the shell", "ymax %g", ymax);
    model_release(&m);
    case_release(&c);

    /* baffle: wall particles replace fluid in its slab (layers x l0 thick), all mapped to it */
    FILE *f = fopen("/tmp/mpsfem_baffle.spec", "w");
    fprintf(f, "[case]\nname=b\ndim=2\n[tank]\nsize=0.4 0.2\n[fluid]\nspacing=0.01\n[fill w]\nmin=0 0\nmax=0.4 0.1\n"
               "[structure gate]\nkind=baffle\nmin=0.2 0\nmax=0.2 0.15\nthickness=0.004\nyoungs_modulus=1e6\n"
               "density=1100\nelement_size=0.01\nedges=clamped free\nlayers=2\n[time]\nend=1\n");
    fclose(f);
    st = build("/tmp/mpsfem_baffle.spec", 0, NULL, &c, &m, &r);
    int nb = 0, nf = 0, stray = 0;
    for (int p = 0; p < m.np; p++) {
        nb += m.sid[p] == 0;
        nf += m.type[p] == PT_FLUID;
        stray += m.sid[p] == 0 && (m.type[p] != PT_WALL || fabs(m.x[3 * p] - 0.2) > 0.01);
    }
    TL_CHECK(st == 0 && nb == 2 * 15 && nf == 40 * 10 - 2 * 10 && stray == 0 && m.st[0].edge[1] == PLATE_EDGE_FREE,
             "baffle particles and mapping", "st %d, %d baffle, %d fluid, %d stray", st, nb, nf, stray);
    model_release(&m);
    case_release(&c);
    unlink("/tmp/mpsfem_baffle.spec");

    /* rigid structures: a wall of 5 layers from the floor to the roof (its plane on a cell face:
     * the tie puts the slab's middle cell above it, cells 13..17), W W D W W across it with
     * 2 wall layers, and a block on the floor (5 x 4 cells, centres in [min, max)), 3 x 2 of
     * them dummies with wall_layers = 1; every one at a lattice site of its own, sid -1, no
     * fluid inside; both stay in the model's structures, with no mesh; the round trip */
    f = fopen("/tmp/mpsfem_rigid.spec", "w");
    fprintf(f, "[case]\nname=r\ndim=2\n[tank]\nsize=0.4 0.2\n[fluid]\nspacing=0.01\n[fill w]\nmin=0 0\nmax=0.4 0.1\n"
               "[structure wall1]\nkind=rigid\nmin=0.15 0\nmax=0.15 0.2\nlayers=5\n"
               "[structure blk]\nkind=rigid\nmin=0.3 0\nmax=0.35 0.04\n[time]\nend=1\n");
    fclose(f);
    for (int wl = 2; wl >= 1; wl--) {
        char wls[32];
        snprintf(wls, sizeof wls, "tank.wall_layers=%d", wl);
        char *sets_r[] = {wls};
        st = build("/tmp/mpsfem_rigid.spec", 1, sets_r, &c, &m, &r);
        int nwall_r = 0, ndummy_r = 0, nblk_w = 0, nblk_d = 0, wrongtype = 0, fluid_in = 0, sid_bad = 0, nfluid = 0;
        for (int p = 0; p < m.np; p++) {
            const double *x = &m.x[3 * p];
            int col = (int)floor(x[0] / 0.01), row = (int)floor(x[1] / 0.01);
            int in_wall = col >= 13 && col <= 17 && row >= 0 && row < 20;
            int in_blk = col >= 30 && col < 35 && row >= 0 && row < 4;
            nfluid += m.type[p] == PT_FLUID;
            if (in_wall || in_blk) {
                fluid_in += m.type[p] == PT_FLUID;
                sid_bad += m.sid[p] != -1;
                int depth = in_wall ? (col - 13 < 17 - col ? col - 13 : 17 - col) : 99;
                if (in_blk) {
                    int dc = col - 30 < 34 - col ? col - 30 : 34 - col, dr = row < 3 - row ? row : 3 - row;
                    depth = dc < dr ? dc : dr;
                }
                wrongtype += m.type[p] != (depth < wl ? PT_WALL : PT_DUMMY);
                if (in_wall)
                    m.type[p] == PT_WALL ? nwall_r++ : ndummy_r++;
                else
                    m.type[p] == PT_WALL ? nblk_w++ : nblk_d++;
            }
        }
        int want_d = wl == 2 ? 20 : 3 * 20, want_bd = wl == 2 ? 0 : 3 * 2;
        snprintf(name, sizeof name, "rigid wall and block particles (wall_layers %d): counts, types, sid -1, no fluid", wl);
        TL_CHECK(st == 0 && nwall_r + ndummy_r == 5 * 20 && ndummy_r == want_d && nblk_w + nblk_d == 5 * 4 &&
                     nblk_d == want_bd && wrongtype == 0 && fluid_in == 0 && sid_bad == 0 &&
                     nfluid == 40 * 10 - 5 * 10 - 5 * 4 && r.rigid[0][0] == nwall_r && r.rigid[0][1] == ndummy_r &&
                     r.rigid[1][0] == nblk_w && r.rigid[1][1] == nblk_d,
                 name, "st %d: wall %d + %d dummy, block %d + %d dummy, %d wrong types, %d fluid inside, %d sid, %d fluid",
                 st, nwall_r, ndummy_r, nblk_w, nblk_d, wrongtype, fluid_in, sid_bad, nfluid);
        int dup = st ? -1 : duplicate_sites(&m);
        snprintf(name, sizeof name, "rigid structures reaching the floor and roof: one particle per lattice site (wall_layers %d)", wl);
        TL_CHECK(dup == 0, name, "%d duplicate sites", dup);
        TL_CHECK(st == 0 && m.nstruct == 2 && m.st[0].kind == CASE_RIGID && m.st[0].nnodes == 0 && m.st[0].nelem == 0 &&
                     m.st[0].nu == 0 && m.st[0].axis == 0 && m.st[0].uaxis == 1 && m.st[0].lu == 0.2 &&
                     m.st[1].kind == CASE_RIGID && m.st[1].axis == -1 && m.st[1].nnodes == 0,
                 wl == 2 ? "rigid structures kept in the model, no mesh" : "rigid structures kept in the model, no mesh (1 layer)",
                 "nstruct %d", m.nstruct);
        if (wl == 2) {
            mf_err_clear(&e);
            w = model_write(&m, "/tmp/mpsfem_unit_rigid.h5", &e);
            rd = w ? -1 : (int)model_read(&m2, "/tmp/mpsfem_unit_rigid.h5", &e);
            TL_CHECK(w == 0 && rd == 0 && same_model(&m, &m2) && m2.st[1].axis == -1 && m2.st[0].nnodes == 0,
                     "model file round trip with a rigid wall and block", "write %d read %d: %s", w, rd, e.msg);
            if (rd == 0)
                model_release(&m2);
            unlink("/tmp/mpsfem_unit_rigid.h5");
        }
        model_release(&m);
        case_release(&c);
    }
    /* every shipped case: no two particles at one lattice site (baffles and rigid walls
     * replace cells, never add to them) */
    static const char *cases_dup[] = {"cases/gate2d.spec", "cases/dambreak2d_obstacle.spec", "cases/tank2d_e20.spec"};
    for (int k = 0; k < 3; k++) {
        st = build(cases_dup[k], 0, NULL, &c, &m, &r);
        int dup = st ? -1 : duplicate_sites(&m);
        snprintf(name, sizeof name, "%s: one particle per lattice site", cases_dup[k]);
        TL_CHECK(st == 0 && dup == 0, name, "st %d, %d duplicates", st, dup);
        if (!st)
            model_release(&m);
        case_release(&c);
    }
    unlink("/tmp/mpsfem_rigid.spec");

    /* a cosine top (surface_amplitude): per lattice column, the cells whose centre lies below
     * max_y + A cos(pi (x - x0) / L) with L the box's lattice length (0.4 m, 40 columns) */
    f = fopen("/tmp/mpsfem_cos.spec", "w");
    fprintf(f, "[case]\nname=c\ndim=2\n[tank]\nsize=0.4 0.3\n[fluid]\nspacing=0.01\n[fill w]\nmin=0 0\nmax=0.4 0.1\n"
               "surface_amplitude=0.035\n[time]\nend=1\n");
    fclose(f);
    st = build("/tmp/mpsfem_cos.spec", 0, NULL, &c, &m, &r);
    int want = 0, cols[40] = {0}, bad = 0;
    for (int i = 0; i < 40; i++)
        for (int j = 0; j < 30; j++)
            want += (j + 0.5) * 0.01 < 0.1 + 0.035 * cos(3.14159265358979323846 * (i + 0.5) * 0.01 / 0.4);
    for (int p = 0; p < m.np; p++)
        if (m.type[p] == PT_FLUID) {
            int i = (int)floor(m.x[3 * p] / 0.01);
            if (i >= 0 && i < 40)
                cols[i]++;
        }
    bad = cols[0] != 13 || cols[39] != 7 || cols[19] != 10; /* crest 0.135 m, trough 0.065 m, node 0.1 m */
    TL_CHECK(st == 0 && m.nfluid == want && m.nfluid == 400 && !bad, "cosine top: first-mode surface, volume kept",
             "st %d, %d fluid (want %d), columns %d %d %d", st, m.nfluid, want, cols[0], cols[19], cols[39]);
    model_release(&m);
    case_release(&c);
    unlink("/tmp/mpsfem_cos.spec");

    /* a structure-only scene has no particles */
    st = build("cases/plate_clamped.spec", 0, NULL, &c, &m, &r);
    TL_CHECK(st == 0 && m.np == 0 && m.nstruct == 1 && m.st[0].nelem == 600, "structure-only scene: plate, no particles",
             "np %d", m.np);
    model_release(&m);
    case_release(&c);
    return tl_finish();
}
