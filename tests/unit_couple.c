/* unit_couple.c - the coupling's interpolations against the paper's own checks (docs/method.md
 * section 3), on the shipped cases cases/interp_force.spec and cases/interp_deflection.spec:
 *   force (eq. 21): wall pressure 10000 - 20000 y Pa; the bottom-centre node gets 1.0 N within
 *     1 % (the paper: 0.996 N); the consistent variant's nodal forces sum to the integral of
 *     the pressure over the plate (300 N) within 0.5 %;
 *   deflection (eq. 22): nodal w = -0.01 f(y) f(z) sin(20 pi t); the particle at the plate
 *     centre follows -0.01 sin(20 pi t) with an amplitude error under 1 %;
 *   the loads do not depend on the particles' memory order (the fluid re-sorts them). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "case.h"
#include "couple.h"
#include "model.h"
#include "motion.h"
#include "mps.h"
#include "plate.h"
#include "pre_build.h"
#include "testlib.h"

static int build(const char *path, mf_case *c, mf_model *m)
{
    spec s = {0};
    mf_err e;
    mf_err_clear(&e);
    memset(c, 0, sizeof *c);
    memset(m, 0, sizeof *m);
    if (case_load(c, &s, path, NULL, 0, NULL, 0, &e)) {
        spec_print_errors(&s, "unit_couple");
        spec_release(&s);
        return -1;
    }
    char *text = spec_resolved_text(&s);
    pre_report r;
    memset(&r, 0, sizeof r);
    int st = pre_build(c, text, m, &r, &e);
    free(text);
    spec_release(&s);
    if (st)
        printf("unit_couple: %s\n", e.msg);
    return st;
}

typedef struct scene {
    mf_case c;
    mf_model m;
    mps_sys s;
    motion mo;
    couple *cp;
} scene;

static int scene_open(scene *x, const char *path, int load_model)
{
    mf_err e;
    mf_err_clear(&e);
    if (build(path, &x->c, &x->m))
        return -1;
    x->c.st[0].load_model = load_model;
    x->c.st[0].load_source = 0; /* the paper's check puts the pressure on the wall particles */
    if (motion_init(&x->mo, &x->c, &x->m.motion, &e) || mps_init(&x->s, &x->m, &x->c, &e) ||
        couple_new(&x->m, &x->c, 1e-4, &x->cp, &e) || !x->cp) {
        printf("unit_couple: %s: %s\n", path, e.msg);
        return -1;
    }
    couple_attach(x->cp, &x->s);
    return 0;
}

static void scene_close(scene *x)
{
    couple_free(&x->cp);
    mps_release(&x->s);
    motion_release(&x->mo);
    model_release(&x->m);
    case_release(&x->c);
}

static void force_checks(void)
{
    for (int variant = 1; variant <= 2; variant++) { /* 1 kernel (eq. 21), 2 consistent */
        scene x;
        if (scene_open(&x, "cases/interp_force.spec", variant)) {
            TL_CHECK(0, "interp_force scene", "cannot build it");
            return;
        }
        const model_structure *p = couple_model_structure(x.cp, 0);
        for (int i = 0; i < x.s.np; i++) /* "x" of the paper is the height on the wall */
            x.s.p[i] = x.s.type[i] == PT_WALL ? 10000 - 20000 * x.s.X0[3 * i + 1] : 0;
        int nn = p->nnodes;
        double *fn = calloc((size_t)nn, sizeof *fn), *pn = calloc((size_t)nn, sizeof *pn);
        couple_loads(x.cp, 0, &x.s, &x.mo, 0, fn, pn, NULL);
        /* bottom centre: u = y = 0 (i = 0), v = z = 0 (j = nv / 2) */
        int n0 = (p->nv / 2) * (p->nu + 1);
        TL_CHECK(fabs(p->node[3 * n0 + 1]) < 1e-12 && fabs(p->node[3 * n0 + 2]) < 1e-12, "interp_force bottom-centre node",
                 "node %d at (%g, %g, %g)", n0, p->node[3 * n0], p->node[3 * n0 + 1], p->node[3 * n0 + 2]);
        if (variant == 1) {
            printf("# eq. 21 bottom-centre node force %.6f N (paper 0.996 N, theory 1.0 N)\n", fn[n0]);
            TL_REL(fn[n0], 1.0, 0.01, "interp_force: eq. 21 gives the bottom-centre node 1.0 N within 1 %");
            double sum = 0;
            for (int n = 0; n < nn; n++)
                sum += fn[n];
            printf("# eq. 21 nodal forces sum to %.4f N against the pressure's integral 300 N (%+.2f %%: every edge "
                   "node takes a full lcell^2)\n", sum, 100 * (sum / 300 - 1));
        } else {
            plate_desc d = {.dim = 3, .nu = p->nu, .nv = p->nv, .lu = p->lu, .lv = p->lv, .thickness = p->thickness,
                            .E = p->E, .poisson = p->poisson, .density = p->density};
            plate *pl;
            mf_err e;
            mf_err_clear(&e);
            if (plate_new(&d, 1e-4, &pl, &e)) {
                TL_CHECK(0, "interp_force plate", "%s", e.msg);
            } else {
                double *F = calloc((size_t)plate_ndof(pl), sizeof *F), sum = 0;
                plate_load(pl, fn, pn, F);
                for (int n = 0; n < nn; n++)
                    sum += F[4 * n];
                printf("# consistent nodal forces sum to %.4f N against the pressure's integral 300 N (%+.3f %%)\n",
                       sum, 100 * (sum / 300 - 1));
                TL_REL(sum, 300.0, 0.005, "interp_force: the consistent forces sum to the pressure's integral within 0.5 %");
                free(F);
                plate_free(&pl);
            }
            /* memory order: reverse the slots, the loads must not change (bitwise) */
            double *fn2 = calloc((size_t)nn, sizeof *fn2), *pn2 = calloc((size_t)nn, sizeof *pn2);
            int np = x.s.np;
            for (int i = 0; i < np / 2; i++) {
                int j = np - 1 - i, ti = x.s.id[i];
                double tp = x.s.p[i];
                x.s.id[i] = x.s.id[j], x.s.id[j] = ti;
                x.s.p[i] = x.s.p[j], x.s.p[j] = tp;
            }
            couple_loads(x.cp, 0, &x.s, &x.mo, 0, fn2, pn2, NULL);
            TL_CHECK(!memcmp(pn, pn2, (size_t)nn * sizeof *pn), "interp_force: the loads do not depend on the slot order",
                     "they changed when the slots were reversed");
            free(fn2);
            free(pn2);
        }
        free(fn);
        free(pn);
        scene_close(&x);
    }
}

static void deflection_checks(void)
{
    scene x;
    if (scene_open(&x, "cases/interp_deflection.spec", 0)) {
        TL_CHECK(0, "interp_deflection scene", "cannot build it");
        return;
    }
    const model_structure *p = couple_model_structure(x.cp, 0);
    /* the wall particle nearest the plate centre (y = 0.25, z = 0) in the layer facing the fluid */
    int c = -1;
    double best = INFINITY;
    for (int i = 0; i < x.s.np; i++) {
        const double *X = &x.s.X0[3 * i];
        if (x.s.sid[i] != 0 || x.s.type[i] != PT_WALL || X[0] < -x.m.l0)
            continue;
        double d = hypot(X[1] - 0.25, X[2]);
        if (d < best)
            best = d, c = i;
    }
    size_t len = couple_state_len(x.cp), nd = (len - 3) / 3;
    double *buf = calloc(len, sizeof *buf), amp = 0, err = 0;
    const double yc = x.s.X0[3 * c + 1], zc = x.s.X0[3 * c + 2];
    const double fc = (8 * yc - 16 * yc * yc) * (1 - 2500.0 / 9 * zc * zc);
    mf_err e;
    mf_err_clear(&e);
    int ok = 1;
    for (int k = 0; k <= 200 && ok; k++) {
        double t = 0.1 * k / 200, a = -0.01 * sin(20 * 3.14159265358979323846 * t);
        memset(buf, 0, len * sizeof *buf);
        for (int n = 0; n < p->nnodes; n++) {
            int i = n % (p->nu + 1), j = n / (p->nu + 1);
            if (i == 0 || i == p->nu || j == 0 || j == p->nv)
                continue; /* clamped: held at zero (f vanishes there, up to rounding) */
            double y = p->node[3 * n + 1], z = p->node[3 * n + 2];
            buf[4 * (size_t)n] = a * (8 * y - 16 * y * y) * (1 - 2500.0 / 9 * z * z);
        }
        (void)nd;
        if (couple_set_state(x.cp, buf, len, &e)) {
            TL_CHECK(0, "interp_deflection state", "%s", e.msg);
            ok = 0;
            break;
        }
        mps_place_walls(&x.s, &x.mo, t);
        if (k == 5) { /* at the centre node (a node: the bilinear value is the nodal one) */
            double P[3] = {0, 0.25, 0}, Q[3], wc = a; /* f(0.25) f(0) = 1 */
            couple_probe_point(x.cp, P, Q);
            TL_CHECK(fabs(Q[0] + wc) < 1e-15 && Q[1] == P[1] && Q[2] == P[2],
                     "a probe on the elastic wall's face moves with it", "moved to (%g, %g, %g), want x = %g", Q[0], Q[1],
                     Q[2], -wc);
            double in[3] = {0.3 * x.m.l0, 0.25, 0}, sd = x.s.walls.surface(x.s.walls.ctx, 0, 0, in);
            TL_CHECK(fabs(sd + wc) < 1e-15, "the wall limit's surface follows the deflected wall", "surface moved by %g, want %g",
                     sd, -wc);
            double far[3] = {0.3 * x.m.l0, 0.25, 0}, so = x.s.walls.surface(x.s.walls.ctx, 0, 1, far);
            TL_CHECK(so == 0, "the rigid opposite wall's surface does not move", "moved by %g", so);
        }
        double w = -(x.s.x[3 * c] - x.s.X0[3 * c]); /* the left wall's outward normal is -x */
        amp = fmax(amp, fabs(w));
        err = fmax(err, fabs(w - a * fc));
    }
    if (ok) {
        printf("# eq. 22 particle at (%.4f, %.4f, %.4f) m: amplitude %.6f mm against 10 mm (%+.3f %%); against the "
               "exact deflection there (%.6f mm) the largest error is %.3g mm\n",
               x.s.X0[3 * c], yc, zc, 1e3 * amp, 100 * (amp / 0.01 - 1), 10 * fc, 1e3 * err);
        TL_REL(amp, 0.01, 0.01, "interp_deflection: the centre particle follows -0.01 sin(20 pi t), amplitude within 1 %");
    }
    free(buf);
    scene_close(&x);
}

int main(void)
{
    force_checks();
    deflection_checks();
    return tl_finish();
}
