# Hydrostatic water column at rest (2-D): a verification case.  After the start-up transient
# settles, the pressure must follow rho g (h - y) and the column's pressure force on the floor
# must equal its weight (rho g h L per unit width).
[case]
name = hydrostatic2d
dim = 2
description = 2-D water column at rest in a rigid tank

[tank]
size = 0.2 0.3             # m
wall_layers = 2
dummy_layers = 2
wall_height = 0.2          # m: fluid never rises above, no roof needed

[fluid]
spacing = 0.005            # m: 40 x 30 fluid particles
density = 998
viscosity = 1e-6
gravity = 9.81

[fill water]
min = 0 0
max = 0.2 0.15             # m: column height h = 0.15

[probe bottom]
type = pressure
position = 0.1 0.0125      # m

[probe level]
type = wave
position = 0.1 0

[time]
end = 2.0                  # s: the check averages over 1..2 s, after the start-up swings of the pressure level
dt = 1e-4                  # s: the paper's step (measured stable with gradient = sum; see issue 3)
output_interval = 0.005
snapshot_interval = 0.1
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 3.1
