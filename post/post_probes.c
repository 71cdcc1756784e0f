/* post_probes.c - probe history -> CSV.  See post_probes.h. */
#define _POSIX_C_SOURCE 200809L
#include "post_probes.h"

#include <stdio.h>
#include <string.h>

#include "post_io.h"

mf_status post_probes_csv(const char *path, const runio_probes *p, mf_err *e)
{
    post_file pf;
    MF_CHECK(e, post_file_open(&pf, path, e));
    post_file_printf(&pf, "time_s");
    for (int j = 0; j < p->nprobe; j++) {
        const char *u = runio_probe_units(p->type[j]);
        post_file_printf(&pf, ",%s_%s", p->name[j], u ? u : "unknown");
    }
    post_file_printf(&pf, "\n");
    for (int k = 0; k < p->n; k++) {
        post_file_printf(&pf, "%.9g", p->time[k]);
        const double *v = p->val + (size_t)k * (size_t)p->nprobe;
        for (int j = 0; j < p->nprobe; j++)
            post_file_printf(&pf, ",%.9g", v[j]);
        post_file_printf(&pf, "\n");
    }
    MF_CHECK(e, post_file_commit(&pf, e));
    return MF_OK;
}

mf_status post_probes_run(const char *rundir, const char *out, int *nrows, int *nprobe, char *outpath, mf_err *e)
{
    char in[POST_PATH_MAX], dflt[POST_PATH_MAX];
    if (snprintf(in, sizeof in, "%s/probes.h5", rundir) >= (int)sizeof in ||
        snprintf(dflt, sizeof dflt, "%s/probes.csv", rundir) >= (int)sizeof dflt)
        return MF_ERR(e, MF_EIO, "run folder name too long: %.200s...", rundir);
    if (!out)
        out = dflt;
    runio_probes p;
    MF_CHECK(e, runio_read_probes(in, &p, e));
    mf_status st = post_probes_csv(out, &p, e);
    if (nrows)
        *nrows = p.n;
    if (nprobe)
        *nprobe = p.nprobe;
    if (outpath)
        snprintf(outpath, POST_PATH_MAX, "%s", out);
    runio_probes_release(&p);
    return st ? mf_err_frame(e, __FILE__, __LINE__, __func__) : MF_OK;
}
