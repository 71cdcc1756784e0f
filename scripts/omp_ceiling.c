/* omp_ceiling.c - what two threads can gain on this machine at all, for `make bench`: the
 * speedup of 2 OpenMP threads over 1 on three kernels that bound the solver's loops.
 *
 *   compute  a dependent multiply-add chain per thread, no memory traffic (the ideal: 2.0)
 *   stream   the triad a = b + s c over 3 x 64 MB (memory bandwidth, no reuse)
 *   gather   y_i = sum_j A_ij x_j over a 3-D lattice of 64^3 points with the 4.0-l0 sphere as
 *            its neighbour list (257 neighbours, CSR, a stencil like the PPE's Laplacian and the
 *            neighbour sums), 67 MB of matrix: the solver's access pattern
 *
 * Each kernel runs REPS times per thread count; the median time is reported, and the speedup
 * t(1) / t(2).  Usage: omp_ceiling  (prints "kernel t1_s t2_s speedup" lines). */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

#define REPS 7

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static volatile double sink; /* keeps the kernels' results live */

static void k_compute(void)
{
    double acc = 0;
#pragma omp parallel reduction(+ : acc)
    {
        int nt = omp_get_num_threads();
        long n = 400000000L / nt;
        double x = 1.0 + 1e-9 * omp_get_thread_num();
        for (long i = 0; i < n; i++)
            x = x * 0.999999999 + 1e-9;
        acc += x;
    }
    sink += acc;
}

static size_t ns;
static double *a, *b, *c;

static void k_stream(void)
{
    for (int r = 0; r < 4; r++) {
#pragma omp parallel for schedule(static)
        for (size_t i = 0; i < ns; i++)
            a[i] = b[i] + 1.5 * c[i];
    }
    sink += a[ns / 2];
}

static int nrow, *rp, *ci;
static double *val, *xv, *yv;

static void k_gather(void)
{
    for (int r = 0; r < 4; r++) {
#pragma omp parallel for schedule(static)
        for (int i = 0; i < nrow; i++) {
            double s = 0;
            for (int k = rp[i]; k < rp[i + 1]; k++)
                s += val[k] * xv[ci[k]];
            yv[i] = s;
        }
    }
    sink += yv[nrow / 2];
}

static double timed(void (*f)(void), int threads)
{
    double t[REPS];
    omp_set_num_threads(threads);
    f(); /* warm up: page faults, thread start */
    for (int r = 0; r < REPS; r++) {
        double t0 = omp_get_wtime();
        f();
        t[r] = omp_get_wtime() - t0;
    }
    qsort(t, REPS, sizeof *t, cmp);
    return t[REPS / 2];
}

int main(void)
{
    ns = 8u << 20; /* 8 Mi doubles = 64 MB per array */
    a = malloc(ns * sizeof *a), b = malloc(ns * sizeof *b), c = malloc(ns * sizeof *c);
    const int L = 64, R = 4; /* lattice side; radius in spacings */
    nrow = L * L * L;
    int per = 0;
    for (int dz = -R; dz <= R; dz++)
        for (int dy = -R; dy <= R; dy++)
            for (int dx = -R; dx <= R; dx++)
                per += dx * dx + dy * dy + dz * dz <= R * R;
    rp = malloc((size_t)(nrow + 1) * sizeof *rp);
    ci = malloc((size_t)nrow * (size_t)per * sizeof *ci);
    val = malloc((size_t)nrow * (size_t)per * sizeof *val);
    xv = malloc((size_t)nrow * sizeof *xv), yv = malloc((size_t)nrow * sizeof *yv);
    if (!a || !b || !c || !rp || !ci || !val || !xv || !yv) {
        fprintf(stderr, "omp_ceiling: out of memory\n");
        return 1;
    }
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < ns; i++)
        a[i] = 0, b[i] = 1e-3 * (double)(i % 1000), c[i] = 2.0;
    int nnz = 0;
    for (int z = 0; z < L; z++)
        for (int y = 0; y < L; y++)
            for (int x = 0; x < L; x++) {
                int i = (z * L + y) * L + x;
                rp[i] = nnz;
                xv[i] = 1.0 / (1 + i % 7);
                for (int dz = -R; dz <= R; dz++)
                    for (int dy = -R; dy <= R; dy++)
                        for (int dx = -R; dx <= R; dx++) {
                            if (dx * dx + dy * dy + dz * dz > R * R)
                                continue;
                            int X = (x + dx + L) % L, Y = (y + dy + L) % L, Z = (z + dz + L) % L;
                            ci[nnz] = (Z * L + Y) * L + X;
                            val[nnz++] = 1.0 / (1 + dx * dx + dy * dy + dz * dz);
                        }
            }
    rp[nrow] = nnz;
    struct {
        const char *name;
        void (*f)(void);
    } K[] = {{"compute", k_compute}, {"stream", k_stream}, {"gather", k_gather}};
    printf("# kernel t1_s t2_s speedup (median of %d)\n", REPS);
    for (int k = 0; k < 3; k++) {
        double t1 = timed(K[k].f, 1), t2 = timed(K[k].f, 2);
        printf("%s %.4f %.4f %.2f\n", K[k].name, t1, t2, t1 / t2);
    }
    return 0;
}
