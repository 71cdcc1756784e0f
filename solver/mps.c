/* mps.c - MPS operators and the semi-implicit time step.  See mps.h; equations are those of
 * docs/method.md section 1 (paper eqs. 4-10). */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "mps.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define LIVE(t) ((t) == PT_FLUID || (t) == PT_WALL)

void mps_lattice_constants(int dim, double l0, double re_n, double re_lap, double *n0, double *n0_lap, double *lambda,
                           double *F0)
{
    int K = (int)ceil(fmax(re_n, re_lap) / l0) + 1;
    double sn = 0, sl = 0, slr2 = 0, F[3] = {0, 0, 0};
    int kz0 = dim == 3 ? -K : 0, kz1 = dim == 3 ? K : 0;
    for (int k = kz0; k <= kz1; k++)
        for (int j = -K; j <= K; j++)
            for (int i = -K; i <= K; i++) {
                if (!i && !j && !k)
                    continue;
                double r = l0 * sqrt((double)(i * i + j * j + k * k));
                double w = kernel_w(r, re_n), wl = kernel_w(r, re_lap);
                sn += w;
                sl += wl;
                slr2 += wl * r * r;
                if (j <= 0) { /* the half lattice below a surface particle: eq. 9 */
                    F[0] += -i * l0 / r * w;
                    F[1] += -j * l0 / r * w;
                    F[2] += -k * l0 / r * w;
                }
            }
    *n0 = sn;
    *n0_lap = sl;
    *lambda = slr2 / sl; /* eq. 7 */
    double f = dim / sn;
    *F0 = f * sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
}

double mps_gamma(const mps_params *p, double dt)
{
    return p->gamma_time > 0 ? fmin(1.0, dt / p->gamma_time) : p->gamma;
}

/* the pressure the gradient model sees: max(P, 0) with mps.clamp_negative */
static inline double clampv(const mps_params *p, double v)
{
    return p->clamp_neg && v < 0 ? 0.0 : v;
}

static double dist(const double *a, const double *b, int dim, double r[3])
{
    double d2 = 0;
    r[2] = 0;
    for (int k = 0; k < dim; k++) {
        r[k] = b[k] - a[k];
        d2 += r[k] * r[k];
    }
    return sqrt(d2);
}

/* The loops over neighbour lists run over every slot, but only fluid and the walls it reaches
 * have work, and those are not spread evenly over the slots (cell order): they are shared in
 * chunks of MPS_CHUNK slots as threads come free.  Each slot writes only its own results, so
 * the schedule does not change them. */
#define MPS_CHUNK 64

#ifdef _OPENMP
#include <omp.h>
#define MPS_MAXT() omp_get_max_threads()
#define MPS_T() omp_get_num_threads()
#define MPS_ID() omp_get_thread_num()
#else
#define MPS_MAXT() 1
#define MPS_T() 1
#define MPS_ID() 0
#endif

/* |b - a|^2 summed as dist() sums it, r = b - a: sqrt of it is dist()'s value, bit for bit */
static inline double dist2(const double *a, const double *b, int dim, double r[3])
{
    double d2 = 0;
    r[2] = 0;
    for (int k = 0; k < dim; k++) {
        r[k] = b[k] - a[k];
        d2 += r[k] * r[k];
    }
    return d2;
}

_Static_assert(3LL * MPS_NP_MAX <= INT_MAX, "x[3 i + q] for i < MPS_NP_MAX is an int index");

mf_status mps_check_size(int np, mf_err *e)
{
    if (np < 0 || np > MPS_NP_MAX)
        return MF_ERR(e, MF_EINPUT, "model of %d particles: more than the %d the solver can index", np, MPS_NP_MAX);
    return MF_OK;
}

mf_status mps_init(mps_sys *s, const mf_model *m, const mf_case *c, mf_err *e)
{
    memset(s, 0, sizeof *s);
    MF_CHECK(e, mps_check_size(m->np, e));
    mps_params *p = &s->par;
    p->dim = m->dim;
    p->l0 = m->l0;
    p->re_n = c->re_n * m->l0;
    p->re_lap = c->re_lap * m->l0;
    mps_lattice_constants(p->dim, p->l0, p->re_n, p->re_lap, &p->n0, &p->n0_lap, &p->lambda, &p->F0);
    p->rho = c->rho;
    p->nu = c->nu;
    p->g = c->g;
    p->gamma = c->gamma;
    p->gamma_time = c->gamma_time;
    p->surf_thr = c->surf_thr;
    p->beta = c->surf_beta;
    p->surf_dense = c->surf_dense;
    p->surf_band = c->surf_band;
    p->ac_courant = c->ac_courant;
    p->coll_dist = c->coll_dist * m->l0;
    p->coll_e = c->coll_e;
    p->coll_wall = (c->coll_wall > 0 ? c->coll_wall : c->coll_dist) * m->l0;
    p->coll_wall_all = c->coll_wall_all;
    p->shift = c->shift;
    p->shift_cap = c->shift_cap * m->l0;
    p->grad = c->grad;
    p->clamp_neg = c->clamp_neg;
    p->wall_dens = c->wall_dens;
    p->wall_limit = c->wall_limit;
    p->hydro_split = c->hydro_split;
    p->split_col = c->split_col * m->l0;
    p->split_q_off = c->split_q_off;
    p->split_q_full = c->split_q_full;
    p->ppe_tol = c->ppe_tol;
    p->ppe_maxit = c->ppe_maxit;
    p->ppe_fail = c->ppe_fail;
    p->precond = c->precond;
    p->skin = c->skin * m->l0;
    double L = (c->wall_layers + c->dummy_layers) * m->l0;
    for (int a = 0; a < 3; a++) {
        p->in_lo[a] = a == 2 ? m->origin[2] : 0;
        p->in_hi[a] = a == 2 ? -m->origin[2] : m->tank_eff[a];
        p->box_lo[a] = p->in_lo[a] - L;
        p->box_hi[a] = p->in_hi[a] + L;
    }
    if (m->dim == 2)
        p->box_lo[2] = -1, p->box_hi[2] = 1;
    p->roof = m->roof;
    p->wall_top = m->wall_height;
    if (!m->roof)
        p->box_hi[1] = 1e3;

    int np = s->np = m->np;
    size_t n3 = (size_t)np * 3 + 3, n1 = (size_t)np + 1;
    s->x = mf_calloc(e, n3, sizeof *s->x, "positions");
    s->v = mf_calloc(e, n3, sizeof *s->v, "velocities");
    s->X0 = mf_calloc(e, n3, sizeof *s->X0, "tank-frame positions");
    s->xb = mf_calloc(e, n3, sizeof *s->xb, "build positions");
    s->ds = mf_calloc(e, n3, sizeof *s->ds, "shifts");
    s->acc = mf_calloc(e, n3, sizeof *s->acc, "accelerations");
    s->tmp = mf_calloc(e, n3, sizeof(double), "reorder buffer");
    s->p = mf_calloc(e, n1, sizeof *s->p, "pressure");
    s->n = mf_calloc(e, n1, sizeof *s->n, "number density");
    s->rhs = mf_calloc(e, n1, sizeof *s->rhs, "PPE right-hand side");
    s->sol = mf_calloc(e, n1, sizeof *s->sol, "PPE solution");
    s->type = mf_calloc(e, n1, sizeof *s->type, "types");
    s->surf = mf_calloc(e, n1, sizeof *s->surf, "surface flags");
    s->need = mf_calloc(e, n1, sizeof *s->need, "list flags");
    s->id = mf_calloc(e, n1, sizeof *s->id, "ids");
    s->sid = mf_calloc(e, n1, sizeof *s->sid, "structure ids");
    s->row = mf_calloc(e, n1, sizeof *s->row, "PPE rows");
    s->slot = mf_calloc(e, n1, sizeof *s->slot, "PPE row slots");
    s->perm = mf_calloc(e, n1, sizeof *s->perm, "permutation");
    if (c->surf_band > 0)
        s->sphi = mf_calloc(e, n1, sizeof *s->sphi, "surface weights");
    if (c->hydro_split > 0) {
        s->split.R = mf_calloc(e, n1, sizeof *s->split.R, "split reference");
        s->split.ga = mf_calloc(e, n3, sizeof *s->split.ga, "split acceleration");
    }
    if (!s->x || !s->v || !s->X0 || !s->xb || !s->ds || !s->acc || !s->tmp || !s->p || !s->n || !s->rhs || !s->sol ||
        !s->type || !s->surf || !s->need || !s->id || !s->sid || !s->row || !s->slot || !s->perm ||
        (c->surf_band > 0 && !s->sphi) || (c->hydro_split > 0 && (!s->split.R || !s->split.ga))) {
        mps_release(s);
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    memcpy(s->x, m->x, (size_t)np * 3 * sizeof *s->x);
    memcpy(s->X0, m->x, (size_t)np * 3 * sizeof *s->X0);
    memcpy(s->type, m->type, (size_t)np);
    memcpy(s->sid, m->sid, (size_t)np * sizeof *s->sid);
    for (int i = 0; i < np; i++)
        s->id[i] = i;
    return MF_OK;
}

void mps_release(mps_sys *s)
{
    if (!s)
        return;
    free(s->x);
    free(s->v);
    free(s->p);
    free(s->X0);
    free(s->n);
    free(s->type);
    free(s->surf);
    free(s->id);
    free(s->sid);
    free(s->need);
    free(s->xb);
    free(s->ds);
    free(s->acc);
    free(s->rhs);
    free(s->sol);
    free(s->sphi);
    free(s->row);
    free(s->slot);
    for (int t = 0; t < s->nasm; t++)
        free(s->asmb[t].col), free(s->asmb[t].val);
    free(s->asmb);
    free(s->perm);
    free(s->tmp);
    free(s->split.eta);
    free(s->split.w);
    free(s->split.occ);
    free(s->split.amp);
    free(s->split.R);
    free(s->split.ga);
    free(s->sstart);
    free(s->sidx);
    nbr_release(&s->nl);
    ppe_release(&s->ppe);
    memset(s, 0, sizeof *s);
}

void mps_place_walls(mps_sys *s, const motion *mo, double t)
{
    motion_frame f; /* the poses once, not per particle */
    motion_frame_at(mo, t, &f);
    const double *off = s->walls.off, *vel = s->walls.vel;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_WALL || s->type[i] == PT_DUMMY) {
            if (!off || s->sid[i] < 0) {
                motion_frame_point(&f, &s->X0[3 * i], &s->x[3 * i], &s->v[3 * i]);
                continue;
            }
            /* an elastic wall's particle: rest position plus the coupling's offset, its rigid
             * velocity there plus the deflection velocity turned into the earth frame */
            const double *o = &off[3 * (size_t)s->id[i]], *u = &vel[3 * (size_t)s->id[i]];
            double X[3] = {s->X0[3 * i] + o[0], s->X0[3 * i + 1] + o[1], s->X0[3 * i + 2] + o[2]};
            double *v = &s->v[3 * i];
            motion_frame_point(&f, X, &s->x[3 * i], v);
            for (int q = 0; q < 3; q++)
                v[q] += f.R[0][3 * q] * u[0] + f.R[0][3 * q + 1] * u[1] + f.R[0][3 * q + 2] * u[2];
        }
}

/* ---- ordering and lists ------------------------------------------------------------- */

static void permute_d(double *a, const int *perm, int np, int w, double *tmp)
{
    for (int k = 0; k < np; k++)
        memcpy(&tmp[(size_t)w * k], &a[(size_t)w * perm[k]], (size_t)w * sizeof *a);
    memcpy(a, tmp, (size_t)np * (size_t)w * sizeof *a);
}

static void permute_i(int *a, const int *perm, int np, int *tmp)
{
    for (int k = 0; k < np; k++)
        tmp[k] = a[perm[k]];
    memcpy(a, tmp, (size_t)np * sizeof *a);
}

static void permute_c(signed char *a, const int *perm, int np, signed char *tmp)
{
    for (int k = 0; k < np; k++)
        tmp[k] = a[perm[k]];
    memcpy(a, tmp, (size_t)np);
}

/* The Verlet lists at positions x (the build positions) and, in the same scan, the short list:
 * the pairs closer than re_n + skin, in the same order.  In 3-D with re_lap = 4 l0 it is about
 * 7 times shorter. */
static mf_status build_lists(mps_sys *s, const double *x, double cutoff, mf_err *e)
{
    nbr_short sh = {.cutoff = s->par.re_n + s->par.skin, .start = s->sstart, .idx = s->sidx, .cap = s->scap};
    mf_status st = nbr_build(&s->nl, s->np, x, s->need, cutoff, &sh, e);
    s->sstart = sh.start, s->sidx = sh.idx, s->scap = sh.cap;
    return st;
}

/* Sort by cell, then build lists for fluid and for the walls fluid can reach. */
static mf_status rebuild(mps_sys *s, mf_err *e)
{
    const mps_params *p = &s->par;
    int np = s->np;
    double cutoff = fmax(p->re_n, p->re_lap) + p->skin;
    MF_CHECK(e, nbr_sort(&s->nl, p->dim, np, s->x, cutoff, s->perm, e));
    double *tmp = s->tmp;
    permute_d(s->x, s->perm, np, 3, tmp);
    permute_d(s->v, s->perm, np, 3, tmp);
    permute_d(s->X0, s->perm, np, 3, tmp);
    permute_d(s->p, s->perm, np, 1, tmp);
    permute_d(s->n, s->perm, np, 1, tmp);
    permute_i(s->id, s->perm, np, (int *)tmp);
    permute_i(s->sid, s->perm, np, (int *)tmp);
    permute_c(s->type, s->perm, np, (signed char *)tmp);
    permute_c(s->surf, s->perm, np, (signed char *)tmp);
    unsigned char *fluid = (unsigned char *)tmp;
    for (int i = 0; i < np; i++)
        fluid[i] = s->type[i] == PT_FLUID;
    nbr_near(&s->nl, np, fluid, s->need);
    for (int i = 0; i < np; i++)
        s->need[i] = s->type[i] == PT_FLUID || (s->type[i] == PT_WALL && s->need[i]);
    MF_CHECK(e, build_lists(s, s->x, cutoff, e));
    memcpy(s->xb, s->x, (size_t)np * 3 * sizeof *s->x);
    s->built = 1;
    return MF_OK;
}

mf_status mps_relist(mps_sys *s, mf_err *e)
{
    const mps_params *p = &s->par;
    double cutoff = fmax(p->re_n, p->re_lap) + p->skin;
    MF_CHECK(e, nbr_sort(&s->nl, p->dim, s->np, s->xb, cutoff, s->perm, e));
    for (int k = 0; k < s->np; k++)
        if (s->perm[k] != k)
            return MF_ERR(e, MF_EINPUT, "restored particles are not in the cell order of their last neighbour build "
                                        "(slot %d): not a state written by a checkpoint", k);
    MF_CHECK(e, build_lists(s, s->xb, cutoff, e));
    s->built = 1;
    return MF_OK;
}

/* The arrays of the state a step changes (mps_saved) and their lengths in bytes, in the order
 * they lie in the copy.  Writable pointers from a const system: mps_save only reads them. */
enum { MPS_SAVED_ARRAYS = 9 };
static void state_arrays(const mps_sys *s, void *a[MPS_SAVED_ARRAYS], size_t n[MPS_SAVED_ARRAYS])
{
    size_t np = (size_t)s->np, v3 = 3 * np * sizeof *s->x;
    void *arr[MPS_SAVED_ARRAYS] = {s->x, s->v, s->X0, s->xb, s->p, s->type, s->need, s->id, s->sid};
    size_t len[MPS_SAVED_ARRAYS] = {v3, v3, v3, v3, np * sizeof *s->p, np, np, np * sizeof *s->id, np * sizeof *s->sid};
    memcpy(a, arr, sizeof arr);
    memcpy(n, len, sizeof len);
}

mf_status mps_save(const mps_sys *s, mps_saved *b, mf_err *e)
{
    void *a[MPS_SAVED_ARRAYS];
    size_t n[MPS_SAVED_ARRAYS], len = 0;
    state_arrays(s, a, n);
    for (int k = 0; k < MPS_SAVED_ARRAYS; k++)
        len += n[k];
    if (!b->buf || b->len != len) {
        free(b->buf);
        if (!(b->buf = malloc(len + 1))) {
            b->len = 0;
            return MF_ERR(e, MF_ENOMEM, "out of memory saving the state of a step (%d particles)", s->np);
        }
        b->len = len;
    }
    for (size_t k = 0, off = 0; k < MPS_SAVED_ARRAYS; off += n[k++])
        memcpy(b->buf + off, a[k], n[k]);
    b->np = s->np, b->nescaped = s->nescaped, b->built = s->built;
    return MF_OK;
}

mf_status mps_restore(mps_sys *s, const mps_saved *b, mf_err *e)
{
    if (!b->buf || b->np != s->np)
        return MF_ERR(e, MF_EINPUT, "no saved state of %d particles to restore", s->np);
    void *a[MPS_SAVED_ARRAYS];
    size_t n[MPS_SAVED_ARRAYS];
    state_arrays(s, a, n);
    for (size_t k = 0, off = 0; k < MPS_SAVED_ARRAYS; off += n[k++])
        memcpy(a[k], b->buf + off, n[k]);
    s->nescaped = b->nescaped;
    s->built = b->built;
    if (b->built) /* rare (a step taken again): always, rather than trust the caller's flag */
        MF_CHECK(e, mps_relist(s, e));
    return MF_OK;
}

void mps_saved_release(mps_saved *b)
{
    if (!b)
        return;
    free(b->buf);
    memset(b, 0, sizeof *b);
}

static double max_disp(const mps_sys *s)
{
    double m = 0;
    int dim = s->par.dim;
#pragma omp parallel for schedule(static) reduction(max : m)
    for (int i = 0; i < s->np; i++) {
        if (s->type[i] == PT_ESCAPED)
            continue;
        double r[3];
        double d = dist(&s->xb[3 * i], &s->x[3 * i], dim, r);
        m = d > m ? d : m;
    }
    return m; /* max is exact: no ordering issue */
}

/* ---- operators ---------------------------------------------------------------------- */

/* The Laplacian-radius weight of pair (i, j) (eq. 6's kernel at re_lap), with the distance in *d
 * and r = x_j - x_i; -1 for a pair that adds nothing: j not live, or beyond re_lap (tested on
 * |r|^2 against re2_hi, re_lap^2 just above rounding, before the sqrt).  The kept pairs' values
 * are dist()'s and kernel_w()'s, bit for bit. */
static inline double lap_pair(const mps_sys *s, int i, int j, double re2_hi, double r[3], double *d)
{
    double d2;
    if (!LIVE(s->type[j]) || (d2 = dist2(&s->x[3 * i], &s->x[3 * j], s->par.dim, r)) > re2_hi)
        return -1;
    *d = sqrt(d2);
    return kernel_w(*d, s->par.re_lap);
}

/* Viscous term nu <lap V>_i (eq. 6, Laplacian radius) plus gravity, for fluid particles. */
static void explicit_accel(mps_sys *s)
{
    const mps_params *p = &s->par;
    const nbr_off *st = s->nl.start;
    const int *nb = s->nl.idx, dim = p->dim;
    double c = 2.0 * dim / (p->n0_lap * p->lambda) * p->nu, re2_hi = p->re_lap * p->re_lap * (1 + 1e-12);
#pragma omp parallel for schedule(dynamic, MPS_CHUNK)
    for (int i = 0; i < s->np; i++) {
        if (s->type[i] != PT_FLUID)
            continue;
        double a[3] = {0, 0, 0}, r[3];
        const double *vi = &s->v[3 * i];
        for (nbr_off k = st[i]; k < st[i + 1]; k++) {
            int j = nb[k];
            double d, w = lap_pair(s, i, j, re2_hi, r, &d); /* beyond re_lap it adds (v_j - v_i) 0 */
            if (w < 0)
                continue;
            for (int q = 0; q < dim; q++)
                a[q] += (s->v[3 * j + q] - vi[q]) * w;
        }
        for (int q = 0; q < 3; q++)
            s->acc[3 * i + q] = c * a[q];
        s->acc[3 * i + 1] -= p->g;
    }
}

/* Inelastic collisions of pairs closer than coll_dist (a common MPS stabiliser; Jacobi
 * update from the velocities before the pass, so the result does not depend on order).  A
 * fluid particle short of neighbours (number density below surface_beta n0 at the positions
 * before the pass), or every fluid particle with mps.collision_wall_all, meets wall particles
 * from coll_wall (mps.collision_distance_wall). */
static void collisions(mps_sys *s, double dt)
{
    const mps_params *p = &s->par;
    if (p->coll_dist <= 0 && p->coll_wall <= 0)
        return;
    const nbr_off *st = s->sstart;
    const int *nb = s->sidx, dim = p->dim; /* pairs within re_n + skin */
    double *dv = s->acc;
#pragma omp parallel for schedule(dynamic, MPS_CHUNK)
    for (int i = 0; i < s->np; i++) {
        double d[3] = {0, 0, 0}, r[3], cw = p->coll_dist;
        if (s->type[i] == PT_FLUID && p->coll_wall != p->coll_dist && p->coll_wall_all)
            cw = p->coll_wall;
        else if (s->type[i] == PT_FLUID && p->coll_wall != p->coll_dist) {
            /* a particle short of neighbours (n < surface_beta n0: a film, a jet, a drop)
             * collides with wall particles from coll_wall */
            double n = 0;
            for (nbr_off k = st[i]; k < st[i + 1]; k++)
                if (s->type[nb[k]] != PT_ESCAPED)
                    n += kernel_w(dist(&s->x[3 * i], &s->x[3 * nb[k]], dim, r), p->re_n);
            if (n < p->beta * p->n0)
                cw = p->coll_wall;
        }
        /* wide wall contacts (cw above coll_dist) act once, along their mean direction with
         * their mean velocity: summed pair by pair, two or three wall particles within 0.9 l0
         * would each take the approach back and throw the particle off faster than it came */
        int wide = cw != p->coll_dist, nw = 0;
        double wn[3] = {0, 0, 0}, wv[3] = {0, 0, 0};
        if (s->type[i] == PT_FLUID)
            for (nbr_off k = st[i]; k < st[i + 1]; k++) {
                int j = nb[k];
                if (!LIVE(s->type[j]))
                    continue;
                double rij = dist(&s->x[3 * i], &s->x[3 * j], dim, r);
                if (rij >= (s->type[j] == PT_WALL ? cw : p->coll_dist) || rij == 0)
                    continue;
                if (wide && s->type[j] == PT_WALL) {
                    for (int q = 0; q < dim; q++) {
                        wn[q] += r[q] / rij;
                        wv[q] += s->v[3 * j + q];
                    }
                    nw++;
                    continue;
                }
                double vr = 0;
                for (int q = 0; q < dim; q++)
                    vr += (s->v[3 * j + q] - s->v[3 * i + q]) * r[q] / rij;
                if (vr >= 0)
                    continue;
                double f = s->type[j] == PT_WALL ? 1 + p->coll_e : 0.5 * (1 + p->coll_e);
                for (int q = 0; q < dim; q++)
                    d[q] += f * vr * r[q] / rij;
            }
        double wl = sqrt(wn[0] * wn[0] + wn[1] * wn[1] + wn[2] * wn[2]);
        if (nw && wl > 0) {
            double vr = 0;
            for (int q = 0; q < dim; q++)
                vr += (wv[q] / nw - s->v[3 * i + q]) * wn[q] / wl;
            if (vr < 0)
                for (int q = 0; q < dim; q++)
                    d[q] += (1 + p->coll_e) * vr * wn[q] / wl;
        }
        for (int q = 0; q < 3; q++)
            dv[3 * i + q] = d[q];
    }
#pragma omp parallel for schedule(static)
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID)
            for (int q = 0; q < dim; q++) {
                s->v[3 * i + q] += dv[3 * i + q];
                s->x[3 * i + q] += dt * dv[3 * i + q];
            }
}

/* Number density n_i = sum_j W(r_ij, re_n) and the free-surface flag (eqs. 9-10):
 * |F_i| > thr |F|0, F_i = d/n0 sum_j (r_i - r_j)/|r_ij| W_ij, or n_i < beta n0; with
 * mps.surface_dense, never when n_i >= surface_dense n0 (a compressed particle: |F_i| grows with
 * the weights of close pairs, so a clump reads as asymmetric, gets P = 0 and grows).
 * With shifting on, also the fluid's shift dr_i = -A l0^2 <grad C>_i, where
 * <grad C>_i = d/n0 sum_j (r_j - r_i)/|r_ij|^2 W_ij (eq. 4 applied to a uniform field: zero
 * on the perfect lattice, pointing to where neighbours crowd), and the unit outward normal
 * F_i/|F_i| (in acc) for the free-surface correction.
 *
 * With mps.surface_band = b > 0 each criterion is also read as a margin in units of b (positive:
 * surface), m_i = max((beta - n_i/n0) / b, min((f_i/|F|0 - thr) / b, (surface_dense - n_i/n0) / b)),
 * the same rule as the flags (surf = m > 0); phi_i = clamp(m_i, 0, 1) is the weight assemble()
 * gives the condition P = 0.  The interior (m <= 0) is untouched; a flagged particle within b of
 * a threshold is solved for, its P tied to 0 the more firmly the farther it lies past it. */
static inline double surface_weight(const mps_params *p, double n, double f, int live)
{
    if (!live)
        return 1;
    double b = p->surf_band, m = -HUGE_VAL;
    if (p->beta > 0)
        m = (p->beta - n / p->n0) / b;
    double mf = (f / p->F0 - p->surf_thr) / b;
    if (p->surf_dense > 0)
        mf = fmin(mf, (p->surf_dense - n / p->n0) / b);
    m = fmax(m, mf);
    return m <= 0 ? 0 : m >= 1 ? 1 : m;
}

static void density_and_surface(mps_sys *s)
{
    const mps_params *p = &s->par;
    const nbr_off *st = s->sstart;
    const int *nb = s->sidx, dim = p->dim; /* pairs within re_n + skin */
    double cs = -p->shift * p->l0 * p->l0 * dim / p->n0, ren2_hi = p->re_n * p->re_n * (1 + 1e-12);
#pragma omp parallel for schedule(dynamic, MPS_CHUNK)
    for (int i = 0; i < s->np; i++) {
        if (!s->need[i] || !LIVE(s->type[i])) {
            s->n[i] = 0;
            s->surf[i] = s->type[i] == PT_WALL; /* walls no fluid reaches: P = 0 */
            if (s->sphi)
                s->sphi[i] = s->surf[i];
            continue;
        }
        double n = 0, F[3] = {0, 0, 0}, G[3] = {0, 0, 0}, r[3];
        int live = 0;
        for (nbr_off k = st[i]; k < st[i + 1]; k++) {
            int j = nb[k];
            /* a pair of the skin, beyond re_n, has w = 0: skipped before its sqrt */
            double d2;
            if (s->type[j] == PT_ESCAPED || (d2 = dist2(&s->x[3 * i], &s->x[3 * j], dim, r)) > ren2_hi)
                continue;
            double rij = sqrt(d2);
            double w = kernel_w(rij, p->re_n);
            if (w == 0)
                continue;
            n += w;
            live += LIVE(s->type[j]);
            if (rij == 0) /* coincident pair (no direction): counts in n only */
                continue;
            for (int q = 0; q < dim; q++) {
                F[q] -= r[q] / rij * w;
                G[q] += r[q] / (rij * rij) * w;
            }
        }
        s->n[i] = n;
        double fn = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]), f = dim / p->n0 * fn;
        /* no fluid or wall within re_n: a lone particle, nothing to solve for (its Laplacian
         * row could be empty) */
        s->surf[i] = (p->beta > 0 && n < p->beta * p->n0) ||
                     (f > p->surf_thr * p->F0 && !(p->surf_dense > 0 && n >= p->surf_dense * p->n0)) || !live;
        if (s->sphi)
            s->sphi[i] = surface_weight(p, n, f, live);
        if (p->shift > 0 && s->type[i] == PT_FLUID)
            for (int q = 0; q < 3; q++) {
                s->ds[3 * i + q] = cs * G[q];
                s->acc[3 * i + q] = fn > 0 ? F[q] / fn : 0;
            }
    }
}

/* The free-surface correction of the shift (as in Lind et al. 2012): a particle on the
 * surface or with a surface neighbour keeps only the part of dr tangent to the surface
 * (normal F_i/|F_i|), since its number-density gradient there reflects the missing air,
 * not disorder.  Then the shift is capped at mps.shifting_cap l0 per step. */
static void shift_surface(mps_sys *s)
{
    const mps_params *p = &s->par;
    const nbr_off *st = s->sstart;
    const int *nb = s->sidx, dim = p->dim;
    double cap = p->shift_cap, re2 = p->re_n * p->re_n;
#pragma omp parallel for schedule(dynamic, MPS_CHUNK)
    for (int i = 0; i < s->np; i++) {
        if (s->type[i] != PT_FLUID)
            continue;
        double *d = &s->ds[3 * i], r[3];
        int near = s->surf[i];
        for (nbr_off k = st[i]; k < st[i + 1] && !near; k++) {
            int j = nb[k];
            double rij = dist(&s->x[3 * i], &s->x[3 * j], dim, r);
            near = s->type[j] == PT_FLUID && s->surf[j] && rij * rij < re2;
        }
        if (near) {
            const double *nv = &s->acc[3 * i];
            double dn = d[0] * nv[0] + d[1] * nv[1] + d[2] * nv[2];
            for (int q = 0; q < 3; q++)
                d[q] -= dn * nv[q];
        }
        double m = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (m > cap)
            for (int q = 0; q < 3; q++)
                d[q] *= cap / m;
    }
}

/* Assemble A = -lap (eq. 6) over the unknowns and b = -(eq. 8 source); warm start from P.
 * The unknowns are the live particles off the free surface; with mps.surface_band, those with
 * phi < 1, a row's diagonal divided by 1 - phi (a penalty phi / (1 - phi) times the diagonal
 * on P_i = 0: the matrix stays symmetric positive definite, and P_i -> 0 as phi -> 1).
 * One pass over the lists: each thread fills a contiguous share of the rows into its own
 * buffers, the shares are then copied one after the other into the packed CSR arrays (the
 * packed matrix is what stays in cache: rows left at their Verlet-list size, tried, spread it
 * over 1.7 times the memory and the 3-D tank's matvec ran three times slower).  The entries
 * and their order are those of a serial fill, for any thread count. */
static mf_status assemble(mps_sys *s, double dt, int warm, mf_err *e)
{
    const mps_params *p = &s->par;
    const nbr_off *st = s->nl.start, *sst = s->sstart;
    const int *nb = s->nl.idx, *snb = s->sidx, dim = p->dim;
    int np = s->np, n = 0;
    for (int i = 0; i < np; i++)
        if ((s->row[i] = s->need[i] && LIVE(s->type[i]) && !(s->sphi ? s->sphi[i] >= 1 : s->surf[i]) ? n : -1) >= 0)
            s->slot[n++] = i;
    MF_CHECK(e, ppe_reserve(&s->ppe, n, 0, e));
    int maxt = MPS_MAXT();
    if (maxt > s->nasm) {
        mps_asm *q = realloc(s->asmb, (size_t)maxt * sizeof *q);
        if (!q)
            return MF_ERR(e, MF_ENOMEM, "out of memory for the pressure system's assembly buffers");
        memset(q + s->nasm, 0, (size_t)(maxt - s->nasm) * sizeof *q);
        s->asmb = q, s->nasm = maxt;
    }
    nbr_off *rp = s->ppe.rowptr;
    double re2 = p->re_lap * p->re_lap, re2_hi = re2 * (1 + 1e-12);
    double c = 2.0 * dim / (p->n0_lap * p->lambda);
    /* the density error relaxes at gamma / dt per second (its part of the corrected velocity's
     * divergence): with mps.gamma_time that rate is 1 / tau at any step */
    double gam = mps_gamma(p, dt);
    double cdiv = (1 - gam) * p->rho / dt * dim / p->n0, cpc = gam * p->rho / (dt * dt);
    /* mps.acoustic_courant C: (P - P_old) / (c dt)^2 = (P - P_old) / (C l0)^2 joins A P = b (Pa/m^2);
     * not on the first step from the initial state, whose P = 0 is no pressure the fluid had */
    double alpha = p->ac_courant > 0 && warm ? 1 / (p->ac_courant * p->ac_courant * p->l0 * p->l0) : 0;
    int nt = 1;
#pragma omp parallel
    {
        int T = MPS_T(), t = MPS_ID();
#pragma omp single
        nt = T;
        mps_asm *ab = &s->asmb[t];
        ab->r0 = (int)((long long)n * t / T), ab->r1 = (int)((long long)n * (t + 1) / T);
        int *bc = ab->col, oom = 0;
        double *bv = ab->val;
        size_t nz = 0, cap = ab->cap;
        for (int ri = ab->r0; ri < ab->r1 && !oom; ri++) {
            int i = s->slot[ri];
            size_t room = nz + (size_t)(st[i + 1] - st[i]) + 1;
            if (room > cap) {
                size_t c2 = cap ? 2 * cap : 4096;
                while (c2 < room)
                    c2 *= 2;
                int *nc = realloc(bc, c2 * sizeof *nc);
                double *nv = nc ? realloc(bv, c2 * sizeof *nv) : NULL;
                if (nc)
                    bc = nc;
                if (nv)
                    bv = nv;
                if (!nc || !nv) {
                    oom = 1;
                    break;
                }
                cap = c2;
            }
            size_t k0 = nz, kk = k0 + 1;
            double diag = 0, div = 0, r[3];
            const double *vi = &s->v[3 * i];
            /* the Laplacian over the long list; a pair beyond re_lap adds W = 0 (an exact
             * no-op), so it is skipped before its sqrt */
            for (nbr_off k = st[i]; k < st[i + 1]; k++) {
                int j = nb[k];
                double d, wl = lap_pair(s, i, j, re2_hi, r, &d);
                if (wl < 0)
                    continue;
                diag += c * wl;
                if (s->row[j] >= 0 && d * d < re2) {
                    bc[kk] = s->row[j];
                    bv[kk++] = -c * wl;
                }
            }
            /* the divergence, eq. 5, over the short list (the pairs within re_n + skin, in the
             * long list's order: the same terms in the same order) */
            for (nbr_off k = sst[i]; k < sst[i + 1]; k++) {
                int j = snb[k];
                if (!LIVE(s->type[j]))
                    continue;
                double d = dist(&s->x[3 * i], &s->x[3 * j], dim, r), wn = kernel_w(d, p->re_n);
                if (wn > 0 && d > 0) { /* a coincident pair has no direction */
                    double dv = 0;
                    for (int q = 0; q < dim; q++)
                        dv += (s->v[3 * j + q] - vi[q]) * r[q];
                    div += dv / (d * d) * wn;
                }
            }
            bc[k0] = ri;
            bv[k0] = (s->sphi ? diag / (1 - s->sphi[i]) : diag) + alpha;
            nz = kk;
            rp[ri + 1] = (nbr_off)(kk - k0);
            /* eq. 8: lap P = (1 - gamma) rho/dt div V* - gamma rho/dt^2 (n* - n0)/n0; A = -lap; without
             * mps.wall_density a wall row keeps the divergence term only */
            double ci = p->wall_dens || s->type[i] != PT_WALL ? cpc : 0;
            s->sol[ri] = s->p[i] - (s->split.on ? s->split.R[i] : 0); /* warm start: the PPE solves for P - R */
            s->rhs[ri] = -(cdiv * div - ci * (s->n[i] - p->n0) / p->n0) + alpha * s->sol[ri];
        }
        ab->col = bc, ab->val = bv, ab->cap = cap, ab->nz = nz, ab->oom = oom;
    }
    for (int t = 0; t < nt; t++)
        if (s->asmb[t].oom)
            return MF_ERR(e, MF_ENOMEM, "out of memory assembling the pressure system (%d rows)", n);
    MF_CHECK(e, ppe_reserve(&s->ppe, n, (size_t)nbr_offsets(s->ppe.rowptr, n), e));
    rp = s->ppe.rowptr;
#pragma omp parallel for schedule(static, 1)
    for (int t = 0; t < nt; t++) {
        const mps_asm *ab = &s->asmb[t];
        if (ab->r1 > ab->r0) {
            memcpy(s->ppe.col + rp[ab->r0], ab->col, ab->nz * sizeof *ab->col);
            memcpy(s->ppe.val + rp[ab->r0], ab->val, ab->nz * sizeof *ab->val);
        }
    }
    return MF_OK;
}

/* ---- the hydrostatic split ---------------------------------------------------------- */

/* The occupancy grid holds one byte per l0 cell of each column.  The paper's 3-D tank at
 * l0 = 7 mm, fluid from floor to roof, needs 65.5 x 9.5 x 73.6 = 4.6e4 cells; beyond 5e7
 * (50 MB, a thousand times that) the fluid has spread far beyond any tank the split is for
 * (particles thrown out): the step fails rather than allocate the grid. */
#define SPLIT_CELLS 5e7

/* The depth profile of the split's R = rho g ramp(h - y): u for u > b, 0 for u < -b, and
 * (u + b)^2 / (4 b) in between (continuous slope, so the exact gradient has no step that
 * the discrete one would blend); its derivative if deriv. */
static inline double split_ramp(double u, double b, int deriv)
{
    if (u >= b)
        return deriv ? 1 : u;
    if (u <= -b)
        return 0;
    return deriv ? (u + b) / (2 * b) : (u + b) * (u + b) / (4 * b);
}

/* The split's surface eta(x, z) (see mps_split in mps.h).  Per column: the top of the fluid
 * stacked up from the column's lowest particle, a gap of at most one l0 cell allowed, so a
 * drop or jet above an air gap is not taken for the surface; the top is the highest particle
 * in the stack (continuous in the positions).  Then the lowest top of each column and its
 * neighbours (spikes narrower than three columns out), then a 1-2-1 average (a smooth
 * reference).  An empty column has no surface, nor have its neighbours: R = 0 there, and
 * near fronts, films and gaps the model sees the whole pressure, as the paper's does.
 * Serial and order-independent: the result is bitwise the same for any thread count. */
static mf_status split_field(mps_sys *s, const double *P, mf_err *e)
{
    const mps_params *p = &s->par;
    mps_split *sp = &s->split;
    const int dim = p->dim, np = s->np;
    sp->on = 0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < np; i++)
        if (s->type[i] == PT_FLUID)
            for (int q = 0; q < dim; q++) {
                lo[q] = fmin(lo[q], s->x[3 * i + q]);
                hi[q] = fmax(hi[q], s->x[3 * i + q]);
            }
    if (!(lo[0] <= hi[0]))
        return MF_OK; /* no fluid: no split */
    double b = p->split_col, cy = p->l0;
    double fx = (hi[0] - lo[0]) / b + 1, fz = dim == 3 ? (hi[2] - lo[2]) / b + 1 : 1, fy = (hi[1] - lo[1]) / cy + 1;
    if (fx * fz * fy > SPLIT_CELLS)
        return MF_ERR(e, MF_ENUM,
                      "hydrostatic split: the fluid spans %.3g x %.3g x %.3g m, %.3g column cells (limit %.0e): "
                      "particles far from the rest (mps.hydrostatic_split = 0 runs without the split)",
                      hi[0] - lo[0], hi[1] - lo[1], dim == 3 ? hi[2] - lo[2] : 0.0, fx * fz * fy, SPLIT_CELLS);
    int nx = (int)fx, nz = (int)fz, ny = (int)fy;
    size_t nc = (size_t)nx * (size_t)nz, no = nc * (size_t)ny;
    if (nc > sp->ccap) {
        double *et = realloc(sp->eta, nc * sizeof *et), *w = et ? realloc(sp->w, 5 * nc * sizeof *w) : NULL;
        double *a = w ? realloc(sp->amp, nc * sizeof *a) : NULL;
        if (et)
            sp->eta = et;
        if (w)
            sp->w = w;
        if (a)
            sp->amp = a;
        if (!a)
            return MF_ERR(e, MF_ENOMEM, "out of memory for the hydrostatic split's %zu columns", nc);
        sp->ccap = nc;
    }
    if (no > sp->ocap) {
        unsigned char *o = realloc(sp->occ, no);
        if (!o)
            return MF_ERR(e, MF_ENOMEM, "out of memory for the hydrostatic split's %zu column cells", no);
        sp->occ = o;
        sp->ocap = no;
    }
    sp->nx = nx, sp->nz = nz, sp->ny = ny, sp->b = b;
    sp->x0 = lo[0], sp->y0 = lo[1], sp->z0 = dim == 3 ? lo[2] : 0;
    unsigned char *occ = sp->occ;
    double *top = sp->w, *lim = sp->w + nc, *ero = sp->w + 2 * nc, *spr = sp->w + 3 * nc, *srr = sp->w + 4 * nc;
    memset(occ, 0, no);
#define SPLIT_COLUMN(i)                                                                                              \
    ((size_t)(dim == 3 ? (int)((s->x[3 * (i) + 2] - sp->z0) / b) : 0) * (size_t)nx + (size_t)(int)((s->x[3 * (i)] - sp->x0) / b))
    for (int i = 0; i < np; i++)
        if (s->type[i] == PT_FLUID)
            occ[SPLIT_COLUMN(i) * (size_t)ny + (size_t)(int)((s->x[3 * i + 1] - sp->y0) / cy)] = 1;
    for (size_t c = 0; c < nc; c++) {
        const unsigned char *o = &occ[c * (size_t)ny];
        int k = 0;
        while (k < ny && !o[k])
            k++;
        if (k == ny) {
            lim[c] = -INFINITY;
        } else {
            while (k + 1 < ny && (o[k + 1] || (k + 2 < ny && o[k + 2])))
                k += o[k + 1] ? 1 : 2;
            lim[c] = sp->y0 + (k + 1) * cy;
        }
        top[c] = -INFINITY;
    }
    for (int i = 0; i < np; i++)
        if (s->type[i] == PT_FLUID) {
            size_t c = SPLIT_COLUMN(i);
            if (s->x[3 * i + 1] < lim[c])
                top[c] = fmax(top[c], s->x[3 * i + 1]);
        }
    for (int kz = 0; kz < nz; kz++) /* erosion over the 3 (x 3) neighbourhood inside the grid */
        for (int kx = 0; kx < nx; kx++) {
            double m = INFINITY;
            for (int dz = -1; dz <= 1; dz++)
                for (int dx = -1; dx <= 1; dx++) {
                    int jx = kx + dx, jz = kz + dz;
                    if (jx >= 0 && jx < nx && jz >= 0 && jz < nz)
                        m = fmin(m, top[(size_t)jz * nx + jx]);
                }
            ero[(size_t)kz * nx + kx] = m;
        }
    for (int kz = 0; kz < nz; kz++) /* 1-2-1 average, weights renormalised at the grid's edges */
        for (int kx = 0; kx < nx; kx++) {
            double sum = 0, wsum = 0;
            for (int dz = -1; dz <= 1; dz++)
                for (int dx = -1; dx <= 1; dx++) {
                    int jx = kx + dx, jz = kz + dz;
                    if (jx < 0 || jx >= nx || jz < 0 || jz >= nz)
                        continue;
                    double w = (dx ? 1 : 2) * (dz ? 1 : 2);
                    sum += w * ero[(size_t)jz * nx + jx];
                    wsum += w;
                }
            sp->eta[(size_t)kz * nx + kx] = sum / wsum; /* -inf if any is */
        }
    /* the amplitude a_c of each column's profile R0_c(y): from q, the least-squares ratio of
     * max(P, 0) to R0_c over the column's fluid (about 1.2 at rest: R0 starts M l0 down),
     * a_c = 1 for q >= mps.split_q_full, 0 for q <= mps.split_q_off, linear between.  Where the
     * pressure is far below hydrostatic (the first steps from rest, a column in free fall)
     * P - R would be clamped to 0 and R's exact gradient alone would hold the fluid up: there
     * the split steps aside and the paper's gradient acts. */
    double rg = p->rho * p->g, off = p->hydro_split * p->l0;
    for (size_t c = 0; c < nc; c++)
        spr[c] = srr[c] = 0;
    for (int i = 0; i < np; i++)
        if (s->type[i] == PT_FLUID) {
            size_t c = SPLIT_COLUMN(i);
            if (sp->eta[c] == -INFINITY)
                continue;
            double r0 = rg * split_ramp(sp->eta[c] - off - s->x[3 * i + 1], p->l0, 0);
            spr[c] += fmax(P[i], 0) * r0;
            srr[c] += r0 * r0;
        }
#undef SPLIT_COLUMN
    for (size_t c = 0; c < nc; c++)
        sp->amp[c] = srr[c] > 0 ? fmin(1, fmax(0, (spr[c] / srr[c] - p->split_q_off) / (p->split_q_full - p->split_q_off))) : 0;
    sp->on = 1;
    return MF_OK;
}

/* hat weights of the two column centres around coordinate u (grid origin u0, n columns):
 * first column k, weight of k + 1 t, dt/du; constant beyond the outer centres */
static inline void split_hat(double u, double u0, double b, int n, int *k, double *t, double *dt)
{
    double f = (u - u0) / b - 0.5;
    *k = (int)floor(f);
    *t = f - *k, *dt = 1 / b;
    if (n == 1 || f <= 0)
        *k = 0, *t = 0, *dt = 0;
    else if (*k >= n - 1)
        *k = n - 2, *t = 1, *dt = 0;
}

/* R at x and, if g, its gradient; R is the hat-weighted blend of the columns' profiles
 * rho g ramp(eta_c - M l0 - y), 0 for a column without surface. */
static double split_ref(const mps_sys *s, const double *x, double g[3])
{
    const mps_params *p = &s->par;
    const mps_split *sp = &s->split;
    int kx, kz;
    double tx, dtx, tz = 0, dtz = 0, R = 0, rg = p->rho * p->g, off = p->hydro_split * p->l0;
    split_hat(x[0], sp->x0, sp->b, sp->nx, &kx, &tx, &dtx);
    if (p->dim == 3)
        split_hat(x[2], sp->z0, sp->b, sp->nz, &kz, &tz, &dtz);
    else
        kz = 0;
    if (g)
        g[0] = g[1] = g[2] = 0;
    for (int cz = 0; cz < (p->dim == 3 && sp->nz > 1 ? 2 : 1); cz++)
        for (int cx = 0; cx < (sp->nx > 1 ? 2 : 1); cx++) {
            size_t c = (size_t)(kz + cz) * sp->nx + kx + cx;
            double eta = sp->eta[c], a = sp->amp[c];
            if (eta == -INFINITY || a == 0)
                continue;
            double wx = cx ? tx : 1 - tx, wz = p->dim == 3 ? (cz ? tz : 1 - tz) : 1;
            double u = eta - off - x[1], r = a * rg * split_ramp(u, p->l0, 0);
            R += wx * wz * r;
            if (g) {
                g[0] += (cx ? dtx : -dtx) * wz * r;
                g[1] -= wx * wz * a * rg * split_ramp(u, p->l0, 1);
                if (p->dim == 3)
                    g[2] += wx * (cz ? dtz : -dtz) * r;
            }
        }
    return R;
}

/* R at the live particles' positions, the columns' amplitudes from the last total pressure
 * P, and -grad R / rho at the fluid particles into split.ga; R = 0 everywhere when the
 * split is off.  *on: whether R is in use. */
static mf_status split_eval(mps_sys *s, const double *P, int *on, mf_err *e)
{
    double *R = s->split.R, *ga = s->split.ga;
    *on = 0;
    if (!(s->par.hydro_split > 0) || !R)
        return MF_OK;
    MF_CHECK(e, split_field(s, P, e));
    if (!(*on = s->split.on))
        return MF_OK;
    const double rho = s->par.rho;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < s->np; i++) {
        double gr[3] = {0, 0, 0};
        int fl = s->type[i] == PT_FLUID;
        R[i] = s->need[i] && LIVE(s->type[i]) ? split_ref(s, &s->x[3 * i], fl ? gr : NULL) : 0;
        for (int q = 0; q < 3; q++)
            ga[3 * i + q] = -gr[q] / rho;
    }
    return MF_OK;
}

/* The pressure model's acceleration -<grad P>_i / rho, eq. 4 (sum form) or the classic
 * P_j - P_min form, of every fluid particle into acc, from P[] at the current positions;
 * returns the largest |a|. */
static double accel_model(const mps_sys *s, const double *P, double *acc)
{
    const mps_params *p = &s->par;
    const nbr_off *st = s->sstart;
    const int *nb = s->sidx, dim = p->dim; /* pairs within re_n + skin */
    double cg = dim / p->n0, amax = 0;
#pragma omp parallel for schedule(static) reduction(max : amax)
    for (int i = 0; i < s->np; i++) {
        if (s->type[i] != PT_FLUID)
            continue;
        double g[3] = {0, 0, 0}, r[3], pi = clampv(p, P[i]), pmin = pi;
        if (p->grad == GRAD_MIN)
            for (nbr_off k = st[i]; k < st[i + 1]; k++) {
                int j = nb[k];
                if (LIVE(s->type[j]) && clampv(p, P[j]) < pmin &&
                    kernel_w(dist(&s->x[3 * i], &s->x[3 * j], dim, r), p->re_n) > 0)
                    pmin = clampv(p, P[j]);
            }
        for (nbr_off k = st[i]; k < st[i + 1]; k++) {
            int j = nb[k];
            if (!LIVE(s->type[j]))
                continue;
            double d = dist(&s->x[3 * i], &s->x[3 * j], dim, r);
            double w = kernel_w(d, p->re_n);
            if (w == 0 || d == 0)
                continue;
            double ph = p->grad == GRAD_SUM ? clampv(p, P[j]) + pi : clampv(p, P[j]) - pmin;
            for (int q = 0; q < dim; q++)
                g[q] += ph * r[q] / (d * d) * w;
        }
        double a2 = 0;
        for (int q = 0; q < 3; q++) {
            double a = q < dim ? -cg * g[q] / p->rho : 0;
            acc[3 * i + q] = a;
            a2 += a * a;
        }
        amax = a2 > amax ? a2 : amax;
    }
    return sqrt(amax);
}

/* The split's predictor: R from the positions and the last total pressure, and its exact
 * acceleration -grad R / rho applied to the fluid before the PPE, which then solves for the
 * rest, P' = P - R.  *on: whether the split is in use this step. */
static mf_status split_predict(mps_sys *s, double dt, int *on, mf_err *e)
{
    MF_CHECK(e, split_eval(s, s->p, on, e));
    if (!*on)
        return MF_OK;
    const double *ga = s->split.ga;
    const int dim = s->par.dim;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID)
            for (int q = 0; q < dim; q++) {
                s->v[3 * i + q] += dt * ga[3 * i + q];
                s->x[3 * i + q] += dt * dt * ga[3 * i + q];
            }
    return MF_OK;
}

/* The pressure acceleration a_i = -<grad P>_i / rho of every fluid particle, from the total
 * pressures P[] at the current positions: the gradient model on P, or with the hydrostatic
 * split the model on P - R plus the exact -grad R / rho (what one step applies in its
 * predictor and correction together).  Returns the largest |a|. */
double mps_pressure_accel(mps_sys *s, const double *P, double *acc, mf_err *e)
{
    int on;
    if (split_eval(s, P, &on, e))
        return -1;
    if (!on)
        return accel_model(s, P, acc);
    double *Pn = s->tmp, amax = 0; /* the reorder buffer is free between steps */
    for (int i = 0; i < s->np; i++)
        Pn[i] = P[i] - s->split.R[i];
    accel_model(s, Pn, acc);
    for (int i = 0; i < s->np; i++) {
        if (s->type[i] != PT_FLUID)
            continue;
        double a2 = 0;
        for (int q = 0; q < s->par.dim; q++) {
            acc[3 * i + q] += s->split.ga[3 * i + q];
            a2 += acc[3 * i + q] * acc[3 * i + q];
        }
        amax = fmax(amax, a2);
    }
    return sqrt(amax);
}

double mps_acting_pressure(const mps_sys *s, int i)
{
    double R = s->split.on && s->split.R ? s->split.R[i] : 0;
    return R + clampv(&s->par, s->p[i] - R);
}

/* Step 3: V = V* + dt a, r = r* + dt^2 a + dr.  Applied only once every gradient is known:
 * neighbours are read at r*. */
static void correct(mps_sys *s, double dt, int split, mps_step_stats *stt)
{
    const mps_params *p = &s->par;
    int dim = p->dim;
    double vmax = 0, amax = 0;
    (void)accel_model(s, s->p, s->acc); /* its largest |a| lacks the split's part: amax below has both */
    int useds = p->shift > 0;
    const double *ga = split ? s->split.ga : NULL; /* the predictor's part, for the statistics */
#pragma omp parallel for schedule(static) reduction(max : vmax, amax)
    for (int i = 0; i < s->np; i++) {
        if (s->type[i] != PT_FLUID)
            continue;
        double v2 = 0, a2 = 0;
        for (int q = 0; q < dim; q++) {
            double a = s->acc[3 * i + q] + (ga ? ga[3 * i + q] : 0.0);
            s->v[3 * i + q] += dt * s->acc[3 * i + q];
            s->x[3 * i + q] += dt * dt * s->acc[3 * i + q] + (useds ? s->ds[3 * i + q] : 0.0);
            v2 += s->v[3 * i + q] * s->v[3 * i + q];
            a2 += a * a;
        }
        vmax = v2 > vmax ? v2 : vmax;
        amax = a2 > amax ? a2 : amax;
    }
    stt->vmax = sqrt(vmax);
    stt->amax = sqrt(amax); /* the whole pressure acceleration: the adaptive step's limit */
}

/* Displacement of the inner surface normal to axis a, face side, at tank point X (along +e_a):
 * an elastic wall's deflection (mps_walls), 0 for rigid walls.  The callers ask only for
 * particles within a spacing of the face or beyond the shell, so rigid tanks and the interior
 * pay nothing. */
static double surface(const mps_sys *s, int a, int side, const double X[3])
{
    return s->walls.surface ? s->walls.surface(s->walls.ctx, a, side, X) : 0.0;
}

/* The hard wall limit: fluid particle i at tank-frame X lies beyond the inner surface of a
 * floor, side wall or roof (the interior box [in_lo, in_hi]; side walls of an open tank only
 * below their top; baffles are not covered).  Put it back on the surface and remove the part
 * of its velocity, relative to the moving wall, that points into the wall.  The pressure and
 * collision models should keep fluid off the walls; this catches what they miss, and every
 * correction is counted in the run summary.  Returns 1 when i was corrected. */
static int wall_limit(mps_sys *s, const motion *mo, double t, const double R[9], double X[3], int i)
{
    const mps_params *p = &s->par;
    int fixed = 0;
    double sgn[3] = {0, 0, 0}; /* per axis: +1 pushed back from the low wall, -1 from the high one */
    for (int a = 0; a < p->dim; a++) {
        if (a != 1 && !p->roof && X[1] > p->wall_top) /* above an open tank's side walls */
            continue;
        double lo = p->in_lo[a], hi = p->in_hi[a];
        if (X[a] < lo + p->l0)
            lo += surface(s, a, 0, X);
        else if (X[a] > hi - p->l0)
            hi += surface(s, a, 1, X);
        if (X[a] < lo)
            X[a] = lo, sgn[a] = 1, fixed = 1;
        else if (X[a] > hi && (a != 1 || p->roof))
            X[a] = hi, sgn[a] = -1, fixed = 1;
    }
    if (!fixed)
        return 0;
    double x[3], vw[3], *v = &s->v[3 * i];
    motion_point(mo, t, X, x, vw);
    for (int a = 0; a < p->dim; a++) {
        if (sgn[a] == 0)
            continue;
        double ne[3], vn = 0; /* inward normal in the earth frame: column a of R, signed */
        for (int q = 0; q < 3; q++) {
            ne[q] = sgn[a] * R[3 * q + a];
            vn += (v[q] - vw[q]) * ne[q];
        }
        if (vn < 0)
            for (int q = 0; q < 3; q++)
                v[q] -= vn * ne[q];
    }
    for (int q = 0; q < p->dim; q++)
        s->x[3 * i + q] = x[q];
    return 1;
}

/* NaN/Inf anywhere in the fluid, then particles that left the tank (tank frame), then the
 * hard wall limit. */
static mf_status guards(mps_sys *s, const motion *mo, double t, mps_step_stats *stt, mf_err *e)
{
    const mps_params *p = &s->par;
    double R[9], d[3];
    motion_pose(mo, t, R, d);
    for (int i = 0; i < s->np; i++) {
        if (s->type[i] != PT_FLUID)
            continue;
        const double *x = &s->x[3 * i], *v = &s->v[3 * i];
        if (!isfinite(x[0] + x[1] + x[2] + v[0] + v[1] + v[2] + s->p[i]))
            return MF_ERR(e, MF_ENUM, "non-finite state of particle %d (x = %g %g %g, v = %g %g %g, P = %g)", s->id[i], x[0],
                          x[1], x[2], v[0], v[1], v[2], s->p[i]);
        double X[3];
        motion_to_tank(R, d, mo->a, x, X);
        int out = 0;
        for (int a = 0; a < p->dim; a++)
            out |= (X[a] < p->box_lo[a] && X[a] < p->box_lo[a] + surface(s, a, 0, X)) ||
                   (X[a] > p->box_hi[a] && X[a] > p->box_hi[a] + surface(s, a, 1, X)); /* an elastic shell moves */
        if (!p->roof && X[1] > p->wall_top) /* above an open tank's walls: out once beside them */
            for (int a = 0; a < p->dim; a++)
                out |= a != 1 && (X[a] < p->in_lo[a] || X[a] > p->in_hi[a]);
        double X0[3] = {X[0], X[1], X[2]};
        if (!out && p->wall_limit && wall_limit(s, mo, t, R, X, i) && !stt->wall_fixed++)
            memcpy(stt->wall_fixed_X, X0, sizeof X0);
        if (out) {
            if (!stt->escaped_now) {
                stt->escaped_id = s->id[i];
                memcpy(stt->escaped_X, X, sizeof X);
            }
            s->type[i] = PT_ESCAPED;
            s->v[3 * i] = s->v[3 * i + 1] = s->v[3 * i + 2] = 0;
            s->p[i] = 0;
            s->nescaped++;
            stt->escaped_now++;
        }
    }
    return MF_OK;
}

/* Wall clock for the phase timings (POSIX, so the OpenMP-less fuzz builds link). */
static double wtime(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

mf_status mps_step(mps_sys *s, const motion *mo, double t, double dt, mps_step_stats *stt, mf_err *e)
{
    const mps_params *p = &s->par;
    memset(stt, 0, sizeof *stt);
    double t0 = wtime(), t1;
#define PHASE(k) (t1 = wtime(), stt->tphase[k] += t1 - t0, t0 = t1)
    if (!s->built || max_disp(s) > p->skin / 2) {
        MF_CHECK(e, rebuild(s, e));
        stt->rebuilt = 1;
    }
    PHASE(MPS_PHASE_NBR);
    /* 1. explicit part: viscosity and gravity, then move; walls to their pose at t + dt */
    explicit_accel(s);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < s->np; i++)
        if (s->type[i] == PT_FLUID)
            for (int q = 0; q < p->dim; q++) {
                s->v[3 * i + q] += dt * s->acc[3 * i + q];
                s->x[3 * i + q] += dt * s->v[3 * i + q];
            }
    mps_place_walls(s, mo, t + dt);
    collisions(s, dt);
    PHASE(MPS_PHASE_EXPLICIT);
    if (max_disp(s) > p->skin / 2) {
        MF_CHECK(e, rebuild(s, e));
        stt->rebuilt = 1;
    }
    PHASE(MPS_PHASE_NBR);
    int split;
    MF_CHECK(e, split_predict(s, dt, &split, e));
    /* 2. pressure: n*, free surface, PPE (for P - R with the split) */
    density_and_surface(s);
    if (p->shift > 0)
        shift_surface(s);
    PHASE(MPS_PHASE_DENSITY);
    MF_CHECK(e, assemble(s, dt, t > 0, e));
    PHASE(MPS_PHASE_ASSEMBLE);
    stt->nunknown = s->ppe.n;
    stt->ppe_iter = ppe_pcg(&s->ppe, s->rhs, s->sol, p->ppe_tol, p->ppe_maxit, p->precond, &stt->ppe_relres);
    PHASE(MPS_PHASE_SOLVE);
    if (s->ppe.n > 0 && !(stt->ppe_relres <= p->ppe_fail))
        return MF_ERR(e, MF_ENUM,
                      "pressure solve stopped short: relative residual %.3g after %d iterations (mps.ppe_maxit = %d), "
                      "above mps.ppe_fail_residual = %g (%d unknowns)",
                      stt->ppe_relres, stt->ppe_iter, p->ppe_maxit, p->ppe_fail, s->ppe.n);
    /* ppe_pcg stops on |r| <= tol |b|; the quotient |r| / |b| it reports can exceed tol by
     * rounding, so a solve counts as short only beyond that */
    stt->ppe_short = s->ppe.n > 0 && stt->ppe_relres > p->ppe_tol * (1 + 1e-12);
    int nsurf = 0;
    double pm = 0;
    for (int i = 0; i < s->np; i++) {
        s->p[i] = s->row[i] >= 0 ? s->sol[s->row[i]] : 0.0;
        nsurf += s->type[i] == PT_FLUID && s->surf[i];
        pm = fmax(pm, clampv(p, s->p[i]));
    }
    stt->nsurface = nsurf;
    stt->pmax = pm;
    /* 3. correction */
    correct(s, dt, split, stt);
    if (split)
        for (int i = 0; i < s->np; i++)
            s->p[i] += s->split.R[i];
    MF_CHECK(e, guards(s, mo, t + dt, stt, e));
    PHASE(MPS_PHASE_CORRECT);
#undef PHASE
    return MF_OK;
}
