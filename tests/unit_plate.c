/* test_plate.c - unit and verification tests of the structural solver (solver/plate*.c).
 *
 * Kernels against closed forms and patch tests; consistent loads against exact integrals;
 * clamped, pinned and cantilever plates and beams against the classical solutions of
 * docs/method.md section 5 and tests/data/clamped_plate.csv; Newmark free and damped vibration;
 * factor-once and timing, restart, bad input.  Material of the project (docs/method.md
 * section 2): E = 40 MPa, rho_s = 1800 kg/m^3, t = 0.004 m, nu = 0.3.
 *
 * Lines starting with "# " are information: the convergence tables, measured errors and
 * timings that solver/PLATE.md quotes.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "plate.h"
#include "plate_elem.h"
#include "testlib.h"

static const double PI = 3.14159265358979323846;
static const double Q = 1000.0; /* test pressure, Pa */

static plate_desc material(int dim, int nu, int nv, double lu, double lv, plate_edge e0,
                           plate_edge e1, plate_edge e2, plate_edge e3)
{
    plate_desc d = {dim, nu, nv, lu, lv, 0.004, 40e6, 0.3, 1800.0, 0.0, 0.0, {e0, e1, e2, e3}, 0, 1.0, 0};
    return d;
}

static plate_desc clamped(int nu, int nv, double lu, double lv)
{
    plate_edge c = PLATE_CLAMPED;
    return material(3, nu, nv, lu, lv, c, c, c, c);
}

static plate_desc beam(int n, double l, plate_edge e0, plate_edge e1)
{
    return material(2, n, 0, l, 0.0, e0, e1, PLATE_FREE, PLATE_FREE);
}

/* sqrt(D / (rho t)): omega = lambda^2 / a^2 times this */
static double wave_factor(const plate_desc *d)
{
    return sqrt(plate_rigidity(d) / (d->density * d->thickness));
}

static int centre_node(const plate_desc *d) { return (d->nv / 2) * (d->nu + 1) + d->nu / 2; }

static double *filled(int n, double value)
{
    double *x = malloc((size_t)n * sizeof *x);
    for (int i = 0; i < n; i++)
        x[i] = value;
    return x;
}

/* Reports a failed call as a FAIL line; returns 1 if st is not MF_OK. */
static int failed(mf_status st, const char *what, const mf_err *e)
{
    if (st != MF_OK)
        TL_CHECK(0, what, "status %d: %s", st, e->msg);
    return st != MF_OK;
}

/* plate_set_state from separate y, v, a (ndof each); a generalized-alpha plate's last load is 0 */
static mf_status set_state3(plate *p, const double *y, const double *v, const double *a, mf_err *e)
{
    size_t nd = (size_t)plate_ndof(p), len = plate_state_len(p);
    double *buf = calloc(len, sizeof *buf);
    if (!buf)
        return MF_ERR(e, MF_ENOMEM, "out of memory");
    memcpy(buf, y, nd * sizeof *buf);
    memcpy(buf + nd, v, nd * sizeof *buf);
    memcpy(buf + 2 * nd, a, nd * sizeof *buf);
    mf_status st = plate_set_state(p, buf, e);
    free(buf);
    return st;
}

static plate *new_plate(const plate_desc *d, double dt)
{
    mf_err e;
    plate *p = NULL;
    mf_err_clear(&e);
    return failed(plate_new(d, dt, &p, &e), "plate_new", &e) ? NULL : p;
}

/* Static deflection and moments under a uniform pressure Q; w, mu, mv may be NULL. */
static int static_uniform(const plate_desc *d, double *w, double *mu, double *mv)
{
    plate *p = new_plate(d, 1e-4);
    if (!p)
        return 1;
    mf_err e;
    mf_err_clear(&e);
    double *q = filled(plate_nnodes(p), Q);
    int bad = failed(plate_static(p, NULL, q, &e), "plate_static", &e);
    if (w)
        plate_deflection(p, w);
    plate_moments(p, mu, mv, NULL);
    free(q);
    plate_free(&p);
    return bad;
}

static double first_omega(const plate_desc *d)
{
    mf_err e;
    double omega = NAN;
    mf_err_clear(&e);
    failed(plate_first_frequency(d, &omega, &e), "plate_first_frequency", &e);
    return omega;
}

/* ---- kernels ---- */

static void test_hermite(void)
{
    /* 1-D Hermite integrals against the closed forms (e.g. Przemieniecki 1968) */
    double h = 0.3, hh = h * h, m0[16], m1[16], m2[16], m20[16], pl[8];
    herm_integrals(h, m0, m1, m2, m20, pl);
    const double c0[16] = {156, 22 * h, 54, -13 * h, 22 * h, 4 * hh, 13 * h, -3 * hh,
                           54, 13 * h, 156, -22 * h, -13 * h, -3 * hh, -22 * h, 4 * hh};
    const double c1[16] = {36, 3 * h, -36, 3 * h, 3 * h, 4 * hh, -3 * h, -hh,
                           -36, -3 * h, 36, -3 * h, 3 * h, -hh, -3 * h, 4 * hh};
    const double c2[16] = {12, 6 * h, -12, 6 * h, 6 * h, 4 * hh, -6 * h, 2 * hh,
                           -12, -6 * h, 12, -6 * h, 6 * h, 2 * hh, -6 * h, 4 * hh};
    double N0[4], dN0[4], d2N0[4], N1[4], dN1[4], d2N1[4], err[4] = {0, 0, 0, 0};
    herm_eval(h, 0.0, N0, dN0, d2N0);
    herm_eval(h, 1.0, N1, dN1, d2N1);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            int k = 4 * i + j;
            err[0] = fmax(err[0], fabs(m0[k] - h / 420.0 * c0[k]));
            err[1] = fmax(err[1], fabs(m1[k] - c1[k] / (30.0 * h)));
            err[2] = fmax(err[2], fabs(m2[k] - c2[k] / (hh * h)) * hh * h);
            /* by parts: int N_i'' N_j = [N_i' N_j]_0^h - int N_i' N_j' */
            err[3] = fmax(err[3], fabs(m20[k] - (dN1[i] * N1[j] - dN0[i] * N0[j] - m1[k])));
        }
    TL_CHECK(err[0] < 1e-15 && err[1] < 1e-14 && err[2] < 1e-14 && err[3] < 1e-14,
             "hermite 1-D integrals", "errors m0 %.3g m1 %.3g m2 h^3 %.3g m20 %.3g", err[0],
             err[1], err[2], err[3]);
}

/* Corner dofs (w, w_u, w_v, w_uv) of polynomial mode k: 1, u, v, u^2/2, u v. */
static void poly_dofs(int mode, double hu, double hv, double ye[16])
{
    for (int k = 0; k < 4; k++) {
        double u = (k & 1) * hu, v = (k >> 1) * hv;
        double all[5][4] = {{1, 0, 0, 0}, {u, 1, 0, 0}, {v, 0, 1, 0}, {0.5 * u * u, u, 0, 0},
                            {u * v, v, u, 1}};
        memcpy(ye + 4 * k, all[mode], sizeof all[mode]);
    }
}

static void test_bfs(void)
{
    double hu = 0.01, hv = 0.015, D = 0.25, nu = 0.3, rhot = 7.2;
    double Ke[256], Me[256], Pe[64];
    bfs_elem(hu, hv, D, nu, rhot, Ke, Me, Pe);
    double kmax = 0, asym = 0, mass = 0;
    for (int I = 0; I < 16; I++)
        for (int J = 0; J < 16; J++) {
            kmax = fmax(kmax, fabs(Ke[16 * I + J]));
            asym = fmax(asym, fabs(Ke[16 * I + J] - Ke[16 * J + I]));
            asym = fmax(asym, fabs(Me[16 * I + J] - Me[16 * J + I]));
            if (I % 4 == 0 && J % 4 == 0)
                mass += Me[16 * I + J];
        }
    TL_CHECK(asym <= 1e-14 * kmax, "bfs symmetric", "asymmetry %.3g", asym);
    TL_REL(mass, rhot * hu * hv, 1e-13, "bfs mass of the w dofs = rho t area");

    double rigid = 0, ye[16];
    for (int mode = 0; mode < 3; mode++) {
        poly_dofs(mode, hu, hv, ye);
        for (int I = 0; I < 16; I++) {
            double s = 0;
            for (int J = 0; J < 16; J++)
                s += Ke[16 * I + J] * ye[J];
            rigid = fmax(rigid, fabs(s));
        }
    }
    TL_CHECK(rigid <= 1e-12 * kmax, "bfs rigid-body modes have zero energy", "|K r| %.3g", rigid);

    /* patch: w = u^2/2 and w = u v have curvatures (1, 0, 0), (0, 0, 1) everywhere and
     * energies y'K y = D area (1) and D area 2 (1 - nu) */
    for (int mode = 3; mode < 5; mode++) {
        double kap[3], want[3] = {mode == 3, 0, mode == 4}, yKy = 0, kerr = 0;
        poly_dofs(mode, hu, hv, ye);
        bfs_curvature(hu, hv, 0.3, 0.8, ye, kap);
        for (int c = 0; c < 3; c++)
            kerr = fmax(kerr, fabs(kap[c] - want[c]));
        for (int I = 0; I < 16; I++)
            for (int J = 0; J < 16; J++)
                yKy += ye[I] * Ke[16 * I + J] * ye[J];
        TL_CHECK(kerr < 1e-9, mode == 3 ? "bfs curvature of u^2/2" : "bfs curvature of u v",
                 "error %.3g 1/m", kerr);
        TL_REL(yKy, D * hu * hv * (mode == 3 ? 1.0 : 2.0 * (1.0 - nu)), 1e-12,
               mode == 3 ? "bfs energy of u^2/2" : "bfs energy of u v");
    }
}

/* ---- consistent loads (check 9) ---- */

static void test_loads(void)
{
    for (int dim = 2; dim <= 3; dim++) {
        plate_desc d = dim == 3 ? clamped(50, 12, 0.5, 0.12)
                                : beam(30, 0.12, PLATE_CLAMPED, PLATE_CLAMPED);
        plate *p = new_plate(&d, 1e-4);
        if (!p)
            return;
        int nn = plate_nnodes(p), ndpn = dim == 3 ? 4 : 2;
        double L = d.lu, W = dim == 3 ? d.lv : 1.0;
        double *pn = malloc((size_t)nn * sizeof *pn);
        double *F = malloc((size_t)plate_ndof(p) * sizeof *F);
        /* p = p0 + gu u + gv v over [0, L] x [0, W] (beams: gv = 0) */
        double p0 = 800.0, gu = 3000.0, gv = dim == 3 ? -2000.0 : 0.0;
        for (int n = 0; n < nn; n++) {
            double u = (n % (d.nu + 1)) * L / d.nu, v = dim == 3 ? (n / (d.nu + 1)) * W / d.nv : 0;
            pn[n] = p0 + gu * u + gv * v;
        }
        double want[3] = {L * W * (p0 + gu * L / 2 + gv * W / 2),               /* int p */
                          W * L * L * (p0 / 2 + gu * L / 3 + gv * W / 4),       /* int u p */
                          Q * L * W};                                           /* int Q */
        double *qn = filled(nn, Q);
        double got[3] = {0, 0, 0};
        plate_load(p, NULL, pn, F);
        for (int n = 0; n < nn; n++) {
            double u = (n % (d.nu + 1)) * L / d.nu;
            got[0] += F[ndpn * n];
            got[1] += u * F[ndpn * n] + F[ndpn * n + 1]; /* u = sum u_n N_w,n + N_wu,n */
        }
        plate_load(p, NULL, qn, F);
        for (int n = 0; n < nn; n++)
            got[2] += F[ndpn * n];
        static const char *what[3] = {"linear pressure: sum F_w = int p dA",
                                      "linear pressure: sum u F_w + F_wu = int u p dA",
                                      "uniform pressure: sum F_w = q area"};
        char name[128];
        for (int k = 0; k < 3; k++) {
            snprintf(name, sizeof name, "%s %s", dim == 3 ? "plate" : "beam", what[k]);
            TL_REL(got[k], want[k], 1e-13, name);
        }
        plate_load(p, qn, NULL, F);
        double fsum = 0;
        for (int n = 0; n < nn; n++)
            fsum += F[ndpn * n];
        TL_REL(fsum, Q * nn, 1e-14, dim == 3 ? "plate nodal forces" : "beam nodal forces");
        free(pn);
        free(qn);
        free(F);
        plate_free(&p);
    }
}

/* ---- clamped plates: deflection and frequency convergence (checks 1, 2) ---- */

static void convergence(const char *name, double lu, double alpha, double lambda2)
{
    const double a = 0.12, hs[3] = {0.02, 0.01, 0.005};
    double al[3], lam[3];
    printf("# %s %.3g x %.3g m clamped: alpha = w_c D/(q a^4) (ref %.6f), "
           "lambda^2 = omega a^2/sqrt(D/(rho t)) (ref %.3f)\n", name, lu, a, alpha, lambda2);
    printf("#   h (m)   mesh      alpha       err      lambda^2     err\n");
    for (int k = 0; k < 3; k++) {
        plate_desc d = clamped((int)lround(lu / hs[k]), (int)lround(a / hs[k]), lu, a);
        double *w = malloc((size_t)((d.nu + 1) * (d.nv + 1)) * sizeof *w);
        al[k] = lam[k] = NAN;
        if (static_uniform(&d, w, NULL, NULL) == 0) {
            al[k] = w[centre_node(&d)] * plate_rigidity(&d) / (Q * pow(a, 4));
            lam[k] = first_omega(&d) * a * a / wave_factor(&d);
        }
        free(w);
        printf("#   %.3f  %3dx%-3d  %.8f  %+.3f%%  %.6f  %+.4f%%\n", hs[k], d.nu, d.nv, al[k],
               100 * (al[k] / alpha - 1), lam[k], 100 * (lam[k] / lambda2 - 1));
    }
    /* observed rate, h halving: p = log2(|f1 - f2| / |f2 - f3|) */
    double da[2] = {fabs(al[0] - al[1]), fabs(al[1] - al[2])};
    double dl[2] = {fabs(lam[0] - lam[1]), fabs(lam[1] - lam[2])};
    double pl = log2(dl[0] / dl[1]);
    printf("#   successive changes: alpha %.2e %.2e (rate %.2f), lambda^2 %.2e %.2e (rate %.2f)\n",
           da[0], da[1], log2(da[0] / da[1]), dl[0], dl[1], pl);
    char buf[128];
    for (int k = 1; k < 3; k++) {
        snprintf(buf, sizeof buf, "%s centre deflection h = %.3f within 1%%", name, hs[k]);
        TL_REL(al[k], alpha, 0.01, buf);
        snprintf(buf, sizeof buf, "%s first frequency h = %.3f within 2%%", name, hs[k]);
        TL_REL(lam[k], lambda2, 0.02, buf);
    }
    /* conforming element: eigenvalues converge from above, error ~ h^4 */
    snprintf(buf, sizeof buf, "%s frequency converges from above at rate >= 3", name);
    TL_CHECK(lam[0] > lam[1] && lam[1] > lam[2] && pl >= 3.0, buf,
             "lambda^2 %.8g %.8g %.8g, rate %.2f", lam[0], lam[1], lam[2], pl);
}

/* ---- other edge conditions, moments, point load ---- */

static void test_clamped_square(void)
{
    /* 24 x 24, moments and point load: Timoshenko & Woinowsky-Krieger, Tables 35 and 58 */
    const double a = 0.12, P = 10.0;
    plate_desc d = clamped(24, 24, a, a);
    int nn = 25 * 25, c = centre_node(&d), edge_mid = 12 * 25; /* node (0, 12) on u = 0 */
    double *w = malloc(nn * sizeof *w), *mu = malloc(nn * sizeof *mu);
    double *mv = malloc(nn * sizeof *mv);
    if (static_uniform(&d, NULL, mu, mv) == 0) {
        printf("# clamped square 24x24: centre moment %.5f q a^2, edge-middle moment %.5f q a^2\n",
               mu[c] / (Q * a * a), mu[edge_mid] / (Q * a * a));
        TL_REL(mu[c] / (Q * a * a), 0.0231, 0.01, "clamped square centre moment 0.0231 q a^2");
        TL_REL(mv[c], mu[c], 1e-10, "clamped square centre moments mu = mv");
        TL_REL(mu[edge_mid] / (Q * a * a), -0.0513, 0.01,
               "clamped square edge moment -0.0513 q a^2");
    }
    plate *p = new_plate(&d, 1e-4);
    if (p) {
        mf_err e;
        mf_err_clear(&e);
        double *f = filled(nn, 0.0);
        f[c] = P;
        if (!failed(plate_static(p, f, NULL, &e), "point load plate_static", &e)) {
            plate_deflection(p, w);
            printf("# clamped square 24x24: point load deflection %.6f P a^2/D\n",
                   w[c] * plate_rigidity(&d) / (P * a * a));
            TL_REL(w[c] * plate_rigidity(&d) / (P * a * a), 0.00560, 0.01,
                   "clamped square point load 0.00560 P a^2/D");
        }
        free(f);
        plate_free(&p);
    }
    free(w);
    free(mu);
    free(mv);
}

static void test_pinned_and_free_plates(void)
{
    const double a = 0.12;
    double w[13 * 13], mu[13 * 13];
    /* simply supported square, 12 x 12: Navier alpha = 0.00406, M = 0.0479 q a^2,
     * lambda^2 = 2 pi^2 */
    plate_edge s = PLATE_PINNED;
    plate_desc d = material(3, 12, 12, a, a, s, s, s, s);
    int c = centre_node(&d);
    if (static_uniform(&d, w, mu, NULL) == 0) {
        double lam = first_omega(&d) * a * a / wave_factor(&d);
        printf("# pinned square 12x12: alpha %.7f, centre moment %.5f q a^2, lambda^2 %.5f\n",
               w[c] * plate_rigidity(&d) / (Q * pow(a, 4)), mu[c] / (Q * a * a), lam);
        TL_REL(w[c] * plate_rigidity(&d) / (Q * pow(a, 4)), 0.00406, 0.005,
               "pinned square centre deflection 0.00406 q a^4/D");
        TL_REL(mu[c] / (Q * a * a), 0.0479, 0.01, "pinned square centre moment 0.0479 q a^2");
        TL_REL(lam, 2 * PI * PI, 0.001, "pinned square frequency 2 pi^2");
    }
    /* cantilever plate (u = 0 clamped, other edges free) with poisson = 0: exact
     * cylindrical bending, tip deflection q L^4 / (8 D) all along the free edge u = L */
    d = material(3, 12, 6, a, 0.06, PLATE_CLAMPED, PLATE_FREE, PLATE_FREE, PLATE_FREE);
    d.poisson = 0.0;
    if (static_uniform(&d, w, NULL, NULL) == 0) {
        double want = Q * pow(a, 4) / (8 * plate_rigidity(&d)), err = 0;
        for (int j = 0; j <= d.nv; j++)
            err = fmax(err, fabs(w[j * (d.nu + 1) + d.nu] / want - 1));
        double om = first_omega(&d), om_ref = pow(1.87510 / a, 2) * wave_factor(&d);
        printf("# cantilever plate 12x6, poisson 0: tip deflection error %.1e, frequency %+.1e\n",
               err, om / om_ref - 1);
        TL_CHECK(err < 1e-3, "cantilever plate tip deflection q L^4/(8D)", "rel err %.3g", err);
        TL_REL(om, om_ref, 0.005,
               "cantilever plate first frequency (1.8751/L)^2 sqrt(D/(rho t))");
    }
}

/* ---- beams (check 3) ---- */

static void test_beams(void)
{
    const double L = 0.12;
    struct {
        const char *name;
        plate_edge e0, e1;
        int wnode;       /* node of the deflection check (20 elements) */
        double wcoef;    /* w = wcoef q L^4 / D there */
        double betaL;    /* first frequency: (beta L)^2 / L^2 sqrt(D / rho t) */
        int mnode[2];    /* nodes of the moment checks */
        double mcoef[2]; /* M = mcoef q L^2 there */
    } cases[3] = {
        {"clamped-clamped", PLATE_CLAMPED, PLATE_CLAMPED, 10, 1.0 / 384, 4.73004, {0, 10},
         {-1.0 / 12, 1.0 / 24}},
        {"cantilever", PLATE_CLAMPED, PLATE_FREE, 20, 1.0 / 8, 1.87510, {0, 10},
         {-1.0 / 2, -1.0 / 8}},
        {"pinned-pinned", PLATE_PINNED, PLATE_PINNED, 10, 5.0 / 384, PI, {10, 5},
         {1.0 / 8, 3.0 / 32}},
    };
    char buf[128];
    for (int k = 0; k < 3; k++) {
        plate_desc d = beam(20, L, cases[k].e0, cases[k].e1);
        double w[21], mu[21], D = plate_rigidity(&d);
        if (static_uniform(&d, w, mu, NULL) != 0)
            continue;
        double wn = w[cases[k].wnode], w_ref = cases[k].wcoef * Q * pow(L, 4) / D;
        double om = first_omega(&d), om_ref = pow(cases[k].betaL / L, 2) * wave_factor(&d);
        printf("# beam %s, 20 elements: relative errors deflection %+.1e, frequency %+.1e, "
               "moments", cases[k].name, wn / w_ref - 1, om / om_ref - 1);
        for (int m = 0; m < 2; m++)
            printf(" %+.1e", mu[cases[k].mnode[m]] / (cases[k].mcoef[m] * Q * L * L) - 1);
        printf("\n");
        snprintf(buf, sizeof buf, "beam %s static deflection %.5f q L^4/D", cases[k].name,
                 cases[k].wcoef);
        TL_REL(wn, w_ref, 0.005, buf);
        snprintf(buf, sizeof buf, "beam %s first frequency, beta L = %.5f", cases[k].name,
                 cases[k].betaL);
        TL_REL(om, om_ref, 0.005, buf);
        for (int m = 0; m < 2; m++) {
            snprintf(buf, sizeof buf, "beam %s moment at node %d = %.4f q L^2", cases[k].name,
                     cases[k].mnode[m], cases[k].mcoef[m]);
            TL_REL(mu[cases[k].mnode[m]], cases[k].mcoef[m] * Q * L * L, 0.01, buf);
        }
    }
}

/* ---- free and damped vibration (checks 4, 5) ---- */

/* Peaks (parabola through three samples) and zero crossings (linear) of a sampled signal. */
typedef struct {
    double s0, s1, t1; /* the two previous samples, the time of s1 */
    double first_peak, last_peak;
    int npeak;
    double first_cross, last_cross;
    int ncross;
} tracker;

static void track_start(tracker *tr, double s)
{
    memset(tr, 0, sizeof *tr);
    tr->s0 = tr->s1 = s;
}

static void track(tracker *tr, double t, double s)
{
    if (tr->s1 > tr->s0 && tr->s1 >= s && tr->s1 > 0) {
        double pk = tr->s1 - 0.125 * (s - tr->s0) * (s - tr->s0) / (tr->s0 - 2 * tr->s1 + s);
        if (tr->npeak++ == 0)
            tr->first_peak = pk;
        tr->last_peak = pk;
    }
    if ((tr->s1 > 0) != (s > 0)) {
        double tc = tr->t1 + (t - tr->t1) * tr->s1 / (tr->s1 - s);
        if (tr->ncross++ == 0)
            tr->first_cross = tc;
        tr->last_cross = tc;
    }
    tr->s0 = tr->s1;
    tr->s1 = s;
    tr->t1 = t;
}

static double tracked_period(const tracker *tr)
{
    return 2 * (tr->last_cross - tr->first_cross) / (tr->ncross - 1);
}

/* Start in the first mode (a single-mode signal at the centre, a = -omega^2 phi), run
 * nper periods of dt = T/50 and track the centre deflection. */
static int run_mode(const plate_desc *d, double omega, const double *phi, int nper,
                    tracker *tr)
{
    double dt = 2 * PI / omega / 50;
    plate *p = new_plate(d, dt);
    if (!p)
        return 1;
    mf_err e;
    mf_err_clear(&e);
    int nd = plate_ndof(p), nn = plate_nnodes(p), c = centre_node(d);
    double *v = filled(nd, 0.0), *a = malloc((size_t)nd * sizeof *a);
    double *w = malloc((size_t)nn * sizeof *w);
    for (int i = 0; i < nd; i++)
        a[i] = -omega * omega * phi[i];
    int bad = failed(set_state3(p, phi, v, a, &e), "plate_set_state", &e);
    track_start(tr, phi[4 * c]);
    for (int s = 1; !bad && s <= nper * 50; s++) {
        bad = failed(plate_step(p, NULL, NULL, &e), "plate_step", &e);
        plate_deflection(p, w);
        track(tr, s * dt, w[c]);
    }
    free(v);
    free(a);
    free(w);
    plate_free(&p);
    return bad;
}

/* The paper's wall (50 x 12 clamped) and its first mode: omega and the shape (caller frees),
 * NULL when the mode cannot be found (reported as a failure). */
static double *wall_mode(plate_desc *d, double *omega)
{
    *d = clamped(50, 12, 0.5, 0.12);
    mf_err e;
    mf_err_clear(&e);
    *omega = 0;
    double *phi = malloc(51 * 13 * 4 * sizeof *phi);
    if (!phi || failed(plate_first_mode(d, omega, phi, &e), "plate_first_mode", &e)) {
        free(phi);
        return NULL;
    }
    return phi;
}

static void test_vibration(void)
{
    plate_desc d;
    double omega;
    double *phi = wall_mode(&d, &omega);
    if (!phi)
        return;
    mf_err e;
    mf_err_clear(&e);
    int c = centre_node(&d);
    double T = 2 * PI / omega, dt = T / 50;
    printf("# wall 50x12: omega_1 = %.6f rad/s (f = %.4f Hz, T = %.6f s)\n", omega,
           omega / (2 * PI), T);

    /* (a) from the static deflection, undamped, dt = T/50, 100 periods.  The centre signal
     * mixes the (1,1), (1,3), (1,5).. modes of the long plate (its peaks reach 1.6 times
     * the static deflection), so the amplitude is taken in the energy norm sqrt(E).  The
     * first step releases the load (the static state has a = 0), so E is taken after it. */
    plate *p = new_plate(&d, dt);
    if (p) {
        double *q = filled(plate_nnodes(p), Q), ek = 0, es = 0, e1 = 0;
        int bad = failed(plate_static(p, NULL, q, &e), "plate_static", &e);
        for (int s = 1; !bad && s <= 100 * 50; s++) {
            bad = failed(plate_step(p, NULL, NULL, &e), "plate_step", &e);
            plate_energy(p, &ek, &es);
            if (s == 1)
                e1 = ek + es;
        }
        double drift = sqrt((ek + es) / e1) - 1;
        printf("# static start, dt = T/50, 100 periods: energy-norm amplitude drift %.3g\n",
               drift);
        TL_CHECK(!bad && fabs(drift) < 1e-3,
                 "undamped vibration from static deflection: amplitude drift < 0.1% in 100 T",
                 "drift %.3g", drift);
        free(q);
        plate_free(&p);
    }

    /* (b) from the first mode: centre peak amplitude and period */
    tracker tr;
    if (run_mode(&d, omega, phi, 100, &tr) == 0) {
        double drift = tr.last_peak / phi[4 * c] - 1;
        /* average acceleration lengthens the period to T x / atan(x), x = omega dt / 2 */
        double x = omega * dt / 2, Th = T * x / atan(x);
        printf("# mode start, dt = T/50, 100 periods: peak drift %.3g, period %.8f s "
               "(eigenvalue %.8f, Newmark theory %.8f)\n", drift, tracked_period(&tr), T, Th);
        TL_CHECK(fabs(drift) < 1e-3,
                 "undamped vibration from first mode: peak drift < 0.1% in 100 T", "drift %.3g",
                 drift);
        TL_REL(tracked_period(&tr), Th, 1e-5, "period = Newmark discrete period T x/atan(x)");
    }

    /* (c) damping ratio by logarithmic decrement, the paper's Rayleigh coefficients and
     * 100 times them */
    for (int scale = 1; scale <= 100; scale *= 100) {
        plate_desc dd = d;
        dd.rayleigh_a1 = 0.0128 * scale;
        dd.rayleigh_a2 = 5.01e-7 * scale;
        if (run_mode(&dd, omega, phi, scale == 1 ? 50 : 10, &tr) != 0)
            continue;
        double delta = log(tr.first_peak / tr.last_peak) / (tr.npeak - 1);
        double zeta = delta / sqrt(4 * PI * PI + delta * delta);
        double want = dd.rayleigh_a1 / (2 * omega) + dd.rayleigh_a2 * omega / 2;
        printf("# Rayleigh a1 = %g, a2 = %g: zeta = %.6g from %d periods, a1/(2w) + a2 w/2 = "
               "%.6g (%+.2f%%)\n", dd.rayleigh_a1, dd.rayleigh_a2, zeta, tr.npeak - 1, want,
               100 * (zeta / want - 1));
        TL_REL(zeta, want, 0.05, scale == 1 ? "damping ratio, paper's Rayleigh coefficients"
                                            : "damping ratio, Rayleigh coefficients x 100");
    }
    free(phi);
}

/* ---- factor once, timing, period at the paper's dt (checks 6, 4) ---- */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void test_long_run(void)
{
    plate_desc d = clamped(50, 12, 0.5, 0.12);
    const double dt = 1e-4;
    const int nsteps = 10000;
    double t0 = now();
    plate *p = new_plate(&d, dt);
    double t_new = now() - t0;
    if (!p)
        return;
    mf_err e;
    mf_err_clear(&e);
    int nn = plate_nnodes(p), c = centre_node(&d);
    double *q = filled(nn, Q), *zero = filled(nn, 0.0), *w = malloc((size_t)nn * sizeof *w);
    int bad = failed(plate_static(p, NULL, q, &e), "plate_static", &e);
    tracker tr;
    plate_deflection(p, w);
    track_start(&tr, w[c]);
    double t_step = 0;
    for (int s = 1; !bad && s <= nsteps; s++) {
        double ts = now();
        bad = failed(plate_step(p, NULL, zero, &e), "plate_step", &e); /* pressure given */
        t_step += now() - ts;
        plate_deflection(p, w);
        track(&tr, s * dt, w[c]);
    }
    TL_CHECK(plate_nfactor(p) == 1, "Keff factored once in 10^4 steps", "nfactor %d",
             plate_nfactor(p));
    double ms = 1e3 * t_step / (nsteps / 1000.0);
    printf("# wall 50x12 (%d dofs), dt = 1e-4 s: plate_new %.1f ms, %.1f ms per 1000 plate_step\n",
           plate_ndof(p), 1e3 * t_new, ms);
#if defined(__SANITIZE_ADDRESS__)
    (void)ms; /* instrumented code runs 3-10 times slower: the bound holds for the real build only */
#else
    TL_CHECK(ms < 1000.0, "plate_step under 1 s per 1000 steps", "%.1f ms", ms);
#endif
    double T = 2 * PI / first_omega(&d);
    printf("# static start, dt = 1e-4 s: period from %d zero crossings %.8f s, eigenvalue "
           "%.8f s\n", tr.ncross, tracked_period(&tr), T);
    TL_REL(tracked_period(&tr), T, 0.01, "period at dt = 1e-4 from zero crossings within 1%");
    free(q);
    free(zero);
    free(w);
    plate_free(&p);
}

/* ---- restart (check 7) ---- */

static int run_steps(plate *p, int from, int to, double *pn)
{
    mf_err e;
    mf_err_clear(&e);
    for (int s = from; s < to; s++) {
        for (int n = 0; n < plate_nnodes(p); n++)
            pn[n] = Q * sin(2 * PI * 40 * s * 1e-4) * (1.0 + 0.001 * n);
        if (failed(plate_step(p, NULL, pn, &e), "plate_step", &e))
            return 1;
    }
    return 0;
}

static void test_restart(int gen_alpha)
{
    plate_desc d = clamped(50, 12, 0.5, 0.12);
    d.rayleigh_a1 = 0.0128;
    d.rayleigh_a2 = 5.01e-7;
    d.gen_alpha = gen_alpha, d.rho_inf = 0.8;
    const char *tag = gen_alpha ? "generalized-alpha restart" : "Newmark restart";
    plate *p = new_plate(&d, 1e-4), *r = new_plate(&d, 1e-4);
    if (!p || !r) {
        plate_free(&p);
        plate_free(&r);
        return;
    }
    mf_err e;
    mf_err_clear(&e);
    int nn = plate_nnodes(p), nd = plate_ndof(p);
    size_t len = plate_state_len(p);
    TL_CHECK(len == (gen_alpha ? 4 : 3) * (size_t)nd, gen_alpha ? "generalized-alpha: state length 4 ndof (the last load)"
                                                                  : "Newmark: state length 3 ndof", "%zu", len);
    double *pn = malloc((size_t)nn * sizeof *pn), *st = malloc(len * sizeof *st);
    double *w1 = malloc((size_t)nn * sizeof *w1), *w2 = malloc((size_t)nn * sizeof *w2);
    int bad = run_steps(p, 0, 200, pn);
    plate_deflection(p, w1);
    plate_free(&p);
    p = new_plate(&d, 1e-4);
    bad = bad || !p || run_steps(p, 0, 100, pn);
    if (!bad) {
        plate_get_state(p, st);
        bad = failed(plate_set_state(r, st, &e), "plate_set_state", &e) || run_steps(r, 100, 200, pn);
    }
    plate_deflection(r, w2);
    double dmax = 0;
    for (int n = 0; n < nn; n++)
        dmax = fmax(dmax, fabs(w1[n] - w2[n]));
    TL_CHECK(!bad && memcmp(w1, w2, (size_t)nn * sizeof *w1) == 0, tag, "%s: max |dw| = %.3g m", tag, dmax);

    st[0] = 1e-3; /* node 0 is a clamped corner */
    mf_status s = plate_set_state(r, st, &e);
    TL_CHECK(s == MF_EINPUT && strstr(e.msg, "constrained dof 0"),
             "set_state rejects a nonzero constrained dof", "status %d: %s", s, e.msg);
    free(pn);
    free(st);
    free(w1);
    free(w2);
    plate_free(&p);
    plate_free(&r);
}

/* A changed time step (plate_set_dt, the coupling with an adaptive fluid step): refactoring
 * Keff numerically on the old symbolic analysis gives bitwise what a plate made for the new dt
 * gives from the same state; the same dt again refactors nothing; each change is counted. */
static void test_set_dt(void)
{
    plate_desc d = clamped(50, 12, 0.5, 0.12);
    d.rayleigh_a1 = 0.0128;
    d.rayleigh_a2 = 5.01e-7;
    plate *p = new_plate(&d, 1e-4), *r = new_plate(&d, 2.5e-4);
    if (!p || !r) {
        plate_free(&p);
        plate_free(&r);
        return;
    }
    mf_err e;
    mf_err_clear(&e);
    int nn = plate_nnodes(p), nd = plate_ndof(p);
    double *pn = malloc((size_t)nn * sizeof *pn), *st = malloc(3 * (size_t)nd * sizeof *st);
    double *w1 = malloc((size_t)nn * sizeof *w1), *w2 = malloc((size_t)nn * sizeof *w2);
    int bad = run_steps(p, 0, 100, pn);
    plate_get_state(p, st);
    bad = bad || failed(plate_set_dt(p, 2.5e-4, &e), "plate_set_dt", &e) ||
          failed(plate_set_dt(p, 2.5e-4, &e), "plate_set_dt", &e) || run_steps(p, 100, 140, pn);
    bad = bad || failed(plate_set_state(r, st, &e), "plate_set_state", &e) ||
          run_steps(r, 100, 140, pn);
    plate_deflection(p, w1);
    plate_deflection(r, w2);
    TL_CHECK(!bad && memcmp(w1, w2, (size_t)nn * sizeof *w1) == 0,
             "set_dt: the refactored step equals a plate made for the new dt, bitwise", "they differ");
    TL_CHECK(plate_nfactor(p) == 2 && plate_dt(p) == 2.5e-4, "set_dt: one refactorisation per change, none for the same dt",
             "nfactor %d, dt %g", plate_nfactor(p), plate_dt(p));
    mf_status s = plate_set_dt(p, -1, &e);
    TL_CHECK(s == MF_EINPUT, "set_dt rejects a step <= 0", "status %d", s);
    free(pn);
    free(st);
    free(w1);
    free(w2);
    plate_free(&p);
    plate_free(&r);
}

/* ---- generalized-alpha (time.structure_rho_inf < 1) ---- */

/* rho_inf = 0.8 against Newmark on the wall:
 * (a) from its first mode at dt = T1/50 (omega dt = 0.126) over 20 periods, the mode keeps its
 *     amplitude (within 1e-3) and its period: both methods are second order, their period
 *     error about (omega dt)^2 / 12 = 1.3e-3 (below 2e-3), and the algorithmic damping of
 *     generalized-alpha at small omega dt is of higher order (Newmark: none);
 * (b) from the static deflection under Q at dt = 100 T1, where every mode is far above 1/dt:
 *     the amplitude falls by rho_inf per step (the amplification matrix tends to a triple
 *     eigenvalue -rho_inf, so the decay is rho_inf^n times a polynomial in n: over steps 40 to
 *     80 the rate per step lies within 5 % above rho_inf); Newmark's stays at 1. */
static void test_gen_alpha(void)
{
    plate_desc d;
    double omega;
    double *phi = wall_mode(&d, &omega);
    if (!phi)
        return;
    mf_err e;
    mf_err_clear(&e);
    int c = centre_node(&d);
    double T = 2 * PI / omega;
    for (int ga = 0; ga <= 1; ga++) {
        d.gen_alpha = ga, d.rho_inf = 0.8;
        const char *tag = ga ? "generalized-alpha 0.8" : "Newmark";
        tracker tr;
        if (run_mode(&d, omega, phi, 20, &tr) == 0) {
            double drift = tr.last_peak / phi[4 * c] - 1, per = tracked_period(&tr) / T - 1;
            printf("# %s, mode start, dt = T/50, 20 periods: peak drift %.3g, period error %.3g\n", tag, drift, per);
            TL_CHECK(fabs(drift) < 1e-3 && fabs(per) < 2e-3,
                     ga ? "generalized-alpha 0.8: the first mode at T/50 keeps its amplitude (< 0.1% in 20 T) and period"
                        : "Newmark: the first mode at T/50 keeps its amplitude (< 0.1% in 20 T) and period",
                     "drift %.3g, period error %.3g", drift, per);
        }
        plate *p = new_plate(&d, 100 * T);
        if (!p)
            break;
        double *q = filled(plate_nnodes(p), Q), ek = 0, es = 0, a40 = 0, a80 = 0;
        int bad = failed(plate_static(p, NULL, q, &e), "plate_static", &e);
        for (int s = 1; !bad && s <= 80; s++) {
            bad = failed(plate_step(p, NULL, NULL, &e), "plate_step", &e);
            plate_energy(p, &ek, &es);
            if (s == 40)
                a40 = sqrt(ek + es);
            a80 = sqrt(ek + es);
        }
        double rate = pow(a80 / a40, 1.0 / 40), want = ga ? 0.8 : 1.0;
        printf("# %s, dt = 100 T1: amplitude per step over steps 40-80 %.5f (rho_inf %.2f)\n", tag, rate, want);
        if (ga)
            TL_CHECK(!bad && rate >= want && rate < 1.05 * want,
                     "generalized-alpha 0.8: modes far above 1/dt decay by rho_inf per step (within 5 %)", "rate %.5f", rate);
        else
            TL_CHECK(!bad && fabs(rate - 1) < 1e-9, "Newmark: modes far above 1/dt keep their amplitude", "rate %.9f", rate);
        free(q);
        plate_free(&p);
    }
    free(phi);
    d.gen_alpha = 1, d.rho_inf = 1.5;
    plate *p = (plate *)&e;
    mf_status st = plate_new(&d, 1e-4, &p, &e);
    TL_CHECK(st == MF_EINPUT && p == NULL && strstr(e.msg, "rho_inf = 1.5"), "generalized-alpha: rho_inf > 1 rejected",
             "status %d: %s", st, e.msg);
}

/* ---- bad input (check 8) ---- */

/* plate_new must fail with MF_EINPUT, clear *out, and name every part in parts. */
static void expect_error(const plate_desc *d, double dt, const char *const *parts,
                         const char *name)
{
    mf_err e;
    plate *p = (plate *)&e;
    mf_err_clear(&e);
    mf_status st = plate_new(d, dt, &p, &e);
    int found = 1;
    for (int k = 0; parts[k]; k++)
        found = found && strstr(e.msg, parts[k]);
    printf("# %s: \"%s\"\n", name, e.msg);
    TL_CHECK(st == MF_EINPUT && p == NULL && found, name, "status %d: \"%s\"", st, e.msg);
}

static void test_bad_input(void)
{
    plate_desc d = clamped(50, 12, 0.5, 0.12);
    d.nu = 0;
    expect_error(&d, 1e-4, (const char *[]){"nu = 0 elements", NULL}, "nu = 0 rejected");
    d = clamped(50, 12, 0.5, 0.12);
    d.thickness = -0.004;
    expect_error(&d, 1e-4, (const char *[]){"thickness = -0.004 m", NULL},
                 "negative thickness rejected");
    d.poisson = 0.7;
    d.edge[2] = (plate_edge)7;
    expect_error(&d, -1.0,
                 (const char *[]){"thickness", "poisson = 0.7", "edge v=0 = 7", "dt = -1", NULL},
                 "all problems reported at once");
    expect_error(NULL, 1e-4, (const char *[]){"NULL", NULL}, "NULL description rejected");

    mf_err e;
    mf_err_clear(&e);
    plate_edge f = PLATE_FREE;
    d = material(3, 10, 4, 0.5, 0.12, f, f, f, f);
    plate *p = new_plate(&d, 1e-4);
    if (p) {
        double *q = filled(plate_nnodes(p), Q);
        mf_status st = plate_static(p, NULL, q, &e);
        printf("# free plate statics: \"%s\"\n", e.msg);
        TL_CHECK(st == MF_EINPUT && strstr(e.msg, "singular"), "all edges free: statics rejected",
                 "status %d: %s", st, e.msg);
        st = plate_step(p, NULL, q, &e);
        TL_CHECK(st == MF_OK, "all edges free: dynamics allowed", "status %d: %s", st, e.msg);
        free(q);
        plate_free(&p);
    }
    double omega;
    d = beam(10, 0.12, PLATE_PINNED, PLATE_FREE);
    mf_status st = plate_first_frequency(&d, &omega, &e);
    TL_CHECK(st == MF_EINPUT && strstr(e.msg, "rigid-body"), "pinned-free beam: frequency rejected",
             "status %d: %s", st, e.msg);
}

/* ---- membrane tension of a beam held at both ends ---- */

/* The clamped-clamped beam under a uniform load q with tension N (Woinowsky-Krieger 1950):
 * D w'''' - N w'' = q has, with s = x - L/2 and k = sqrt(N / D),
 *   w = q / (2 N) (L^2/4 - s^2) - C (cosh(k L/2) - cosh(k s)),  C = q L / (2 N k sinh(k L/2)),
 * and N = EA / (2 L) int w'^2 closes it (EA = E t / (1 - nu^2)).  Returns the centre
 * deflection and *N, the root found by bisection in log N with the integral by Simpson's rule. */
static double membrane_exact(const plate_desc *d, double q, double *N)
{
    double L = d->lu, D = plate_rigidity(d), ea = d->E * d->thickness / (1 - d->poisson * d->poisson);
    double lo = 1e-8, hi = 1e8, n = 0, C = 0, k = 0;
    for (int it = 0; it < 200; it++) {
        n = sqrt(lo * hi);
        k = sqrt(n / D);
        C = q * L / (2 * n * k * sinh(k * L / 2));
        int m = 20000;
        double hs = L / m, I = 0;
        for (int i = 0; i <= m; i++) {
            double s = -L / 2 + i * hs, dw = C * k * sinh(k * s) - q * s / n;
            I += (i == 0 || i == m ? 1 : i % 2 ? 4 : 2) * dw * dw;
        }
        I *= hs / 3;
        if (n - ea / (2 * L) * I < 0)
            lo = n;
        else
            hi = n;
    }
    *N = n;
    return q / (2 * n) * L * L / 4 - C * (cosh(k * L / 2) - 1);
}

/* Centre deflection (and tension, energy) of the beam under q by plate_static; nan on failure. */
static double membrane_static(const plate_desc *d, double q, double *N, double *estrain)
{
    plate *p = new_plate(d, 1e-4);
    if (!p)
        return NAN;
    mf_err e;
    mf_err_clear(&e);
    int nn = plate_nnodes(p);
    double *pn = filled(nn, q), *w = malloc((size_t)nn * sizeof *w), ek;
    int bad = failed(plate_static(p, NULL, pn, &e), "membrane plate_static", &e);
    plate_deflection(p, w);
    double wc = bad ? NAN : w[d->nu / 2];
    *N = plate_axial_force(p);
    plate_energy(p, &ek, estrain);
    free(pn);
    free(w);
    plate_free(&p);
    return wc;
}

/* Restart of a membrane wall d at dt = 1e-3 s under the load amp sin(2 pi f t) (1 + 0.01 node):
 * one plate steps nstep steps; a second takes the first's state after step nstep/2 - 1 and steps
 * the rest.  Returns 1 when the two end bitwise alike (deflection and tension), 0 when not or on
 * a failure; *N gets the two tensions, *wmax the first's largest |w|. */
static int membrane_restart(const plate_desc *d, int nstep, double amp, double f, double N[2], double *wmax)
{
    plate *p = new_plate(d, 1e-3), *r = new_plate(d, 1e-3);
    int same = 0;
    N[0] = N[1] = NAN, *wmax = NAN;
    if (p && r) {
        mf_err e;
        mf_err_clear(&e);
        int nn = plate_nnodes(p), bad = 0, half = nstep / 2;
        double *pn = malloc((size_t)nn * sizeof *pn), *st = malloc(plate_state_len(p) * sizeof *st);
        double *w1 = malloc((size_t)nn * sizeof *w1), *w2 = malloc((size_t)nn * sizeof *w2);
        for (int s = 0; s < nstep && !bad; s++) {
            for (int n = 0; n < nn; n++)
                pn[n] = amp * sin(2 * PI * f * s * 1e-3) * (1.0 + 0.01 * n);
            bad = failed(plate_step(p, NULL, pn, &e), "plate_step", &e);
            if (s == half - 1)
                plate_get_state(p, st);
            if (s == half - 1 && !bad)
                bad = failed(plate_set_state(r, st, &e), "plate_set_state", &e);
            if (s >= half && !bad)
                bad = failed(plate_step(r, NULL, pn, &e), "plate_step (resumed)", &e);
        }
        plate_deflection(p, w1);
        plate_deflection(r, w2);
        *wmax = 0;
        for (int n = 0; n < nn; n++)
            *wmax = fmax(*wmax, fabs(w1[n]));
        N[0] = plate_axial_force(p), N[1] = plate_axial_force(r);
        same = !bad && memcmp(w1, w2, (size_t)nn * sizeof *w1) == 0 && N[0] == N[1];
        free(pn);
        free(st);
        free(w1);
        free(w2);
    }
    plate_free(&p);
    plate_free(&r);
    return same;
}

static void test_membrane(void)
{
    /* (a) statics against the closed form, from 0.2 to 10 thicknesses of deflection */
    static const double qs[3] = {1.0, 50.0, 1000.0};
    for (int k = 0; k < 3; k++) {
        double q = qs[k], Nx, Nh, Nf, es;
        plate_desc d = beam(50, 0.5, PLATE_CLAMPED, PLATE_CLAMPED);
        double wx = membrane_exact(&d, q, &Nx);
        d.membrane = 1;
        double wh = membrane_static(&d, q, &Nh, &es);
        d.nu = 100;
        double wf = membrane_static(&d, q, &Nf, &es);
        d.membrane = 0;
        double dummy, wl = membrane_static(&d, q, &dummy, &es);
        double ew = fabs(wf / wx - 1), en = fabs(Nf / Nx - 1);
        printf("# membrane statics q = %g Pa: w_c %.6g m (exact %.6g, linear %.6g: %.3g thicknesses), "
               "N %.6g N/m (exact %.6g); error w 50 / 100 elements %.2e / %.2e, N %.2e / %.2e\n",
               q, wf, wx, wl, wx / 0.004, Nf, Nx, fabs(wh / wx - 1), ew, fabs(Nh / Nx - 1), en);
        TL_CHECK(ew < 1e-3 && en < 1e-3, "membrane beam statics = Woinowsky-Krieger's closed form within 0.1 %",
                 "q = %g: w error %.3g, N error %.3g", q, ew, en);
        TL_CHECK(fabs(wf / wx - 1) <= fabs(wh / wx - 1) + 1e-9, "membrane statics converge under refinement",
                 "q = %g: 50 elements %.3g, 100 %.3g", q, fabs(wh / wx - 1), ew);
    }

    /* (b) free vibration from the static deflection at 6 thicknesses, dt = T/50 of the linear
     * first mode.  A membrane beam steps by the midpoint form (alpha_m = alpha_f = 1/2) with the
     * energy-consistent force, which keeps the energy exactly but for the Newton tolerance
     * (1e-10 a step, 2,500 steps: 1e-6 asserted); Newmark's end-point form, N(y1) G y1, gained
     * 28.6 times the energy in these 50 periods (measured on a draft with that form, not kept).  Generalized-alpha at dt = 20 T only loses it. */
    for (int ga = 0; ga < 2; ga++) {
        plate_desc d = beam(50, 0.5, PLATE_CLAMPED, PLATE_CLAMPED);
        double T = 2 * PI / first_omega(&d);
        d.membrane = 1, d.gen_alpha = ga, d.rho_inf = 0.5;
        double dt = ga ? 20 * T : T / 50;
        int nstep = ga ? 200 : 50 * 50;
        plate *p = new_plate(&d, dt);
        if (!p)
            continue;
        mf_err e;
        mf_err_clear(&e);
        double *q = filled(plate_nnodes(p), 1000.0), ek, es, e1 = 0, emin = INFINITY, emax = 0, eprev = INFINITY;
        int bad = failed(plate_static(p, NULL, q, &e), "membrane plate_static", &e), grew = 0;
        long f0 = plate_membrane_factorizations(p), t0 = plate_membrane_terms(p), b0 = plate_membrane_fallbacks(p);
        for (int s = 1; !bad && s <= nstep; s++) {
            bad = failed(plate_step(p, NULL, NULL, &e), "membrane plate_step", &e);
            plate_energy(p, &ek, &es);
            double en = ek + es;
            if (s == 1)
                e1 = en;
            emin = fmin(emin, en), emax = fmax(emax, en);
            grew += en > eprev * (1 + 1e-12);
            eprev = en;
        }
        double fac = (double)(plate_membrane_factorizations(p) - f0) / nstep,
               terms = (double)(plate_membrane_terms(p) - t0) / nstep;
        long fb = plate_membrane_fallbacks(p) - b0;
        if (!ga) {
            printf("# membrane free vibration, midpoint rule dt = T/50, 50 linear periods: energy within "
                   "%+.3g / %+.3g of the first step's; per step %.2f factorizations, %.2f series terms; %ld fallbacks\n",
                   emin / e1 - 1, emax / e1 - 1, fac, terms, fb);
            /* at six thicknesses the tension changes by up to half in a step: the series falls
             * back to Newton in some steps, so both paths keep the energy here */
            TL_CHECK(!bad && emax / e1 - 1 < 1e-6 && 1 - emin / e1 < 1e-6 && fb > 0 && fb < nstep,
                     "membrane free vibration (midpoint rule): energy kept within 1e-6 over 50 periods, series and Newton steps",
                     "%+.3g / %+.3g, %ld fallbacks", emin / e1 - 1, emax / e1 - 1, fb);
        } else {
            printf("# membrane free vibration, generalized-alpha 0.5, dt = 20 T: energy %.3g of the first "
                   "step's after %d steps, %d rises; per step %.2f factorizations, %.2f series terms; %ld fallbacks\n",
                   eprev / e1, nstep, grew, fac, terms, fb);
            TL_CHECK(!bad && grew == 0 && eprev < e1, "membrane at dt = 20 T (generalized-alpha): energy never rises",
                     "%d rises, end %.3g", grew, eprev / e1);
        }
        free(q);
        plate_free(&p);
    }

    /* (c) restart bitwise; (d) bad descriptions */
    plate_desc d = beam(50, 0.5, PLATE_CLAMPED, PLATE_PINNED);
    d.membrane = 1, d.gen_alpha = 1, d.rho_inf = 0.5;
    double N[2], wm;
    TL_CHECK(membrane_restart(&d, 200, 500.0, 3.0, N, &wm) && N[0] > 0, "membrane restart bitwise", "N %.17g / %.17g",
             N[0], N[1]);
    d = beam(10, 0.1, PLATE_CLAMPED, PLATE_FREE);
    d.membrane = 1;
    expect_error(&d, 1e-4, (const char *[]){"both beam ends held", "clamped free", NULL}, "membrane cantilever rejected");
    d = material(3, 10, 4, 0.5, 0.12, PLATE_CLAMPED, PLATE_CLAMPED, PLATE_CLAMPED, PLATE_FREE);
    d.membrane = 1;
    expect_error(&d, 1e-4, (const char *[]){"all four plate edges held", "clamped clamped clamped free", NULL},
                 "membrane plate with a free edge rejected");
}

/* ---- Berger's membrane tension of a plate held on its four edges ---- */

/* The simply supported a x b plate under a uniform load q with Berger's uniform tension N:
 * D lap^2 w - N lap w = q has the Navier solution w = sum_{m,n odd} w_mn sin(m pi x/a)
 * sin(n pi y/b), w_mn = 16 q / (pi^2 m n (D k^4 + N k^2)), k^2 = (m pi/a)^2 + (n pi/b)^2, and
 * N = EA / (2 a b) int |grad w|^2 = EA / (2 a b) sum (a b / 4) k^2 w_mn^2 closes it.  Returns
 * the centre deflection and *N (bisection in log N; the series to m, n < 400). */
static double berger_navier(const plate_desc *d, double q, double *N)
{
    double a = d->lu, b = d->lv, D = plate_rigidity(d), ea = d->E * d->thickness / (1 - d->poisson * d->poisson);
    double lo = 1e-10, hi = 1e9, n = 0, wc = 0;
    for (int it = 0; it < 200; it++) {
        n = sqrt(lo * hi);
        double sum = 0;
        wc = 0;
        for (int m = 1; m < 400; m += 2)
            for (int k = 1; k < 400; k += 2) {
                double k2 = pow(m * PI / a, 2) + pow(k * PI / b, 2);
                double wmn = 16 * q / (PI * PI * m * k * (D * k2 * k2 + n * k2));
                sum += k2 * wmn * wmn;
                wc += wmn * ((m / 2) % 2 ? -1 : 1) * ((k / 2) % 2 ? -1 : 1);
            }
        if (n - ea / (2 * a * b) * (a * b / 4) * sum < 0)
            lo = n;
        else
            hi = n;
    }
    *N = n;
    return wc;
}

static void test_membrane_plate(void)
{
    /* (a) statics of the pinned square against the Navier series, 0.25 to 6.3 thicknesses */
    static const double qs[3] = {1.0, 100.0, 2000.0};
    for (int k = 0; k < 3; k++) {
        plate_edge s = PLATE_PINNED;
        plate_desc d = material(3, 16, 16, 0.5, 0.5, s, s, s, s);
        double q = qs[k], Nx, Nh = NAN;
        double wx = berger_navier(&d, q, &Nx);
        d.membrane = 1;
        plate *p = new_plate(&d, 1e-4);
        double wc = NAN;
        if (p) {
            mf_err e;
            mf_err_clear(&e);
            int nn = plate_nnodes(p);
            double *pn = filled(nn, q), *w = malloc((size_t)nn * sizeof *w);
            if (!failed(plate_static(p, NULL, pn, &e), "membrane plate_static (plate)", &e)) {
                plate_deflection(p, w);
                wc = w[centre_node(&d)];
                Nh = plate_axial_force(p);
            }
            free(pn);
            free(w);
            plate_free(&p);
        }
        d.membrane = 0;
        double wl[17 * 17], lin = NAN;
        if (static_uniform(&d, wl, NULL, NULL) == 0)
            lin = wl[centre_node(&d)] * q / Q; /* linear: scales with the load */
        double ew = wc / wx - 1, en = Nh / Nx - 1;
        printf("# Berger plate (pinned square 0.5 m, 16 x 16) q = %g Pa: w_c %.6g m (Navier %.6g, linear %.6g: %.3g "
               "thicknesses), N %.6g N/m (Navier %.6g); error w %+.2e, N %+.2e\n",
               q, wc, wx, lin, wx / d.thickness, Nh, Nx, ew, en);
        /* the BFS rectangle on pinned edges meets the linear series to 1e-5 at this mesh: the
         * tolerance is ten times that */
        TL_CHECK(fabs(ew) < 1e-4 && fabs(en) < 1e-4, "Berger plate statics = the Navier series within 0.01 %",
                 "q = %g: w error %.3g, N error %.3g", q, ew, en);
    }

    /* (b) free vibration of the clamped plate from its static deflection at about 2.5
     * thicknesses, midpoint rule, dt = T/40 of the linear first mode, 10 periods: the energy is
     * kept but for the Newton tolerance */
    plate_desc d = clamped(8, 8, 0.3, 0.3);
    double T = 2 * PI / first_omega(&d);
    d.membrane = 1;
    plate *p = new_plate(&d, T / 40);
    if (p) {
        mf_err e;
        mf_err_clear(&e);
        double *q = filled(plate_nnodes(p), 1000.0), ek, es, e1 = 0, emin = INFINITY, emax = 0;
        double *w = malloc((size_t)plate_nnodes(p) * sizeof *w);
        int bad = failed(plate_static(p, NULL, q, &e), "membrane plate_static (clamped plate)", &e);
        plate_deflection(p, w);
        double w0 = w[centre_node(&d)];
        long f0 = plate_membrane_factorizations(p), t0 = plate_membrane_terms(p), b0 = plate_membrane_fallbacks(p);
        for (int s = 1; !bad && s <= 400; s++) {
            bad = failed(plate_step(p, NULL, NULL, &e), "membrane plate_step (plate)", &e);
            plate_energy(p, &ek, &es);
            double en = ek + es;
            if (s == 1)
                e1 = en;
            emin = fmin(emin, en), emax = fmax(emax, en);
        }
        long nf = plate_membrane_factorizations(p) - f0, nt = plate_membrane_terms(p) - t0, nb = plate_membrane_fallbacks(p) - b0;
        printf("# Berger plate free vibration (clamped 0.3 m square, %.2f thicknesses, midpoint rule dt = T/40, 10 "
               "linear periods): energy within %+.3g / %+.3g of the first step's, N at the end %.4g N/m; "
               "per step %.2f factorizations, %.2f series terms; %ld fallbacks\n",
               w0 / d.thickness, emin / e1 - 1, emax / e1 - 1, plate_axial_force(p), nf / 400.0, nt / 400.0, nb);
        TL_CHECK(!bad && w0 > 2 * d.thickness && emax / e1 - 1 < 1e-6 && 1 - emin / e1 < 1e-6,
                 "Berger plate free vibration (midpoint rule): energy kept within 1e-6 over 10 periods",
                 "w0 %.3g m, %+.3g / %+.3g", w0, emin / e1 - 1, emax / e1 - 1);
        TL_CHECK(!bad && nf == 0 && nb == 0 && nt > 0, "Berger plate steps at dt = T/40: the series on Keff's factor, no refactorization",
                 "%ld factorizations, %ld fallbacks", nf, nb);
        free(q);
        free(w);
        plate_free(&p);
    }

    /* (c) restart bitwise: a clamped plate with the membrane, generalized-alpha 0.5 (the
     * coupled scheme's), stopped after 60 of 120 steps under a varying load */
    d = clamped(8, 4, 0.3, 0.12);
    d.membrane = 1, d.gen_alpha = 1, d.rho_inf = 0.5;
    double N[2], wmax;
    TL_CHECK(membrane_restart(&d, 120, 20000.0, 5.0, N, &wmax) && wmax > d.thickness,
             "membrane plate restart bitwise (beyond a thickness)", "w max %.3g m, N %.17g / %.17g", wmax, N[0], N[1]);
}

int main(void)
{
    test_hermite();
    test_bfs();
    test_loads();
    convergence("square", 0.12, 0.001265, 35.985); /* tests/data/clamped_plate.csv, b/a = 1 */
    convergence("wall", 0.5, 0.002606, 22.761);    /* tests/data/clamped_plate.csv, b/a = 4.1667 */
    test_clamped_square();
    test_pinned_and_free_plates();
    test_beams();
    test_vibration();
    test_long_run();
    test_restart(0);
    test_restart(1);
    test_set_dt();
    test_gen_alpha();
    test_bad_input();
    test_membrane();
    test_membrane_plate();
    return tl_finish();
}
