/* ppe.h - the pressure Poisson system: a sparse symmetric positive-definite matrix in CSR
 * form and its preconditioned conjugate-gradient solve (docs/method.md section 1, step 2).
 *
 * Reductions (dot products) are summed in fixed blocks of PPE_BLOCK rows and the block sums
 * added in order, so results are bitwise the same for any thread count.
 */
#ifndef MF_PPE_H
#define MF_PPE_H

#include <limits.h>
#include <stddef.h>
#include <stdint.h>

#include "err.h"

#define PPE_BLOCK 2048
/* Rows the system may have: row indices, the work vectors' capacity and the blocked dot
 * products are int arithmetic, safe up to here (ppe_reserve refuses more). */
#define PPE_ROWS_MAX (INT_MAX / 2)

typedef struct ppe_sys {
    int n;
    int64_t *rowptr;     /* [n + 1] CSR row starts: 64-bit, the entry count passes INT_MAX (nbr.h) */
    int *col;            /* column indices, the diagonal stored first in each row */
    double *val;
    size_t nnz_cap;
    int n_cap;
    double *r, *z, *d, *q, *part; /* work vectors, block partial sums */
} ppe_sys;

/* Make room for n rows and nnz entries (keeps previous capacity).  MF_EINPUT beyond
 * PPE_ROWS_MAX rows, before any allocation. */
mf_status ppe_reserve(ppe_sys *s, int n, size_t nnz, mf_err *e);

/* Solve A x = b by PCG (precond 0: none, 1: Jacobi) from the initial guess in x, until
 * |r| <= tol |b|.  Returns the iterations; *relres gets |r| / |b| (0 when b = 0). */
int ppe_pcg(ppe_sys *s, const double *b, double *x, double tol, int maxit, int precond, double *relres);

/* y = A x (tests). */
void ppe_matvec(const ppe_sys *s, const double *x, double *y);

void ppe_release(ppe_sys *s);

#endif
