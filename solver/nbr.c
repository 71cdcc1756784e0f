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
    l->h = h / NBR_SUB;
    l->reach = NBR_SUB;
    h = l->h;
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

/* Visit the rows of cells of the block (2 reach + 1)^dim around cell c: for each (z, y) row,
 * the particles of the cells x - reach .. x + reach are one slot range [j0_, j1_) of the cell
 * order.  body sees j0_ and j1_. */
#define FOR_BLOCK_ROWS(l, c, body)                                                                 \
    do {                                                                                           \
        int R_ = (l)->reach, nx_ = (l)->ncell[0], ny_ = (l)->ncell[1], nz_ = (l)->ncell[2];       \
        int cx_ = (c) % nx_, cy_ = ((c) / nx_) % ny_, cz_ = (c) / (nx_ * ny_);                     \
        int xl_ = cx_ - R_ < 0 ? 0 : cx_ - R_, xh_ = cx_ + R_ >= nx_ ? nx_ - 1 : cx_ + R_;         \
        int dz0_ = (l)->dim == 3 ? -R_ : 0, dz1_ = (l)->dim == 3 ? R_ : 0;                         \
        for (int dz_ = dz0_; dz_ <= dz1_; dz_++)                                                   \
            for (int dy_ = -R_; dy_ <= R_; dy_++) {                                                \
                int y_ = cy_ + dy_, z_ = cz_ + dz_;                                                \
                if (y_ < 0 || z_ < 0 || y_ >= ny_ || z_ >= nz_)                                    \
                    continue;                                                                      \
                int row_ = nx_ * (y_ + ny_ * z_);                                                  \
                int j0_ = (l)->cell_start[row_ + xl_], j1_ = (l)->cell_start[row_ + xh_ + 1];      \
                body;                                                                              \
            }                                                                                      \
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
            FOR_BLOCK_ROWS(l, l->cell[i], {
                for (int j = j0_; j < j1_; j++) {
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
        FOR_BLOCK_ROWS(l, l->cell[i], {
            for (int j = j0_; j < j1_; j++) {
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
    /* a slot range per row: has[] marks slots (cells of the sorted order) */
    unsigned char *hs = calloc((size_t)np + 1, 1);
    if (!hs) {
        free(has);
        memset(out, 1, (size_t)np);
        return;
    }
    for (int i = 0; i < np; i++)
        hs[i] = has[l->cell[i]];
    /* prefix counts over slots: a row range [j0, j1) holds a flagged cell iff the count grows */
    int *pre = malloc(((size_t)np + 1) * sizeof *pre);
    if (!pre) {
        free(has);
        free(hs);
        memset(out, 1, (size_t)np);
        return;
    }
    pre[0] = 0;
    for (int i = 0; i < np; i++)
        pre[i + 1] = pre[i] + hs[i];
#pragma omp parallel for schedule(static)
    for (int i = 0; i < np; i++) {
        int near = 0;
        FOR_BLOCK_ROWS(l, l->cell[i], { near |= pre[j1_] > pre[j0_]; });
        out[i] = (unsigned char)near;
    }
    free(hs);
    free(pre);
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
