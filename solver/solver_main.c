/* solver_main.c - mpsfem-solver: model file -> run directory (the coupled time loop), or
 * --resume RUNDIR: continue a run from its newest valid checkpoint.
 * Exit codes: 0 ok, 1 numerical failure, 2 bad input or usage, 3 I/O, 4 interrupted, 5 memory. */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "run.h"

static volatile sig_atomic_t stop_signal; /* the only global: set by the handler, read by the run loop */

static void on_signal(int sig)
{
    stop_signal = sig;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: mpsfem-solver MODEL.h5 -o RUNDIR [--set section.key=value]... [--threads N] [--quiet]\n"
            "       mpsfem-solver --resume RUNDIR [--set time.end=T]... [--threads N] [--quiet]\n"
            "\n"
            "Runs the scene of a model file (from mpsfem-pre) to its end time.  --set overrides the\n"
            "run-time keys of the spec (time.*, mps.ppe_*; see cases/README.md).  Writes RUNDIR/spec.txt,\n"
            "RUNDIR/probes.h5, RUNDIR/snap/snap_NNNNNN.h5, RUNDIR/summary.txt and checkpoints\n"
            "RUNDIR/ckpt/ckpt_NNNNNNNNN.h5 (time.checkpoint_steps / _seconds / _keep).  Progress on stderr.\n"
            "--resume continues the run in RUNDIR from its newest valid checkpoint, bitwise as if it had\n"
            "not stopped (model and spec come from the checkpoint and RUNDIR/spec.txt; only time.end and\n"
            "time.checkpoint_* may be changed).  SIGINT/SIGTERM: the current step is finished, a\n"
            "checkpoint written, and the solver exits with code 4.\n"
            "Exit codes: 0 ok, 1 numerical failure, 2 bad input or usage, 3 I/O failure,\n"
            "4 interrupted (checkpoint written), 5 out of memory.\n");
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"output", required_argument, 0, 'o'}, {"set", required_argument, 0, 's'},
                                         {"threads", required_argument, 0, 't'}, {"quiet", no_argument, 0, 'q'},
                                         {"resume", required_argument, 0, 'r'},  {"help", no_argument, 0, 'h'},
                                         {"version", no_argument, 0, 'V'},       {0, 0, 0, 0}};
    run_opts o = {0};
    o.sets = calloc((size_t)argc + 1, sizeof *o.sets);
    if (!o.sets)
        return 5;
    const char *resume = NULL;
    int ch;
    while ((ch = getopt_long(argc, argv, "o:s:t:qhV", opts, NULL)) != -1) {
        switch (ch) {
        case 'o': o.rundir = optarg; break;
        case 's': o.sets[o.nset++] = optarg; break;
        case 'r': resume = optarg; break;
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
    if (resume) {
        if (optind != argc || o.rundir) {
            fprintf(stderr, "mpsfem-solver: error: --resume RUNDIR takes no model file and no -o (both come from the "
                            "run's checkpoint)\n");
            usage(stderr);
            free(o.sets);
            return 2;
        }
        o.rundir = resume;
        o.resume = 1;
    } else if (optind != argc - 1 || !o.rundir) {
        fprintf(stderr, "mpsfem-solver: error: expected one model file and -o RUNDIR (or --resume RUNDIR)\n");
        usage(stderr);
        free(o.sets);
        return 2;
    } else
        o.model = argv[optind];

    /* SIGINT/SIGTERM: finish the step, checkpoint, exit 4; a second one stops at once
     * (SA_RESETHAND).  SIGXFSZ ignored: a file-size limit makes write() fail with EFBIG,
     * reported like a full disk, instead of killing the process mid-checkpoint. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART | SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGXFSZ, SIG_IGN);
    o.stop = &stop_signal;

    mf_err e;
    mf_err_clear(&e);
    run_report rep;
    run_solver(&o, &rep, &e);
    if (e.code == MF_EINTR)
        fprintf(stderr, "mpsfem-solver: %s\nmpsfem-solver: resume with: %s --resume %s\n", e.msg, argv[0], o.rundir);
    else {
        mf_err_print(&e, "mpsfem-solver");
        if (e.code != MF_OK && e.code != MF_EINPUT && rep.ckpt[0])
            fprintf(stderr, "mpsfem-solver: note: last good checkpoint %s; resume with: %s --resume %s\n", rep.ckpt,
                    argv[0], o.rundir);
    }
    free(o.sets);
    return mf_err_exit_code(&e);
}
