/* spec.c - the case-spec key table and its table-driven parser.  See spec.h.
 *
 * The tables below are the single source of truth for what a case file may say; the
 * reference cases/README.md is generated from them ("make docs"), so they cannot drift.
 */
#define _POSIX_C_SOURCE 200809L
#include "spec.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define BIG 1e300

static const spec_secdef SECTIONS[] = {
    {"case", 0, "What the case is: its name and the number of space dimensions."},
    {"tank", 0, "The box tank (inner size) and its wall particle layers. Origin at the floor, "
                "at the left wall (x = 0), mid-width (z = 0)."},
    {"fluid", 0, "Particle spacing and fluid properties."},
    {"fill", 1, "A box of fluid (repeatable, one label each): lattice cells whose centre lies "
                "inside the box (below its cosine top, with surface_amplitude) become fluid particles."},
    {"structure", 1, "A structure (repeatable): an elastic axis-aligned rectangle (3-D plate) or "
                     "segment (2-D beam), either a tank wall (wetted on one side) or a baffle "
                     "inside the tank (wetted on both sides); or a rigid wall or block inside the "
                     "tank (kind = rigid: wall particles only, no finite elements, so none of the "
                     "keys marked 'wall and baffle only'). Everything else is rigid."},
    {"motion", 0, "Prescribed rigid motion of the tank."},
    {"probe", 1, "A named sensor, fixed in the tank frame (repeatable)."},
    {"time", 0, "Time stepping, output and checkpoint intervals."},
    {"mps", 0, "MPS model parameters and the pressure solver."},
};

/* clang-format off */
static const spec_keydef KEYS[] = {
 /* section, name, type, unit, min, max, default, choices, flags, help */
 {"case", "name", SPEC_STR, "-", 0, 0, NULL, NULL, 0, "short name of the case (letters, digits, '_', '-')"},
 {"case", "dim", SPEC_INT, "-", 2, 3, NULL, NULL, 0, "number of space dimensions, 2 or 3"},
 {"case", "description", SPEC_STR, "-", 0, 0, "", NULL, 0, "free text"},

 {"tank", "size", SPEC_VEC, "m", 1e-6, 1e3, NULL, NULL, 0,
  "inner length, height[, width] (x, y[, z]); the particle model snaps each to a whole number of spacings"},
 {"tank", "wall_layers", SPEC_INT, "-", 1, 8, "2", NULL, 0, "layers of wall particles (pressure solved in the PPE)"},
 {"tank", "dummy_layers", SPEC_INT, "-", 0, 8, "2", NULL, 0,
  "layers of dummy particles behind the wall layers (number density only, never solved)"},
 {"tank", "wall_height", SPEC_REAL, "m", 0, 1e3, "0", NULL, 0,
  "make wall and dummy particles only up to this height and no roof (fluid cannot reach above); "
  "0: the full height, closed by a roof"},

 {"fluid", "spacing", SPEC_REAL, "m", 1e-5, 1, NULL, NULL, 0, "initial particle spacing l0"},
 {"fluid", "density", SPEC_REAL, "kg/m^3", 1e-3, 1e5, "998", NULL, 0, "fluid density rho"},
 {"fluid", "viscosity", SPEC_REAL, "m^2/s", 0, 1, "1e-6", NULL, 0, "kinematic viscosity nu"},
 {"fluid", "gravity", SPEC_REAL, "m/s^2", 0, 100, "9.81", NULL, 0, "gravity, along -y of the earth frame"},

 {"fill", "min", SPEC_VEC, "m", -1e3, 1e3, NULL, NULL, 0, "lower corner (x, y[, z])"},
 {"fill", "max", SPEC_VEC, "m", -1e3, 1e3, NULL, NULL, 0, "upper corner (x, y[, z])"},
 {"fill", "surface_amplitude", SPEC_REAL, "m", -1e3, 1e3, "0", NULL, 0,
  "a standing wave released at rest: the box's top becomes y = max_y + A cos(2 pi (x - x0) / surface_wavelength), "
  "x0 the left face of the box's first lattice column (uniform along z); 0: flat"},
 {"fill", "surface_wavelength", SPEC_REAL, "m", 0, 1e3, "0", NULL, 0,
  "wavelength of that cosine; 0: twice the box's lattice length, so that a box spanning the tank starts in the "
  "tank's first sloshing mode"},

 {"structure", "kind", SPEC_ENUM, "-", 0, 0, NULL, "wall|baffle|rigid", 0,
  "wall: lies on a tank wall, wetted on the inner side; baffle: inside the tank, wetted on both sides; "
  "rigid: a rigid wall (min = max along one axis, like a baffle) or block (min < max along every axis) "
  "inside the tank, made of wall particles that move with the tank; it may reach the tank's walls and floor"},
 {"structure", "min", SPEC_VEC, "m", -1e3, 1e3, NULL, NULL, 0,
  "lower corner; along the plate normal min = max (the plate's plane; a rigid block: min < max along every axis)"},
 {"structure", "max", SPEC_VEC, "m", -1e3, 1e3, NULL, NULL, 0, "upper corner"},
 {"structure", "thickness", SPEC_REAL, "m", 1e-6, 1, NULL, NULL, SPEC_ELASTIC, "plate (beam) thickness t"},
 {"structure", "youngs_modulus", SPEC_REAL, "Pa", 1, 1e13, NULL, NULL, SPEC_ELASTIC, "Young's modulus E"},
 {"structure", "poisson", SPEC_REAL, "-", 0, 0.499, "0.3", NULL, SPEC_ELASTIC, "Poisson's ratio"},
 {"structure", "density", SPEC_REAL, "kg/m^3", 1e-3, 1e5, NULL, NULL, SPEC_ELASTIC, "structure density rho_s"},
 {"structure", "rayleigh_a1", SPEC_REAL, "1/s", 0, 1e6, "0", NULL, SPEC_ELASTIC, "Rayleigh damping C = a1 M + a2 K: mass factor a1"},
 {"structure", "rayleigh_a2", SPEC_REAL, "s", 0, 1, "0", NULL, SPEC_ELASTIC, "Rayleigh damping: stiffness factor a2"},
 {"structure", "element_size", SPEC_REAL, "m", 1e-5, 1, NULL, NULL, SPEC_ELASTIC,
  "finite-element size; each side must be a whole number of elements"},
 {"structure", "edges", SPEC_ENUMLIST, "-", 2, 4, "clamped clamped clamped clamped", "clamped|free|pinned", SPEC_ELASTIC,
  "edge conditions at u = 0, u = lu[, v = 0, v = lv]; u, v are the in-plane axes in x, y, z order "
  "(2-D beams: the two ends)"},
 {"structure", "load_pressure", SPEC_REAL, "Pa", -1e9, 1e9, "0", NULL, SPEC_ELASTIC,
  "uniform pressure on the wetted face, added to the fluid load (structure-only scenes, tests)"},
 {"structure", "initial", SPEC_ENUM, "-", 0, 0, "rest", "rest|static", SPEC_ELASTIC,
  "rest: starts undeformed at rest; static: starts from the static deflection under load_pressure, "
  "which is then removed (free vibration)"},
 {"structure", "layers", SPEC_INT, "-", 1, 16, "2", NULL, 0,
  "baffle and rigid wall: particle layers making up its thickness in the particle model (a rigid wall's "
  "outer tank.wall_layers on each side are wall particles, the rest dummies); a rigid block ignores it (it fills its box)"},
 {"structure", "load", SPEC_ENUM, "-", 0, 0, "auto", "auto|kernel|consistent", SPEC_ELASTIC,
  "fluid load on the nodes: kernel: the paper's eq. 21, lcell^2 times the kernel mean of the wall pressures at "
  "every node; consistent: that mean as a nodal pressure integrated against the shape functions (the nodal "
  "forces sum to the integral of the pressure); auto: consistent when an edge is free, kernel otherwise"},
 {"structure", "load_source", SPEC_ENUM, "-", 0, 0, "fluid", "wall|fluid", SPEC_ELASTIC,
  "pressures eq. 21 averages: fluid: each wall particle's pressure extrapolated from its fluid neighbours with "
  "the hydrostatic and rigid-acceleration term (no one-sided PPE row: unbiased, and stable for light walls); "
  "wall: the wall particles' own PPE pressures (the paper; on the static 2-D beam 4-6 % high over 0.2..0.4 s, "
  "9-10 % over 0.2..2 s, and unstable for light walls)"},
 {"structure", "load_clamp", SPEC_BOOL, "-", 0, 1, "yes", NULL, SPEC_ELASTIC,
  "load_source = fluid: yes takes each wall particle's extrapolated pressure as at least 0, as the fluid's "
  "gradient and the pressure probes take the acting pressure under mps.clamp_negative: water does not pull the "
  "wall, and below 0 the extrapolation reaches above the water's surface (-36 to -43 Pa at the static plate's "
  "top; the 3-D study at 0.01 m runs without a correction at 80, 40 and 20 MPa with it, docs/results.md \"The "
  "wall rows' density term\"); no: the extrapolation as it is (the default "
  "before; the studies measured before the change ran with it)"},
 {"structure", "max_deflection", SPEC_REAL, "-", 1e-4, 1, "0.1", NULL, SPEC_ELASTIC,
  "a deflection above this fraction of the structure's shorter span stops the coupled run (exit 1): the linear "
  "small-deflection plate and beam have no membrane stiffening (but with membrane = yes), so "
  "far beyond the wall's thickness their answers are only the linear model's"},
 {"structure", "membrane", SPEC_BOOL, "-", 0, 1, "no", NULL, SPEC_ELASTIC,
  "2-D beams held at both ends, 3-D plates held on all four edges (edges clamped or pinned): yes adds the "
  "tension of the stretching, N = E t / (1 - nu^2) / (2 L) int w'^2 for a beam (Woinowsky-Krieger 1950) and "
  "Berger's (1955) uniform N = E t / (1 - nu^2) / (2 A) int |grad w|^2 dA for a plate, which stiffens the wall "
  "once it deflects by more than its thickness; such a wall steps by the energy-consistent midpoint rule "
  "(solver/PLATE.md). no: the linear beam and plate of the paper"},
 {"structure", "geometry", SPEC_ENUM, "-", 0, 0, "linear", "linear|corotational", SPEC_ELASTIC,
  "linear: small deflection along the rest normal (the paper's plates and beams); corotational: a 2-D baffle "
  "as a geometrically nonlinear beam (Crisfield's co-rotational elements, solver/beam_cr.h) whose nodes move and "
  "turn freely and whose particles follow its rotation, with follower pressures: a gate whose tip swings by a "
  "good part of its length (cases/gate2d.spec); max_deflection then bounds the displacement's magnitude"},
 {"structure", "interp_radius", SPEC_REAL, "l0", 0.5, 10, "2.1", NULL, SPEC_ELASTIC,
  "radius of the kernel interpolations between particles and nodes (eqs. 21-22), in particle spacings"},

 {"motion", "type", SPEC_ENUM, "-", 0, 0, "none", "none|roll|table", 0,
  "none; roll: theta(t) = alpha(t) amplitude sin(2 pi t / period) about the z-parallel axis "
  "through axis_point; table: a CSV time series"},
 {"motion", "axis_point", SPEC_VEC, "m", -1e3, 1e3, "0 0 0", NULL, 0,
  "point of the rotation axis (tank frame at t = 0)"},
 {"motion", "amplitude", SPEC_REAL, "deg", 0, 90, "0", NULL, 0, "roll amplitude theta0"},
 {"motion", "period", SPEC_REAL, "s", 1e-6, 1e6, "1", NULL, 0, "roll period T"},
 {"motion", "ramp", SPEC_ENUM, "-", 0, 0, "tanh", "none|tanh", 0,
  "tanh: alpha(t) = 0.5 (1 + tanh(2 pi t / T - pi)) for t < T, 1 after; none: alpha = 1"},
 {"motion", "file", SPEC_STR, "-", 0, 0, "", NULL, 0,
  "table: CSV with header t,x,y,z,rx,ry,rz (s, m, deg): translation of the tank and rotation "
  "angles about axis_point (applied Rz Ry Rx), interpolated linearly; path relative to the case file"},

 {"probe", "type", SPEC_ENUM, "-", 0, 0, NULL, "pressure|wave|displacement", 0,
  "pressure: gauge pressure at a point, as the momentum equation acts with it (a negative PPE pressure "
  "under mps.clamp_negative reads 0); wave: free-surface elevation above the floor at (x[, z]): the top of the "
  "water column stacked up from the floor with gaps of at most 2 l0 (drops above it do not count); "
  "displacement: plate deflection at a point of a structure"},
 {"probe", "position", SPEC_VEC, "m", -1e3, 1e3, NULL, NULL, 0, "position in the tank frame"},
 {"probe", "radius", SPEC_REAL, "m", 0, 1, "0", NULL, 0,
  "estimator radius for pressure and wave probes; 0: mps.re_number times the spacing"},
 {"probe", "structure", SPEC_STR, "-", 0, 0, "", NULL, 0, "displacement probes: label of the structure"},

 {"time", "end", SPEC_REAL, "s", 0, 1e6, NULL, NULL, SPEC_RUNTIME,
  "simulated end time: the run ends at the first step boundary at or after it (no step is shortened to meet it, so "
  "the steps do not depend on it: a finished run continued to a later end equals one run to that end)"},
 {"time", "dt", SPEC_REAL, "s", 1e-9, 1, "1e-4", NULL, SPEC_RUNTIME, "fixed time step (initial step when adaptive)"},
 {"time", "adaptive", SPEC_BOOL, "-", 0, 1, "no", NULL, SPEC_RUNTIME,
  "CFL-adaptive time step within [dt_min, dt_max]"},
 {"time", "cfl", SPEC_REAL, "-", 1e-3, 1, "0.2", NULL, SPEC_RUNTIME, "Courant number on the largest velocity (adaptive)"},
 {"time", "cfl_accel", SPEC_REAL, "-", 0, 1, "0.2", NULL, SPEC_RUNTIME,
  "adaptive: dt <= cfl_accel sqrt(l0 / (a + g)) with a the largest pressure acceleration of the last step; 0: on "
  "gravity alone (cfl_accel is then time.cfl).  The pressure acceleration of a projection is the impulse that "
  "stopped the flow divided by the step, so during an impact this limit shrinks the step in proportion to itself"},
 {"time", "cfl_pressure", SPEC_REAL, "-", 0, 10, "0", NULL, SPEC_RUNTIME,
  "adaptive: dt <= cfl_pressure l0 sqrt(rho / P) with P the largest pressure the gradient model acted with in the "
  "last step (P - R with the hydrostatic split): the sum-form gradient's zeroth-order term makes the packing a "
  "lattice of springs whose stiffness grows with P, integrated explicitly; the 2-D column at rest (P = 1.5 kPa, "
  "l0 = 5 mm) holds at dt = 1e-3 s and fails at 2e-3 s (docs/results.md).  0: off"},
 {"time", "dt_min", SPEC_REAL, "s", 1e-9, 1, "1e-6", NULL, SPEC_RUNTIME,
  "smallest adaptive step; a CFL step below it is taken at dt_min only as time.dt_min_clamps allows"},
 {"time", "dt_min_clamps", SPEC_INT, "-", 0, 1e9, "0", NULL, SPEC_RUNTIME,
  "adaptive steps that may be taken at dt_min although the CFL step is smaller (clamped: the step outruns the "
  "CFL limit); each is counted (summary: dt_clamped) and warned, one more stops the run (exit 1).  0: the first "
  "clamped step stops it (the dam break, full run, steps down to 65 dt_min; the deep tank stays at dt_max)"},
 {"time", "dt_max", SPEC_REAL, "s", 1e-9, 1, "1e-3", NULL, SPEC_RUNTIME, "largest adaptive step"},
 {"time", "step_accept", SPEC_REAL, "l0", 0, 1, "0", NULL, SPEC_RUNTIME,
  "adaptive: a step whose pressure correction moved a fluid particle more than step_accept l0 (dt^2 a, a the "
  "largest magnitude of the step's pressure acceleration) is taken again from its start at half the step, up to "
  "time.step_redos times (summary: steps_redone).  The step is sized on the last step's accelerations, so a "
  "pressure spike that arises within it is caught only afterwards; one that still moves a particle more is kept, "
  "counted (steps_over_accept) and warned.  0: off"},
 {"time", "step_redos", SPEC_INT, "-", 0, 20, "3", NULL, SPEC_RUNTIME,
  "time.step_accept: how many times a step may be halved and taken again"},
 {"time", "structure_rho_inf", SPEC_REAL, "-", 0, 1, "1", NULL, SPEC_RUNTIME,
  "the structures' time integrator: 1 is the paper's Newmark average acceleration, which damps no mode; below 1 "
  "the generalized-alpha method (Chung & Hulbert 1993) with this spectral radius at infinite frequency: second "
  "order like Newmark, the modes far above 1/dt lose all but this fraction of their amplitude each step, those "
  "far below it almost nothing.  The staggered coupling at large steps feeds the walls' modes near 1/dt "
  "(docs/results.md, \"Numerical damping of the walls' chatter\")"},
 {"time", "output_interval", SPEC_REAL, "s", 0, 1e6, "0.001", NULL, SPEC_RUNTIME, "probe sampling interval: the probes are sampled at the first step boundary at or after each multiple of it (so an alternation of the pressure from step to step is sampled at one parity or by the steps' lengths: docs/results.md, \"The pressure an engineer reads\"); 0: at every step"},
 {"time", "snapshot_interval", SPEC_REAL, "s", 0, 1e6, "0.05", NULL, SPEC_RUNTIME,
  "particle snapshot interval; 0: none"},
 {"time", "checkpoint_steps", SPEC_INT, "-", 0, 1e9, "1000", NULL, SPEC_RUNTIME, "checkpoint every N steps; 0: off"},
 {"time", "checkpoint_seconds", SPEC_REAL, "s", 0, 1e9, "0", NULL, SPEC_RUNTIME,
  "checkpoint every S seconds of wall time; 0: off"},
 {"time", "checkpoint_keep", SPEC_INT, "-", 1, 1000, "3", NULL, SPEC_RUNTIME, "checkpoints kept"},

 {"mps", "re_number", SPEC_REAL, "l0", 1.0, 6, "2.1", NULL, 0,
  "kernel radius for number density, gradient, divergence and free surface"},
 {"mps", "re_laplacian", SPEC_REAL, "l0", 1.0, 6, "4.0", NULL, 0, "kernel radius for the Laplacian"},
 {"mps", "gamma", SPEC_REAL, "-", 0, 1, "0.01", NULL, 0, "weight of the number-density term in the PPE source (eq. 8)"},
 {"mps", "gamma_time", SPEC_REAL, "s", 0, 10, "0", NULL, 0,
  "relaxation time tau of the number-density error: each step uses gamma = min(1, dt / tau) in eq. 8 instead of "
  "mps.gamma, so the error decays at the same rate 1/tau whatever the step (a fixed gamma relaxes it at gamma / dt: "
  "ten times slower at a ten times larger step, and the fluid clumps).  The paper's gamma = 0.01 at dt = 1e-4 s is "
  "tau = 0.01 s.  0: gamma fixed at mps.gamma"},
 {"mps", "surface_threshold", SPEC_REAL, "-", 0, 10, "0.9", NULL, 0,
  "free surface when |F| > threshold |F|0 (eqs. 9-10)"},
 {"mps", "surface_beta", SPEC_REAL, "-", 0, 1, "0.97", NULL, 0,
  "also free surface when n < beta n0; 0: off"},
 {"mps", "acoustic_courant", SPEC_REAL, "-", 0, 1e3, "0", NULL, 0,
  "C > 0: a compressibility term in the PPE, (P - P_old) / (c dt)^2 on the left of eq. 8 (the continuity "
  "equation with dP/dt / (rho c^2)), P_old the step before's solution, with the sound speed c = C l0 / dt that "
  "makes C the acoustic Courant number at every step: the fluid at rest and any steady pressure are unchanged, "
  "pressure modes longer than about C l0 follow over a few steps, and c grows as dt falls (the scheme tends to "
  "the incompressible one).  0: off"},
 {"mps", "surface_band", SPEC_REAL, "-", 0, 1, "0", NULL, 0,
  "width b of a smooth free-surface condition: each criterion (beta - n/n0, |F|/|F|0 - threshold, and "
  "surface_dense - n/n0 for the asymmetry's gate) is read as a margin m in units of b, positive on the surface's "
  "side; m <= 0 is interior as before, m >= 1 free surface (P = 0), and in between the particle is solved for "
  "with its PPE row's diagonal divided by 1 - m, so its pressure goes to 0 continuously as it crosses the band "
  "and a flag that flips no longer steps the pressure field.  0: the flags of eqs. 9-10 (the paper's rule)"},
 {"mps", "surface_dense", SPEC_REAL, "-", 0, 10, "0", NULL, 0,
  "a particle with n >= surface_dense n0 is never free surface, whatever its |F| (a compressed particle has "
  "all its neighbours: flagged by the asymmetry of eq. 10 it would get P = 0, and such a clump draws in the fluid "
  "around it like a bubble of air); 0: off, the paper's rule"},
 {"mps", "gradient", SPEC_ENUM, "-", 0, 0, "sum", "sum|min", 0,
  "pressure gradient: sum = the paper's (P_j + P_i) form, minus the adjoint of the divergence: the projection cannot add kinetic energy; min = classic (P_j - P_min): not energy-stable, grows faster at smaller dt"},
 {"mps", "wall_density", SPEC_BOOL, "-", 0, 1, "yes", NULL, 0,
  "the density term (n - n0) / n0 of eq. 8 in the wall particles' PPE rows as in the fluid's (the paper's); no: "
  "the wall rows keep the divergence term only.  A wall particle cannot move, so its density term only pushes the "
  "fluid at its kernel's edge away: beside the static 3-D plate (cases/fsi_static3d.spec) the outer wall "
  "layer reads 27 % above hydrostatic, the fluid's first layer 4 % low, and loads on elastic walls read low with it "
  "(docs/results.md, \"The wall rows' density term\")"},
 {"mps", "clamp_negative", SPEC_BOOL, "-", 0, 1, "yes", NULL, 0,
  "use max(P, 0) in the pressure gradient (negative pressures from the PPE pull particles into clumps)"},
 {"mps", "hydrostatic_split", SPEC_REAL, "l0", 0, 1000, "0", NULL, 0,
  "hydrostatic split: R = rho g (eta - this many l0 - y) below the local top eta of the fluid (columns mps.split_column wide, smoothed; off in columns whose pressure is far below R) is applied exactly before the PPE, which solves for P - R; the sum form's zeroth-order term then acts on P - R only, not on the absolute pressure that stiffens the packing (free waves 12 % fast without it, about 3 % with it at 2, issue 3).  Needs mps.shifting > 0: the weakly repelling packing it leaves is unstable alone.  For waves and sloshing; a collapsing column (dam break) fragments.  0: off (the paper's scheme)"},
 {"mps", "split_column", SPEC_REAL, "l0", 1, 100, "2", NULL, 0,
  "hydrostatic split: width of its columns (the surface eta is found per column, then smoothed over three)"},
 {"mps", "split_q_off", SPEC_REAL, "-", 0, 10, "0.2", NULL, 0,
  "hydrostatic split: a column whose fluid pressure is at most this fraction of R (least-squares ratio q of "
  "max(P, 0) to R; about 1.2 at rest) gets no R: a column in free fall or starting from rest, where R's exact "
  "gradient alone would hold the fluid up"},
 {"mps", "split_q_full", SPEC_REAL, "-", 0, 10, "0.5", NULL, 0,
  "hydrostatic split: from this ratio q up a column gets the whole R, linearly from split_q_off (must exceed it)"},
 {"mps", "collision_distance", SPEC_REAL, "l0", 0, 1, "0.5", NULL, 0,
  "particle pairs closer than this are separated by an inelastic collision; 0: off"},
 {"mps", "collision_distance_wall", SPEC_REAL, "l0", 0, 1, "0", NULL, 0,
  "the collision distance of a wall particle and a fluid particle short of neighbours (number density below "
  "mps.surface_beta n0: a film, a jet, a drop); 0: mps.collision_distance.  The tank's inner surface lies half a "
  "spacing in front of its first wall layer, so at 0.5 such a particle meets a wall particle only once it has "
  "crossed that surface: a film or jet at P = 0 reaches the wall limit first"},
 {"mps", "collision_wall_all", SPEC_BOOL, "-", 0, 1, "no", NULL, 0,
  "yes: every fluid particle meets wall particles from mps.collision_distance_wall, not only those short of "
  "neighbours (during an impact a bulk particle at the wall, its pressure above the wall's, is pushed across "
  "the inner surface by its own pressure gradient)"},
 {"mps", "collision_restitution", SPEC_REAL, "-", 0, 1, "0.2", NULL, 0, "restitution of the collision model"},
 {"mps", "escape_limit", SPEC_INT, "-", 0, 1e9, "0", NULL, SPEC_RUNTIME,
  "particles that may leave the tank (beyond the escape box around the walls; they are then frozen and counted: "
  "summary escaped) before the run stops with exit 1 as a numerical failure; 0: the first one stops it"},
 {"mps", "wall_limit", SPEC_BOOL, "-", 0, 1, "yes", NULL, 0,
  "the tank walls' inner surfaces are a hard limit: a fluid particle that crosses one is put back on it and loses its velocity into the wall (counted: wall_corrections)"},
 {"mps", "shifting", SPEC_REAL, "-", 0, 1, "0", NULL, 0,
  "particle shifting coefficient A: dr = -A l0^2 <grad C> per step, tangential only near the free surface; 0: off"},
 {"mps", "shifting_cap", SPEC_REAL, "l0", 1e-6, 1, "0.05", NULL, 0,
  "largest length of a particle's shift in one step (a longer shift is scaled down to it)"},
 {"mps", "neighbour_skin", SPEC_REAL, "l0", 0.01, 2, "0.3", NULL, 0,
  "Verlet skin: the neighbour lists hold the pairs within the kernel radius plus this, and are rebuilt (particles "
  "re-sorted by cell) once a particle has moved half of it; larger: fewer rebuilds, longer lists"},
 {"mps", "ppe_tol", SPEC_REAL, "-", 1e-14, 1e-1, "1e-8", NULL, SPEC_RUNTIME, "PPE relative residual tolerance"},
 {"mps", "ppe_maxit", SPEC_INT, "-", 1, 1e7, "2000", NULL, SPEC_RUNTIME, "PPE iteration cap"},
 {"mps", "ppe_fail_residual", SPEC_REAL, "-", 1e-14, 1, "1e-4", NULL, SPEC_RUNTIME,
  "a PPE solve that ends above this relative residual (iteration cap or breakdown) stops the run (exit 1); one that "
  "ends between ppe_tol and this is counted (summary: ppe_not_converged, ppe_relres_max) and warned.  1e-4: the "
  "loosest tolerance at which the make test fluid checks were measured to stay within their spread (\"The PPE "
  "tolerance\" above); no solve of the shipped cases ends above ppe_tol"},
 {"mps", "preconditioner", SPEC_ENUM, "-", 0, 0, "jacobi", "none|jacobi", SPEC_RUNTIME, "PPE preconditioner"},
};
/* clang-format on */

#define NKEYS ((int)(sizeof KEYS / sizeof KEYS[0]))
#define NSECS ((int)(sizeof SECTIONS / sizeof SECTIONS[0]))

const spec_keydef *spec_keys(int *n)
{
    *n = NKEYS;
    return KEYS;
}

const spec_secdef *spec_sections(int *n)
{
    *n = NSECS;
    return SECTIONS;
}

/* ---- errors ------------------------------------------------------------------------- */

static void push_error(spec *s, const char *msg)
{
    if (s->nerr == s->caperr) {
        int cap = s->caperr ? 2 * s->caperr : 16;
        char **p = realloc(s->errs, (size_t)cap * sizeof *p);
        if (!p)
            return;
        s->errs = p;
        s->caperr = cap;
    }
    s->errs[s->nerr] = strdup(msg);
    if (s->errs[s->nerr])
        s->nerr++;
}

void spec_error(spec *s, int line, const char *fmt, ...)
{
    char body[768], full[1400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    if (line > 0)
        snprintf(full, sizeof full, "%s:%d: %s", s->file, line, body);
    else if (line == 0)
        snprintf(full, sizeof full, "%s: %s", s->file, body);
    else
        snprintf(full, sizeof full, "--set: %s", body);
    push_error(s, full);
}

void spec_print_errors(const spec *s, const char *prog)
{
    for (int i = 0; i < s->nerr; i++)
        fprintf(stderr, "%s: %s\n", prog, s->errs[i]);
}

/* ---- table look-ups ----------------------------------------------------------------- */

static int find_secdef(const char *name)
{
    for (int i = 0; i < NSECS; i++)
        if (!strcmp(SECTIONS[i].name, name))
            return i;
    return -1;
}

static int find_key(const char *sec, const char *name)
{
    for (int i = 0; i < NKEYS; i++)
        if (!strcmp(KEYS[i].section, sec) && !strcmp(KEYS[i].name, name))
            return i;
    return -1;
}

static const char *type_word(const spec_keydef *k)
{
    switch (k->type) {
    case SPEC_REAL: return "a real number";
    case SPEC_INT: return "an integer";
    case SPEC_BOOL: return "yes or no";
    case SPEC_ENUM: return "one of";
    case SPEC_VEC: return "2 or 3 real numbers";
    case SPEC_STR: return "text";
    case SPEC_ENUMLIST: return "a list of";
    }
    return "?";
}

/* Describe what a key expects, for messages: "a real number in [1e-05, 1] m". */
static void expected(const spec_keydef *k, char *buf, size_t n)
{
    if (k->type == SPEC_ENUM || k->type == SPEC_ENUMLIST)
        snprintf(buf, n, "%s %s", type_word(k), k->choices);
    else if (k->type == SPEC_REAL || k->type == SPEC_INT || k->type == SPEC_VEC)
        snprintf(buf, n, "%s in [%g, %g] %s", type_word(k), k->min, k->max, k->unit);
    else
        snprintf(buf, n, "%s", type_word(k));
}

/* Index of word in "a|b|c", or -1. */
static int choice_index(const char *choices, const char *word, size_t len)
{
    int idx = 0;
    const char *p = choices;
    while (*p) {
        const char *q = strchr(p, '|');
        size_t l = q ? (size_t)(q - p) : strlen(p);
        if (l == len && !strncmp(p, word, len))
            return idx;
        idx++;
        if (!q)
            break;
        p = q + 1;
    }
    return -1;
}

static int parse_real(const char *t, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(t, &end);
    if (end == t || errno == ERANGE || !isfinite(v))
        return -1;
    while (isspace((unsigned char)*end))
        end++;
    if (*end)
        return -1;
    *out = v;
    return 0;
}

/* Parse value text for key k into val; on error return a message in why. */
static int parse_value(const spec_keydef *k, const char *text, spec_value *val, char *why, size_t nwhy)
{
    char exp[256];
    expected(k, exp, sizeof exp);
    val->n = 0;
    switch (k->type) {
    case SPEC_STR:
        return 0;
    case SPEC_REAL:
    case SPEC_INT: {
        double v;
        if (parse_real(text, &v)) {
            snprintf(why, nwhy, "expected %s, got '%s'", exp, text);
            return -1;
        }
        if (k->type == SPEC_INT && v != floor(v)) {
            snprintf(why, nwhy, "expected %s, got '%s'", exp, text);
            return -1;
        }
        if (v < k->min || v > k->max) {
            snprintf(why, nwhy, "expected %s, got %s (out of range)", exp, text);
            return -1;
        }
        val->v[0] = v;
        val->n = 1;
        return 0;
    }
    case SPEC_BOOL:
        if (!strcmp(text, "yes") || !strcmp(text, "true") || !strcmp(text, "1"))
            val->v[0] = 1;
        else if (!strcmp(text, "no") || !strcmp(text, "false") || !strcmp(text, "0"))
            val->v[0] = 0;
        else {
            snprintf(why, nwhy, "expected yes or no, got '%s'", text);
            return -1;
        }
        val->n = 1;
        return 0;
    case SPEC_ENUM: {
        int i = choice_index(k->choices, text, strlen(text));
        if (i < 0) {
            snprintf(why, nwhy, "expected %s, got '%s'", exp, text);
            return -1;
        }
        val->v[0] = i;
        val->n = 1;
        return 0;
    }
    case SPEC_VEC:
    case SPEC_ENUMLIST: {
        const char *p = text;
        int n = 0;
        while (*p) {
            while (isspace((unsigned char)*p) || *p == ',')
                p++;
            if (!*p)
                break;
            const char *q = p;
            while (*q && !isspace((unsigned char)*q) && *q != ',')
                q++;
            if (n == SPEC_VEC_MAX) {
                snprintf(why, nwhy, "expected %s, got too many values in '%s'", exp, text);
                return -1;
            }
            char word[128];
            size_t l = (size_t)(q - p) < sizeof word - 1 ? (size_t)(q - p) : sizeof word - 1;
            memcpy(word, p, l);
            word[l] = '\0';
            if (k->type == SPEC_VEC) {
                double v;
                if (parse_real(word, &v)) {
                    snprintf(why, nwhy, "expected %s, got '%s'", exp, text);
                    return -1;
                }
                if (v < k->min || v > k->max) {
                    snprintf(why, nwhy, "expected %s, got %s (out of range)", exp, word);
                    return -1;
                }
                val->v[n++] = v;
            } else {
                int i = choice_index(k->choices, word, l);
                if (i < 0) {
                    snprintf(why, nwhy, "expected %s, got '%s'", exp, word);
                    return -1;
                }
                val->v[n++] = i;
            }
            p = q;
        }
        int lo = k->type == SPEC_VEC ? 2 : (int)k->min, hi = k->type == SPEC_VEC ? 3 : (int)k->max;
        if (n < lo || n > hi) {
            snprintf(why, nwhy, "expected %s (%d to %d values), got %d in '%s'", exp, lo, hi, n, text);
            return -1;
        }
        val->n = n;
        return 0;
    }
    }
    return -1;
}

/* ---- sections ----------------------------------------------------------------------- */

static spec_section *find_section(spec *s, int def, const char *label)
{
    for (int i = 0; i < s->nsec; i++)
        if (s->sec[i].def == def && !strcmp(s->sec[i].name, label))
            return &s->sec[i];
    return NULL;
}

static spec_section *add_section(spec *s, int def, const char *label, int line)
{
    if (s->nsec == s->capsec) {
        int cap = s->capsec ? 2 * s->capsec : 16;
        spec_section *p = realloc(s->sec, (size_t)cap * sizeof *p);
        if (!p)
            return NULL;
        s->sec = p;
        s->capsec = cap;
    }
    spec_section *sec = &s->sec[s->nsec];
    memset(sec, 0, sizeof *sec);
    sec->vals = calloc(NKEYS, sizeof *sec->vals);
    if (!sec->vals)
        return NULL;
    sec->def = def;
    snprintf(sec->name, sizeof sec->name, "%s", label);
    sec->line = line;
    s->nsec++;
    return sec;
}

static int valid_label(const char *l)
{
    if (!*l || strlen(l) >= SPEC_NAME_MAX)
        return 0;
    for (; *l; l++)
        if (!isalnum((unsigned char)*l) && *l != '_' && *l != '-')
            return 0;
    return 1;
}

/* Store value text for key index k in sec; line < 0 marks --set. */
static void set_value(spec *s, spec_section *sec, int k, const char *text, int line)
{
    spec_value *v = &sec->vals[k];
    char why[512];
    const char *secname = SECTIONS[sec->def].name;
    if (v->set && line > 0 && v->line > 0) {
        spec_error(s, line, "[%s%s%s] %s: duplicate key (first set on line %d)", secname,
                   sec->name[0] ? " " : "", sec->name, KEYS[k].name, v->line);
        return;
    }
    spec_value tmp = {0};
    if (parse_value(&KEYS[k], text, &tmp, why, sizeof why)) {
        v->bad = 1;
        if (sec->name[0])
            spec_error(s, line, "[%s %s] %s: %s", secname, sec->name, KEYS[k].name, why);
        else
            spec_error(s, line, "[%s] %s: %s", secname, KEYS[k].name, why);
        return;
    }
    free(v->text);
    *v = tmp;
    v->text = strdup(text);
    v->set = 1;
    v->line = line > 0 ? line : 0;
}

static char *trim(char *p)
{
    while (isspace((unsigned char)*p))
        p++;
    char *end = p + strlen(p);
    while (end > p && isspace((unsigned char)end[-1]))
        *--end = '\0';
    return p;
}

mf_status spec_parse_text(spec *s, const char *file, const char *text, mf_err *e)
{
    snprintf(s->file, sizeof s->file, "%s", file);
    char *buf = strdup(text);
    if (!buf)
        return MF_ERR(e, MF_ENOMEM, "out of memory parsing %s", file);
    spec_section *cur = NULL;
    int lineno = 0, skipping = 0;
    char *p = buf; /* split by hand: strtok would merge empty lines and shift line numbers */
    while (p) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        lineno++;
        char *hash = strchr(p, '#');
        if (hash)
            *hash = '\0';
        char *line = trim(p);
        if (!*line) {
            p = nl ? nl + 1 : NULL;
            continue;
        }
        if (line[0] == '[') {
            char *close = strchr(line, ']');
            skipping = 1;
            cur = NULL;
            if (!close || trim(close + 1)[0]) {
                spec_error(s, lineno, "malformed section header '%s': expected [section] or [section LABEL]", line);
            } else {
                *close = '\0';
                char *inner = trim(line + 1), *label = inner;
                while (*label && !isspace((unsigned char)*label))
                    label++;
                if (*label)
                    *label++ = '\0';
                label = trim(label);
                int def = find_secdef(inner);
                if (def < 0) {
                    char list[256] = "";
                    for (int i = 0; i < NSECS; i++) {
                        strcat(list, SECTIONS[i].name);
                        if (i + 1 < NSECS)
                            strcat(list, ", ");
                    }
                    spec_error(s, lineno, "unknown section [%s]: expected one of %s", inner, list);
                } else if (SECTIONS[def].named && !valid_label(label)) {
                    spec_error(s, lineno, "[%s] needs a label (letters, digits, '_', '-'), as in [%s NAME]", inner, inner);
                } else if (!SECTIONS[def].named && *label) {
                    spec_error(s, lineno, "[%s] takes no label, got '%s'", inner, label);
                } else if ((cur = find_section(s, def, label))) {
                    spec_error(s, lineno, "duplicate section [%s%s%s] (first on line %d)", inner,
                               *label ? " " : "", label, cur->line);
                    cur = NULL;
                } else {
                    cur = add_section(s, def, label, lineno);
                    if (!cur) {
                        free(buf);
                        return MF_ERR(e, MF_ENOMEM, "out of memory parsing %s", file);
                    }
                    skipping = 0;
                }
            }
        } else {
            char *eq = strchr(line, '=');
            if (!eq) {
                spec_error(s, lineno, "expected 'key = value', got '%s'", line);
            } else {
                *eq = '\0';
                char *key = trim(line), *val = trim(eq + 1);
                if (!cur) {
                    if (!skipping)
                        spec_error(s, lineno, "key '%s' outside any section", key);
                } else {
                    const char *secname = SECTIONS[cur->def].name;
                    int k = find_key(secname, key);
                    if (k < 0)
                        spec_error(s, lineno, "[%s] unknown key '%s' (see cases/README.md for the keys of [%s])",
                                   secname, key, secname);
                    else if (!*val && KEYS[k].type != SPEC_STR)
                        spec_error(s, lineno, "[%s] %s: missing value", secname, key);
                    else
                        set_value(s, cur, k, val, lineno);
                }
            }
        }
        p = nl ? nl + 1 : NULL;
    }
    free(buf);
    return s->nerr ? MF_EINPUT : MF_OK;
}

mf_status spec_parse_file(spec *s, const char *path, mf_err *e)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return MF_ERR(e, MF_EIO, "cannot read case file %s: %s", path, strerror(errno));
    size_t cap = 4096, len = 0;
    char *text = malloc(cap);
    size_t got;
    while (text && (got = fread(text + len, 1, cap - len - 1, f)) > 0) {
        len += got;
        if (cap - len - 1 == 0) {
            char *t = realloc(text, cap * 2);
            if (!t) {
                free(text);
                text = NULL;
                break;
            }
            text = t;
            cap *= 2;
        }
    }
    int rerr = ferror(f);
    fclose(f);
    if (!text)
        return MF_ERR(e, MF_ENOMEM, "out of memory reading %s", path);
    if (rerr) {
        free(text);
        return MF_ERR(e, MF_EIO, "error reading case file %s", path);
    }
    text[len] = '\0';
    mf_status st = spec_parse_text(s, path, text, e);
    free(text);
    return st;
}

void spec_apply_set(spec *s, const char *assignment, int runtime_only)
{
    char buf[1024];
    /* the resolved spec stores the value on one line, where '#' starts a comment: refuse
     * what would read back otherwise (and keep the messages one line) */
    for (const char *c = assignment; *c; c++)
        if (((unsigned char)*c < 0x20 && *c != '\t') || *c == 0x7f) {
            char shown[128];
            size_t n = 0;
            for (const char *d = assignment; *d && n < sizeof shown - 1; d++)
                shown[n++] = (unsigned char)*d < 0x20 || *d == 0x7f ? '?' : *d;
            shown[n] = '\0';
            spec_error(s, -1, "'%s': a --set assignment cannot hold a line break or other control character", shown);
            return;
        }
    snprintf(buf, sizeof buf, "%s", assignment);
    char *eq = strchr(buf, '=');
    if (!eq) {
        spec_error(s, -1, "'%s': expected section.key=value", assignment);
        return;
    }
    *eq = '\0';
    char *path = trim(buf), *val = trim(eq + 1);
    if (strchr(val, '#')) {
        spec_error(s, -1, "'%s': a --set value cannot hold '#' (it starts a comment in the stored spec)", assignment);
        return;
    }
    char *dot1 = strchr(path, '.');
    if (!dot1) {
        spec_error(s, -1, "'%s': expected section.key=value or section.label.key=value", assignment);
        return;
    }
    *dot1 = '\0';
    char *rest = dot1 + 1, *dot2 = strrchr(rest, '.');
    const char *label = "", *key = rest;
    if (dot2) {
        *dot2 = '\0';
        label = rest;
        key = dot2 + 1;
    }
    int def = find_secdef(path);
    if (def < 0) {
        spec_error(s, -1, "'%s': unknown section '%s'", assignment, path);
        return;
    }
    if (SECTIONS[def].named && !*label) {
        spec_error(s, -1, "'%s': [%s] sections are labelled: use %s.LABEL.%s=value", assignment, path, path, key);
        return;
    }
    if (!SECTIONS[def].named && *label) {
        spec_error(s, -1, "'%s': [%s] takes no label", assignment, path);
        return;
    }
    int k = find_key(path, key);
    if (k < 0) {
        spec_error(s, -1, "'%s': unknown key '%s' in [%s]", assignment, key, path);
        return;
    }
    if (runtime_only && !(KEYS[k].flags & SPEC_RUNTIME)) {
        spec_error(s, -1, "'%s': %s.%s shapes the model: change it with mpsfem-pre --set and re-run the preprocessor",
                   assignment, path, key);
        return;
    }
    spec_section *sec = find_section(s, def, label);
    if (!sec) {
        if (SECTIONS[def].named) {
            spec_error(s, -1, "'%s': there is no [%s %s] section to override", assignment, path, label);
            return;
        }
        sec = add_section(s, def, "", 0);
        if (!sec) {
            spec_error(s, -1, "out of memory");
            return;
        }
    }
    set_value(s, sec, k, val, -1);
}

/* Is sec a [structure] whose kind is rigid (as given: a bad kind is already reported and the
 * section is checked as an elastic one)? */
static int rigid_structure(const spec_section *sec)
{
    if (strcmp(SECTIONS[sec->def].name, "structure"))
        return 0;
    const spec_value *v = &sec->vals[find_key("structure", "kind")];
    return v->set && !v->bad && v->text && !strcmp(v->text, "rigid");
}

void spec_finish(spec *s)
{
    for (int i = 0; i < s->nsec; i++) {
        spec_section *sec = &s->sec[i];
        const char *secname = SECTIONS[sec->def].name;
        int rigid = rigid_structure(sec);
        for (int k = 0; k < NKEYS; k++) {
            if (strcmp(KEYS[k].section, secname))
                continue;
            if (rigid && (KEYS[k].flags & SPEC_ELASTIC)) { /* neither required nor defaulted */
                if (sec->vals[k].set)
                    spec_error(s, sec->vals[k].line > 0 ? sec->vals[k].line : -1,
                               "[%s %s] %s: a rigid structure has no finite elements (remove the key)", secname,
                               sec->name, KEYS[k].name);
                continue;
            }
            if (sec->vals[k].set || sec->vals[k].text || sec->vals[k].bad)
                continue;
            if (!KEYS[k].def) {
                if (sec->name[0])
                    spec_error(s, sec->line, "[%s %s] missing required key '%s' (%s, %s)", secname, sec->name,
                               KEYS[k].name, KEYS[k].help, KEYS[k].unit);
                else
                    spec_error(s, sec->line, "[%s] missing required key '%s' (%s, %s)", secname, KEYS[k].name,
                               KEYS[k].help, KEYS[k].unit);
                continue;
            }
            char why[512];
            spec_value *v = &sec->vals[k];
            if (parse_value(&KEYS[k], KEYS[k].def, v, why, sizeof why) == 0)
                v->text = strdup(KEYS[k].def);
        }
    }
    /* singleton sections that must be present */
    static const char *required[] = {"case", "tank", "fluid", "time"};
    for (size_t r = 0; r < sizeof required / sizeof required[0]; r++)
        if (!spec_count(s, required[r]))
            spec_error(s, 0, "missing section [%s]", required[r]);
    /* optional singletons are added so that their defaults appear in the resolved spec */
    static const char *optional[] = {"motion", "mps"};
    for (size_t r = 0; r < sizeof optional / sizeof optional[0]; r++)
        if (!spec_count(s, optional[r])) {
            int def = find_secdef(optional[r]);
            spec_section *sec = add_section(s, def, "", 0);
            if (!sec)
                continue;
            for (int k = 0; k < NKEYS; k++)
                if (!strcmp(KEYS[k].section, optional[r])) {
                    char why[512];
                    if (parse_value(&KEYS[k], KEYS[k].def, &sec->vals[k], why, sizeof why) == 0)
                        sec->vals[k].text = strdup(KEYS[k].def);
                }
        }
}

int spec_count(const spec *s, const char *secname)
{
    int def = find_secdef(secname), n = 0;
    for (int i = 0; i < s->nsec; i++)
        n += s->sec[i].def == def;
    return n;
}

const spec_section *spec_nth(const spec *s, const char *secname, int i)
{
    int def = find_secdef(secname);
    for (int j = 0; j < s->nsec; j++)
        if (s->sec[j].def == def && i-- == 0)
            return &s->sec[j];
    return NULL;
}

const spec_value *spec_get(const spec *s, const spec_section *sec, const char *key)
{
    (void)s;
    if (!sec)
        return NULL;
    int k = find_key(SECTIONS[sec->def].name, key);
    return k < 0 || !sec->vals[k].text ? NULL : &sec->vals[k];
}

int spec_keyline(const spec *s, const spec_section *sec, const char *key)
{
    const spec_value *v = spec_get(s, sec, key);
    if (v && v->line > 0)
        return v->line;
    if (v && v->set)
        return -1; /* came from --set */
    return sec ? sec->line : 0;
}

/* ---- output ------------------------------------------------------------------------- */

typedef struct sbuf {
    char *p;
    size_t len, cap;
    int oom;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (b->oom)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(b->p ? b->p + b->len : NULL, b->p ? b->cap - b->len : 0, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->oom = 1;
            return;
        }
        if (b->p && b->len + (size_t)n < b->cap) {
            b->len += (size_t)n;
            return;
        }
        size_t cap = b->cap ? b->cap : 1024;
        while (cap <= b->len + (size_t)n)
            cap *= 2;
        char *q = realloc(b->p, cap);
        if (!q) {
            b->oom = 1;
            return;
        }
        b->p = q;
        b->cap = cap;
    }
}

char *spec_resolved_text(const spec *s)
{
    sbuf b = {0};
    sb_printf(&b, "# resolved case spec (every key, defaults filled in) from %s\n", s->file);
    for (int d = 0; d < NSECS; d++)
        for (int i = 0; i < s->nsec; i++) {
            const spec_section *sec = &s->sec[i];
            if (sec->def != d)
                continue;
            if (sec->name[0])
                sb_printf(&b, "\n[%s %s]\n", SECTIONS[d].name, sec->name);
            else
                sb_printf(&b, "\n[%s]\n", SECTIONS[d].name);
            for (int k = 0; k < NKEYS; k++)
                if (!strcmp(KEYS[k].section, SECTIONS[d].name) && sec->vals[k].text)
                    sb_printf(&b, "%s = %s%s\n", KEYS[k].name, sec->vals[k].text, sec->vals[k].set ? "" : "  # default");
        }
    if (b.oom) {
        free(b.p);
        return NULL;
    }
    return b.p;
}

void spec_write_reference(FILE *f)
{
    fprintf(f, "<!-- generated by `bin/mpsfem-pre --keys` from common/spec.c: edit the table there, then `make docs` -->\n");
    for (int d = 0; d < NSECS; d++) {
        fprintf(f, "\n### [%s%s]\n\n%s\n\n", SECTIONS[d].name, SECTIONS[d].named ? " LABEL" : "", SECTIONS[d].help);
        fprintf(f, "| key | type | unit | range | default | meaning |\n|---|---|---|---|---|---|\n");
        for (int k = 0; k < NKEYS; k++) {
            const spec_keydef *kd = &KEYS[k];
            if (strcmp(kd->section, SECTIONS[d].name))
                continue;
            char range[128] = "";
            if (kd->type == SPEC_REAL || kd->type == SPEC_INT || kd->type == SPEC_VEC)
                snprintf(range, sizeof range, "%g .. %g", kd->min, kd->max);
            else if (kd->choices)
                snprintf(range, sizeof range, "%s", kd->choices);
            static const char *tn[] = {"real", "integer", "yes/no", "choice", "vector", "text", "list"};
            fprintf(f, "| `%s` | %s | %s | %s | %s | %s%s%s |\n", kd->name, tn[kd->type], kd->unit, range,
                    kd->def ? (kd->def[0] ? kd->def : "(empty)") : "**required**", kd->help,
                    kd->flags & SPEC_RUNTIME ? " (solver `--set`)" : "",
                    kd->flags & SPEC_ELASTIC ? " (wall and baffle only: an error for kind = rigid)" : "");
        }
    }
}

void spec_release(spec *s)
{
    for (int i = 0; i < s->nsec; i++) {
        for (int k = 0; k < NKEYS; k++)
            free(s->sec[i].vals[k].text);
        free(s->sec[i].vals);
    }
    free(s->sec);
    for (int i = 0; i < s->nerr; i++)
        free(s->errs[i]);
    free(s->errs);
    memset(s, 0, sizeof *s);
}

unsigned long long spec_hash(const char *text)
{
    unsigned long long h = 1469598103934665603ULL;
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
        h ^= *p;
        h *= 1099511628211ULL;
    }
    return h;
}
