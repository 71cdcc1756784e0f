/* model.h - the model file written by mpsfem-pre and read by the solver and post.
 *
 * HDF5 schema "mpsfem-model", version MODEL_SCHEMA_VERSION (documented in README.md):
 *   /                        attributes: schema, schema_version, mpsfem_version, dim, spacing [m],
 *                            tank_size [m] (nominal), tank_effective [m] (snapped to the lattice),
 *                            lattice_origin [m], ncell, wall_height [m], roof, nfluid, nwall, ndummy
 *   /spec                    the fully resolved case spec (text), attribute hash (hex FNV-1a)
 *   /particles/position      [N][3] m, tank frame at t = 0
 *   /particles/type          [N] int8: 0 fluid, 1 wall (pressure solved), 2 dummy (never solved)
 *   /particles/structure     [N] int: index of the elastic structure a wall/dummy particle rides on, -1 rigid
 *   /structures/<label>      one group per structure, attribute index gives its order; attributes
 *                            kind, axis, uaxis, vaxis, normal_sign, nu, nv, lu, lv, origin, thickness,
 *                            youngs_modulus, poisson, density, rayleigh_a1, rayleigh_a2, element_size,
 *                            load_pressure, initial, edges; datasets nodes [Nn][3] m, elements [Ne][4] (3-D) or [Ne][2] (2-D)
 * Vectors are always stored with 3 components (z = 0 in 2-D).
 */
#ifndef MF_MODEL_H
#define MF_MODEL_H

#include "err.h"

#define MODEL_SCHEMA_VERSION 1
#define MPSFEM_VERSION "0.1.0"

enum { PT_FLUID = 0, PT_WALL = 1, PT_DUMMY = 2 };

typedef struct model_structure {
    char name[64];
    int kind, axis, uaxis, vaxis;
    int normal_sign;            /* outward normal (away from the wetted side) = normal_sign * e_axis */
    int nu, nv;                 /* elements along u and v (nv = 0 for 2-D beams) */
    double lu, lv;              /* m */
    double origin[3];           /* m, node (0, 0) */
    double thickness, E, poisson, density, a1, a2, element_size;
    double load_pressure;       /* Pa, uniform on the wetted face */
    int initial;                /* STRUCT_REST / STRUCT_STATIC (case.h) */
    int nedges, edge[4];
    int nnodes, nelem, nvert;   /* nvert: nodes per element (4 or 2) */
    double *node;               /* [nnodes][3] m */
    int *elem;                  /* [nelem][nvert] */
} model_structure;

typedef struct mf_model {
    int dim;
    double l0;
    double tank[3], tank_eff[3], origin[3], wall_height;
    int ncell[3], roof;
    int np, nfluid, nwall, ndummy;
    double *x;                  /* [np][3] m */
    signed char *type;          /* [np] */
    int *sid;                   /* [np] */
    int nstruct;
    model_structure *st;
    char *spec_text;            /* resolved spec */
    unsigned long long hash;    /* spec_hash(spec_text): identifies the model */
} mf_model;

mf_status model_write(const mf_model *m, const char *path, mf_err *e);
mf_status model_read(mf_model *m, const char *path, mf_err *e);
void model_release(mf_model *m);

#endif
