/* unit_ckpt.c - the run identity of checkpoints (solver/ckpt.h): which spec changes --resume
 * accepts (ckpt_spec_hash, ckpt_resume_key_ok), and how a run's spec written by an older build
 * is kept when this build has more keys (ckpt_spec_keep). */
#include <stdlib.h>
#include <string.h>

#include "ckpt.h"
#include "testlib.h"

/* a run's resolved spec as an older build wrote it */
static const char PREV[] = "# resolved case spec (every key, defaults filled in) from tank.spec\n"
                           "\n[fluid]\nspacing = 0.01\nrho = 1000  # default\n"
                           "\n[mps]\nshifting = 0.02\nsurface_threshold = 0.95  # default\n"
                           "\n[wall left]\nkind = elastic\nthickness = 0.005\n"
                           "\n[wall right]\nkind = rigid\n"
                           "\n[time]\nend = 1\ncheckpoint_steps = 100  # default\ndt = 0.0001  # default\n";

/* the same run resolved by a later build: two keys more in [mps], one more in [wall right]
 * that [wall left] had already, a section more, and the end time raised on --resume */
static const char NEWER[] = "# resolved case spec (every key, defaults filled in) from /run/spec.txt\n"
                            "\n[fluid]\nspacing = 0.01\nrho = 1000  # default\n"
                            "\n[mps]\nshifting = 0.02\nsurface_threshold = 0.95  # default\n"
                            "surface_dense = 0  # default\ncollision_wall_all = no  # default\n"
                            "\n[wall left]\nkind = elastic\nthickness = 0.005\n"
                            "\n[wall right]\nkind = rigid\nthickness = 0.005  # default\n"
                            "\n[gauge]\nradius = 0  # default\n"
                            "\n[time]\nend = 3\ncheckpoint_steps = 100  # default\ndt = 0.0001  # default\n";

static int count(const char *text, const char *what)
{
    int n = 0;
    for (const char *p = text; (p = strstr(p, what)); p += strlen(what))
        n++;
    return n;
}

static void test_hash(void)
{
    /* comments and the keys --resume may change are outside the identity; every other key is in */
    char t[1024];
    unsigned long long h = ckpt_spec_hash(PREV);
    snprintf(t, sizeof t, "%s# a comment\n", PREV);
    TL_CHECK(ckpt_spec_hash(t) == h, "spec hash: a comment line changes nothing", "%016llx != %016llx",
             ckpt_spec_hash(t), h);
    snprintf(t, sizeof t, "%s", PREV);
    char *e = strstr(t, "end = 1");
    e[6] = '7';
    TL_CHECK(ckpt_spec_hash(t) == h, "spec hash: time.end is outside the identity", "changed");
    snprintf(t, sizeof t, "%s", PREV);
    char *d = strstr(t, "dt = 0.0001");
    d[10] = '2';
    TL_CHECK(ckpt_spec_hash(t) != h, "spec hash: time.dt is in the identity", "unchanged");
    snprintf(t, sizeof t, "%s", PREV);
    char *sh = strstr(t, "shifting = 0.02");
    sh[14] = '3';
    TL_CHECK(ckpt_spec_hash(t) != h, "spec hash: mps.shifting is in the identity", "unchanged");
    TL_CHECK(ckpt_resume_key_ok("time.end=4") && ckpt_resume_key_ok("time.checkpoint_seconds = 60") &&
                 !ckpt_resume_key_ok("time.dt=1e-3") && !ckpt_resume_key_ok("mps.shifting=0") &&
                 !ckpt_resume_key_ok("time.end"),
             "resume keys: time.end and the checkpoint keys only", "wrong");
}

static void test_keep(void)
{
    int nnew = -1;
    char *k = ckpt_spec_keep(NEWER, PREV, &nnew);
    TL_CHECK(k != NULL, "spec keep: returns a text", "NULL");
    if (!k)
        return;
    TL_CHECK(nnew == 4, "spec keep: the four keys the older spec has not are found", "%d", nnew);
    TL_CHECK(ckpt_spec_hash(k) == ckpt_spec_hash(PREV), "spec keep: the kept text hashes as the run's own spec",
             "%016llx != %016llx", ckpt_spec_hash(k), ckpt_spec_hash(PREV));
    TL_CHECK(count(k, "# not in the run's spec") == 5 &&
                 strstr(k, "# not in the run's spec (a later key, at its default): surface_dense = 0  # default\n") &&
                 strstr(k, "# not in the run's spec (a later key, at its default): [gauge]\n"),
             "spec keep: the new keys and the new section are kept as comments", "%s", k);
    TL_CHECK(strstr(k, "\nshifting = 0.02\n") && strstr(k, "\nend = 3\n") && strstr(k, "[wall left]\nkind = elastic\n"),
             "spec keep: the keys both have stay as they are", "%s", k);
    free(k);
    /* the same build: nothing to keep out */
    k = ckpt_spec_keep(PREV, PREV, &nnew);
    TL_CHECK(k && nnew == 0 && !strcmp(k, PREV), "spec keep: a spec of this build is returned unchanged", "%d", nnew);
    free(k);
    /* a value that differs is not a new key: the identity check still refuses it */
    char t[2048];
    snprintf(t, sizeof t, "%s", NEWER);
    char *sh = strstr(t, "shifting = 0.02");
    sh[14] = '3';
    k = ckpt_spec_keep(t, PREV, &nnew);
    TL_CHECK(k && ckpt_spec_hash(k) != ckpt_spec_hash(PREV), "spec keep: a changed value still changes the identity",
             "hash equal");
    free(k);
    /* a key the older build had in one section only is new in the other ([wall right] thickness) */
    k = ckpt_spec_keep(NEWER, PREV, &nnew);
    TL_CHECK(k && strstr(k, "[wall right]\nkind = rigid\n# not in the run's spec (a later key, at its default): thickness"),
             "spec keep: keys are matched within their section", "%s", k ? k : "");
    free(k);
}

int main(void)
{
    test_hash();
    test_keep();
    return tl_finish();
}
