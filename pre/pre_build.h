/* pre_build.h - turn a validated case into the particle and plate model.
 *
 * Lattice rule (documented in cases/README.md): every tank side is snapped to a whole number
 * of spacings, n = round(L / l0); lattice cells of size l0 start at the floor (y = 0), the left
 * wall (x = 0) and -n_z l0 / 2 (z).  A cell whose centre lies inside a [fill] box becomes a
 * fluid particle (so a box edge of length L on the lattice gives round(L / l0) layers).  Cells
 * outside the tank interior form the wall shell: the first wall_layers are wall particles
 * (solved), the next dummy_layers dummy particles (number density only); without a roof the
 * shell stops at wall_height.  Baffles replace the fluid cells within layers * l0 / 2 of their
 * plane by wall particles.  A rigid structure (kind = rigid) fills its interior cells (a wall:
 * the `layers` cells nearest its plane across it; a block: its box) with wall particles, dummies
 * deeper than wall_layers from its surface, riding on no structure (sid -1), and no fluid; it
 * keeps its place in the model's structures, with no mesh.  A table motion's CSV (case.motion_file) is read and parsed here
 * and bound into the model (mf_model.motion), so that the solver never opens it.
 */
#ifndef MF_PRE_BUILD_H
#define MF_PRE_BUILD_H

#include "case.h"
#include "model.h"

typedef struct pre_report {
    int fill_layers[16][3];   /* particle layers along x, y, z of each fill box (first 16) */
    double fill_extent[16][3];/* effective extents, m (layers x l0) */
    int mapped[16];           /* wall + dummy particles mapped to each structure (first 16) */
    int rigid[16][2];         /* a rigid structure's particles: wall, dummy (first 16) */
} pre_report;

mf_status pre_build(const mf_case *c, const char *spec_text, mf_model *m, pre_report *r, mf_err *e);

#endif
