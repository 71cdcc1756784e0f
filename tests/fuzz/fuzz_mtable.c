/* fuzz_mtable.c - libFuzzer harness for the table-motion CSV parser, mtable_parse()
 * (common/mtable.c).  The input is the CSV file's bytes.  Invariants: the parser never
 * reads outside the buffer (it gets no NUL terminator: ASan catches an overread), and either
 * fails with MF_EINPUT / MF_ENOMEM, one message line and an empty table, or returns at least
 * 2 rows of finite numbers with strictly increasing times.
 * Seeds: tests/fuzz/corpus/mtable/ (cases/slosh2d_pulse.csv and small variants). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzzlib.h"
#include "mtable.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* an exact-size copy: a read past the end is a heap overflow, not a read of libFuzzer's slack */
    char *text = malloc(size ? size : 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    mtable t;
    mf_err e;
    mf_err_clear(&e);
    mf_status st = mtable_parse("fuzz.csv", text, size, &t, &e);
    fz_check_err(st, &e, 1u << MF_OK | 1u << MF_EINPUT | 1u << MF_ENOMEM, "mtable_parse");
    if (st) {
        FZ_ASSERT(t.n == 0 && t.tab == NULL, "mtable_parse failed but left %d rows", t.n);
    } else {
        FZ_ASSERT(t.n >= 2 && t.n <= MTABLE_MAX_ROWS && t.tab, "mtable_parse returned %d rows", t.n);
        for (int i = 0; i < t.n; i++) {
            for (int c = 0; c < MTABLE_COLS; c++)
                FZ_ASSERT(isfinite(t.tab[MTABLE_COLS * i + c]), "row %d column %d is not finite", i, c);
            FZ_ASSERT(i == 0 || t.tab[MTABLE_COLS * i] > t.tab[MTABLE_COLS * (i - 1)], "time of row %d does not increase",
                      i);
        }
    }
    mtable_release(&t);
    free(text);
    return 0;
}
