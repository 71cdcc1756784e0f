# Rigid 3-D tank under forced roll (the paper's reference case).
# The paper's 3-D tank (Chen, Zhang & Wan 2019, J. Ship Research; docs/method.md section 4):
# 0.9 m x 0.508 m x 0.12 m, water depth 0.093 m, forced roll of 4 deg about the floor centre at
# T = 1.6312 s = 0.85 T1 with a tanh ramp over the first period.  Table 1 of the paper gives
# rho, nu, g, dt = 1e-4 s and l0 = 0.007 m (production); 0.01 and 0.005 m for convergence.
[case]
name = tank3d_rigid
dim = 3
description = Rigid 3-D tank under forced roll (the paper's reference case).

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
