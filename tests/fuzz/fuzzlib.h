/* fuzzlib.h - what the libFuzzer harnesses of tests/fuzz/ share (not part of the programs).
 *
 * - FZ_ASSERT: a broken invariant aborts, so libFuzzer saves the input as a crash.
 * - fz_check_err: a failed call must have filled its mf_err with one clear line.
 * - fz: a cursor over the fuzz input.  Past its end every read returns 0, so the empty input
 *   and an input of zero bytes decode to the harness's valid file; op 0 always means "as a
 *   valid writer would do it" (see FZ_OP_* below).
 * - fz_h5_*: the structure-aware harnesses (fuzz_model.c, fuzz_ckpt.c) build an HDF5 file in
 *   memory (core driver, no backing store) through the raw HDF5 API, each attribute and
 *   dataset either as a valid writer makes it or spoilt by the input (missing, wrong type,
 *   wrong shape, hostile value, huge extent without data); fz_h5_image() writes the image to
 *   a file under /dev/shm (or $TMPDIR) for the reader under test, which takes a path.
 * - FZ_SEEDS: `build/fuzz/fuzz_X --make-seeds DIR` writes the harness's seed corpus (the
 *   structure-aware harnesses have their own input encoding, so their seeds are generated).
 */
#ifndef MF_FUZZLIB_H
#define MF_FUZZLIB_H

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

#include "err.h"

void fz_fail(const char *file, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4), noreturn));
#define FZ_ASSERT(cond, ...)                                   \
    do {                                                       \
        if (!(cond))                                           \
            fz_fail(__FILE__, __LINE__, __VA_ARGS__);          \
    } while (0)

/* st must be one of the allowed codes; a failure must carry e->code == st and a message
 * that is one non-empty line.  allowed: bit mask of (1 << MF_E...). */
void fz_check_err(mf_status st, const mf_err *e, unsigned allowed, const char *what);

/* The fields of a model returned by model_read() agree (see fuzz_model.c). */
struct mf_model;
void fz_check_model(const struct mf_model *m);

typedef struct fz {
    const uint8_t *p;
    size_t n, i;
} fz;

unsigned fz_u8(fz *c);
uint32_t fz_u32(fz *c);
uint64_t fz_u64(fz *c);
int fz_hostile_int(fz *c);       /* one of a table of hostile ints, or raw 32 bits */
double fz_hostile_double(fz *c); /* NaN, inf, 0, -0, huge, subnormal, ... or raw 64 bits */

/* ---- building an HDF5 file from the input ------------------------------------------------ */

/* The op byte read before each attribute / dataset (op % FZ_NOPS; 0 = valid). */
enum {
    FZ_OP_VALID = 0,
    FZ_OP_MISSING,  /* not written */
    FZ_OP_VALUE,    /* one element replaced by a hostile value (index and value from the input) */
    FZ_OP_COUNT,    /* wrong number of elements / rows (hostile count; extra rows without data) */
    FZ_OP_TYPE,     /* another datatype (int <-> double, string) */
    FZ_OP_RANK,     /* rank 2 for rank 1 and vice versa (same number of elements) */
    FZ_OP_STRING,   /* a string in place of numbers, or for strings: fuzz text, no NUL, var-length */
    FZ_OP_VALUES,   /* several elements hostile */
    FZ_NOPS
};

/* Count the ops that spoilt something: a file with none must be read back successfully. */
#define FZ_TRACE_MAX 512
typedef struct fz_trace { /* where each item's op byte lies (--make-seeds, --make-regress) */
    int n;
    struct {
        size_t pos;
        char name[64];
    } e[FZ_TRACE_MAX];
} fz_trace;

typedef struct fz_h5 {
    fz *c;
    int spoilt;
    fz_trace *trace; /* NULL: not traced */
} fz_h5;

/* Read the op byte of item name (0 valid, else counted in h->spoilt), traced. */
unsigned fz_h5_op(fz_h5 *h, const char *name);
/* Offset of the op byte of the nth item called name in a traced decode (exits if none). */
size_t fz_trace_pos(const fz_h5 *h, const char *name, int nth);

/* Start / finish the in-memory file.  fz_h5_image() closes fid, writes the image to a file
 * named after tag (unique per process) and returns its path (static buffer), NULL on
 * failure (the harness then skips the input). */
hid_t fz_h5_create(void);
const char *fz_h5_image(hid_t fid, const char *tag);
/* Number of HDF5 identifiers still open (files, groups, datasets, types, spaces, attributes). */
long fz_h5_open_ids(void);

/* Group (op: valid, missing, or a dataset of that name in its place); returns -1 when absent. */
hid_t fz_h5_group(fz_h5 *h, hid_t loc, const char *name);
void fz_h5_group_close(hid_t g);

/* Attributes of object loc (an open group or file). */
void fz_h5_attr_int(fz_h5 *h, hid_t loc, const char *name, const int *v, size_t n);
void fz_h5_attr_double(fz_h5 *h, hid_t loc, const char *name, const double *v, size_t n);
void fz_h5_attr_string(fz_h5 *h, hid_t loc, const char *name, const char *v);

/* Datasets [n][m] (m = 0: rank 1) of type (H5T_NATIVE_DOUBLE / INT / SCHAR / UCHAR), esize
 * bytes per element; data has n*max(m,1) elements.  chunked_f32: chunked with Fletcher32 as
 * the checkpoint writer makes them (contiguous otherwise, as H5LT does). */
void fz_h5_dataset(fz_h5 *h, hid_t loc, const char *name, hid_t type, size_t esize, size_t n, size_t m,
                   const void *data, int chunked_f32);
void fz_h5_string_dataset(fz_h5 *h, hid_t loc, const char *name, const char *text);

/* --make-seeds DIR: each harness calls this from a constructor-free main hook (see fuzz.mk);
 * writes n bytes as DIR/name. */
int fz_write_file(const char *dir, const char *name, const void *p, size_t n);

#endif
