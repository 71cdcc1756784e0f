/* post_io.h - output files of mpsfem-post: written under a temporary name in the target's
 * folder and renamed into place on success, so an interrupted or failed conversion never
 * leaves a half ParaView file or CSV under the final name.  Write errors (disk full, ...) are
 * remembered at the first failing call and reported by post_file_commit(). */
#ifndef MF_POST_IO_H
#define MF_POST_IO_H

#include <stdio.h>

#include "err.h"

#define POST_PATH_MAX 4096

typedef struct post_file {
    FILE *f;
    int err;                        /* errno of the first failed write, 0 if none */
    unsigned long long bytes;       /* bytes written so far */
    char final[POST_PATH_MAX];
    char tmp[POST_PATH_MAX + 32];
} post_file;

/* Open "<final>.tmp<pid>" for writing. */
mf_status post_file_open(post_file *pf, const char *final, mf_err *e);
void post_file_write(post_file *pf, const void *data, size_t n);
void post_file_printf(post_file *pf, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Flush, fsync, close and rename to the final name; on any failure the tmp file is removed. */
mf_status post_file_commit(post_file *pf, mf_err *e);
/* Close and remove the tmp file after a failure elsewhere. */
void post_file_abandon(post_file *pf);

/* mkdir -p */
mf_status post_mkdirs(const char *dir, mf_err *e);

#endif
