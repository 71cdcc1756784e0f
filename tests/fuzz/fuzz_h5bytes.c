/* fuzz_h5bytes.c - byte-level libFuzzer harness: the input is an HDF5 file (seeds: a real
 * model and a real checkpoint, tests/fuzz/make_h5_seeds.sh) given to both model_read()
 * (common/model.c) and ckpt_read() (solver/ckpt.c).  Most mutants exercise libhdf5's own
 * parser (not ours; HDF5 1.10 has known crashes on malformed files) or are refused by the
 * Fletcher32 checksums and the record hash; fuzz_model.c and fuzz_ckpt.c build hostile
 * files structurally instead.  This one checks what holds for any bytes: a clean status
 * (MF_OK, MF_EINPUT or MF_EIO) with a one-line message, no HDF5 identifier left open, a
 * consistent model when one is returned, no allocation beyond 256 MiB (fuzzlib.c). */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ckpt.h"
#include "fuzzlib.h"
#include "model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
const char *__lsan_default_suppressions(void);

/* libhdf5 1.10 leaks a few blocks on some malformed files (the first found: 56 bytes
 * allocated inside H5Fopen's error path, no frame of ours: libhdf5 has no frame pointers);
 * they are its own and reported at exit, so they are suppressed here, in this harness only.
 * Leaks of our readers through HDF5 (a variable-length string never freed) are caught by
 * fuzz_model and fuzz_ckpt, which suppress nothing. */
const char *__lsan_default_suppressions(void)
{
    return "leak:libhdf5_serial.so\n";
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[256];
    if (!path[0]) {
        const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
        snprintf(path, sizeof path, "%s/mpsfem-fuzz-bytes-%ld.h5", dir, (long)getpid());
    }
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0)
        return 0;
    int ok = write(fd, data, size) == (ssize_t)size;
    close(fd);
    if (!ok)
        return 0;
    mf_model m;
    mf_err e;
    mf_err_clear(&e);
    mf_status st = model_read(&m, path, &e);
    fz_check_err(st, &e, 1u << MF_OK | 1u << MF_EINPUT | 1u << MF_EIO, "model_read");
    FZ_ASSERT(fz_h5_open_ids() == 0, "model_read left %ld HDF5 identifiers open (%s)", fz_h5_open_ids(), e.msg);
    if (st == MF_OK)
        fz_check_model(&m);
    model_release(&m);
    ckpt_data d;
    mf_err_clear(&e);
    st = ckpt_read(path, &d, &e);
    fz_check_err(st, &e, 1u << MF_OK | 1u << MF_EINPUT | 1u << MF_EIO, "ckpt_read");
    FZ_ASSERT(fz_h5_open_ids() == 0, "ckpt_read left %ld HDF5 identifiers open (%s)", fz_h5_open_ids(), e.msg);
    if (st == MF_OK)
        FZ_ASSERT(d.np >= 0 && d.x && d.type && d.pid && d.spec, "ckpt_read returned %d particles without arrays", d.np);
    ckpt_data_release(&d);
    unlink(path);
    return 0;
}
