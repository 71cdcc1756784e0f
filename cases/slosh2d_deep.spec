# Free first-mode sloshing in deep water (2-D), the period check of issue 3: the paper's tank
# length with h = 0.3556 m of water (kh = 1.24), released at rest from the first mode's own
# shape, a cosine surface of amplitude A = 46 mm ([fill] surface_amplitude), no tank motion.
# The period is checked against linear theory on the model's effective geometry (the lattice is
# 76 cells, L = 0.9009 m: T1 = 1.1683 s; tests/fluid_check.py) over the first two periods.
#  - Linear: a k = 0.16; the third-order correction of Tadjbakhsh & Keller (1960) at this kh is
#    +0.14 % on the period.
#  - Resolved: A = 3.9 l0 at l0 = h / 30.  The measured period error grows as A / l0 falls (the
#    particle lattice resists sub-spacing motion): at 20 layers -5.7, -5.1, -0.9 and 0.0 % over
#    the first half period for A = 0.65, 1.3, 2.6 and 3.9 l0; over two periods at A = 46 mm,
#    -2.8 % at 20 layers and -1.5 % at 30 (docs/results.md, "The period check on the mode's own shape").  A step start (the earlier form of this case) excites
#    several modes and its mode-1 amplitude, 1.3 l0, was below that limit.
#  - Unlike the shallow slosh2d, the period hardly depends on the depth (dT/T = -0.21 dh/h), so an
#    error in the particle surface's position (l0/2) cannot hide in it.
# It runs with the hydrostatic split and shifting ([mps]); the paper's scheme (hydrostatic_split =
# 0, shifting = 0) on the same start is run beside it by `make verify` and reported.
[case]
name = slosh2d_deep
dim = 2
description = free first-mode sloshing in deep water, period against linear theory

[tank]
size = 0.9 0.6
wall_layers = 2
dummy_layers = 2
wall_height = 0.6

[fluid]
spacing = 0.0118533        # m: h / 30
density = 998
viscosity = 1e-6
gravity = 9.81

[fill water]
min = 0 0
max = 0.9 0.3556           # m: 30 layers, the mean level
surface_amplitude = 0.046  # m: the first mode, at rest (a k = 0.16, 3.9 l0)

[probe W]
type = wave
position = 0.018 0         # m: near the left wall, where mode 1 is largest

[time]
end = 2.4                  # s: two periods
adaptive = yes
cfl = 0.2
dt_min = 1e-5
dt_max = 5e-4             # s: 2.5e-4 gives the same period within 0.2 %
output_interval = 0.005
snapshot_interval = 0.02
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 3.1
gradient = sum
hydrostatic_split = 2      # l0: R follows the local surface 2 l0 down (issue 3)
shifting = 0.02            # needed by the split
