/* unit_ppe.c - the pressure system's PCG (solver/ppe.c) on a problem with a known answer:
 * the 5-point Laplacian of a 2-D grid with Dirichlet edges (symmetric positive definite),
 * right-hand side from a chosen solution.  Checks convergence to that solution, that Jacobi
 * preconditioning helps on a varying diagonal, the same bits on 1 and 2 threads, and the edge
 * cases (zero right-hand side, exact warm start, an indefinite matrix). */
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "ppe.h"
#include "testlib.h"

#define NX 60
#define NY 45
#define N (NX * NY)

static unsigned long long rng = 0x9E3779B97F4A7C15ULL;

/* Row scaling of the test matrix: D L D keeps L's definiteness (a congruence) but not its
 * constant diagonal, so Jacobi preconditioning has something to do. */
static double scale(int i) { return 1 + 0.9 * sin(0.37 * i); }

/* Fill s with D L D, L the grid Laplacian (diagonal 4 + shift, -1 per grid neighbour;
 * diagonal first in each row). */
static int laplacian(ppe_sys *s, double shift)
{
    mf_err e;
    mf_err_clear(&e);
    if (ppe_reserve(s, N, (size_t)N * 5, &e))
        return 1;
    size_t k = 0;
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            int r = j * NX + i;
            s->rowptr[r] = (int)k;
            s->col[k] = r;
            s->val[k++] = (4 + shift) * scale(r) * scale(r);
            int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
            for (int q = 0; q < 4; q++)
                if (nb[q][0] >= 0 && nb[q][0] < NX && nb[q][1] >= 0 && nb[q][1] < NY) {
                    int c = nb[q][1] * NX + nb[q][0];
                    s->col[k] = c;
                    s->val[k++] = -scale(r) * scale(c);
                }
        }
    s->rowptr[N] = (int)k;
    return 0;
}

static double rel_err(const double *x, const double *y, int n)
{
    double d = 0, m = 0;
    for (int i = 0; i < n; i++) {
        d += (x[i] - y[i]) * (x[i] - y[i]);
        m += y[i] * y[i];
    }
    return sqrt(d / m);
}

int main(void)
{
    static double u[N], b[N], x[N], x2[N] __attribute__((unused));
    ppe_sys s = {0};
    TL_CHECK(laplacian(&s, 0) == 0, "ppe: reserve and fill the grid Laplacian", "out of memory");
    for (int i = 0; i < N; i++)
        u[i] = tl_urand(&rng) - 0.5 + 0.01 * (i % NX);
    ppe_matvec(&s, u, b);

    int its[2];
    for (int pc = 0; pc <= 1; pc++) {
        double rr;
        memset(x, 0, sizeof x);
        int it = its[pc] = ppe_pcg(&s, b, x, 1e-12, 5000, pc, &rr);
        char name[96];
        snprintf(name, sizeof name, "ppe: PCG (%s) converges to the known solution", pc ? "Jacobi" : "none");
        TL_CHECK(it > 0 && it < 5000 && rr <= 1e-12 && rel_err(x, u, N) < 1e-8, name,
                 "%d iterations, relres %.3g, error %.3g", it, rr, rel_err(x, u, N));
        printf("# PCG %s: %d iterations to relres %.2g, solution error %.2g\n", pc ? "Jacobi" : "none", it, rr,
               rel_err(x, u, N));
    }

    TL_CHECK(its[1] < its[0], "ppe: Jacobi preconditioning cuts the iterations on a varying diagonal",
             "%d against %d", its[1], its[0]);

    /* the same bits on 1 and 2 threads */
#ifdef _OPENMP
    double rr1, rr2;
    memset(x, 0, sizeof x);
    int nt = omp_get_max_threads();
    omp_set_num_threads(2);
    int it1 = ppe_pcg(&s, b, x, 1e-10, 2000, 1, &rr1);
    omp_set_num_threads(1);
    memset(x2, 0, sizeof x2);
    int it2 = ppe_pcg(&s, b, x2, 1e-10, 2000, 1, &rr2);
    omp_set_num_threads(2);
    omp_set_num_threads(nt);
    TL_CHECK(it1 == it2 && memcmp(x, x2, sizeof x) == 0, "ppe: the same bits on 1 and 2 threads",
             "%d / %d iterations", it1, it2);
#endif

    /* warm start from the answer: no iteration; zero right-hand side: x = 0 */
    double rr;
    memcpy(x, u, sizeof x);
    ppe_matvec(&s, u, b);
    TL_CHECK(ppe_pcg(&s, b, x, 1e-10, 2000, 1, &rr) == 0 && memcmp(x, u, sizeof x) == 0,
             "ppe: an exact warm start takes no iteration", "relres %.3g", rr);
    memset(b, 0, sizeof b);
    int it0 = ppe_pcg(&s, b, x, 1e-10, 2000, 1, &rr);
    int zero = 1;
    for (int i = 0; i < N; i++)
        zero &= x[i] == 0;
    TL_CHECK(it0 == 0 && rr == 0 && zero, "ppe: a zero right-hand side gives x = 0", "%d iterations", it0);

    /* indefinite (diagonal 4 - 6 < the spectrum's top): the solve stops short and says so */
    ppe_sys d = {0};
    laplacian(&d, -6);
    for (int i = 0; i < N; i++)
        b[i] = 1, x[i] = 0;
    ppe_pcg(&d, b, x, 1e-10, 500, 0, &rr);
    TL_CHECK(!(rr <= 1e-10), "ppe: an indefinite matrix is reported as not converged", "relres %.3g", rr);

    ppe_release(&s);
    ppe_release(&d);
    return tl_finish();
}
