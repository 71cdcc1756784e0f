# Static fluid-structure equilibrium (issue 14): water at rest, 0.15 m deep in a 0.2 m wide 2-D
# tank, against an elastic right wall (a clamped-clamped beam 0.2 m tall).  The coupled run from
# rest, damped, must settle to the beam's own static deflection under rho g (h - y).
[case]
name = fsi_static2d
dim = 2
description = 2-D water column at rest against a clamped elastic wall

[tank]
size = 0.2 0.3
wall_layers = 2
dummy_layers = 2
wall_height = 0.2

[fluid]
spacing = 0.005
density = 998
viscosity = 1e-6
gravity = 9.81

[fill water]
min = 0 0
max = 0.2 0.15

[structure right]
kind = wall
min = 0.2 0
max = 0.2 0.2
thickness = 0.005
youngs_modulus = 1e9
density = 50000            # kg/m^3: 250 kg/m^2, above the added mass: the plain staggered step is stable (a 1800 kg/m^3 wall is not)
rayleigh_a1 = 88           # 1/s: about 20 % of critical at the wet first mode, so the start-up swing settles
element_size = 0.01
edges = clamped clamped
load_source = fluid       # the default; the wall particles' own pressures read 4-6 % high here
initial = rest

[probe d05]
type = displacement
position = 0.2 0.05
structure = right

[probe d10]
type = displacement
position = 0.2 0.1
structure = right

[probe d15]
type = displacement
position = 0.2 0.15
structure = right

[time]
end = 0.4
dt = 1e-4
output_interval = 0.001
snapshot_interval = 0
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 3.1
