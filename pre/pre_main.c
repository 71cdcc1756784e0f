/* pre_main.c - mpsfem-pre: case spec -> model file (particles, plate meshes), the first stage
 * of every pipeline.  Exit codes: 0 ok, 2 bad input or usage, 3 I/O, 5 out of memory. */
#define _DEFAULT_SOURCE /* realpath, PATH_MAX */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case.h"
#include "model.h"
#include "pre_build.h"

static const char *PROG = "mpsfem-pre";

static void usage(FILE *f)
{
    fprintf(f,
            "usage: mpsfem-pre CASE.spec -o MODEL.h5 [--set section[.label].key=value]... [--quiet]\n"
            "       mpsfem-pre CASE.spec --check [--set ...]   validate only, print the resolved spec\n"
            "       mpsfem-pre --keys                          print the key reference (Markdown)\n"
            "\n"
            "Fills the case's boxes with fluid particles on a lattice of spacing l0, builds the wall\n"
            "and dummy particle shell, the plate (3-D) or beam (2-D) meshes of its elastic structures,\n"
            "maps every wall particle of an elastic structure to it, fills its rigid walls and blocks\n"
            "with wall particles, and writes the model file.\n"
            "Exit codes: 0 ok, 2 bad input or usage, 3 I/O failure, 5 out of memory.\n");
}

/* "a x b[ x c]" for the case's dimension */
static const char *dims(char *buf, size_t n, int dim, double a, double b, double c)
{
    if (dim == 3)
        snprintf(buf, n, "%.6g x %.6g x %.6g", a, b, c);
    else
        snprintf(buf, n, "%.6g x %.6g", a, b);
    return buf;
}

static void print_counts(const mf_case *c, const mf_model *m, const pre_report *r)
{
    char b1[96], b2[96], b3[96];
    printf("case %s (%d-D), spacing l0 = %g m\n", c->name, m->dim, m->l0);
    printf("tank %s m, lattice %s cells, effective %s m\n", dims(b1, sizeof b1, m->dim, m->tank[0], m->tank[1], m->tank[2]),
           dims(b2, sizeof b2, m->dim, m->ncell[0], m->ncell[1], m->ncell[2]),
           dims(b3, sizeof b3, m->dim, m->tank_eff[0], m->tank_eff[1], m->tank_eff[2]));
    if (!m->roof)
        printf("open tank: wall particles up to %.6g m, no roof\n", m->wall_height);
    for (int f = 0; f < c->nfill && f < 16; f++) {
        const int *n = r->fill_layers[f];
        const double *x = r->fill_extent[f];
        printf("fill %s: %s layers, effective extent %s m, fill depth %.6g m\n", c->fill[f].name,
               dims(b1, sizeof b1, m->dim, n[0], n[1], n[2]), dims(b2, sizeof b2, m->dim, x[0], x[1], x[2]), x[1]);
        if (c->fill[f].amp != 0)
            printf("fill %s: cosine top, amplitude %.6g m, wavelength %.6g m (a standing wave at rest)\n", c->fill[f].name,
                   c->fill[f].amp, c->fill[f].wavelength > 0 ? c->fill[f].wavelength : 2 * x[0]);
    }
    printf("particles: %d fluid, %d wall, %d dummy, %d total\n", m->nfluid, m->nwall, m->ndummy, m->np);
    for (int s = 0; s < m->nstruct; s++) {
        const model_structure *p = &m->st[s];
        if (p->kind == CASE_RIGID) {
            int nw = s < 16 ? r->rigid[s][0] : -1, nd = s < 16 ? r->rigid[s][1] : -1;
            printf("structure %s: rigid %s, %d particles (%d wall, %d dummy), no elements\n", p->name,
                   p->axis >= 0 ? "wall" : "block", nw + nd, nw, nd);
            continue;
        }
        printf("structure %s: %s, %d nodes, %d %s (%d x %d), %d wall/dummy particles mapped\n", p->name,
               p->kind == CASE_WALL ? "wall" : "baffle", p->nnodes, p->nelem, m->dim == 3 ? "plate elements" : "beam elements",
               p->nu, m->dim == 3 ? p->nv : 1, s < 16 ? r->mapped[s] : -1);
    }
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, 0, 'o'}, {"set", required_argument, 0, 's'}, {"check", no_argument, 0, 'c'},
        {"quiet", no_argument, 0, 'q'},        {"keys", no_argument, 0, 'k'},      {"help", no_argument, 0, 'h'},
        {"version", no_argument, 0, 'V'},      {0, 0, 0, 0}};
    const char *out = NULL;
    int check = 0, quiet = 0, nset = 0;
    char **sets = calloc((size_t)argc + 1, sizeof *sets);
    if (!sets)
        return 5;
    int ch;
    while ((ch = getopt_long(argc, argv, "o:s:cqhV", opts, NULL)) != -1) {
        switch (ch) {
        case 'o': out = optarg; break;
        case 's': sets[nset++] = optarg; break;
        case 'c': check = 1; break;
        case 'q': quiet = 1; break;
        case 'k': spec_write_reference(stdout); free(sets); return 0;
        case 'h': usage(stdout); free(sets); return 0;
        case 'V': printf("mpsfem-pre %s (model schema %d)\n", MPSFEM_VERSION, MODEL_SCHEMA_VERSION); free(sets); return 0;
        default: usage(stderr); free(sets); return 2;
        }
    }
    if (optind != argc - 1 || (!out && !check)) {
        fprintf(stderr, "%s: error: expected one case file and -o MODEL.h5 (or --check)\n", PROG);
        usage(stderr);
        free(sets);
        return 2;
    }
    const char *path = argv[optind];
    mf_err e;
    mf_err_clear(&e);
    spec s = {0};
    mf_case c;
    memset(&c, 0, sizeof c);
    mf_status st = case_load(&c, &s, path, NULL, nset, sets, 0, &e);
    free(sets);
    /* the table-motion CSV is read here only (bound into the model): a missing one is a
     * problem of the case file, at its line, with the others */
    if ((st == MF_OK || st == MF_EINPUT) && c.motion == MOTION_TABLE && c.motion_file[0] && access(c.motion_file, R_OK)) {
        spec_error(&s, spec_keyline(&s, spec_nth(&s, "motion", 0), "file"), "[motion] file: cannot read '%s': %s",
                   c.motion_file, strerror(errno));
        st = MF_ERR(&e, MF_EINPUT, "%s: %d problem%s in the case spec", path, s.nerr, s.nerr == 1 ? "" : "s");
    }
    if (st) {
        spec_print_errors(&s, PROG);
        mf_err_print(&e, PROG);
        spec_release(&s);
        case_release(&c);
        return mf_err_exit_code(&e);
    }
    if (c.motion == MOTION_TABLE) { /* for the record (the solver uses the table bound into the model) */
        char abs[PATH_MAX], set[PATH_MAX + 32];
        if (realpath(c.motion_file, abs)) {
            snprintf(set, sizeof set, "motion.file=%s", abs);
            spec_apply_set(&s, set, 0);
        }
    }
    char *resolved = spec_resolved_text(&s);
    if (!resolved) {
        fprintf(stderr, "%s: error: out of memory\n", PROG);
        return 5;
    }
    if (check) {
        fputs(resolved, stdout);
        free(resolved);
        spec_release(&s);
        case_release(&c);
        return 0;
    }
    mf_model m;
    pre_report r;
    st = pre_build(&c, resolved, &m, &r, &e);
    if (!st)
        st = model_write(&m, out, &e);
    if (!st && !quiet) {
        print_counts(&c, &m, &r);
        printf("wrote %s\n", out);
    }
    if (st)
        mf_err_print(&e, PROG);
    model_release(&m);
    free(resolved);
    spec_release(&s);
    case_release(&c);
    return mf_err_exit_code(&e);
}
