# Dam break (2-D) onto a rigid obstacle: dambreak2d.spec's Martin & Moyce column (a = 0.05715 m,
# 2a high) collapses onto the dry floor and hits a block standing on it downstream, 10 x 20
# spacings (19 x 38 mm) at x = 0.1596 .. 0.1786 m, in the spirit of Koshizuka, Tamako & Oka (1995,
# Comput. Fluid Dyn. J. 4), the MPS dam break with an obstacle.  The block is a rigid structure
# (kind = rigid): wall particles on the tank's lattice, its two outer layers solved in the PPE,
# dummies inside, moving with the tank.  No elastic structure: the current solver runs it.
[case]
name = dambreak2d_obstacle
dim = 2
description = Martin & Moyce dam break onto a rigid block on the floor

[tank]
size = 0.32 0.16           # m
wall_layers = 2
dummy_layers = 2
wall_height = 0            # closed: the splash over the block would overtop an open tank

[fluid]
spacing = 0.0019           # m: a / l0 = 30 layers across the column
density = 998
viscosity = 1e-6
gravity = 9.81

[fill column]
min = 0 0
max = 0.05715 0.1143       # m: a x 2a

[structure block]
kind = rigid
min = 0.1596 0             # m: 84 spacings from the left wall, on the floor
max = 0.1786 0.038         # m: 10 x 20 cells (centres in [min, max))

[probe impact]
type = pressure            # on the block's upstream face, just above the floor
position = 0.1586 0.0095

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
