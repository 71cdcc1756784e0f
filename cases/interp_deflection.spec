# The paper's deflection-interpolation check (docs/method.md section 3): nodal deflections
# D(x, y) = -0.01 f(x) f(y) sin(20 pi t), f(x) = 8x - 16x^2, f(y) = 1 - (2500/9) y^2, are
# interpolated to the wall particles by eq. 22; the particle at the plate centre must follow
# -0.01 sin(20 pi t) (l0 = 0.007 m, 0.01 m elements).
# Only the wall and its particles matter: a minimal fill keeps the particle shell; the rest of
# the scene is the paper's tank.
[case]
name = interp_deflection
dim = 3
description = KFBI deflection interpolation check (paper section on coupling)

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
end = 0.1
