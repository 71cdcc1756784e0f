/* mtable.h - the table-motion CSV (docs/method.md section 4, [motion] type = table).
 *
 * Format: a header line (t,x,y,z,rx,ry,rz), then one row per time: seven comma-separated
 * numbers, t in s strictly increasing, the translation x, y, z in m, the angles rx, ry, rz in
 * degrees (the pose is Rz Ry Rx, motion.h).  Lines starting with '#' and blank lines are
 * skipped.  At least 2 rows.  Shared by the preprocessor (which binds the table into the
 * model) and the solver; a pure parser over a byte buffer, so it can be fuzzed.
 */
#ifndef MF_MTABLE_H
#define MF_MTABLE_H

#include <stddef.h>

#include "err.h"

#define MTABLE_COLS 7
#define MTABLE_MAX_ROWS 10000000 /* 560 MB of rows: a table beyond that is refused, not allocated */

typedef struct mtable {
    int n;       /* rows */
    double *tab; /* [n][7]: t, x, y, z, rx, ry, rz (s, m, rad) */
} mtable;

/* Parse len bytes of CSV text (no NUL needed; a NUL byte is an error).  name is used in
 * messages ("name:line: ...").  On failure t is left empty. */
mf_status mtable_parse(const char *name, const char *text, size_t len, mtable *t, mf_err *e);
void mtable_release(mtable *t);

#endif
