/* pre_build.c - particle lattice, wall shell, baffles and plate meshes.  See pre_build.h. */
#include "pre_build.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5.h"
#include "mtable.h"

typedef struct growbuf {
    int n, cap;
    double *x;
    signed char *type;
    int *sid;
} growbuf;

static mf_status push(growbuf *b, const double x[3], int type, int sid, mf_err *e)
{
    if (b->n == b->cap) {
        int cap = b->cap ? 2 * b->cap : 4096;
        double *nx = realloc(b->x, (size_t)cap * 3 * sizeof *nx);
        if (nx)
            b->x = nx;
        signed char *nt = realloc(b->type, (size_t)cap);
        if (nt)
            b->type = nt;
        int *ns = realloc(b->sid, (size_t)cap * sizeof *ns);
        if (ns)
            b->sid = ns;
        if (!nx || !nt || !ns)
            return MF_ERR(e, MF_ENOMEM, "out of memory at %d particles", b->n);
        b->cap = cap;
    }
    memcpy(&b->x[3 * b->n], x, 3 * sizeof *x);
    b->type[b->n] = (signed char)type;
    b->sid[b->n] = sid;
    b->n++;
    return MF_OK;
}

/* How many cells a cell index lies outside [0, n): 0 inside. */
static int outside(int i, int n)
{
    return i < 0 ? -i : (i >= n ? i - n + 1 : 0);
}

/* Is the cell centre x fluid of fill f: inside its box, with the box's top replaced by the
 * cosine y = max_y + A cos(2 pi (x - x0) / wavelength) when f has a surface amplitude (a
 * standing wave released at rest).  x0 and the default wavelength come from the lattice: x0 is
 * the lower face of the box's first cell column and the wavelength twice its lattice length, so
 * that a box spanning the tank starts in the tank's first sloshing mode, without the higher modes
 * a step carries. */
static int in_fill(const case_fill *f, double x0, double wavelength, const double x[3], int dim)
{
    for (int a = 0; a < dim; a++) {
        double hi = f->hi[a];
        if (a == 1 && f->amp != 0)
            hi += f->amp * cos(2 * 3.14159265358979323846 * (x[0] - x0) / wavelength);
        if (x[a] < f->lo[a] || x[a] >= hi)
            return 0;
    }
    return 1;
}

/* Does x lie within structure p's rectangle along its in-plane axes (edges included)? */
static int in_plane(const case_structure *p, int dim, const double x[3])
{
    for (int b = 0; b < dim; b++)
        if (b != p->axis && (x[b] < p->lo[b] - 1e-9 || x[b] > p->hi[b] + 1e-9))
            return 0;
    return 1;
}

/* Structure a shell particle at x rides on: on the outer side of a wall structure's plane,
 * with its in-plane coordinates within the rectangle (edges included). */
static int wall_structure(const mf_case *c, const double x[3], const double lo[3], const double hi[3])
{
    for (int s = 0; s < c->nstruct; s++) {
        const case_structure *p = &c->st[s];
        if (p->kind != CASE_WALL)
            continue;
        int a = p->axis;
        int at_lo = fabs(p->lo[a] - lo[a]) < 1e-9;
        if (at_lo ? x[a] >= lo[a] : x[a] <= hi[a])
            continue;
        if (in_plane(p, c->dim, x))
            return s;
    }
    return -1;
}

/* Baffle occupying a fluid cell centre x, or -1. */
static int baffle_at(const mf_case *c, const double x[3])
{
    for (int s = 0; s < c->nstruct; s++) {
        const case_structure *p = &c->st[s];
        if (p->kind != CASE_BAFFLE)
            continue;
        int a = p->axis;
        if (fabs(x[a] - p->lo[a]) > p->layers * c->l0 / 2)
            continue;
        if (in_plane(p, c->dim, x))
            return s;
    }
    return -1;
}

/* Lattice cell index of coordinate x along axis a (cell n has its centre at base + (n + 0.5) l0),
 * as a real number: the centre of cell n is n + 0.5. */
static double cell_coord(const mf_case *c, const mf_model *m, int a, double x)
{
    return (x - (a == 2 ? m->origin[2] : 0)) / c->l0;
}

/* The first of the `layers` cells, along its normal, of a rigid wall whose plane is at cell
 * coordinate q: the run of cells whose centre is nearest the plane (i0 + layers / 2 = q,
 * rounded; a tie, layers odd on a cell face or even on a cell centre, goes to the upper cell,
 * with a margin so that rounding in q cannot decide it).  Integer indices, so a slab is
 * exactly `layers` cells thick wherever its plane lies. */
static int slab_first(double q, int layers)
{
    return (int)floor(q - 0.5 * layers + 0.5 + 1e-6);
}

/* Rigid structure occupying interior cell idx = (i, j, k), or -1; *type gets PT_WALL for
 * the tank.wall_layers cells nearest the structure's surface (they can face fluid; their
 * pressure is solved) and PT_DUMMY deeper inside (number density only), as in the tank's shell.
 * A rigid wall is a slab of `layers` cells along its normal, its in-plane extent the cells whose
 * centre lies within [min, max] (edges included, like a baffle); a block is the cells whose
 * centre lies in [min, max) along every axis (like a [fill] box: an extent L is round(L / l0)
 * cells).  A face against the tank's shell counts as surface too: those cells cost memory only. */
static int rigid_at(const mf_case *c, const mf_model *m, const int idx[3], int *type)
{
    for (int s = 0; s < c->nstruct; s++) {
        const case_structure *p = &c->st[s];
        if (p->kind != CASE_RIGID)
            continue;
        int depth = 1 << 30, in = 1;
        for (int a = 0; a < c->dim && in; a++) {
            int n0, n1; /* cells n0 .. n1 - 1 along a */
            if (a == p->axis) {
                n0 = slab_first(cell_coord(c, m, a, p->lo[a]), p->layers);
                n1 = n0 + p->layers;
            } else if (p->axis >= 0) { /* a wall's in-plane extent, edges included */
                n0 = (int)ceil(cell_coord(c, m, a, p->lo[a]) - 0.5 - 1e-9);
                n1 = (int)floor(cell_coord(c, m, a, p->hi[a]) - 0.5 + 1e-9) + 1;
            } else { /* a block: centre in [min, max) */
                n0 = (int)ceil(cell_coord(c, m, a, p->lo[a]) - 0.5 - 1e-9);
                n1 = (int)ceil(cell_coord(c, m, a, p->hi[a]) - 0.5 - 1e-9);
            }
            in = idx[a] >= n0 && idx[a] < n1;
            /* distance in cells to the surface across the slab (a wall) or to any face (a block) */
            if (in && (a == p->axis || p->axis < 0)) {
                int d = idx[a] - n0 < n1 - 1 - idx[a] ? idx[a] - n0 : n1 - 1 - idx[a];
                depth = d < depth ? d : depth;
            }
        }
        if (in) {
            *type = depth < c->wall_layers ? PT_WALL : PT_DUMMY;
            return s;
        }
    }
    return -1;
}

static mf_status build_mesh(const mf_case *c, int s, model_structure *p, mf_err *e)
{
    const case_structure *cs = &c->st[s];
    snprintf(p->name, sizeof p->name, "%s", cs->name);
    p->kind = cs->kind;
    p->axis = cs->axis;
    p->uaxis = cs->uaxis;
    p->vaxis = cs->vaxis;
    if (cs->kind == CASE_RIGID) { /* particles only (rigid_at): no mesh, no elastic values */
        p->normal_sign = 1;
        if (cs->axis >= 0) {
            p->lu = cs->hi[cs->uaxis] - cs->lo[cs->uaxis];
            p->lv = c->dim == 3 ? cs->hi[cs->vaxis] - cs->lo[cs->vaxis] : 0;
        }
        memcpy(p->origin, cs->lo, sizeof p->origin);
        p->nvert = c->dim == 3 ? 4 : 2;
        p->node = mf_calloc(e, 0, 3 * sizeof *p->node, "rigid structure (no nodes)");
        p->elem = mf_calloc(e, 0, sizeof *p->elem, "rigid structure (no elements)");
        return p->node && p->elem ? MF_OK : mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    p->normal_sign = cs->kind == CASE_WALL && fabs(cs->lo[cs->axis] - (cs->axis == 2 ? -c->tank[2] / 2 : 0)) < 1e-9 ? -1 : 1;
    p->lu = cs->hi[cs->uaxis] - cs->lo[cs->uaxis];
    p->lv = c->dim == 3 ? cs->hi[cs->vaxis] - cs->lo[cs->vaxis] : 0;
    p->nu = (int)floor(p->lu / cs->element_size + 0.5);
    p->nv = c->dim == 3 ? (int)floor(p->lv / cs->element_size + 0.5) : 0;
    memcpy(p->origin, cs->lo, sizeof p->origin);
    p->thickness = cs->thickness;
    p->E = cs->E;
    p->poisson = cs->poisson;
    p->density = cs->density;
    p->a1 = cs->a1;
    p->a2 = cs->a2;
    p->element_size = cs->element_size;
    p->load_pressure = cs->load_pressure;
    p->initial = cs->initial;
    p->nedges = cs->nedges;
    memcpy(p->edge, cs->edge, sizeof p->edge);
    int nvn = c->dim == 3 ? p->nv + 1 : 1;
    p->nvert = c->dim == 3 ? 4 : 2;
    p->nnodes = (p->nu + 1) * nvn;
    p->nelem = c->dim == 3 ? p->nu * p->nv : p->nu;
    p->node = mf_calloc(e, (size_t)p->nnodes * 3, sizeof *p->node, "plate nodes");
    p->elem = mf_calloc(e, (size_t)p->nelem * (size_t)p->nvert, sizeof *p->elem, "plate elements");
    if (!p->node || !p->elem)
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    /* node (i, j) = j (nu + 1) + i at origin + i du e_u + j dv e_v */
    for (int j = 0; j < nvn; j++)
        for (int i = 0; i <= p->nu; i++) {
            double *x = &p->node[3 * (j * (p->nu + 1) + i)];
            memcpy(x, p->origin, 3 * sizeof *x);
            x[p->uaxis] += i * p->lu / p->nu;
            if (c->dim == 3)
                x[p->vaxis] += j * p->lv / p->nv;
        }
    if (c->dim == 3)
        for (int j = 0; j < p->nv; j++)
            for (int i = 0; i < p->nu; i++) {
                int *q = &p->elem[4 * (j * p->nu + i)], n0 = j * (p->nu + 1) + i;
                q[0] = n0;
                q[1] = n0 + 1;
                q[2] = n0 + p->nu + 2;
                q[3] = n0 + p->nu + 1;
            }
    else
        for (int i = 0; i < p->nu; i++) {
            p->elem[2 * i] = i;
            p->elem[2 * i + 1] = i + 1;
        }
    return MF_OK;
}

/* Read the table-motion CSV at path, parse it (mtable_parse: rows in SI units) and bind it
 * into the model with its path and the hash of its bytes, so that the solver never opens it. */
static mf_status bind_motion_table(const char *path, mf_model *m, mf_err *e)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return MF_ERR(e, MF_EIO, "cannot read motion table %s: %s", path, strerror(errno));
    size_t n = 0, cap = 1 << 16;
    char *buf = malloc(cap);
    while (buf && (n += fread(buf + n, 1, cap - n, f)) == cap) {
        char *b = cap < ((size_t)1 << 31) ? realloc(buf, cap *= 2) : NULL;
        if (!b)
            free(buf);
        buf = b;
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf)
        return MF_ERR(e, MF_ENOMEM, "out of memory reading motion table %s", path);
    if (bad) {
        free(buf);
        return MF_ERR(e, MF_EIO, "cannot read motion table %s", path);
    }
    mf_status st = mtable_parse(path, buf, n, &m->motion, e);
    m->motion_source_hash = h5_hash_mix(H5_HASH_SEED, buf, n);
    free(buf);
    if (st)
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    snprintf(m->motion_source, sizeof m->motion_source, "%s", path);
    return MF_OK;
}

mf_status pre_build(const mf_case *c, const char *spec_text, mf_model *m, pre_report *r, mf_err *e)
{
    memset(m, 0, sizeof *m);
    memset(r, 0, sizeof *r);
    int dim = c->dim, L = c->wall_layers + c->dummy_layers;
    double l0 = c->l0;
    m->dim = dim;
    m->l0 = l0;
    memcpy(m->tank, c->tank, sizeof m->tank);
    for (int a = 0; a < dim; a++) {
        m->ncell[a] = (int)floor(c->tank[a] / l0 + 0.5);
        m->tank_eff[a] = m->ncell[a] * l0;
    }
    m->origin[2] = dim == 3 ? -m->ncell[2] * l0 / 2 : 0;
    m->roof = c->roof;
    int ntop = c->roof ? m->ncell[1] + L : (int)floor(c->wall_height / l0 + 0.5);
    m->wall_height = c->roof ? m->tank_eff[1] : ntop * l0;
    /* interior bounds of the effective tank */
    double lo[3] = {0, 0, m->origin[2]}, hi[3] = {m->tank_eff[0], m->tank_eff[1], -m->origin[2]};

    /* the cosine tops' phase origin and wavelength on the lattice (in_fill) */
    double *fx0 = malloc(2 * ((size_t)c->nfill + 1) * sizeof *fx0), *flam = fx0 + c->nfill + 1;
    if (!fx0)
        return MF_ERR(e, MF_ENOMEM, "out of memory");
    for (int f = 0; f < c->nfill; f++) {
        int i0 = (int)ceil(c->fill[f].lo[0] / l0 - 0.5), i1 = (int)ceil(c->fill[f].hi[0] / l0 - 0.5);
        i0 = i0 < 0 ? 0 : i0;
        i1 = i1 > m->ncell[0] ? m->ncell[0] : i1;
        fx0[f] = i0 * l0;
        flam[f] = c->fill[f].wavelength > 0 ? c->fill[f].wavelength : 2 * (i1 - i0) * l0;
    }

    growbuf b = {0};
    mf_status st = MF_OK;
    int kmin = dim == 3 ? -L : 0, kmax = dim == 3 ? m->ncell[2] + L : 1;
    if (c->nfill == 0)
        kmax = kmin; /* a structure-only scene: no particles at all */
    for (int k = kmin; k < kmax && !st; k++)
        for (int j = -L; j < ntop && !st; j++)
            for (int i = -L; i < m->ncell[0] + L && !st; i++) {
                double x[3] = {(i + 0.5) * l0, (j + 0.5) * l0, dim == 3 ? m->origin[2] + (k + 0.5) * l0 : 0};
                int d = outside(i, m->ncell[0]);
                int dj = outside(j, m->ncell[1]);
                d = dj > d ? dj : d;
                if (dim == 3) {
                    int dk = outside(k, m->ncell[2]);
                    d = dk > d ? dk : d;
                }
                if (d == 0) {
                    int inside = 0, rtype = PT_WALL;
                    for (int f = 0; f < c->nfill && !inside; f++)
                        inside = in_fill(&c->fill[f], fx0[f], flam[f], x, dim);
                    int bs = baffle_at(c, x), rs = bs >= 0 ? -1 : rigid_at(c, m, (int[3]){i, j, k}, &rtype);
                    /* an interior cell holds one particle: a baffle's, else a rigid structure's
                     * (it rides on nothing: sid -1), else fluid; a rigid structure that reaches the
                     * tank's walls stops at the shell, whose cells are outside the interior */
                    if (bs >= 0)
                        st = push(&b, x, PT_WALL, bs, e);
                    else if (rs >= 0) {
                        st = push(&b, x, rtype, -1, e);
                        if (rs < 16)
                            r->rigid[rs][rtype == PT_DUMMY]++;
                    } else if (inside)
                        st = push(&b, x, PT_FLUID, -1, e);
                } else if (d <= L) {
                    st = push(&b, x, d <= c->wall_layers ? PT_WALL : PT_DUMMY, wall_structure(c, x, lo, hi), e);
                }
            }
    free(fx0);
    if (st) {
        free(b.x);
        free(b.type);
        free(b.sid);
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    m->np = b.n;
    m->x = b.x;
    m->type = b.type;
    m->sid = b.sid;
    for (int p = 0; p < m->np; p++) {
        m->nfluid += m->type[p] == PT_FLUID;
        m->nwall += m->type[p] == PT_WALL;
        m->ndummy += m->type[p] == PT_DUMMY;
        if (m->sid[p] >= 0 && m->sid[p] < 16)
            r->mapped[m->sid[p]]++;
    }
    for (int f = 0; f < c->nfill && f < 16; f++)
        for (int a = 0; a < dim; a++) {
            /* cells with lo <= centre < hi along a, clipped to the tank */
            int i0 = (int)ceil((c->fill[f].lo[a] - (a == 2 ? m->origin[2] : 0)) / l0 - 0.5);
            int i1 = (int)ceil((c->fill[f].hi[a] - (a == 2 ? m->origin[2] : 0)) / l0 - 0.5);
            if (i0 < 0)
                i0 = 0;
            if (i1 > m->ncell[a])
                i1 = m->ncell[a];
            r->fill_layers[f][a] = i1 > i0 ? i1 - i0 : 0;
            r->fill_extent[f][a] = r->fill_layers[f][a] * l0;
        }

    m->nstruct = c->nstruct;
    m->st = calloc((size_t)c->nstruct + 1, sizeof *m->st);
    m->spec_text = malloc(strlen(spec_text) + 1);
    if (!m->st || !m->spec_text) {
        model_release(m);
        return MF_ERR(e, MF_ENOMEM, "out of memory");
    }
    strcpy(m->spec_text, spec_text);
    for (int s = 0; s < c->nstruct; s++)
        if (build_mesh(c, s, &m->st[s], e)) {
            model_release(m);
            return mf_err_frame(e, __FILE__, __LINE__, __func__);
        }
    if (c->motion == MOTION_TABLE && bind_motion_table(c->motion_file, m, e)) {
        model_release(m);
        return mf_err_frame(e, __FILE__, __LINE__, __func__);
    }
    m->hash = model_identity(m);
    return MF_OK;
}
