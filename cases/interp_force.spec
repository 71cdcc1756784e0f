# The paper's force-interpolation check (docs/method.md section 3): a linear pressure
# P(x) = 10000 - 20000 x Pa (x the height on the wall) is put on the wall particles of the
# elastic left wall (l0 = 0.007 m) and interpolated to the plate nodes (0.01 m elements) by
# eq. 21.  The node at the bottom centre must get 1.0 N (the paper reports 0.996 N).
# Only the wall and its particles matter: a minimal fill keeps the particle shell; the rest of
# the scene is the paper's tank.
[case]
name = interp_force
dim = 3
description = KFBI force interpolation check (paper section on coupling)

[tank]
size = 0.9 0.508 0.12
wall_layers = 2
dummy_layers = 2

[fluid]
spacing = 0.007

[fill water]
min = 0 0 -0.06
max = 0.9 0.093 0.06

[structure left]
kind = wall
min = 0 0 -0.06
max = 0 0.5 0.06
thickness = 0.004
youngs_modulus = 40e6
density = 1800
element_size = 0.01

[time]
end = 0
