/* h5.h - thin HDF5 helpers with mf_err reporting, and atomic file commit.
 *
 * Built on HDF5's high-level Lite API (H5LT).  Every dataset written through h5_put_*
 * carries a "units" attribute.  A file is built in memory (h5_create_tmp) and committed with
 * h5_commit(): written under a temporary name, fsync'd, renamed, the folder fsync'd.  A
 * failure (disk full, file-size limit) never leaves a half-written file under the final name
 * and never damages the previous one.
 */
#ifndef MF_H5_H
#define MF_H5_H

#include <hdf5.h>
#include <stddef.h>

#include "err.h"

void h5_quiet(void); /* turn off HDF5's own error printing (we report through mf_err) */

/* Start the in-memory image of the file for final path; tmp receives the temporary name
 * ("<final>.tmp<pid>") that h5_commit() writes before renaming. */
mf_status h5_create_tmp(const char *final, char *tmp, size_t ntmp, hid_t *fid, mf_err *e);
/* Write the image to tmp, fsync, rename to final, fsync its folder; fid is closed in all
 * cases.  On failure tmp is removed and final untouched (MF_EIO, or MF_ENOMEM). */
mf_status h5_commit(hid_t fid, const char *tmp, const char *final, mf_err *e);
/* Close and remove a tmp file after a failure (ignores errors). */
void h5_abandon(hid_t fid, const char *tmp);
mf_status h5_open_ro(const char *path, hid_t *fid, mf_err *e);

mf_status h5_group(hid_t loc, const char *name, hid_t *gid, mf_err *e);

/* rank-1 or rank-2 ([n][m], m = 0 for rank 1) datasets */
mf_status h5_put_double(hid_t loc, const char *name, size_t n, size_t m, const double *data, const char *units, mf_err *e);
mf_status h5_put_int(hid_t loc, const char *name, size_t n, size_t m, const int *data, const char *units, mf_err *e);
mf_status h5_put_char(hid_t loc, const char *name, size_t n, const signed char *data, const char *units, mf_err *e);
mf_status h5_put_string(hid_t loc, const char *name, const char *text, mf_err *e);
/* Read a dataset whose element count must be exactly n*(m ? m : 1). */
mf_status h5_get_double(hid_t loc, const char *name, size_t n, size_t m, double *data, mf_err *e);
mf_status h5_get_int(hid_t loc, const char *name, size_t n, size_t m, int *data, mf_err *e);
mf_status h5_get_char(hid_t loc, const char *name, size_t n, signed char *data, mf_err *e);
mf_status h5_get_string(hid_t loc, const char *name, char **text, mf_err *e); /* malloc'd */
/* number of elements of a dataset (all dims multiplied) */
mf_status h5_len(hid_t loc, const char *name, size_t *n, mf_err *e);

/* attributes on an object (path "." for loc itself) */
mf_status h5_attr_put_double(hid_t loc, const char *obj, const char *name, const double *v, size_t n, mf_err *e);
mf_status h5_attr_put_int(hid_t loc, const char *obj, const char *name, const int *v, size_t n, mf_err *e);
mf_status h5_attr_put_string(hid_t loc, const char *obj, const char *name, const char *v, mf_err *e);
mf_status h5_attr_get_double(hid_t loc, const char *obj, const char *name, double *v, size_t n, mf_err *e);
mf_status h5_attr_get_int(hid_t loc, const char *obj, const char *name, int *v, size_t n, mf_err *e);
mf_status h5_attr_get_string(hid_t loc, const char *obj, const char *name, char *v, size_t nv, mf_err *e);

#endif
