# Small-amplitude sloshing (2-D): the paper's tank (L = 0.9 m, still-water depth 0.093 m) is
# rocked by a smooth 1 deg roll pulse over 0.6 s (slosh2d_pulse.csv) and then held still, so
# the free surface oscillates in its first mode.  Linear theory: omega^2 = g k tanh(k h),
# k = pi / L, gives T1 = 1.9171 s (tests/data/sloshing_periods.csv).  A coarse spacing
# (10 layers of water) keeps it a test that runs in seconds.
[case]
name = slosh2d
dim = 2
description = first-mode sloshing period against linear theory

[tank]
size = 0.9 0.2
wall_layers = 2
dummy_layers = 2
wall_height = 0.2

[fluid]
spacing = 0.0093           # m: 0.093 m is exactly 10 layers
density = 998
viscosity = 1e-6
gravity = 9.81

[fill water]
min = 0 0
max = 0.9 0.093

[motion]
type = table
axis_point = 0.45 0
file = slosh2d_pulse.csv

[probe W]
type = wave
position = 0.03 0          # m: near the left wall, where mode 1 is largest

[time]
end = 5.0
adaptive = yes
cfl = 0.2
dt_min = 1e-5
dt_max = 2.5e-4             # s: 5e-4 blows up at 1.6 s with l0 = 9.3 mm, 2.5e-4 holds to 5 s (issue 3)
output_interval = 0.005
snapshot_interval = 0
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 3.1
gradient = sum             # paper eq. 4 (issue 3: the min form is not energy-stable)
# Late in the run (from t = 4.26 s) single particles of the bottom layer sink into the floor:
# at the paper's collision distance the wall limit put fluid back 1,287 times.  With wall
# collisions from 0.9 l0 for every fluid particle (as in the dam break cases and the 3-D
# large-step scheme) none (docs/results.md, "The dam break's wall collisions").
collision_distance_wall = 0.9
collision_wall_all = yes
