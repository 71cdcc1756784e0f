/* unit_policy.c - the solver's size limits, driven with synthetic counts (millions of
 * particles do not fit the test budget): pair offsets are 64-bit past INT_MAX, and what stays
 * int is refused with a clear message before it could overflow. */
#include <limits.h>
#include <string.h>

#include "mps.h"
#include "nbr.h"
#include "ppe.h"
#include "testlib.h"

int main(void)
{
    /* offsets from per-particle counts: 6.4 M particles of about 333 pairs each (4.0 l0
     * Laplacian plus skin, 3-D) sum past INT_MAX; three particles of 2e9 + 2e9 + 5 stand in */
    nbr_off a[4] = {0, 2000000000, 2000000000, 5};
    nbr_off total = nbr_offsets(a, 3);
    volatile long long want2 = 4000000000LL, want3 = 4000000005LL; /* volatile: compared at run time */
    TL_CHECK((long long)total == want3 && a[1] == 2000000000 && (long long)a[2] == want2 && a[0] == 0,
             "pair offsets past INT_MAX are exact", "offsets %lld %lld %lld %lld", (long long)a[0], (long long)a[1],
             (long long)a[2], (long long)a[3]);
    TL_CHECK(sizeof(((nbr_list *)0)->start[0]) == 8 && sizeof(((ppe_sys *)0)->rowptr[0]) == 8,
             "neighbour and matrix row starts are 64-bit", "sizes %zu %zu", sizeof(((nbr_list *)0)->start[0]),
             sizeof(((ppe_sys *)0)->rowptr[0]));

    /* the pressure system: rows beyond PPE_ROWS_MAX are refused before any allocation */
    ppe_sys s;
    memset(&s, 0, sizeof s);
    mf_err e;
    mf_err_clear(&e);
    mf_status st = ppe_reserve(&s, PPE_ROWS_MAX + 1, 0, &e);
    TL_CHECK(st == MF_EINPUT && strstr(e.msg, "rows: more than the") && s.rowptr == NULL,
             "a pressure system beyond PPE_ROWS_MAX rows is refused, nothing allocated", "status %d: '%s'", st, e.msg);
    mf_err_clear(&e);
    st = ppe_reserve(&s, INT_MAX, 0, &e);
    TL_CHECK(st == MF_EINPUT, "INT_MAX rows refused (no overflow in the capacity)", "status %d: '%s'", st, e.msg);
    mf_err_clear(&e);
    st = ppe_reserve(&s, 1000, 10000, &e);
    TL_CHECK(st == MF_OK && s.n == 1000 && s.n_cap >= 1001, "a small pressure system is reserved", "status %d: '%s'", st,
             e.msg);
    ppe_release(&s);

    /* particles: [np][3] arrays are indexed 3 i + q in int */
    mf_err_clear(&e);
    st = mps_check_size(MPS_NP_MAX + 1, &e);
    TL_CHECK(st == MF_EINPUT && strstr(e.msg, "particles: more than the"), "more than MPS_NP_MAX particles refused",
             "status %d: '%s'", st, e.msg);
    mf_err_clear(&e);
    st = mps_check_size(6400000, &e);
    TL_CHECK(st == MF_OK, "6.4 M particles accepted (their pair sums are 64-bit)", "status %d: '%s'", st, e.msg);
    return tl_finish();
}
