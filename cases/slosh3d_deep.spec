# Free first-mode sloshing in deep water, in 3-D: slosh2d_deep's start at half its size (kh = 1.24,
# the first mode's cosine surface released at rest, A = 2.6 l0, no tank motion) in a slice four
# spacings wide between two rigid walls (z), at 12 layers.  The 3-D period check of `make test`:
# the 3-D operators (n0, lambda, the PPE) and the walls along z, against linear theory on the
# model's effective geometry (tests/fluid_check.py), over the first two periods.  Sized for the
# test budget: 1,440 fluid particles.
[case]
name = slosh3d_deep
dim = 3
description = free first-mode sloshing in deep water (3-D slice), period against linear theory

[tank]
size = 0.45 0.3 0.0592664   # m: 4 spacings wide (the least the preprocessor takes)
wall_layers = 2
dummy_layers = 2
wall_height = 0.3          # m: the crest stays below 0.22 m

[fluid]
spacing = 0.0148166        # m: h / 12
density = 998
viscosity = 1e-6
gravity = 9.81

[fill water]
min = 0 0 -0.0296332
max = 0.45 0.1778 0.0296332 # m: 12 layers, the mean level (z centred)
surface_amplitude = 0.0385 # m: the first mode, at rest (a k = 0.27, 2.6 l0)

[probe W]
type = wave
position = 0.0222 0 0       # m: near the left wall, where mode 1 is largest

[time]
end = 1.7                  # s: two periods
adaptive = yes
cfl = 0.2
dt_min = 1e-5
dt_max = 5e-4
output_interval = 0.005
snapshot_interval = 0.02
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 3.1
gradient = sum
hydrostatic_split = 2      # l0: as slosh2d_deep
shifting = 0.02            # needed by the split
