/* sched.h - the OpenMP schedule of loops whose work per iteration is uneven.
 *
 * Particle loops do very different work per index: a fluid particle walks a full
 * neighbourhood, a wall particle no fluid reaches none, and the cell order puts runs of each
 * together, so equal index ranges (schedule(static)) leave one thread waiting (16 % of the
 * 3-D tank's time in the OpenMP runtime).  Dynamic chunks balance them.  Every such loop
 * writes only its own iteration's outputs (reductions are max, which is exact, or fixed
 * blocks; see ppe.h), so the result does not depend on which thread ran which chunk: bitwise
 * the same for any schedule and thread count.
 */
#ifndef MF_SCHED_H
#define MF_SCHED_H

#define MF_UNEVEN schedule(dynamic, 256)

#endif
