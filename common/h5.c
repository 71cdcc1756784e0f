/* h5.c - HDF5 helpers and atomic commit.  See h5.h. */
#define _POSIX_C_SOURCE 200809L
#include "h5.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void h5_quiet(void)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static int fsync_path(const char *path, int dir)
{
    int fd = open(path, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0)
        return -1;
    int r = fsync(fd);
    close(fd);
    return r;
}

/* Files are built in memory (HDF5's core driver, no backing store) and only committed to
 * disk by h5_commit() with plain write(), fsync() and rename(): every disk failure (full
 * disk, file-size limit, EIO) is then an ordinary write() error, nothing half-written ever
 * carries the final name, and HDF5 never holds an open file whose flush failed (HDF5 1.10
 * crashes at exit in that state).  The cost is memory of about the file's size. */
mf_status h5_create_tmp(const char *final, char *tmp, size_t ntmp, hid_t *fid, mf_err *e)
{
    snprintf(tmp, ntmp, "%s.tmp%ld", final, (long)getpid());
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0 || H5Pset_fapl_core(fapl, 1 << 20, 0) < 0) {
        if (fapl >= 0)
            H5Pclose(fapl);
        return MF_ERR(e, MF_ENOMEM, "HDF5: cannot set up an in-memory file for %s", final);
    }
    *fid = H5Fcreate(final, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (*fid < 0)
        return MF_ERR(e, MF_ENOMEM, "HDF5: cannot create the in-memory image of %s", final);
    return MF_OK;
}

void h5_abandon(hid_t fid, const char *tmp)
{
    if (fid >= 0)
        H5Fclose(fid);
    unlink(tmp); /* nothing is on disk before h5_commit(); remove a stale one all the same */
}

/* Write n bytes to tmp, fsync, rename to final, fsync the folder; on failure remove tmp. */
static mf_status write_atomic(const char *tmp, const char *final, const void *buf, size_t n, mf_err *e)
{
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd < 0)
        return MF_ERR(e, MF_EIO, "cannot write %s: cannot create %s: %s", final, tmp, strerror(errno));
    const char *p = buf;
    int err = 0;
    while (n > 0 && !err) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            err = w < 0 ? errno : ENOSPC;
        else
            p += w, n -= (size_t)w;
    }
    if (!err && fsync(fd))
        err = errno;
    if (close(fd) && !err)
        err = errno;
    if (!err && rename(tmp, final))
        err = errno;
    if (err) {
        unlink(tmp);
        return MF_ERR(e, MF_EIO, "cannot write %s: %s%s", final, strerror(err),
                      err == ENOSPC || err == EFBIG ? " (disk full or file-size limit)" : "");
    }
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", final);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    fsync_path(dir, 1); /* best effort: some file systems refuse directory fsync */
    return MF_OK;
}

mf_status h5_commit(hid_t fid, const char *tmp, const char *final, mf_err *e)
{
    ssize_t size = H5Fflush(fid, H5F_SCOPE_GLOBAL) < 0 ? -1 : H5Fget_file_image(fid, NULL, 0);
    void *img = size > 0 ? malloc((size_t)size) : NULL;
    if (!img || H5Fget_file_image(fid, img, (size_t)size) != size) {
        free(img);
        H5Fclose(fid);
        return MF_ERR(e, MF_ENOMEM, "out of memory building %s (%zd bytes)", final, size);
    }
    H5Fclose(fid);
    mf_status st = write_atomic(tmp, final, img, (size_t)size, e);
    free(img);
    return st;
}

mf_status h5_open_ro(const char *path, hid_t *fid, mf_err *e)
{
    if (access(path, R_OK))
        return MF_ERR(e, MF_EIO, "cannot read %s: %s", path, strerror(errno));
    *fid = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (*fid < 0)
        return MF_ERR(e, MF_EIO, "%s is not a readable HDF5 file (truncated or corrupt?)", path);
    return MF_OK;
}

mf_status h5_group(hid_t loc, const char *name, hid_t *gid, mf_err *e)
{
    *gid = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (*gid < 0)
        return MF_ERR(e, MF_EIO, "cannot create HDF5 group %s", name);
    return MF_OK;
}

static mf_status put(hid_t loc, const char *name, size_t n, size_t m, hid_t type, const void *data,
                     const char *units, mf_err *e)
{
    hsize_t dims[2] = {n, m};
    if (H5LTmake_dataset(loc, name, m ? 2 : 1, dims, type, data) < 0)
        return MF_ERR(e, MF_EIO, "cannot write dataset %s (%zu values)", name, n * (m ? m : 1));
    if (units && H5LTset_attribute_string(loc, name, "units", units) < 0)
        return MF_ERR(e, MF_EIO, "cannot write units of dataset %s", name);
    return MF_OK;
}

mf_status h5_put_double(hid_t loc, const char *name, size_t n, size_t m, const double *data, const char *units, mf_err *e)
{
    return put(loc, name, n, m, H5T_NATIVE_DOUBLE, data, units, e);
}

mf_status h5_put_int(hid_t loc, const char *name, size_t n, size_t m, const int *data, const char *units, mf_err *e)
{
    return put(loc, name, n, m, H5T_NATIVE_INT, data, units, e);
}

mf_status h5_put_char(hid_t loc, const char *name, size_t n, const signed char *data, const char *units, mf_err *e)
{
    return put(loc, name, n, 0, H5T_NATIVE_SCHAR, data, units, e);
}

mf_status h5_put_string(hid_t loc, const char *name, const char *text, mf_err *e)
{
    if (H5LTmake_dataset_string(loc, name, text) < 0)
        return MF_ERR(e, MF_EIO, "cannot write string dataset %s", name);
    return MF_OK;
}

mf_status h5_len(hid_t loc, const char *name, size_t *n, mf_err *e)
{
    int rank;
    if (H5LTfind_dataset(loc, name) <= 0 || H5LTget_dataset_ndims(loc, name, &rank) < 0 || rank > 4)
        return MF_ERR(e, MF_EIO, "missing dataset %s", name);
    hsize_t dims[4] = {1, 1, 1, 1};
    if (H5LTget_dataset_info(loc, name, dims, NULL, NULL) < 0)
        return MF_ERR(e, MF_EIO, "cannot read the shape of dataset %s", name);
    *n = 1;
    for (int i = 0; i < rank; i++)
        *n *= (size_t)dims[i];
    return MF_OK;
}

static mf_status get(hid_t loc, const char *name, size_t n, size_t m, hid_t type, void *data, mf_err *e)
{
    size_t len;
    MF_CHECK(e, h5_len(loc, name, &len, e));
    size_t want = n * (m ? m : 1);
    if (len != want)
        return MF_ERR(e, MF_EIO, "dataset %s has %zu values, expected %zu", name, len, want);
    if (want && H5LTread_dataset(loc, name, type, data) < 0)
        return MF_ERR(e, MF_EIO, "cannot read dataset %s", name);
    return MF_OK;
}

mf_status h5_get_double(hid_t loc, const char *name, size_t n, size_t m, double *data, mf_err *e)
{
    return get(loc, name, n, m, H5T_NATIVE_DOUBLE, data, e);
}

mf_status h5_get_int(hid_t loc, const char *name, size_t n, size_t m, int *data, mf_err *e)
{
    return get(loc, name, n, m, H5T_NATIVE_INT, data, e);
}

mf_status h5_get_char(hid_t loc, const char *name, size_t n, signed char *data, mf_err *e)
{
    return get(loc, name, n, 0, H5T_NATIVE_SCHAR, data, e);
}

/* 1 when attribute name of obj (attr = 1) or dataset name (attr = 0) holds one fixed-length
 * string: H5LT would write a pointer for a variable-length one, and every element of an
 * array of strings into a buffer sized for one. */
static int one_fixed_string(hid_t loc, const char *obj, const char *name, int attr)
{
    hid_t o = attr ? H5Aopen_by_name(loc, obj, name, H5P_DEFAULT, H5P_DEFAULT) : H5Dopen2(loc, name, H5P_DEFAULT);
    if (o < 0)
        return 0;
    hid_t t = attr ? H5Aget_type(o) : H5Dget_type(o), sp = attr ? H5Aget_space(o) : H5Dget_space(o);
    int ok = t >= 0 && sp >= 0 && H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) == 0 &&
             H5Sget_simple_extent_npoints(sp) == 1;
    if (t >= 0)
        H5Tclose(t);
    if (sp >= 0)
        H5Sclose(sp);
    if (attr)
        H5Aclose(o);
    else
        H5Dclose(o);
    return ok;
}

mf_status h5_get_string(hid_t loc, const char *name, char **text, mf_err *e)
{
    H5T_class_t cls;
    size_t size;
    hsize_t dims[1];
    if (H5LTfind_dataset(loc, name) <= 0 || H5LTget_dataset_info(loc, name, dims, &cls, &size) < 0 || cls != H5T_STRING ||
        !one_fixed_string(loc, ".", name, 0))
        return MF_ERR(e, MF_EIO, "missing string dataset %s", name);
    *text = calloc(size + 1, 1);
    if (!*text)
        return MF_ERR(e, MF_ENOMEM, "out of memory reading %s", name);
    if (H5LTread_dataset_string(loc, name, *text) < 0) {
        mf_free(text);
        return MF_ERR(e, MF_EIO, "cannot read string dataset %s", name);
    }
    return MF_OK;
}

mf_status h5_attr_put_double(hid_t loc, const char *obj, const char *name, const double *v, size_t n, mf_err *e)
{
    if (H5LTset_attribute_double(loc, obj, name, v, n) < 0)
        return MF_ERR(e, MF_EIO, "cannot write attribute %s of %s", name, obj);
    return MF_OK;
}

mf_status h5_attr_put_int(hid_t loc, const char *obj, const char *name, const int *v, size_t n, mf_err *e)
{
    if (H5LTset_attribute_int(loc, obj, name, v, n) < 0)
        return MF_ERR(e, MF_EIO, "cannot write attribute %s of %s", name, obj);
    return MF_OK;
}

mf_status h5_attr_put_string(hid_t loc, const char *obj, const char *name, const char *v, mf_err *e)
{
    if (H5LTset_attribute_string(loc, obj, name, v) < 0)
        return MF_ERR(e, MF_EIO, "cannot write attribute %s of %s", name, obj);
    return MF_OK;
}

static mf_status attr_check(hid_t loc, const char *obj, const char *name, size_t n, mf_err *e)
{
    int rank;
    hsize_t dims[4] = {0};
    H5T_class_t cls;
    size_t sz;
    if (H5LTget_attribute_ndims(loc, obj, name, &rank) < 0 || rank > 1 ||
        H5LTget_attribute_info(loc, obj, name, dims, &cls, &sz) < 0)
        return MF_ERR(e, MF_EIO, "missing attribute %s of %s", name, obj);
    size_t len = rank ? (size_t)dims[0] : 1;
    if (n && len != n)
        return MF_ERR(e, MF_EIO, "attribute %s of %s has %zu values, expected %zu", name, obj, len, n);
    return MF_OK;
}

mf_status h5_attr_get_double(hid_t loc, const char *obj, const char *name, double *v, size_t n, mf_err *e)
{
    MF_CHECK(e, attr_check(loc, obj, name, n, e));
    if (H5LTget_attribute_double(loc, obj, name, v) < 0)
        return MF_ERR(e, MF_EIO, "cannot read attribute %s of %s", name, obj);
    return MF_OK;
}

mf_status h5_attr_get_int(hid_t loc, const char *obj, const char *name, int *v, size_t n, mf_err *e)
{
    MF_CHECK(e, attr_check(loc, obj, name, n, e));
    if (H5LTget_attribute_int(loc, obj, name, v) < 0)
        return MF_ERR(e, MF_EIO, "cannot read attribute %s of %s", name, obj);
    return MF_OK;
}

mf_status h5_attr_get_string(hid_t loc, const char *obj, const char *name, char *v, size_t nv, mf_err *e)
{
    int rank;
    hsize_t dims[4] = {0};
    H5T_class_t cls;
    size_t sz;
    if (H5LTget_attribute_ndims(loc, obj, name, &rank) < 0 || rank > 1 ||
        H5LTget_attribute_info(loc, obj, name, dims, &cls, &sz) < 0 || cls != H5T_STRING ||
        !one_fixed_string(loc, obj, name, 1))
        return MF_ERR(e, MF_EIO, "missing string attribute %s of %s", name, obj);
    char *buf = calloc(sz + 1, 1);
    if (!buf)
        return MF_ERR(e, MF_ENOMEM, "out of memory");
    if (H5LTget_attribute_string(loc, obj, name, buf) < 0) {
        free(buf);
        return MF_ERR(e, MF_EIO, "cannot read attribute %s of %s", name, obj);
    }
    snprintf(v, nv, "%s", buf);
    free(buf);
    return MF_OK;
}
