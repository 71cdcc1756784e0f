/* post_info.h - a snapshot's summary (mpsfem-post info): particle counts by type, ranges of
 * pressure, speed and type, and each structure's deflection range.  The numbers tests and
 * users check a snapshot (and its ParaView file) against. */
#ifndef MF_POST_INFO_H
#define MF_POST_INFO_H

#include "runio.h"

typedef struct post_range {
    double min, max;                /* over finite values; min > max when there is none */
} post_range;

typedef struct post_snap_stats {
    int count[4];                   /* fluid, wall, dummy, escaped */
    int nother;                     /* particles of any other type */
    int nsurface;                   /* surface flag set */
    int nonfinite;                  /* particles with a NaN/Inf in position, velocity or pressure */
    post_range pressure, speed, type;
} post_snap_stats;

void post_snap_stats_of(const runio_snapdata *d, post_snap_stats *s);
/* range of a[0], a[stride], ... (n values) */
post_range post_range_of(const double *a, size_t n, size_t stride);

#endif
