/* ppe.c - CSR storage and deterministic PCG.  See ppe.h. */
#include "ppe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

mf_status ppe_reserve(ppe_sys *s, int n, size_t nnz, mf_err *e)
{
    if (n < 0 || n > PPE_ROWS_MAX)
        return MF_ERR(e, MF_EINPUT, "pressure system of %d rows: more than the %d the solver can index", n,
                      PPE_ROWS_MAX);
    if (n + 1 > s->n_cap) {
        int cap = (int)(((size_t)n + 1) * 5 / 4 + 16);
        int nb = 2 * (cap / PPE_BLOCK + 2); /* two sets of block sums (ppe_pcg) */
        int64_t *rp = realloc(s->rowptr, (size_t)cap * sizeof *rp);
        if (rp)
            s->rowptr = rp;
        double *v[5] = {0};
        double **w[5] = {&s->r, &s->z, &s->d, &s->q, &s->part};
        int ok = rp != NULL;
        for (int k = 0; k < 5 && ok; k++) {
            v[k] = realloc(*w[k], (size_t)(k == 4 ? nb : cap) * sizeof **w[k]);
            if (v[k])
                *w[k] = v[k];
            else
                ok = 0;
        }
        if (!ok)
            return MF_ERR(e, MF_ENOMEM, "out of memory for the pressure system (%d rows)", n);
        s->n_cap = cap;
    }
    if (nnz > s->nnz_cap) {
        size_t cap = nnz * 5 / 4 + 64;
        int *c = realloc(s->col, cap * sizeof *c);
        if (c)
            s->col = c;
        double *v = realloc(s->val, cap * sizeof *v);
        if (v)
            s->val = v;
        if (!c || !v)
            return MF_ERR(e, MF_ENOMEM, "out of memory for the pressure system (%zu entries)", nnz);
        s->nnz_cap = cap;
    }
    s->n = n;
    return MF_OK;
}

void ppe_matvec(const ppe_sys *s, const double *x, double *y)
{
    const int64_t *rp = s->rowptr;
    const int *col = s->col;
    const double *val = s->val;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < s->n; i++) {
        double acc = 0;
        for (int64_t k = rp[i]; k < rp[i + 1]; k++)
            acc += val[k] * x[col[k]];
        y[i] = acc;
    }
}

/* sum_i a_i b_i in fixed blocks: the same bits for any thread count */
static double dot(const ppe_sys *s, const double *a, const double *b)
{
    int n = s->n, nb = (n + PPE_BLOCK - 1) / PPE_BLOCK;
    double *part = s->part;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nb; k++) {
        int i1 = (k + 1) * PPE_BLOCK < n ? (k + 1) * PPE_BLOCK : n;
        double acc = 0;
        for (int i = k * PPE_BLOCK; i < i1; i++)
            acc += a[i] * b[i];
        part[k] = acc;
    }
    double sum = 0;
    for (int k = 0; k < nb; k++)
        sum += part[k];
    return sum;
}

/* z_i = (M^-1 r)_i: Jacobi (precond 1) divides by the diagonal, stored first in each row */
static inline double precond_row(const ppe_sys *s, int precond, const double *r, int i)
{
    return precond == 1 ? r[i] / s->val[s->rowptr[i]] : r[i];
}

static void precondition(const ppe_sys *s, int precond, const double *r, double *z)
{
#pragma omp parallel for schedule(static)
    for (int i = 0; i < s->n; i++)
        z[i] = precond_row(s, precond, r, i);
}

int ppe_pcg(ppe_sys *s, const double *b, double *x, double tol, int maxit, int precond, double *relres)
{
    int n = s->n;
    double *r = s->r, *z = s->z, *d = s->d, *q = s->q;
    double bnorm = sqrt(dot(s, b, b));
    if (n == 0 || bnorm == 0) {
        for (int i = 0; i < n; i++)
            x[i] = 0;
        *relres = 0;
        return 0;
    }
    ppe_matvec(s, x, q);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; i++)
        r[i] = b[i] - q[i];
    double rn = sqrt(dot(s, r, r));
    if (rn <= tol * bnorm) {
        *relres = rn / bnorm;
        return 0;
    }
    precondition(s, precond, r, z);
    memcpy(d, z, (size_t)n * sizeof *d);
    double rz = dot(s, r, z);
    int it = 0;
    while (it < maxit) {
        ppe_matvec(s, d, q);
        double dq = dot(s, d, q);
        if (!(dq > 0)) /* breakdown: the matrix is not positive definite here */
            break;
        double alpha = rz / dq;
        it++;
        /* x += alpha d, r -= alpha q, then z = M^-1 r, with the blocks of r.r and r.z in the
         * same pass (the sums of dot(), block by block); z is not needed when r has converged */
        int nb = (n + PPE_BLOCK - 1) / PPE_BLOCK;
        double *part = s->part, *part2 = s->part + nb;
#pragma omp parallel for schedule(static)
        for (int k = 0; k < nb; k++) {
            int i1 = (k + 1) * PPE_BLOCK < n ? (k + 1) * PPE_BLOCK : n;
            double rr = 0, rzk = 0;
            for (int i = k * PPE_BLOCK; i < i1; i++) {
                x[i] += alpha * d[i];
                r[i] -= alpha * q[i];
                z[i] = precond_row(s, precond, r, i);
                rr += r[i] * r[i];
                rzk += r[i] * z[i];
            }
            part[k] = rr;
            part2[k] = rzk;
        }
        double rr = 0, rz1 = 0;
        for (int k = 0; k < nb; k++)
            rr += part[k];
        for (int k = 0; k < nb; k++)
            rz1 += part2[k];
        rn = sqrt(rr);
        if (rn <= tol * bnorm || !isfinite(rn))
            break;
        double beta = rz1 / rz;
        rz = rz1;
#pragma omp parallel for schedule(static)
        for (int i = 0; i < n; i++)
            d[i] = z[i] + beta * d[i];
    }
    *relres = rn / bnorm;
    return it;
}

void ppe_release(ppe_sys *s)
{
    free(s->rowptr);
    free(s->col);
    free(s->val);
    free(s->r);
    free(s->z);
    free(s->d);
    free(s->q);
    free(s->part);
    memset(s, 0, sizeof *s);
}
