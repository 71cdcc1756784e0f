/* probe.h - sensor estimators, evaluated in the tank frame (docs/method.md section 4).
 *
 * pressure: kernel-weighted mean P = sum_j W(r_j, R) P_j / sum_j W(r_j, R) over the fluid
 *           particles within the probe radius R of the probe point (gauge pressure: the free
 *           surface is at P = 0); 0 when no fluid particle is within R (a dry sensor).  P_j is
 *           the pressure the momentum equation acted with (mps_acting_pressure): under
 *           mps.clamp_negative a negative PPE pressure exerts no force, and the paper's 3-D
 *           tank has them down to -40 kPa at a receding waterline (docs/results.md, "The period
 *           check on the mode's own shape..."); the snapshots keep the PPE's own values.  Wall particles are left out: their
 *           PPE pressures near a waterline are not a fluid pressure (a dry sensor would read
 *           them).
 * wave:     free-surface elevation above the floor at the probe's (x, z): the top of the water
 *           column among the fluid particles within R horizontally, stacked up from the floor
 *           with gaps of at most 2 l0 (a drop or jet above a longer gap is no wave height: it read
 *           0.49 m over a 0.1 m wave), plus l0 / 2 (the top of its cell); 0 when dry.
 * displacement: deflection of a structure at the probe point (filled in by the run from the
 *           coupling, couple_deflection_at).
 */
#ifndef MF_PROBE_H
#define MF_PROBE_H

#include "case.h"
#include "motion.h"
#include "mps.h"

/* Evaluate the pressure and wave probes of c at time t into val[nprobe] (displacement probes
 * are left untouched).  where[nprobe][3]: the probe points now (tank frame: a probe on an
 * elastic wall moves with it, couple_probe_point); NULL: the case's positions. */
void probe_sample(const mf_case *c, const mps_sys *s, const motion *mo, double t, const double *where, double *val);

#endif
