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

/* The image of an open in-memory file (malloc'd); fid is closed. */
static mf_status image(hid_t fid, const char *final, void **img, size_t *n, mf_err *e)
{
    ssize_t size = H5Fflush(fid, H5F_SCOPE_GLOBAL) < 0 ? -1 : H5Fget_file_image(fid, NULL, 0);
    *img = size > 0 ? malloc((size_t)size) : NULL;
    if (!*img || H5Fget_file_image(fid, *img, (size_t)size) != size) {
        free(*img);
        *img = NULL;
        H5Fclose(fid);
        return MF_ERR(e, MF_ENOMEM, "out of memory building %s (%zd bytes)", final, size);
    }
    H5Fclose(fid);
    *n = (size_t)size;
    return MF_OK;
}

mf_status h5_commit(hid_t fid, const char *tmp, const char *final, mf_err *e)
{
    void *img;
    size_t n;
    MF_CHECK(e, image(fid, final, &img, &n, e));
    mf_status st = write_atomic(tmp, final, img, n, e);
    free(img);
    return st;
}

/* The seal: the user block's text, "mpsfem-seal 1\nbytes N\nhash H\n" (N: the bytes after
 * the user block, H: h5_hash_mix of them, 16 hex digits), zero-padded to H5_SEAL_SIZE. */
static void seal_text(const unsigned char *img, size_t n, char out[H5_SEAL_SIZE])
{
    memset(out, 0, H5_SEAL_SIZE);
    snprintf(out, H5_SEAL_SIZE, "mpsfem-seal 1\nbytes %zu\nhash %016llx\n", n,
             (unsigned long long)h5_hash_mix(H5_HASH_SEED, img, n));
}

/* HDF5 addresses are relative to the superblock, which HDF5 looks for at 0, 512, 1024 ...:
 * an image written after a 512-byte user block opens as it is (h5jam does the same). */
mf_status h5_commit_sealed(hid_t fid, const char *tmp, const char *final, mf_err *e)
{
    unsigned char *img;
    size_t n;
    MF_CHECK(e, image(fid, final, (void **)&img, &n, e));
    unsigned char *out = malloc(H5_SEAL_SIZE + n);
    if (!out) {
        free(img);
        return MF_ERR(e, MF_ENOMEM, "out of memory building %s (%zu bytes)", final, n);
    }
    seal_text(img, n, (char *)out);
    memcpy(out + H5_SEAL_SIZE, img, n);
    free(img);
    mf_status st = write_atomic(tmp, final, out, H5_SEAL_SIZE + n, e);
    free(out);
    return st;
}

mf_status h5_open_sealed(const char *path, hid_t *fid, int *bad_seal, mf_err *e)
{
    *fid = -1;
    *bad_seal = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return MF_ERR(e, MF_EIO, "cannot read %s: %s", path, strerror(errno));
    unsigned char *img = NULL;
    size_t n = 0, cap = 0;
    int err = 0;
    for (;;) {
        if (n == cap) {
            size_t nc = cap ? 2 * cap : 1 << 16;
            unsigned char *b = nc > cap ? realloc(img, nc) : NULL;
            if (!b) {
                err = ENOMEM;
                break;
            }
            img = b, cap = nc;
        }
        size_t r = fread(img + n, 1, cap - n, f);
        n += r;
        if (r == 0) {
            err = ferror(f) ? EIO : 0;
            break;
        }
    }
    fclose(f);
    mf_status st = MF_OK;
    char seal[H5_SEAL_SIZE];
    if (err)
        st = MF_ERR(e, err == ENOMEM ? MF_ENOMEM : MF_EIO, "cannot read %s: %s", path, strerror(err));
    else if (n < H5_SEAL_SIZE || memcmp(img, "mpsfem-seal ", 12)) {
        *bad_seal = 2;
        st = MF_ERR(e, MF_EINPUT, "no seal in its first %d bytes", H5_SEAL_SIZE);
    } else {
        seal_text(img + H5_SEAL_SIZE, n - H5_SEAL_SIZE, seal);
        if (memcmp(seal, img, H5_SEAL_SIZE)) {
            *bad_seal = 1;
            char stored[64];
            size_t k = 0;
            for (; k + 1 < sizeof stored && img[k] && k < 60; k++)
                stored[k] = img[k] == '\n' ? ' ' : (img[k] < 32 || img[k] > 126 ? '?' : (char)img[k]);
            while (k > 0 && stored[k - 1] == ' ')
                k--;
            stored[k] = '\0';
            st = MF_ERR(e, MF_EINPUT, "file seal: stored \"%s\", computed hash %016llx over %zu bytes", stored,
                        (unsigned long long)h5_hash_mix(H5_HASH_SEED, img + H5_SEAL_SIZE, n - H5_SEAL_SIZE),
                        n - H5_SEAL_SIZE);
        }
    }
    if (!st) { /* HDF5 parses only the bytes the seal verified (its own copy of them) */
        *fid = H5LTopen_file_image(img + H5_SEAL_SIZE, n - H5_SEAL_SIZE, 0);
        if (*fid < 0)
            st = MF_ERR(e, MF_EINPUT, "HDF5 cannot open the sealed image of %s", path);
    }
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
    hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
    hsize_t storage = ds < 0 ? 0 : H5Dget_storage_size(ds);
    if (ds >= 0)
        H5Dclose(ds);
    if (size > storage) /* a damaged type size: never allocate beyond what the file holds */
        return MF_ERR(e, MF_EIO, "string dataset %s claims %zu bytes, the file holds %llu", name, size,
                      (unsigned long long)storage);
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
    if (sz > (1u << 20)) /* attributes here are names and hashes: a longer one is damage */
        return MF_ERR(e, MF_EIO, "string attribute %s of %s claims %zu bytes", name, obj, sz);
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

/* ---- checked datasets and record hashes ------------------------------------------------ */

uint64_t h5_hash_mix(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    uint64_t len = n;
    for (int i = 0; i < 8; i++) {
        h ^= (len >> (8 * i)) & 0xff;
        h *= 0x100000001b3ULL;
    }
    while (n >= 8) {
        uint64_t w;
        memcpy(&w, b, 8);
        h ^= w;
        h *= 0x100000001b3ULL;
        h ^= h >> 29;
        b += 8;
        n -= 8;
    }
    while (n--) {
        h ^= *b++;
        h *= 0x100000001b3ULL;
    }
    return h;
}

mf_status h5_put_checked(hid_t loc, const char *name, hid_t type, size_t esize, size_t n, size_t m, int rank,
                         const void *data, const char *units, mf_err *e)
{
    hsize_t dims[2] = {n, m};
    hid_t sp = H5Screate_simple(rank, dims, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE), ds = -1;
    mf_status st = sp < 0 || dcpl < 0 ? MF_ERR(e, MF_EIO, "HDF5: cannot make the dataspace of %s", name) : MF_OK;
    if (!st && n * (rank == 2 ? m : 1) > 0) {
        size_t row = esize * (rank == 2 ? m : 1);
        hsize_t rows = (hsize_t)((1u << 20) / row);
        rows = rows < 1 ? 1 : rows > n ? n : rows;
        hsize_t chunk[2] = {rows, m};
        if (H5Pset_chunk(dcpl, rank, chunk) < 0 || H5Pset_fletcher32(dcpl) < 0)
            st = MF_ERR(e, MF_EIO, "HDF5: cannot set chunking and Fletcher32 on %s", name);
    }
    if (!st && (ds = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT)) < 0)
        st = MF_ERR(e, MF_EIO, "cannot create dataset %s (disk full?)", name);
    if (!st && n * (rank == 2 ? m : 1) > 0 && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        st = MF_ERR(e, MF_EIO, "cannot write dataset %s (%zu values; disk full?)", name, n * (rank == 2 ? m : 1));
    if (ds >= 0)
        H5Dclose(ds);
    if (!st && units && H5LTset_attribute_string(loc, name, "units", units) < 0)
        st = MF_ERR(e, MF_EIO, "cannot write the units of %s", name);
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (sp >= 0)
        H5Sclose(sp);
    return st;
}

/* Shape of an open dataset; MF_EIO unless rank matches and the data fits in its storage. */
static mf_status extent_of(hid_t ds, const char *name, int want_rank, size_t esize, size_t dims[2], mf_err *e)
{
    hid_t sp = H5Dget_space(ds);
    int rank = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
    hsize_t d[2] = {0, 1};
    int ok = rank == want_rank && (rank == 1 || rank == 2) && H5Sget_simple_extent_dims(sp, d, NULL) >= 0;
    if (sp >= 0)
        H5Sclose(sp);
    if (!ok)
        return MF_ERR(e, MF_EIO, "dataset %s has rank %d, expected %d", name, rank, want_rank);
    if (rank == 1)
        d[1] = 1;
    /* bytes the extent claims, without overflow: beyond the storage, the counts are damage */
    hsize_t storage = H5Dget_storage_size(ds);
    if (d[0] && d[1] && (esize == 0 || d[1] > storage / esize || d[0] > storage / (esize * d[1])))
        return MF_ERR(e, MF_EIO, "dataset %s claims %llu x %llu values, more than its %llu bytes in the file hold",
                      name, (unsigned long long)d[0], (unsigned long long)d[1], (unsigned long long)storage);
    dims[0] = (size_t)d[0];
    dims[1] = (size_t)d[1];
    return MF_OK;
}

mf_status h5_extent(hid_t loc, const char *name, int rank, size_t esize, size_t dims[2], mf_err *e)
{
    hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
    if (ds < 0)
        return MF_ERR(e, MF_EIO, "missing dataset %s", name);
    mf_status st = extent_of(ds, name, rank, esize, dims, e);
    H5Dclose(ds);
    return st;
}

mf_status h5_get_checked(hid_t loc, const char *name, hid_t type, size_t n, size_t m, int rank, void *data, mf_err *e)
{
    hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
    if (ds < 0)
        return MF_ERR(e, MF_EIO, "missing dataset %s", name);
    size_t dims[2], want = rank == 2 ? m : 1;
    mf_status st = extent_of(ds, name, rank, H5Tget_size(type), dims, e);
    if (!st && (dims[0] != n || dims[1] != want))
        st = MF_ERR(e, MF_EIO, "dataset %s has the wrong shape (%zu x %zu, expected %zu x %zu)", name, dims[0], dims[1], n,
                    want);
    else if (!st && n * want > 0 && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        st = MF_ERR(e, MF_EIO, "cannot read dataset %s (Fletcher32 checksum mismatch or truncated data)", name);
    H5Dclose(ds);
    return st;
}

mf_status h5_attr_put_hex(hid_t loc, const char *name, unsigned long long v, mf_err *e)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%016llx", v);
    return h5_attr_put_string(loc, ".", name, buf, e);
}

mf_status h5_attr_get_hex(hid_t loc, const char *name, unsigned long long *v, mf_err *e)
{
    char buf[32], *end;
    MF_CHECK(e, h5_attr_get_string(loc, ".", name, buf, sizeof buf, e));
    errno = 0;
    *v = strtoull(buf, &end, 16);
    if (errno || *end || end == buf) { /* quoted printable only: the message stays one line (found by fuzz_ckpt) */
        for (char *c = buf; *c; c++)
            *c = *c >= ' ' && *c <= '~' ? *c : '?';
        return MF_ERR(e, MF_EIO, "attribute %s is not a hex hash: '%s'", name, buf);
    }
    return MF_OK;
}
