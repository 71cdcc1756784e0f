/* solver_main.c - mpsfem-solver (placeholder until the MPS solver lands, issue 3). */
#include <stdio.h>
#include <string.h>

#include "model.h"

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "--version")) {
        printf("mpsfem-solver %s\n", MPSFEM_VERSION);
        return 0;
    }
    printf("usage: mpsfem-solver MODEL.h5 -o RUNDIR [--set section.key=value]... [--threads N]\n");
    return argc > 1 && !strcmp(argv[1], "--help") ? 0 : 2;
}
