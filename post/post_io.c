/* post_io.c - atomic output files and folders for mpsfem-post.  See post_io.h. */
#define _POSIX_C_SOURCE 200809L
#include "post_io.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

mf_status post_file_open(post_file *pf, const char *final, mf_err *e)
{
    memset(pf, 0, sizeof *pf);
    if (snprintf(pf->final, sizeof pf->final, "%s", final) >= (int)sizeof pf->final)
        return MF_ERR(e, MF_EIO, "output path too long: %.200s...", final);
    snprintf(pf->tmp, sizeof pf->tmp, "%s.tmp%ld", final, (long)getpid());
    pf->f = fopen(pf->tmp, "wb");
    if (!pf->f)
        return MF_ERR(e, MF_EIO, "cannot create %s: %s", pf->tmp, strerror(errno));
    return MF_OK;
}

void post_file_write(post_file *pf, const void *data, size_t n)
{
    if (pf->err || !n)
        return;
    if (fwrite(data, 1, n, pf->f) != n)
        pf->err = errno ? errno : EIO;
    else
        pf->bytes += n;
}

void post_file_printf(post_file *pf, const char *fmt, ...)
{
    if (pf->err)
        return;
    va_list ap;
    va_start(ap, fmt);
    int r = vfprintf(pf->f, fmt, ap);
    va_end(ap);
    if (r < 0)
        pf->err = errno ? errno : EIO;
    else
        pf->bytes += (unsigned long long)r;
}

void post_file_abandon(post_file *pf)
{
    if (pf->f)
        fclose(pf->f);
    pf->f = NULL;
    unlink(pf->tmp);
}

mf_status post_file_commit(post_file *pf, mf_err *e)
{
    int err = pf->err;
    if (!err && fflush(pf->f))
        err = errno;
    if (!err && fsync(fileno(pf->f)))
        err = errno;
    if (fclose(pf->f) && !err)
        err = errno;
    pf->f = NULL;
    if (!err && rename(pf->tmp, pf->final))
        err = errno;
    if (err) {
        unlink(pf->tmp);
        return MF_ERR(e, MF_EIO, "cannot write %s: %s", pf->final, strerror(err));
    }
    return MF_OK;
}

mf_status post_mkdirs(const char *dir, mf_err *e)
{
    char buf[POST_PATH_MAX];
    if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf)
        return MF_ERR(e, MF_EIO, "output folder name too long: %.200s...", dir);
    for (char *c = buf + 1;; c++) {
        if (*c && *c != '/')
            continue;
        char keep = *c;
        *c = '\0';
        struct stat sb;
        if (mkdir(buf, 0777) && errno != EEXIST)
            return MF_ERR(e, MF_EIO, "cannot create folder %s: %s", buf, strerror(errno));
        if (stat(buf, &sb) || !S_ISDIR(sb.st_mode))
            return MF_ERR(e, MF_EIO, "cannot create folder %s: a file of that name is in the way", buf);
        *c = keep;
        if (!keep)
            break;
    }
    return MF_OK;
}
