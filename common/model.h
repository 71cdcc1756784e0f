/* model.h - the model file written by mpsfem-pre and read by the solver and post.
 *
 * HDF5 schema "mpsfem-model", version MODEL_SCHEMA_VERSION (2):
 *   /                        attributes: schema, schema_version, mpsfem_version, dim, spacing [m],
 *                            tank_size [m] (nominal), tank_effective [m] (snapped to the lattice),
 *                            lattice_origin [m], ncell, wall_height [m], roof, nfluid, nwall, ndummy,
 *                            model_hash (hex, mf_model.hash: the identity below),
 *                            record_hash (hex: every value of the file, below)
 *   /spec                    the fully resolved case spec (text), attribute hash (hex FNV-1a of the text)
 *   /particles/position      [N][3] m, tank frame at t = 0
 *   /particles/type          [N] int8: 0 fluid, 1 wall (pressure solved), 2 dummy (never solved)
 *   /particles/structure     [N] int: index of the elastic structure a wall/dummy particle rides on, -1 rigid
 *                            (the tank's shell and rigid structures: they move with the tank only)
 *   /structures/<label>      one group per structure of the case, in its order (attribute index),
 *                            so that structure indices are the case's; attributes kind (0 wall,
 *                            1 baffle, 2 rigid), axis, uaxis, vaxis, normal_sign, nu, nv, lu, lv, origin,
 *                            thickness, youngs_modulus, poisson, density, rayleigh_a1, rayleigh_a2,
 *                            element_size, load_pressure, initial, edges; datasets nodes [Nn][3] m,
 *                            elements [Ne][4] (3-D) or [Ne][2] (2-D).
 *                            A rigid structure (kind 2) is particles only: nu = nv = 0, nodes [0][3],
 *                            elements [0][nvert] (written unchunked), no edges attribute, the elastic
 *                            values 0, normal_sign 1; a rigid wall has axis, uaxis, vaxis, lu, lv and
 *                            origin like a baffle; a rigid block has axis = uaxis = vaxis = -1, lu = lv = 0,
 *                            origin its lower corner (its box is in /spec).  No particle rides on it.
 *   /motion/table            only for [motion] type = table: [n][7] t (s), x, y, z (m), rx, ry, rz (rad),
 *                            the CSV parsed by mtable_parse() when mpsfem-pre ran; attributes of /motion:
 *                            source (the CSV's path then), source_hash (hex, h5_hash_mix of its bytes).
 *                            The solver moves the tank by this table and never opens the CSV.
 * Vectors are always stored with 3 components (z = 0 in 2-D).
 *
 * Integrity (version 2), three layers: the file's first H5_SEAL_SIZE (512) bytes are a user
 * block holding a seal, the length and an h5_hash_mix hash of every byte after it (common/h5.h),
 * checked before HDF5 parses a byte (HDF5 1.10 reads out of bounds on some damaged metadata);
 * every numeric dataset is chunked with HDF5's Fletcher32 checksum; record_hash is
 * h5_hash_mix over every value (the identity, mpsfem_version, the motion table's source and
 * source hash).  model_read() checks all three, the header's counts against the datasets'
 * extents before allocating, and the indices the solver uses (types, structure ids, element
 * nodes, the table's times) after the hashes.  A mismatch is refused with one line naming the file and
 * what failed ("model file X fails its checksum (dataset /particles/position): rebuild it with
 * mpsfem-pre"), as bad input (MF_EINPUT, exit 2); a file that cannot be read from the file
 * system at all is MF_EIO (exit 3).  Version 1 files (no seal, no checksums, the motion CSV
 * re-read by the solver) are refused with "rebuild it with mpsfem-pre".
 *
 * Identity: mf_model.hash = model_identity(), a hash of everything that changes a trajectory (the
 * spec text, the header's sizes, every particle, every structure and its mesh, the motion table).
 * Checkpoints store it and --resume refuses a model whose identity differs.
 */
#ifndef MF_MODEL_H
#define MF_MODEL_H

#include "err.h"
#include "mtable.h"

#define MODEL_SCHEMA_VERSION 2
#define MPSFEM_VERSION "0.1.0"

enum { PT_FLUID = 0, PT_WALL = 1, PT_DUMMY = 2 };
/* model_structure.kind: the case's CASE_WALL, CASE_BAFFLE, CASE_RIGID (case.h) */
enum { STRUCT_KIND_WALL = 0, STRUCT_KIND_BAFFLE = 1, STRUCT_KIND_RIGID = 2 };

typedef struct model_structure {
    char name[64];
    int kind, axis, uaxis, vaxis;
    int normal_sign;            /* outward normal (away from the wetted side) = normal_sign * e_axis */
    int nu, nv;                 /* elements along u and v (nv = 0 for 2-D beams; both 0 for a rigid structure) */
    double lu, lv;              /* m */
    double origin[3];           /* m, node (0, 0) */
    double thickness, E, poisson, density, a1, a2, element_size;
    double load_pressure;       /* Pa, uniform on the wetted face */
    int initial;                /* STRUCT_REST / STRUCT_STATIC (case.h) */
    int nedges, edge[4];
    int nnodes, nelem, nvert;   /* nvert: nodes per element (4 or 2); nnodes = nelem = 0 when rigid */
    double *node;               /* [nnodes][3] m (an allocation of no rows when rigid) */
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
    mtable motion;              /* [motion] type = table: the CSV's rows (s, m, rad); n = 0 otherwise */
    char motion_source[512];    /* the CSV's path when mpsfem-pre read it ("" without a table) */
    unsigned long long motion_source_hash; /* h5_hash_mix of the CSV's bytes */
    unsigned long long hash;    /* model_identity(): identifies the model */
} mf_model;

/* The identity hash of a model (see the top of this file); pre_build and model_read set
 * m->hash to it. */
unsigned long long model_identity(const mf_model *m);

mf_status model_write(const mf_model *m, const char *path, mf_err *e);
/* Read and verify a model file (Fletcher32, record hash, counts against extents, indices in
 * range).  MF_EINPUT when the file is not a model of this schema version or fails a check,
 * MF_EIO when it cannot be read, MF_ENOMEM.  On failure m is released. */
mf_status model_read(mf_model *m, const char *path, mf_err *e);
void model_release(mf_model *m);

#endif
