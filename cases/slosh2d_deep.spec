# Free first-mode sloshing in deep water (2-D), the period check of `make verify` (issue 3):
# the paper's tank length with h = 0.3556 m of water (kh = 1.24; refdata/sloshing_periods.csv:
# T1 = 1.1675 s), released at rest from a step of 2 l0 in the free surface at mid-tank (21
# layers left, 19 right), no tank motion.  Unlike the shallow slosh2d, the period hardly
# depends on the depth (dT/T = -0.21 dh/h), so an error in the particle surface's position
# (l0/2) cannot hide in it.  The step's mode-1 amplitude is about 0.64 x 2 l0 = 23 mm
# (a k = 0.08: linear).  l0 = 0.3556 m / 20 does not divide L: the lattice is 51 cells
# (0.9068 m).  It runs with the hydrostatic split and shifting ([mps]): the paper's scheme
# (hydrostatic_split = 0, shifting = 0) makes the period -11.7 % at 20 layers and -13.2 % at
# 40; the split about -3.5 % at both, and at dt 1e-4 (cases/README.md, "Session 5").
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
spacing = 0.01778          # m: h / 20
density = 998
viscosity = 1e-6
gravity = 9.81

[fill left]
min = 0 0
max = 0.45 0.37338         # m: 21 layers

[fill right]
min = 0.45 0
max = 0.9 0.33782          # m: 19 layers

[probe W]
type = wave
position = 0.027 0         # m: near the left wall, where mode 1 is largest

[time]
end = 4.0
adaptive = yes
cfl = 0.2
dt_min = 1e-5
dt_max = 2.5e-4
output_interval = 0.005
snapshot_interval = 0.05
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 3.1
gradient = sum
hydrostatic_split = 2      # l0: R follows the local surface 2 l0 down (issue 3)
shifting = 0.02            # needed by the split
