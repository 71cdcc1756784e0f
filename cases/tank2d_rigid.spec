# Rigid 2-D tank under forced roll.
# 2-D counterpart of the paper's tank (Zhang & Wan 2018, Ocean Engineering 152; docs/method.md
# section 4): 0.9 m x 0.508 m, depth 0.093 m, the same 4 deg roll at T = 1.6312 s.  In 2-D an
# elastic wall is a clamped-clamped Euler-Bernoulli beam standing for a unit-width strip of the
# plate (bending stiffness per width D = E t^3 / (12 (1 - nu^2)), mass per length rho_s t).
[case]
name = tank2d_rigid
dim = 2
description = Rigid 2-D tank under forced roll.

[tank]
size = 0.9 0.508           # m
wall_layers = 2
dummy_layers = 2

[fluid]
spacing = 0.004            # m
density = 998
viscosity = 1e-6
gravity = 9.81

[fill water]
min = 0 0
max = 0.9 0.093

[motion]
type = roll
axis_point = 0.45 0
amplitude = 4              # deg
period = 1.6312            # s
ramp = tanh

[probe P]
type = pressure
position = 0 0.093

[probe W]
type = wave
position = 0.005 0

[time]
end = 8.0
dt = 1e-4
output_interval = 0          # probes at every step: a pressure alternating from step to step is sampled, not aliased (docs/results.md, "The pressure an engineer reads")
snapshot_interval = 0.05
checkpoint_steps = 2000

[mps]
re_number = 2.1
re_laplacian = 3.1         # l0: a common 2-D choice (the paper's 4.0 is for 3-D)
gamma = 0.01
surface_threshold = 0.9
gradient = sum             # paper eq. 4; = -(divergence)^T, so the projection is energy-stable (issue 3)
