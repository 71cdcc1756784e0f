/* post_probes.h - the probe history RUNDIR/probes.h5 (runio.h) -> CSV (mpsfem-post probes).
 *
 * One header line naming each column and its unit, probes in the case file's order:
 *     time_s,P_Pa,W_m,A_m
 * then one row per sample, values as %.9g (enough for a double's 7-8 significant digits of
 * physics; time to 1 ns at t < 1 s).
 */
#ifndef MF_POST_PROBES_H
#define MF_POST_PROBES_H

#include "err.h"
#include "runio.h"

/* Write the CSV of probe history p to path, atomically. */
mf_status post_probes_csv(const char *path, const runio_probes *p, mf_err *e);

/* Read RUNDIR/probes.h5 and write it as CSV to out (NULL: RUNDIR/probes.csv).
 * *nrows, *nprobe receive the sizes (may be NULL); outpath (POST_PATH_MAX) the file written. */
mf_status post_probes_run(const char *rundir, const char *out, int *nrows, int *nprobe, char *outpath, mf_err *e);

#endif
