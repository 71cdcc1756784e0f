/* nbr.c - cell lists, cell ordering and Verlet neighbour lists.  See nbr.h. */
#include "nbr.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int grow(void **p, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap)
        return 0;
    size_t c = *cap ? *cap : 1024;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, c * size);
    if (!q)
        return -1;
    *p = q;
    *cap = c;
    return 0;
}

static int cell_of(const nbr_list *l, const double *x)
{
    int c = 0, stride = 1;
    for (int a = 0; a < l->dim; a++) {
        int i = (int)floor((x[a] - l->lo[a]) / l->h);
        if (i < 0)
            i = 0;
        if (i >= l->ncell[a])
            i = l->ncell[a] - 1;
        c += i * stride;
        stride *= l->ncell[a];
    }
    return c;
}

mf_status nbr_sort(nbr_list *l, int dim, int np, const double *x, double h, int *perm, mf_err *e)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < np; i++)
        for (int a = 0; a < dim; a++) {
            double v = x[3 * i + a];
            if (!(fabs(v) < 1e6))
                return MF_ERR(e, MF_ENUM, "particle slot %d has a non-finite or huge coordinate %g", i, v);
            lo[a] = v < lo[a] ? v : lo[a];
            hi[a] = v > hi[a] ? v : hi[a];
        }
    l->dim = dim;
    l->h = h;
    size_t ncells = 1;
    for (int a = 0; a < 3; a++) {
        if (a >= dim || np == 0) {
            l->ncell[a] = 1;
            l->lo[a] = 0;
            continue;
        }
        l->lo[a] = lo[a] - 1e-9;
        l->ncell[a] = (int)floor((hi[a] - l->lo[a]) / h) + 1;
        ncells *= (size_t)l->ncell[a];
    }
    if (ncells > 200000000u)
        return MF_ERR(e, MF_ENUM, "neighbour grid of %zu cells: particles spread too far (escaped?)", ncells);
    if (grow((void **)&l->cell_start, &l->cell_cap, ncells + 1, sizeof *l->cell_start) ||
        grow((void **)&l->cell, &l->np_cap, (size_t)np + 1, sizeof *l->cell))
        return MF_ERR(e, MF_ENOMEM, "out of memory for the neighbour grid (%zu cells)", ncells);
    memset(l->cell_start, 0, (ncells + 1) * sizeof *l->cell_start);
    for (int i = 0; i < np; i++) {
        l->cell[i] = cell_of(l, &x[3 * i]);
        l->cell_start[l->cell[i] + 1]++;
    }
    for (size_t c = 0; c < ncells; c++)
        l->cell_start[c + 1] += l->cell_start[c];
    /* stable placement: slot = running offset of the cell (serial, deterministic) */
    int *fill = malloc((ncells + 1) * sizeof *fill);
    if (!fill)
        return MF_ERR(e, MF_ENOMEM, "out of memory sorting particles");
    memcpy(fill, l->cell_start, (ncells + 1) * sizeof *fill);
    for (int i = 0; i < np; i++)
        perm[fill[l->cell[i]]++] = i;
    free(fill);
    /* cells of the sorted order */
    int k = 0;
    for (size_t c = 0; c < ncells; c++)
        for (; k < l->cell_start[c + 1]; k++)
            l->cell[k] = (int)c;
    return MF_OK;
}

/* Visit the cells of the 3^dim block around cell c: calls body for each cell index. */
#define FOR_BLOCK(l, c, cc, body)                                                               \
    do {                                                                                        \
        int ci_[3] = {(c) % (l)->ncell[0], ((c) / (l)->ncell[0]) % (l)->ncell[1],                \
                      (c) / ((l)->ncell[0] * (l)->ncell[1])};                                   \
        int dz0_ = (l)->dim == 3 ? -1 : 0, dz1_ = (l)->dim == 3 ? 1 : 0;                        \
        for (int dz_ = dz0_; dz_ <= dz1_; dz_++)                                                \
            for (int dy_ = -1; dy_ <= 1; dy_++)                                                 \
                for (int dx_ = -1; dx_ <= 1; dx_++) {                                           \
                    int x_ = ci_[0] + dx_, y_ = ci_[1] + dy_, z_ = ci_[2] + dz_;                \
                    if (x_ < 0 || y_ < 0 || z_ < 0 || x_ >= (l)->ncell[0] || y_ >= (l)->ncell[1] || \
                        z_ >= (l)->ncell[2])                                                    \
                        continue;                                                               \
                    int cc = x_ + (l)->ncell[0] * (y_ + (l)->ncell[1] * z_);                    \
                    body;                                                                       \
                }                                                                               \
    } while (0)

mf_status nbr_build(nbr_list *l, int np, const double *x, const unsigned char *need, double cutoff, mf_err *e)
{
    nbr_off *start = realloc(l->start, ((size_t)np + 1) * sizeof *start);
    if (!start)
        return MF_ERR(e, MF_ENOMEM, "out of memory for neighbour lists");
    l->start = start;
    l->np = np;
    double c2 = cutoff * cutoff;
    int dim = l->dim;
    /* pass 1: counts */
#pragma omp parallel for schedule(static)
    for (int i = 0; i < np; i++) {
        int cnt = 0;
        if (need[i]) {
            const double *xi = &x[3 * i];
            FOR_BLOCK(l, l->cell[i], cc, {
                for (int j = l->cell_start[cc]; j < l->cell_start[cc + 1]; j++) {
                    double d2 = 0;
                    for (int a = 0; a < dim; a++) {
                        double d = x[3 * j + a] - xi[a];
                        d2 += d * d;
                    }
                    cnt += j != i && d2 < c2;
                }
            });
        }
        start[i + 1] = cnt;
    }
    nbr_off npair = nbr_offsets(start, np);
    if (grow((void **)&l->idx, &l->cap, (size_t)npair + 1, sizeof *l->idx))
        return MF_ERR(e, MF_ENOMEM, "out of memory for %lld neighbour pairs", (long long)npair);
    int *idx = l->idx;
    /* pass 2: fill, in the same order */
#pragma omp parallel for schedule(static)
    for (int i = 0; i < np; i++) {
        if (!need[i])
            continue;
        nbr_off k = start[i];
        const double *xi = &x[3 * i];
        FOR_BLOCK(l, l->cell[i], cc, {
            for (int j = l->cell_start[cc]; j < l->cell_start[cc + 1]; j++) {
                double d2 = 0;
                for (int a = 0; a < dim; a++) {
                    double d = x[3 * j + a] - xi[a];
                    d2 += d * d;
                }
                if (j != i && d2 < c2)
                    idx[k++] = j;
            }
        });
    }
    return MF_OK;
}

void nbr_near(const nbr_list *l, int np, const unsigned char *src, unsigned char *out)
{
    size_t ncells = (size_t)l->ncell[0] * (size_t)l->ncell[1] * (size_t)l->ncell[2];
    unsigned char *has = calloc(ncells, 1);
    if (!has) { /* conservative fallback: everyone is near */
        memset(out, 1, (size_t)np);
        return;
    }
    for (int i = 0; i < np; i++)
        if (src[i])
            has[l->cell[i]] = 1;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < np; i++) {
        int near = 0;
        FOR_BLOCK(l, l->cell[i], cc, { near |= has[cc]; });
        out[i] = (unsigned char)near;
    }
    free(has);
}

void nbr_release(nbr_list *l)
{
    if (!l)
        return;
    free(l->start);
    free(l->idx);
    free(l->cell_start);
    free(l->cell);
    memset(l, 0, sizeof *l);
}

nbr_off nbr_offsets(nbr_off *a, int n)
{
    a[0] = 0;
    for (int i = 0; i < n; i++)
        a[i + 1] += a[i];
    return a[n];
}

int nbr_brute_count(int np, const double *x, int i, double cutoff)
{
    int n = 0;
    for (int j = 0; j < np; j++) {
        double d2 = 0;
        for (int a = 0; a < 3; a++) {
            double d = x[3 * j + a] - x[3 * i + a];
            d2 += d * d;
        }
        n += j != i && d2 < cutoff * cutoff;
    }
    return n;
}
