# 3-D tank with elastic lateral walls, E = 20 MPa (softest wall).
# The paper's 3-D tank (Chen, Zhang & Wan 2019, J. Ship Research; docs/method.md section 4):
# 0.9 m x 0.508 m x 0.12 m, water depth 0.093 m, forced roll of 4 deg about the floor centre at
# T = 1.6312 s = 0.85 T1 with a tanh ramp over the first period.  Table 1 of the paper gives
# rho, nu, g, dt = 1e-4 s and l0 = 0.007 m (production); 0.01 and 0.005 m for convergence.
[case]
name = tank3d_e20
dim = 3
description = 3-D tank with elastic lateral walls, E = 20 MPa (softest wall).

[tank]
size = 0.9 0.508 0.12      # m: length x, height y, width z
wall_layers = 2
dummy_layers = 2

[fluid]
spacing = 0.007            # m, l0 (paper's production resolution)
density = 998              # kg/m^3
viscosity = 1e-6           # m^2/s
gravity = 9.81             # m/s^2

[fill water]
min = 0 0 -0.06
max = 0.9 0.093 0.06       # m: still-water depth 0.093

[motion]
type = roll
axis_point = 0.45 0 0      # floor centre
amplitude = 4              # deg
period = 1.6312            # s
ramp = tanh

[probe P]
type = pressure
position = 0 0.093 0       # left wall at the still-water line

[probe W]
type = wave
position = 0.005 0 0       # wave height 5 mm from the left wall

[structure left]
kind = wall
min = 0 0 -0.06           # m: the lateral wall, 0.5 m high x 0.12 m wide
max = 0 0.5 0.06
thickness = 0.004          # m (assumption: the paper does not state it)
youngs_modulus = 20e6        # Pa
poisson = 0.3              # assumption: the paper does not state it
density = 1800             # kg/m^3 (paper Table 1)
rayleigh_a1 = 0.0128       # 1/s (paper)
rayleigh_a2 = 5.01e-7      # s (paper)
element_size = 0.01        # m: 50 x 12 elements (paper)
edges = clamped clamped clamped clamped

[structure right]
kind = wall
min = 0.9 0 -0.06           # m: the lateral wall, 0.5 m high x 0.12 m wide
max = 0.9 0.5 0.06
thickness = 0.004          # m (assumption: the paper does not state it)
youngs_modulus = 20e6        # Pa
poisson = 0.3              # assumption: the paper does not state it
density = 1800             # kg/m^3 (paper Table 1)
rayleigh_a1 = 0.0128       # 1/s (paper)
rayleigh_a2 = 5.01e-7      # s (paper)
element_size = 0.01        # m: 50 x 12 elements (paper)
edges = clamped clamped clamped clamped

[probe A]
type = displacement
position = 0 0.05 0
structure = left

[probe B]
type = displacement
position = 0 0.08 0
structure = left

[probe C]
type = displacement
position = 0 0.1 0
structure = left

[probe D]
type = displacement
position = 0 0.15 0
structure = left

[probe E]
type = displacement
position = 0 0.2 0
structure = left

[probe F]
type = displacement
position = 0 0.25 0
structure = left

[time]
end = 8.0                  # s (about 5 roll periods)
dt = 1e-4                  # s (paper, fluid and structure)
output_interval = 0        # probes at every step: a pressure alternating from step to step is sampled, not aliased (docs/results.md, "The pressure an engineer reads")
snapshot_interval = 0.05   # s: particle snapshots
checkpoint_steps = 2000

[mps]
re_number = 2.1            # l0 (paper)
re_laplacian = 4.0         # l0 (paper, 3-D)
gamma = 0.01               # paper eq. 8
surface_threshold = 0.9    # paper eq. 10
gradient = sum             # paper eq. 4; = -(divergence)^T, so the projection is energy-stable (issue 3)
hydrostatic_split = 2      # l0 (issue 3): with the paper's scheme alone the 3-D tank needed 77,720 wall-limit
shifting = 0.02            # corrections in its first roll period at l0 = 0.01 (pressures to -43 kPa); with the
                           # split and shifting, 10 over two periods (cases/README.md, "MPS choices in the shipped cases")
