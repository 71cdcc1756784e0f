/* fuzz_spec.c - libFuzzer harness for the case-spec language: spec_parse_text(),
 * spec_apply_set(), spec_finish() and case_from_spec() (common/spec.c, common/case.c), the
 * path of `mpsfem-pre CASE.spec --set ...` (case_load).
 *
 * Input: the case file's text (cut at a NUL byte, as a C string would be).  Comment lines
 * "#@set section.key=value" are also applied as --set overrides, "#@rset ..." as the
 * solver's runtime-only ones (a "\n" in them stands for a newline, as a shell could pass).
 * Invariants:
 *   - case_load returns MF_OK or MF_EINPUT; with MF_EINPUT at least one problem is collected,
 *     each one non-empty line; with MF_OK none;
 *   - an accepted case is consistent: dim 2 or 3, finite positive spacing, one typed entry
 *     per [fill] / [structure] / [probe] section, probe structure indices in range, plate
 *     axes in range;
 *   - the resolved spec (what mpsfem-pre stores in the model and the solver parses again)
 *     parses back without a problem, to the same case and the same resolved text.
 * Seeds: tests/fuzz/corpus/spec/ (the shipped case specs of cases/). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "case.h"
#include "fuzzlib.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_SETS 16

/* Collect the "#@set " / "#@rset " lines of text as override strings (malloc'd). */
static int collect_sets(const char *text, char **sets, int *runtime_only)
{
    int n = 0;
    for (const char *l = text; l && *l && n < MAX_SETS; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL) {
        size_t skip = !strncmp(l, "#@set ", 6) ? 6 : !strncmp(l, "#@rset ", 7) ? 7 : 0;
        if (!skip)
            continue;
        if (skip == 7)
            *runtime_only = 1;
        const char *a = l + skip, *end = strchr(a, '\n');
        size_t len = end ? (size_t)(end - a) : strlen(a);
        char *s = malloc(len + 1), *q = s;
        if (!s)
            break;
        for (size_t i = 0; i < len; i++) {
            if (a[i] == '\\' && i + 1 < len && a[i + 1] == 'n') {
                *q++ = '\n';
                i++;
            } else {
                *q++ = a[i];
            }
        }
        *q = '\0';
        sets[n++] = s;
    }
    return n;
}

/* The resolved text without its first line (it names the source) and "  # default" marks
 * (the second parse sees every key as given). */
static char *normalised(const char *resolved)
{
    const char *body = strchr(resolved, '\n');
    char *t = strdup(body ? body : "");
    char *p;
    FZ_ASSERT(t, "out of memory");
    while ((p = strstr(t, "  # default")))
        memmove(p, p + 11, strlen(p + 11) + 1);
    return t;
}

static void check_errors(const spec *s)
{
    for (int i = 0; i < s->nerr; i++)
        FZ_ASSERT(s->errs[i][0] && !strchr(s->errs[i], '\n'), "spec problem %d is not one line: '%s'", i, s->errs[i]);
}

static void check_case(const mf_case *c, const spec *s)
{
    FZ_ASSERT(c->dim == 2 || c->dim == 3, "accepted a %d-D case", c->dim);
    FZ_ASSERT(isfinite(c->l0) && c->l0 > 0, "accepted spacing %g", c->l0);
    for (int a = 0; a < c->dim; a++)
        FZ_ASSERT(isfinite(c->tank[a]) && c->tank[a] >= 4 * c->l0, "accepted tank size %g along %d", c->tank[a], a);
    FZ_ASSERT(c->nfill == spec_count(s, "fill") && c->nstruct == spec_count(s, "structure") &&
                  c->nprobe == spec_count(s, "probe"),
              "section counts differ from the typed case");
    FZ_ASSERT(c->nfill + c->nstruct > 0, "accepted a case with nothing to simulate");
    for (int i = 0; i < c->nstruct; i++) {
        const case_structure *p = &c->st[i];
        FZ_ASSERT(p->axis >= 0 && p->axis < c->dim && p->uaxis >= 0 && p->uaxis < c->dim &&
                      (c->dim == 2 ? p->vaxis == -1 : p->vaxis >= 0 && p->vaxis < c->dim),
                  "structure %d: axes %d %d %d", i, p->axis, p->uaxis, p->vaxis);
        FZ_ASSERT(p->nedges == 2 * (c->dim - 1), "structure %d has %d edges", i, p->nedges);
    }
    for (int i = 0; i < c->nprobe; i++) {
        const case_probe *p = &c->probe[i];
        FZ_ASSERT(p->structure >= -1 && p->structure < c->nstruct, "probe %d names structure %d of %d", i, p->structure,
                  c->nstruct);
        FZ_ASSERT((p->type == PROBE_DISPLACEMENT) == (p->structure >= 0), "probe %d: type %d, structure %d", i, p->type,
                  p->structure);
        FZ_ASSERT(isfinite(p->radius) && p->radius > 0, "probe %d radius %g", i, p->radius);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 65536)
        return 0;
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    char *sets[MAX_SETS];
    int runtime_only = 0, nset = collect_sets(text, sets, &runtime_only);

    spec s = {0};
    mf_case c;
    mf_err e;
    mf_err_clear(&e);
    memset(&c, 0, sizeof c);
    mf_status st = case_load(&c, &s, "fuzz.spec", text, nset, sets, runtime_only, &e);
    fz_check_err(st, &e, 1u << MF_OK | 1u << MF_EINPUT, "case_load");
    check_errors(&s);
    FZ_ASSERT((st == MF_OK) == (s.nerr == 0), "case_load returned %d with %d problems", (int)st, s.nerr);
    if (st == MF_OK) {
        check_case(&c, &s);
        /* the resolved spec parses back to the same case */
        char *r1 = spec_resolved_text(&s);
        FZ_ASSERT(r1, "spec_resolved_text failed");
        spec s2 = {0};
        mf_case c2;
        mf_err e2;
        mf_err_clear(&e2);
        memset(&c2, 0, sizeof c2);
        mf_status st2 = case_load(&c2, &s2, "fuzz.spec", r1, 0, NULL, 0, &e2);
        FZ_ASSERT(st2 == MF_OK, "the resolved spec does not parse back: %s (first problem: %s)\n%s", e2.msg,
                  s2.nerr ? s2.errs[0] : "-", r1);
        char *r2 = spec_resolved_text(&s2), *n1 = normalised(r1), *n2 = normalised(r2);
        FZ_ASSERT(!strcmp(n1, n2), "the resolved spec changes when parsed again:\n%s\n---\n%s", n1, n2);
        FZ_ASSERT(!strcmp(c.name, c2.name) && c.dim == c2.dim && c.l0 == c2.l0 && c.nfill == c2.nfill &&
                      c.nstruct == c2.nstruct && c.nprobe == c2.nprobe && c.t_end == c2.t_end && c.motion == c2.motion &&
                      !strcmp(c.motion_file, c2.motion_file),
                  "the resolved spec gives another case");
        free(n1);
        free(n2);
        free(r1);
        free(r2);
        case_release(&c2);
        spec_release(&s2);
    }
    case_release(&c);
    spec_release(&s);
    for (int i = 0; i < nset; i++)
        free(sets[i]);
    free(text);
    return 0;
}
