/* unit_nbr.c - the cell-list neighbour search against brute force (2-D and 3-D), on a
 * jittered lattice with a hole and a far outlier, and the kernel/lattice constants. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "mps.h"
#include "nbr.h"
#include "testlib.h"

static unsigned long long rng = 88172645463325252ULL;
#define urand() tl_urand(&rng)

static void check(int dim, int n1, double cutoff, const char *name)
{
    int np = 0, cap = n1 * n1 * (dim == 3 ? n1 : 1) + 1;
    double *x = calloc((size_t)cap * 3, sizeof *x), *xs = calloc((size_t)cap * 3, sizeof *x);
    int *perm = calloc((size_t)cap, sizeof *perm);
    unsigned char *need = calloc((size_t)cap, 1);
    for (int k = 0; k < (dim == 3 ? n1 : 1); k++)
        for (int j = 0; j < n1; j++)
            for (int i = 0; i < n1; i++) {
                if (i > n1 / 3 && i < n1 / 2 && j > n1 / 3 && j < n1 / 2)
                    continue; /* a hole */
                double *p = &x[3 * np++];
                p[0] = i + 0.3 * (urand() - 0.5);
                p[1] = j + 0.3 * (urand() - 0.5);
                p[2] = dim == 3 ? k + 0.3 * (urand() - 0.5) : 0;
            }
    x[3 * np] = 3.0 * n1; /* an outlier far away */
    x[3 * np + 1] = -2.0 * n1;
    np++;
    nbr_list l = {0};
    mf_err e;
    mf_err_clear(&e);
    int st = nbr_sort(&l, dim, np, x, cutoff, perm, &e);
    for (int k = 0; k < np; k++)
        memcpy(&xs[3 * k], &x[3 * perm[k]], 3 * sizeof *x);
    for (int i = 0; i < np; i++)
        need[i] = i % 3 != 1; /* lists for two thirds of the particles */
    st |= nbr_build(&l, np, xs, need, cutoff, NULL, &e);
    int bad = 0, pairs = 0, sorted = 1;
    for (int i = 0; i < np && !bad; i++) {
        if (i > 0 && l.cell[i] < l.cell[i - 1])
            sorted = 0;
        if (!need[i])
            continue;
        int want = nbr_brute_count(np, xs, i, cutoff), got = l.start[i + 1] - l.start[i];
        pairs += got;
        if (got != want)
            bad++;
        for (int k = l.start[i]; k < l.start[i + 1]; k++) {
            int j = l.idx[k];
            double d2 = 0;
            for (int a = 0; a < 3; a++)
                d2 += (xs[3 * j + a] - xs[3 * i + a]) * (xs[3 * j + a] - xs[3 * i + a]);
            if (j == i || d2 >= cutoff * cutoff)
                bad++;
        }
    }
    TL_CHECK(st == 0 && bad == 0 && sorted, name, "status %d, %d mismatches over %d pairs, sorted %d", st, bad, pairs, sorted);
    /* the order: every cell of the 3^dim block scanned in turn, its slots in order, each pair
     * kept by distance (nbr_build skips the cells beyond the cutoff, which hold none) */
    int obad = 0;
    for (int i = 0; i < np; i++) {
        if (!need[i])
            continue;
        nbr_off k = l.start[i];
        int c = l.cell[i], ci[3] = {c % l.ncell[0], (c / l.ncell[0]) % l.ncell[1], c / (l.ncell[0] * l.ncell[1])};
        for (int dz = dim == 3 ? -1 : 0; dz <= (dim == 3 ? 1 : 0); dz++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int cx = ci[0] + dx, cy = ci[1] + dy, cz = ci[2] + dz;
                    if (cx < 0 || cy < 0 || cz < 0 || cx >= l.ncell[0] || cy >= l.ncell[1] || cz >= l.ncell[2])
                        continue;
                    int cc = cx + l.ncell[0] * (cy + l.ncell[1] * cz);
                    for (int j = l.cell_start[cc]; j < l.cell_start[cc + 1]; j++) {
                        double d2 = 0;
                        for (int a = 0; a < dim; a++)
                            d2 += (xs[3 * j + a] - xs[3 * i + a]) * (xs[3 * j + a] - xs[3 * i + a]);
                        if (j != i && d2 < cutoff * cutoff)
                            obad += k >= l.start[i + 1] || l.idx[k++] != j;
                    }
                }
        obad += k != l.start[i + 1];
    }
    TL_CHECK(obad == 0, "lists in cell-scan order (the skipped cells held no pair)", "%d entries out of order", obad);
    /* the short list of the same scan: each list filtered by distance < cutoff / 1.8, in order,
     * and the same lists again with one thread and with three (the shares of the scan) */
    nbr_short sh = {.cutoff = cutoff / 1.8};
    int sbad = 0, tbad = 0;
    for (int nt = 1; nt <= 3; nt += 2) {
#ifdef _OPENMP
        omp_set_num_threads(nt);
#endif
        nbr_list l2 = {0};
        int *perm2 = calloc((size_t)np, sizeof *perm2);
        st |= nbr_sort(&l2, dim, np, x, cutoff, perm2, &e);
        st |= nbr_build(&l2, np, xs, need, cutoff, &sh, &e);
        for (int i = 0; i < np; i++) {
            tbad += l2.start[i] != l.start[i];
            nbr_off q = sh.start[i];
            for (nbr_off k = l2.start[i]; k < l2.start[i + 1]; k++) {
                int j = l2.idx[k];
                tbad += j != l.idx[k];
                double d2 = 0;
                for (int a = 0; a < dim; a++)
                    d2 += (xs[3 * j + a] - xs[3 * i + a]) * (xs[3 * j + a] - xs[3 * i + a]);
                if (sqrt(d2) < sh.cutoff)
                    sbad += q >= sh.start[i + 1] || sh.idx[q++] != j;
            }
            sbad += q != sh.start[i + 1];
        }
        nbr_release(&l2);
        free(perm2);
    }
#ifdef _OPENMP
    omp_set_num_threads(omp_get_num_procs());
#endif
    TL_CHECK(st == 0 && sbad == 0 && tbad == 0, "short list = the long one filtered, in order; same lists on 1 and 3 threads",
             "status %d, %d short-list and %d thread mismatches", st, sbad, tbad);
    free(sh.start);
    free(sh.idx);
    /* permutation is a permutation */
    int *seen = calloc((size_t)np, sizeof *seen), dup = 0;
    for (int k = 0; k < np; k++)
        dup += seen[perm[k]]++ != 0;
    TL_CHECK(dup == 0, "cell sort is a permutation", "%d duplicates", dup);
    free(seen);
    nbr_release(&l);
    free(x);
    free(xs);
    free(perm);
    free(need);
}

int main(void)
{
    check(2, 40, 3.4, "2-D neighbour lists equal brute force (cutoff 3.4 l0)");
    check(3, 14, 4.3, "3-D neighbour lists equal brute force (cutoff 4.3 l0)");
    check(3, 10, 2.4, "3-D neighbour lists equal brute force (cutoff 2.4 l0)");
    /* kernel and lattice constants */
    TL_CHECK(kernel_w(0.5, 2.1) > 0 && kernel_w(2.1, 2.1) == 0 && kernel_w(3, 2.1) == 0, "kernel support", "W(re) != 0");
    TL_REL(kernel_w(1.0, 2.1), 2.1 / (0.85 + 0.15 * 2.1) - 1, 1e-15, "kernel value (Zhang, Wan & Hino 2014)");
    double n0, nl, la, F0;
    mps_lattice_constants(2, 1.0, 2.1, 2.1, &n0, &nl, &la, &F0);
    /* 2-D lattice within 2.1: 4 at 1, 4 at sqrt 2, 4 at 2 */
    double want = 4 * kernel_w(1, 2.1) + 4 * kernel_w(sqrt(2), 2.1) + 4 * kernel_w(2, 2.1);
    TL_REL(n0, want, 1e-14, "2-D n0 on the square lattice");
    TL_CHECK(F0 > 0 && nl == n0, "surface |F|0 positive", "F0 %g", F0);
    return tl_finish();
}
