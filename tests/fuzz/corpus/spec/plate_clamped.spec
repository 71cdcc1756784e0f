# A clamped plate alone (no fluid): the tank's 0.5 m x 0.12 m lateral wall, 4 mm thick,
# E = 40 MPa, nu = 0.3, under a uniform pressure of 100 Pa.  Static centre deflection
# w = alpha q a^4 / D with alpha = 0.002611 at b/a = 4.17 (tests/data/clamped_plate.csv):
# D = 40e6 * 0.004^3 / (12 * 0.91) = 0.2344 N m, w = 0.002611 * 100 * 0.12^4 / D = 0.2309 mm.
# initial = static starts the run from that deflection and removes the load: free vibration at
# the first frequency lambda^2 / a^2 sqrt(D / (rho t)), lambda^2 = 22.761 (about 44.8 Hz dry).
[case]
name = plate_clamped
dim = 3
description = Clamped 0.5 x 0.12 m plate alone: static deflection and free vibration

[tank]
size = 0.2 0.5 0.12        # m: the plate is its left wall

[fluid]
spacing = 0.01             # m (no fluid: no particles are made)

[structure wall]
kind = wall
min = 0 0 -0.06
max = 0 0.5 0.06
thickness = 0.004
youngs_modulus = 40e6
poisson = 0.3
density = 1800
rayleigh_a1 = 0
rayleigh_a2 = 0
element_size = 0.01
edges = clamped clamped clamped clamped
load_pressure = 100        # Pa
initial = static

[probe centre]
type = displacement
position = 0 0.25 0
structure = wall

[time]
end = 0.2                  # s: about 9 periods
dt = 1e-4
output_interval = 1e-4
snapshot_interval = 0
checkpoint_steps = 0
