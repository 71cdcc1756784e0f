# Hydrostatic water column at rest (3-D): the same check as hydrostatic2d in three dimensions,
# at a coarse spacing so that it runs in seconds.
[case]
name = hydrostatic3d
dim = 3
description = 3-D water column at rest in a rigid tank

[tank]
size = 0.1 0.2 0.1         # m
wall_layers = 2
dummy_layers = 2
wall_height = 0.15

[fluid]
spacing = 0.01             # m: 10 x 10 x 10 fluid particles
density = 998
viscosity = 1e-6
gravity = 9.81

[fill water]
min = 0 0 -0.05
max = 0.1 0.1 0.05

[probe bottom]
type = pressure
position = 0.05 0.025 0

[time]
end = 0.5
dt = 1e-4                   # s: at 1e-3 the column breaks up by 0.5 s (vrms 0.3 m/s, docs/results.md)
output_interval = 0.005
snapshot_interval = 0.1
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 2.1
