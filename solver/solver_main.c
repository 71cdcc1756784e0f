/* solver_main.c - mpsfem-solver: model file -> run directory (the coupled time loop).
 * Exit codes: 0 ok, 1 numerical failure, 2 bad input or usage, 3 I/O, 4 interrupted, 5 memory. */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>

#include "model.h"
#include "run.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: mpsfem-solver MODEL.h5 -o RUNDIR [--set section.key=value]... [--threads N] [--quiet]\n"
            "\n"
            "Runs the scene of a model file (from mpsfem-pre) to its end time.  --set overrides the\n"
            "run-time keys of the spec (time.*, mps.ppe_*; see cases/README.md).  Writes RUNDIR/spec.txt,\n"
            "RUNDIR/probes.h5, RUNDIR/snap/snap_NNNNNN.h5 and RUNDIR/summary.txt.  Progress on stderr.\n"
            "Exit codes: 0 ok, 1 numerical failure, 2 bad input or usage, 3 I/O failure,\n"
            "4 interrupted (checkpoint written), 5 out of memory.\n");
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"output", required_argument, 0, 'o'}, {"set", required_argument, 0, 's'},
                                         {"threads", required_argument, 0, 't'}, {"quiet", no_argument, 0, 'q'},
                                         {"help", no_argument, 0, 'h'},          {"version", no_argument, 0, 'V'},
                                         {0, 0, 0, 0}};
    run_opts o = {0};
    o.sets = calloc((size_t)argc + 1, sizeof *o.sets);
    if (!o.sets)
        return 5;
    int ch;
    while ((ch = getopt_long(argc, argv, "o:s:t:qhV", opts, NULL)) != -1) {
        switch (ch) {
        case 'o': o.rundir = optarg; break;
        case 's': o.sets[o.nset++] = optarg; break;
        case 't': {
            char *end;
            long n = strtol(optarg, &end, 10);
            if (*end || n < 1 || n > 1024) {
                fprintf(stderr, "mpsfem-solver: error: --threads expects a whole number from 1 to 1024, got '%s'\n", optarg);
                free(o.sets);
                return 2;
            }
            o.threads = (int)n;
            break;
        }
        case 'q': o.quiet = 1; break;
        case 'h': usage(stdout); free(o.sets); return 0;
        case 'V': printf("mpsfem-solver %s (model schema %d)\n", MPSFEM_VERSION, MODEL_SCHEMA_VERSION); free(o.sets); return 0;
        default: usage(stderr); free(o.sets); return 2;
        }
    }
    if (optind != argc - 1 || !o.rundir) {
        fprintf(stderr, "mpsfem-solver: error: expected one model file and -o RUNDIR\n");
        usage(stderr);
        free(o.sets);
        return 2;
    }
    o.model = argv[optind];
    mf_err e;
    mf_err_clear(&e);
    run_solver(&o, &e);
    mf_err_print(&e, "mpsfem-solver");
    free(o.sets);
    return mf_err_exit_code(&e);
}
