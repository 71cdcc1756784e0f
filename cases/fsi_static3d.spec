# Static fluid-structure equilibrium in 3-D (issue 14): water at rest, 0.15 m deep in a
# 0.2 x 0.3 x 0.1 m tank, against an elastic right wall: a plate 0.2 m tall and 0.1 m wide,
# clamped on all edges.  The coupled run from rest, damped, must settle to the plate's own
# static deflection under rho g (h - y) (the same run with initial = static and end = 0 gives it).
[case]
name = fsi_static3d
dim = 3
description = 3-D water column at rest against a clamped elastic plate

[tank]
size = 0.2 0.3 0.1         # m
wall_layers = 2
dummy_layers = 2
wall_height = 0.2

[fluid]
spacing = 0.01             # m: 20 x 15 x 10 fluid particles
density = 998
viscosity = 1e-6
gravity = 9.81

[fill water]
min = 0 0 -0.05
max = 0.2 0.15 0.05

[structure right]
kind = wall
min = 0.2 0 -0.05
max = 0.2 0.2 0.05
thickness = 0.005
youngs_modulus = 1e9
density = 50000            # kg/m^3: 250 kg/m^2, a slow start-up swing
rayleigh_a1 = 150          # 1/s: strongly damped, so the swing settles within the run
element_size = 0.01
edges = clamped clamped clamped clamped
initial = rest

[probe d05]
type = displacement
position = 0.2 0.05 0
structure = right

[probe d08]
type = displacement
position = 0.2 0.08 0
structure = right

[probe d12]
type = displacement
position = 0.2 0.12 0
structure = right

[time]
end = 0.3
dt = 1e-4
output_interval = 0.001
snapshot_interval = 0
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 2.1
