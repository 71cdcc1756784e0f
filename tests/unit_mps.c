/* unit_mps.c - properties of the MPS step (solver/mps.c) on the hydrostatic columns:
 *   - the projection alone (no gravity, viscosity, collisions or density term, no clamp):
 *     a power iteration on a jittered lattice finds the largest energy amplification per
 *     step.  With the sum-form gradient (eq. 4, minus the adjoint of the eq. 5 divergence)
 *     the projection is symmetric and amplifies nothing at re_lap = 3.1 l0 (2-D) and 2.1,
 *     3.1, 4.0 l0 (3-D); the min form amplifies a mode by over 0.5 % per step (the
 *     instability of issue 3), and so does the sum form in 2-D at re_lap = 4.0 l0, where
 *     the Laplacian is too weak for the divergence of the gradient (over-correction);
 *   - one bare projection step of a solenoidal field (the column's first sloshing mode) keeps
 *     its energy on the lattice, and loses about 1e-4 of it on a jittered packing: a loss
 *     per step, so the wave's damping grows as 1/dt (issue 3);
 *   - given the exact hydrostatic pressure on a jittered column, the hydrostatic split
 *     (mps.hydrostatic_split) cuts the pressure acceleration's error by over half: the sum
 *     form's zeroth-order term no longer sees the absolute pressure;
 *   - the hard wall limit puts a fluid particle that crossed the floor back on its surface,
 *     removes its velocity into the floor and counts the correction; with the limit off the
 *     particle stays beyond;
 *   - a lone fluid particle far above the column is a free-surface particle (P = 0) and the
 *     step stays finite. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "case.h"
#include "model.h"
#include "motion.h"
#include "mps.h"
#include "pre_build.h"
#include "testlib.h"

static unsigned long long rng = 0x9E3779B97F4A7C15ULL;
#define urand() tl_urand(&rng)

typedef struct scene {
    mf_case c;
    mf_model m;
    motion mo;
    mps_sys s;
} scene;

static int setup(scene *sc, const char *path, int nset, char **sets)
{
    spec sp = {0};
    mf_err e;
    mf_err_clear(&e);
    memset(sc, 0, sizeof *sc);
    if (case_load(&sc->c, &sp, path, NULL, nset, sets, 0, &e)) {
        spec_print_errors(&sp, "unit_mps");
        spec_release(&sp);
        return -1;
    }
    char *text = spec_resolved_text(&sp);
    pre_report r;
    int st = pre_build(&sc->c, text, &sc->m, &r, &e);
    free(text);
    spec_release(&sp);
    if (st || motion_init(&sc->mo, &sc->c, &e) || mps_init(&sc->s, &sc->m, &sc->c, &e)) {
        fprintf(stderr, "unit_mps: %s\n", e.msg);
        return -1;
    }
    mps_place_walls(&sc->s, &sc->mo, 0);
    return 0;
}

static void teardown(scene *sc)
{
    mps_release(&sc->s);
    motion_release(&sc->mo);
    model_release(&sc->m);
    case_release(&sc->c);
}

static double kinetic(const mps_sys *s)
{
    double k = 0;
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID)
            for (int q = 0; q < 3; q++)
                k += 0.5 * s->v[3 * i + q] * s->v[3 * i + q];
    return k;
}

static void projection_energy(const char *path, const char *form, double re_lap, int expect_stable)
{
    char *sets[] = {"fluid.gravity=0", "fluid.viscosity=0", "mps.gamma=0", "mps.collision_distance=0",
                    "mps.clamp_negative=no", NULL, "fluid.spacing=0.01", NULL};
    char g[64], rl[64];
    snprintf(g, sizeof g, "mps.gradient=%s", form);
    snprintf(rl, sizeof rl, "mps.re_laplacian=%g", re_lap);
    sets[5] = g;
    sets[7] = rl;
    scene sc;
    if (setup(&sc, path, 8, sets)) {
        TL_CHECK(0, "projection energy: set up", "no scene");
        return;
    }
    mps_sys *s = &sc.s;
    double l0 = s->par.l0, worst = 0;
    for (int i = 0; i < s->np; i++) /* jitter the fluid by up to 0.1 l0: a disordered lattice */
        if (s->type[i] == PT_FLUID)
            for (int q = 0; q < s->par.dim; q++)
                s->x[3 * i + q] += 0.2 * l0 * (urand() - 0.5);
    /* power iteration: repeat the projection, rescaling the velocity to its start energy,
     * so that the ratio converges to the largest amplification of any mode */
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID)
            for (int q = 0; q < s->par.dim; q++)
                s->v[3 * i + q] = 0.01 * (urand() - 0.5);
    double k0 = kinetic(s), last = 0;
    int ok = 1;
    for (int it = 0; it < 150 && ok; it++) {
        mps_step_stats st;
        mf_err e;
        mf_err_clear(&e);
        if (mps_step(s, &sc.mo, 0, 1e-4, &st, &e)) {
            ok = 0;
            break;
        }
        double k1 = kinetic(s);
        last = k1 / k0;
        worst = fmax(worst, last);
        double f = sqrt(k0 / k1);
        for (int i = 0; i < s->np; i++)
            if (s->type[i] == PT_FLUID)
                for (int q = 0; q < 3; q++)
                    s->v[3 * i + q] *= f;
    }
    /* sum: I - Q with Q = D^T A^-1 D symmetric positive semi-definite, so a mode can grow
     * only if Q over-corrects it by more than a factor 2.  Measured here (l0 = 1 cm, 150
     * iterations): 0.99996 for sum, 1.0149 for min; on the 5 mm column with 300 iterations
     * sum reaches 1.00025 (a marginal mode) and min 1.0148 */
    char name[160];
    snprintf(name, sizeof name, "%d-D projection, gradient = %s, re_lap = %g l0: largest energy amplification per step %.6f (%s)",
             s->par.dim, form, re_lap, worst, expect_stable ? "at most 1 + 1e-3" : "above 1 + 5e-3");
    if (expect_stable)
        TL_CHECK(ok && worst <= 1 + 1e-3, name, "a mode grows by a factor %.6f per step", worst);
    else
        TL_CHECK(ok && worst > 1 + 5e-3, name, "no growing mode found (worst %.6f): the test lost its teeth", worst);
    teardown(&sc);
}

/* The energy one bare projection step keeps of a solenoidal field: the first sloshing mode
 * of the column's potential flow, phi = cos(k x) cosh(k y), k = pi / W.  The exact
 * projection keeps all of it; what the MPS projection removes per step is removed again at
 * every step, so the wave's damping per period grows as 1/dt. */
static double wave_kept(const char *path, double re_lap, double jitter)
{
    char *sets[] = {"fluid.gravity=0", "fluid.viscosity=0", "mps.gamma=0", "mps.collision_distance=0",
                    "mps.clamp_negative=no", NULL};
    char rl[64];
    snprintf(rl, sizeof rl, "mps.re_laplacian=%g", re_lap);
    sets[5] = rl;
    scene sc;
    if (setup(&sc, path, 6, sets))
        return -1;
    mps_sys *s = &sc.s;
    double l0 = s->par.l0, W = 0;
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID)
            W = fmax(W, s->x[3 * i] + 0.5 * l0);
    double k = 3.14159265358979323846 / W;
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID) {
            double x = s->x[3 * i], y = s->x[3 * i + 1];
            s->v[3 * i] = -0.01 * sin(k * x) * cosh(k * y);
            s->v[3 * i + 1] = 0.01 * cos(k * x) * sinh(k * y);
            for (int q = 0; q < s->par.dim; q++)
                s->x[3 * i + q] += jitter * l0 * (urand() - 0.5);
        }
    double k0 = kinetic(s);
    mps_step_stats st;
    mf_err e;
    mf_err_clear(&e);
    double kept = mps_step(s, &sc.mo, 0, 1e-4, &st, &e) ? -1 : kinetic(s) / k0;
    teardown(&sc);
    return kept;
}

/* The hydrostatic split (mps.hydrostatic_split): on a jittered column given the exact
 * hydrostatic pressure, the pressure acceleration should cancel gravity.  The sum form's
 * zeroth-order term 2 P_i sum_j (r_ij / r_ij^2) W_ij makes an error proportional to the
 * absolute pressure; the split leaves it only the pressure above the reference level.
 * This checks the force for a given pressure only; what a run's pressures read is in
 * make verify and cases/README.md.
 * Returns the rms of |a - g e_y| over the fluid deeper than 5 l0 and 3 l0 off the walls. */
static double hydrostatic_accel_error(double split)
{
    char sp[64];
    snprintf(sp, sizeof sp, "mps.hydrostatic_split=%g", split);
    char *sets[] = {"fluid.viscosity=0", "mps.collision_distance=0", "mps.shifting=0.02", sp};
    scene sc;
    if (setup(&sc, "cases/hydrostatic2d.spec", 4, sets))
        return -1;
    mps_sys *s = &sc.s;
    double l0 = s->par.l0, h = 0, W = 0, g = s->par.g, rho = s->par.rho;
    unsigned long long seed = 0x1234567ULL;
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID) {
            h = fmax(h, s->x[3 * i + 1] + 0.5 * l0);
            W = fmax(W, s->x[3 * i] + 0.5 * l0);
            for (int q = 0; q < 2; q++)
                s->x[3 * i + q] += 0.2 * l0 * (tl_urand(&seed) - 0.5);
        }
    mps_step_stats st;
    mf_err e;
    mf_err_clear(&e);
    double *P = calloc((size_t)s->np, sizeof *P), *acc = calloc(3 * (size_t)s->np, sizeof *acc), err = -1;
    if (P && acc && !mps_step(s, &sc.mo, 0, 1e-6, &st, &e)) { /* builds the neighbour lists */
        for (int i = 0; i < s->np; i++) {
            double y = s->x[3 * i + 1];
            P[i] = s->type[i] == PT_DUMMY ? 0 : rho * g * fmax(0, h - y);
        }
        double sum = 0;
        int n = 0, ok = mps_pressure_accel(s, P, acc, &e) >= 0;
        for (int i = 0; ok && i < s->np; i++) {
            double x = s->x[3 * i], y = s->x[3 * i + 1];
            if (s->type[i] != PT_FLUID || y > h - 5 * l0 || y < 3 * l0 || x < 3 * l0 || x > W - 3 * l0)
                continue;
            sum += acc[3 * i] * acc[3 * i] + (acc[3 * i + 1] - g) * (acc[3 * i + 1] - g);
            n++;
        }
        err = ok && n ? sqrt(sum / n) : -1;
    }
    free(P);
    free(acc);
    teardown(&sc);
    return err;
}

/* index of the fluid particle nearest (x, y) */
static int nearest_fluid(const mps_sys *s, double x, double y)
{
    int best = -1;
    double bd = 1e30;
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID) {
            double d = hypot(s->x[3 * i] - x, s->x[3 * i + 1] - y);
            if (d < bd)
                bd = d, best = i;
        }
    return best;
}

static void wall_limit(int on)
{
    char *sets[] = {"fluid.gravity=0", on ? "mps.wall_limit=yes" : "mps.wall_limit=no"};
    scene sc;
    if (setup(&sc, "cases/hydrostatic2d.spec", 2, sets)) {
        TL_CHECK(0, "wall limit: set up", "no scene");
        return;
    }
    mps_sys *s = &sc.s;
    double l0 = s->par.l0;
    int i = nearest_fluid(s, 0.1, 0.5 * l0);
    s->x[3 * i + 1] = -0.2 * l0; /* crossed the floor, moving down at 1 m/s */
    s->v[3 * i + 1] = -1.0;
    mps_step_stats st;
    mf_err e;
    mf_err_clear(&e);
    int bad = mps_step(s, &sc.mo, 0, 1e-4, &st, &e);
    int j = -1;
    for (int k = 0; k < s->np; k++) /* slots are reordered by the neighbour build: find it again */
        if (s->type[k] == PT_FLUID && s->x[3 * k + 1] < 0.3 * l0 && fabs(s->x[3 * k] - 0.1) < 0.5 * l0 &&
            (j < 0 || s->x[3 * k + 1] < s->x[3 * j + 1]))
            j = k;
    if (on)
        TL_CHECK(!bad && j >= 0 && s->x[3 * j + 1] >= 0 && s->v[3 * j + 1] >= 0 && st.wall_fixed == 1,
                 "wall limit: a particle beyond the floor is put back on it, its velocity into the floor removed",
                 "step %d, y = %g m, v_y = %g m/s, corrections %d", bad, j >= 0 ? s->x[3 * j + 1] : NAN,
                 j >= 0 ? s->v[3 * j + 1] : NAN, st.wall_fixed);
    else
        TL_CHECK(!bad && j >= 0 && s->x[3 * j + 1] < 0 && st.wall_fixed == 0,
                 "wall limit off: the particle stays beyond the floor (the limit is what holds it)",
                 "step %d, y = %g m, corrections %d", bad, j >= 0 ? s->x[3 * j + 1] : NAN, st.wall_fixed);
    teardown(&sc);
}

static void lone_particle(void)
{
    char *sets[] = {"time.dt=1e-4"};
    scene sc;
    if (setup(&sc, "cases/hydrostatic2d.spec", 1, sets)) {
        TL_CHECK(0, "lone particle: set up", "no scene");
        return;
    }
    mps_sys *s = &sc.s;
    int i = nearest_fluid(s, 0.1, 0.14);
    double id = s->id[i];
    s->x[3 * i + 1] = 0.19; /* 4 cm above the column, nobody within re_n */
    mps_step_stats st;
    mf_err e;
    mf_err_clear(&e);
    int bad = mps_step(s, &sc.mo, 0, 1e-4, &st, &e);
    int j = -1;
    for (int k = 0; k < s->np; k++)
        if (s->id[k] == id)
            j = k;
    TL_CHECK(!bad && j >= 0 && s->surf[j] && s->p[j] == 0 && isfinite(s->x[3 * j + 1]),
             "a lone fluid particle is a free-surface particle and the step stays finite",
             "step %d (%s), surface %d, P %g", bad, e.msg, j >= 0 ? s->surf[j] : -1, j >= 0 ? s->p[j] : NAN);
    teardown(&sc);
}

/* The probes' pressure is the one the momentum equation acts with: max(P, 0) under the
 * clamp; with the hydrostatic split R + max(P - R, 0), after a step has built R. */
static void acting_pressure(void)
{
    char *split[] = {"mps.hydrostatic_split=2", "mps.shifting=0.02"};
    scene sc;
    if (setup(&sc, "cases/slosh2d_deep.spec", 2, split)) {
        TL_CHECK(0, "acting pressure: set up", "no scene");
        return;
    }
    mps_sys *s = &sc.s;
    mps_step_stats st;
    mf_err e;
    mf_err_clear(&e);
    int bad = 0, wrong = 0;
    for (int k = 0; k < 3 && !bad; k++) /* the columns' amplitudes come from the last pressure */
        bad = mps_step(s, &sc.mo, k * 2.5e-4, 2.5e-4, &st, &e);
    int i = nearest_fluid(s, 0.45, 0.1);
    double R = s->split.R[i], P = s->p[i];
    s->p[i] = 0.5 * R; /* below R: the model acted with R */
    wrong += mps_acting_pressure(s, i) != R;
    s->p[i] = R + 7; /* above: the pressure itself */
    wrong += mps_acting_pressure(s, i) != R + 7;
    s->p[i] = P;
    s->split.on = 0; /* no split: the clamp alone */
    s->p[i] = -50;
    wrong += mps_acting_pressure(s, i) != 0;
    s->p[i] = 50;
    wrong += mps_acting_pressure(s, i) != 50;
    TL_CHECK(!bad && R > 1000 && wrong == 0, "probe pressure = the pressure the model acts with (split, clamp)",
             "step %d, R %g Pa, %d wrong", bad, R, wrong);
    teardown(&sc);
}

int main(void)
{
    const char *h2 = "cases/hydrostatic2d.spec", *h3 = "cases/hydrostatic3d.spec";
    projection_energy(h2, "sum", 3.1, 1);
    projection_energy(h2, "min", 3.1, 0);
    projection_energy(h2, "sum", 4.0, 0);
    projection_energy(h3, "sum", 2.1, 1);
    projection_energy(h3, "sum", 3.1, 1);
    projection_energy(h3, "sum", 4.0, 1); /* stable here: the 3-D tank's trouble at 4.0 is elsewhere (issue 3) */
    /* measured (2-D column, l0 = 5 mm), energy kept per step:
     *   re_lap 2.1 / 3.1 / 4.1 l0, lattice:         0.999994 / 0.999992 / 0.999987
     *   the same, jittered by up to 0.1 l0:          0.999938 / 0.999922 / 0.999907
     * so a disordered packing loses about 1e-4 of a wave's energy per step: 30 % per period
     * of the 0.9 m tank's deep mode (T = 1.17 s) at dt = 2.5e-4 s, more at smaller dt. */
    double kl = wave_kept(h2, 3.1, 0), kj = wave_kept(h2, 3.1, 0.2);
    TL_CHECK(kl >= 1 - 2e-5, "projection of a sloshing mode on the lattice keeps all but 2e-5 of its energy per step",
             "kept %.6f", kl);
    TL_CHECK(kj < 1 - 2e-5 && kj >= 1 - 5e-4,
             "projection of a sloshing mode on a jittered packing loses 2e-5 to 5e-4 of its energy per step (1e-4 measured)",
             "kept %.6f", kj);
    double e0 = hydrostatic_accel_error(0), e3 = hydrostatic_accel_error(3);
    printf("# hydrostatic pressure on a jittered column: rms pressure-acceleration error %.4f m/s^2 (paper's sum form), "
           "%.4f m/s^2 (hydrostatic split at 3 l0)\n", e0, e3);
    TL_CHECK(e0 > 0 && e3 >= 0 && e3 < 0.5 * e0,
             "the hydrostatic split removes most of the sum form's error on a jittered column at rest",
             "rms error %.4f with the split, %.4f without", e3, e0);
    wall_limit(1);
    wall_limit(0);
    lone_particle();
    acting_pressure();
    return tl_finish();
}
