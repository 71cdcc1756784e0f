# 2-D tank with elastic lateral walls (beams), E = 20 MPa.
# 2-D counterpart of the paper's tank (Zhang & Wan 2018, Ocean Engineering 152; docs/method.md
# section 4): 0.9 m x 0.508 m, depth 0.093 m, the same 4 deg roll at T = 1.6312 s.  In 2-D an
# elastic wall is a clamped-clamped Euler-Bernoulli beam standing for a unit-width strip of the
# plate (bending stiffness per width D = E t^3 / (12 (1 - nu^2)), mass per length rho_s t),
# with the axial tension of its stretching (membrane = yes).
[case]
name = tank2d_e20
dim = 2
description = 2-D tank with elastic lateral walls (beams), E = 20 MPa.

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

[structure left]
kind = wall
min = 0 0
max = 0 0.5               # m: beam along the wall, 0.5 m
thickness = 0.004          # m (assumption)
youngs_modulus = 20e6        # Pa
poisson = 0.3              # assumption
density = 1800
rayleigh_a1 = 0.0128
rayleigh_a2 = 5.01e-7
element_size = 0.01        # m: 50 beam elements
edges = clamped clamped
membrane = yes             # the strip is held at both ends, so it stretches: this strip is about 20 times
                           # softer than the 3-D wall (linear static deflection 15 mm against 0.77 mm), and
                           # as a linear beam (Zhang & Wan's 2-D model) it resonates past 150 mm, 37
                           # thicknesses, in the third roll cycle; its stretching's tension holds it
                           # (docs/results.md, "The 2-D tank with membrane tension")

[structure right]
kind = wall
min = 0.9 0
max = 0.9 0.5               # m: beam along the wall, 0.5 m
thickness = 0.004          # m (assumption)
youngs_modulus = 20e6        # Pa
poisson = 0.3              # assumption
density = 1800
rayleigh_a1 = 0.0128
rayleigh_a2 = 5.01e-7
element_size = 0.01        # m: 50 beam elements
edges = clamped clamped
membrane = yes             # the strip is held at both ends, so it stretches: this strip is about 20 times
                           # softer than the 3-D wall (linear static deflection 15 mm against 0.77 mm), and
                           # as a linear beam (Zhang & Wan's 2-D model) it resonates past 150 mm, 37
                           # thicknesses, in the third roll cycle; its stretching's tension holds it
                           # (docs/results.md, "The 2-D tank with membrane tension")

[probe A]
type = displacement
position = 0 0.05
structure = left

[probe B]
type = displacement
position = 0 0.08
structure = left

[probe C]
type = displacement
position = 0 0.1
structure = left

[probe D]
type = displacement
position = 0 0.15
structure = left

[probe E]
type = displacement
position = 0 0.2
structure = left

[probe F]
type = displacement
position = 0 0.25
structure = left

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
