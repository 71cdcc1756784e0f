# Dam break (2-D) in the geometry of Martin & Moyce (1952), Phil. Trans. R. Soc. A 244: a water
# column of width a = 2.25 in = 0.05715 m and height 2a collapses onto a dry floor.  The surge
# front x(t) is compared with tests/data/martin_moyce_1952.csv (Table 2: Z = x / a against
# T = t sqrt(2 g / a)), over the table's range Z <= 4.11 (x <= 0.235 m).
[case]
name = dambreak2d
dim = 2
description = Martin & Moyce dam break, a = 0.05715 m, column 2a high

[tank]
size = 0.32 0.16           # m: room for the front to run to x = 0.3 m
wall_layers = 2
dummy_layers = 2
wall_height = 0            # closed: the run-up at the end wall would overtop an open tank

[fluid]
spacing = 0.0019           # m: a / l0 = 30 layers across the column
density = 998
viscosity = 1e-6
gravity = 9.81

[fill column]
min = 0 0
max = 0.05715 0.1143       # m: a x 2a

[time]
end = 0.3
dt = 1e-4
adaptive = yes
cfl = 0.2
dt_min = 1e-6
dt_max = 5e-4
output_interval = 0.002
snapshot_interval = 0.02
checkpoint_steps = 0

[mps]
re_number = 2.1
re_laplacian = 3.1
# The surge is a film at P = 0 where it meets a wall (the end wall; with the block, the roof the
# splash reaches).  At the paper's collision distance (0.5 l0) such a particle meets a wall
# particle only after crossing the wall's inner surface, and the wall limit puts it back: the
# full run needed 1 correction (5 with the block).  With wall collisions from 0.9 l0 for every
# fluid particle, as in the 3-D large-step scheme, it needs none (docs/results.md, "The dam
# break's wall collisions").
collision_distance_wall = 0.9
collision_wall_all = yes
