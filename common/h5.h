/* h5.h - thin HDF5 helpers with mf_err reporting, and atomic file commit.
 *
 * Built on HDF5's high-level Lite API (H5LT).  Every dataset written through h5_put_*
 * carries a "units" attribute.  A file is built in memory (h5_create_tmp) and committed with
 * h5_commit(): written under a temporary name, fsync'd, renamed, the folder fsync'd.  A
 * failure (disk full, file-size limit) never leaves a half-written file under the final name
 * and never damages the previous one.
 *
 * Checked files (the model, the checkpoints) use h5_put_checked / h5_get_checked: datasets
 * chunked with HDF5's Fletcher32 filter, verified by HDF5 on every read, and h5_hash_mix to
 * build a 64-bit hash of every value written (the file's "record hash"), recomputed after
 * reading.  Fletcher32 catches damaged chunks; the record hash catches what Fletcher32 does
 * not cover (attributes, strings, a dataset replaced whole by another tool).
 */
#ifndef MF_H5_H
#define MF_H5_H

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

#include "err.h"

void h5_quiet(void); /* turn off HDF5's own error printing (we report through mf_err) */

/* Start the in-memory image of the file for final path; tmp receives the temporary name
 * ("<final>.tmp<pid>") that h5_commit() writes before renaming. */
mf_status h5_create_tmp(const char *final, char *tmp, size_t ntmp, hid_t *fid, mf_err *e);
/* Write the image to tmp, fsync, rename to final, fsync its folder; fid is closed in all
 * cases.  On failure tmp is removed and final untouched (MF_EIO, or MF_ENOMEM). */
mf_status h5_commit(hid_t fid, const char *tmp, const char *final, mf_err *e);
/* Sealed files (the model): h5_commit_sealed writes a user block of H5_SEAL_SIZE bytes before
 * the image (HDF5 finds its superblock after it; h5dump, h5diff and h5py read the file as
 * usual) holding the length and an h5_hash_mix hash of every byte after it.  h5_open_sealed reads
 * the whole file, checks the seal, and only then lets HDF5 parse those verified bytes: HDF5
 * 1.10 reads out of bounds on some damaged metadata (an ASan report in tests/unit_model.c
 * before the seal), so damaged bytes must never reach its parser.  On a wrong seal *bad_seal
 * = 1, on none (an older file) 2, and MF_EINPUT with the reason (the caller names the file); MF_EIO when the
 * file cannot be read; fid is open only on MF_OK. */
#define H5_SEAL_SIZE 512
mf_status h5_commit_sealed(hid_t fid, const char *tmp, const char *final, mf_err *e);
mf_status h5_open_sealed(const char *path, hid_t *fid, int *bad_seal, mf_err *e);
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

/* ---- checked datasets and record hashes ------------------------------------------------- */

#define H5_HASH_SEED 0xcbf29ce484222325ULL /* start value of a record hash */
/* Mix n bytes (and n itself) into the 64-bit record hash h: word-wise FNV-style.  Not
 * cryptographic: it detects damage, not forgery. */
uint64_t h5_hash_mix(uint64_t h, const void *p, size_t n);

/* A dataset [n] (rank 1) or [n][m] (rank 2) of esize-byte elements, chunked (about 1 MiB per
 * chunk) with Fletcher32; an empty one is written without chunks. */
mf_status h5_put_checked(hid_t loc, const char *name, hid_t type, size_t esize, size_t n, size_t m, int rank,
                         const void *data, const char *units, mf_err *e);
/* The extent of a rank-`rank` dataset (dims[1] = 1 for rank 1), checked to be physically
 * present: dims[0] * dims[1] * esize bytes no more than the dataset's storage in the file, so
 * a count read from a damaged or crafted file never sizes an allocation beyond the file.
 * MF_EIO with a message naming the dataset otherwise. */
mf_status h5_extent(hid_t loc, const char *name, int rank, size_t esize, size_t dims[2], mf_err *e);
/* Read a dataset written by h5_put_checked whose shape must be [n] or [n][m] (MF_EIO naming the
 * dataset on a wrong shape; on a Fletcher32 mismatch or truncated data MF_EIO with a message
 * that says so). */
mf_status h5_get_checked(hid_t loc, const char *name, hid_t type, size_t n, size_t m, int rank, void *data, mf_err *e);
/* A 64-bit hash as a 16-digit hex string attribute of loc itself. */
mf_status h5_attr_put_hex(hid_t loc, const char *name, unsigned long long v, mf_err *e);
mf_status h5_attr_get_hex(hid_t loc, const char *name, unsigned long long *v, mf_err *e);

#endif
