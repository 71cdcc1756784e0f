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

/* Visit the cells of the 3^dim block around cell c: runs the body (the trailing arguments) for
 * each cell index cc, the offsets dx_, dy_, dz_ in scope. */
#define FOR_BLOCK(l, c, cc, ...)                                                               \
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
                    __VA_ARGS__;                                                                \
                }                                                                               \
    } while (0)

/* One thread's share of a build: the lists of slots [i0, i1), in slot order. */
typedef struct nbr_part {
    int i0, i1;
    int *a, *b;        /* the long and the short lists of the share */
    size_t na, nb, capa, capb;
    int oom;
} nbr_part;

#ifdef _OPENMP
#include <omp.h>
#define NBR_MAXT() omp_get_max_threads()
#define NBR_T() omp_get_num_threads()
#define NBR_ID() omp_get_thread_num()
#else
#define NBR_MAXT() 1
#define NBR_T() 1
#define NBR_ID() 0
#endif

mf_status nbr_build(nbr_list *l, int np, const double *x, const unsigned char *need, double cutoff, nbr_short *sh,
                    mf_err *e)
{
    nbr_off *start = realloc(l->start, ((size_t)np + 1) * sizeof *start);
    if (!start)
        return MF_ERR(e, MF_ENOMEM, "out of memory for neighbour lists");
    l->start = start;
    l->np = np;
    nbr_off *sst = NULL;
    if (sh) {
        if (!(sst = realloc(sh->start, ((size_t)np + 1) * sizeof *sst)))
            return MF_ERR(e, MF_ENOMEM, "out of memory for the short neighbour lists");
        sh->start = sst;
    }
    int maxt = NBR_MAXT();
    if (maxt > l->npart) {
        nbr_part *q = realloc(l->part, (size_t)maxt * sizeof *q);
        if (!q)
            return MF_ERR(e, MF_ENOMEM, "out of memory for neighbour lists");
        memset(q + l->npart, 0, (size_t)(maxt - l->npart) * sizeof *q);
        l->part = q;
        l->npart = maxt;
    }
    double c2 = cutoff * cutoff, sc = sh ? sh->cutoff : 0, slo2 = sc * sc * (1 - 1e-12), shi2 = sc * sc * (1 + 1e-12);
    int dim = l->dim, nt = 1;
    /* One scan: each thread lists a contiguous share of slots into its own buffers (counts into
     * start[i + 1]); the shares are then placed one after the other.  Every list, and so the
     * result, is the same for any thread count.  A pair goes to the short list when its
     * distance, sqrt(d2) as mps.c's dist() computes it, is below sh->cutoff. */
#pragma omp parallel
    {
        int T = NBR_T(), t = NBR_ID();
        nbr_part *pt = &l->part[t];
#pragma omp single
        {
            /* shares of equal counts of listed slots (the work), each contiguous: share k
             * starts at the first slot before which k / T of them lie */
            nt = T;
            long long tot = 0, run = 0;
            for (int i = 0; i < np; i++)
                tot += need[i] != 0;
            int k = 1;
            l->part[0].i0 = 0;
            for (int i = 0; i <= np && k < T; i++) {
                while (k < T && run >= tot * k / T) {
                    l->part[k - 1].i1 = l->part[k].i0 = i;
                    k++;
                }
                if (i < np)
                    run += need[i] != 0;
            }
            l->part[T - 1].i1 = np;
        }
        /* the share's buffers in locals while it runs: the threads' nbr_part records share
         * cache lines, and writing them per cell made the cores fight over those lines */
        int *la = pt->a, *lb = pt->b, oom = 0;
        size_t na = 0, nb = 0, capa = pt->capa, capb = pt->capb;
        for (int i = pt->i0; i < pt->i1; i++) {
            nbr_off cnt = 0, scnt = 0;
            if (need[i]) {
                const double *xi = &x[3 * i];
                /* gap[a][0 / 2]: the distance from xi to the lower / upper face of its own cell
                 * along axis a, so a neighbour cell's box lies at least the gaps of its offsets
                 * away; a cell farther than the cutoff holds no pair and is not scanned (about
                 * a quarter of the 27 in 3-D).  The cells that are scanned keep their order, so
                 * the lists are the same as scanning all. */
                double gap[3][3] = {{0}};
                int c = l->cell[i], ci[3] = {c % l->ncell[0], (c / l->ncell[0]) % l->ncell[1], c / (l->ncell[0] * l->ncell[1])};
                for (int a = 0; a < dim; a++) {
                    double g0 = xi[a] - (l->lo[a] + ci[a] * l->h), g1 = l->lo[a] + (ci[a] + 1) * l->h - xi[a];
                    gap[a][0] = g0 > 0 ? g0 * g0 : 0;
                    gap[a][2] = g1 > 0 ? g1 * g1 : 0;
                }
                FOR_BLOCK(l, c, cc, {
                    if (gap[0][dx_ + 1] + gap[1][dy_ + 1] + gap[2][dz_ + 1] > c2 * (1 + 1e-9) || oom)
                        continue;
                    int j0 = l->cell_start[cc], j1 = l->cell_start[cc + 1];
                    /* room for the whole cell in both lists: one check a cell, not a pair */
                    if (grow((void **)&la, &capa, na + (size_t)(j1 - j0), sizeof *la) ||
                        (sh && grow((void **)&lb, &capb, nb + (size_t)(j1 - j0), sizeof *lb))) {
                        oom = 1;
                        continue;
                    }
                    size_t na0 = na, nb0 = nb;
                    for (int j = j0; j < j1; j++) {
                        const double *xj = &x[3 * j];
                        double dx = xj[0] - xi[0], dy = xj[1] - xi[1], d2 = dx * dx + dy * dy;
                        if (dim == 3) {
                            double dz = xj[2] - xi[2];
                            d2 += dz * dz;
                        }
                        /* written always, kept by the count (room is reserved): no branch
                         * on the pair test, which goes either way about a fifth of the time */
                        int in = (j != i) & (d2 < c2);
                        la[na] = j;
                        na += (size_t)in;
                        if (sh) {
                            int ins = in & (d2 < slo2);
                            if (in & !ins & (d2 < shi2)) /* sqrt only within rounding of sc^2 */
                                ins = sqrt(d2) < sc;
                            lb[nb] = j;
                            nb += (size_t)ins;
                        }
                    }
                    cnt += (nbr_off)(na - na0), scnt += (nbr_off)(nb - nb0);
                });
            }
            start[i + 1] = cnt;
            if (sh)
                sst[i + 1] = scnt;
        }
        pt->a = la, pt->b = lb, pt->na = na, pt->nb = nb, pt->capa = capa, pt->capb = capb, pt->oom = oom;
    }
    for (int t = 0; t < nt; t++)
        if (l->part[t].oom)
            return MF_ERR(e, MF_ENOMEM, "out of memory building neighbour lists");
    nbr_off npair = nbr_offsets(start, np), nshort = sh ? nbr_offsets(sst, np) : 0;
    if (grow((void **)&l->idx, &l->cap, (size_t)npair + 1, sizeof *l->idx))
        return MF_ERR(e, MF_ENOMEM, "out of memory for %lld neighbour pairs", (long long)npair);
    if (sh && grow((void **)&sh->idx, &sh->cap, (size_t)nshort + 1, sizeof *sh->idx))
        return MF_ERR(e, MF_ENOMEM, "out of memory for %lld short neighbour pairs", (long long)nshort);
#pragma omp parallel for schedule(static, 1)
    for (int t = 0; t < nt; t++) {
        const nbr_part *pt = &l->part[t];
        if (pt->i1 > pt->i0) {
            memcpy(l->idx + start[pt->i0], pt->a, pt->na * sizeof *pt->a);
            if (sh)
                memcpy(sh->idx + sst[pt->i0], pt->b, pt->nb * sizeof *pt->b);
        }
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
    for (int t = 0; t < l->npart; t++)
        free(l->part[t].a), free(l->part[t].b);
    free(l->part);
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
