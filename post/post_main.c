/* post_main.c - mpsfem-post (placeholder until snapshots exist, issue 3). */
#include <stdio.h>
#include <string.h>

#include "model.h"

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "--version")) {
        printf("mpsfem-post %s\n", MPSFEM_VERSION);
        return 0;
    }
    printf("usage: mpsfem-post {vtk|probes} RUNDIR\n");
    return argc > 1 && !strcmp(argv[1], "--help") ? 0 : 2;
}
