/* nbr.h - neighbour search by cell lists, and the cell ordering of particles.
 *
 * Particles are sorted by cell (stable counting sort: deterministic for any thread count)
 * so that neighbours sit close in memory.  The lists are Verlet lists: every pair closer
 * than cutoff = re_max + skin, rebuilt when some particle has moved more than skin / 2 since
 * the last build.  Only particles flagged in `need` get a list (fluid, and walls that fluid
 * can reach); every particle can appear as a neighbour.
 */
#ifndef MF_NBR_H
#define MF_NBR_H

#include <stdint.h>

#include "err.h"

/* Offsets into pair arrays (neighbour lists, matrix rows) are 64-bit: they hold sums over all
 * particles, which pass INT_MAX near 6.4 million particles in 3-D at a 4.0 l0 Laplacian with
 * the 0.3 l0 skin (about 333 pairs each).  Indices of particles and rows stay int. */
typedef int64_t nbr_off;

typedef struct nbr_list {
    int np;          /* particles (slots) covered */
    nbr_off *start;  /* [np + 1]: neighbours of i are idx[start[i] .. start[i + 1]) */
    int *idx;
    size_t cap;      /* capacity of idx */
    /* cell grid of the last build */
    int dim, ncell[3];
    double lo[3], h; /* grid origin and cell size, m */
    int *cell_start; /* [ncells + 1] after sorting */
    int *cell;       /* [np] cell of each particle */
    size_t cell_cap, np_cap;
    struct nbr_part *part; /* per-thread buffers of the build (nbr.c) */
    int npart;
} nbr_list;

/* A second, shorter list built in the same scan: the pairs of each list closer than cutoff,
 * in the same order (nbr_build with sh != NULL).  The caller owns and frees start and idx. */
typedef struct nbr_short {
    double cutoff;
    nbr_off *start;  /* [np + 1] */
    int *idx;
    size_t cap;      /* capacity of idx */
} nbr_short;

/* Cell-sort permutation of x[np][3] on a grid of cell size h:
 * perm[k] = old index of the particle that goes to slot k.  Also fills the grid of l. */
mf_status nbr_sort(nbr_list *l, int dim, int np, const double *x, double h, int *perm, mf_err *e);

/* Build lists for the particles with need[i] != 0 (x already in cell order: call after
 * nbr_sort and applying perm).  Pairs with distance < cutoff, j != i, in cell-scan order;
 * with sh, also sh's list of the pairs closer than sh->cutoff.  One scan of the cells (each
 * thread its own share of slots, placed in order after it): the same lists for any thread
 * count, at the cost of a second copy of them in l's buffers. */
mf_status nbr_build(nbr_list *l, int np, const double *x, const unsigned char *need, double cutoff, nbr_short *sh,
                    mf_err *e);

/* Flag particles within one cell (3^dim block) of a cell holding a particle with src[i]. */
void nbr_near(const nbr_list *l, int np, const unsigned char *src, unsigned char *out);

void nbr_release(nbr_list *l);

/* Offsets from counts: a[0] = 0, a[i + 1] = a[i] + (count of i, held in a[i + 1] on entry),
 * i < n, in 64 bits; returns the total a[n]. */
nbr_off nbr_offsets(nbr_off *a, int n);

/* Brute-force reference (tests): count of j != i with |x_j - x_i| < cutoff. */
int nbr_brute_count(int np, const double *x, int i, double cutoff);

#endif
