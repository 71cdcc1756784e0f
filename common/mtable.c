/* mtable.c - the table-motion CSV parser.  See mtable.h. */
#include "mtable.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define LINE_MAX_LEN 1024

mf_status mtable_parse(const char *name, const char *text, size_t len, mtable *t, mf_err *e)
{
    memset(t, 0, sizeof *t);
    int cap = 0, lineno = 0, header = 1;
    mf_status st = MF_OK;
    size_t pos = 0;
    while (!st && pos < len) {
        size_t end = pos;
        while (end < len && text[end] != '\n')
            end++;
        size_t n = end - pos;
        const char *p = text + pos;
        pos = end + 1;
        lineno++;
        if (n && p[n - 1] == '\r')
            n--;
        if (memchr(p, '\0', n)) {
            st = MF_ERR(e, MF_EINPUT, "%s:%d: NUL byte in the motion table", name, lineno);
            break;
        }
        size_t k = 0;
        while (k < n && (p[k] == ' ' || p[k] == '\t'))
            k++;
        if (k == n || p[k] == '#')
            continue;
        if (header) { /* the first non-comment line is the column header t,x,y,z,rx,ry,rz */
            header = 0;
            continue;
        }
        if (n >= LINE_MAX_LEN) {
            st = MF_ERR(e, MF_EINPUT, "%s:%d: line longer than %d characters", name, lineno, LINE_MAX_LEN - 1);
            break;
        }
        char line[LINE_MAX_LEN];
        memcpy(line, p, n);
        line[n] = '\0';
        double r[MTABLE_COLS];
        char *s = line, *q;
        int c;
        for (c = 0; c < MTABLE_COLS; c++) {
            r[c] = strtod(s, &q);
            if (q == s || !isfinite(r[c]))
                break;
            while (*q == ' ' || *q == '\t')
                q++;
            if (c < MTABLE_COLS - 1) {
                if (*q != ',')
                    break;
                q++;
            }
            s = q;
        }
        if (c < MTABLE_COLS || *s != '\0') {
            st = MF_ERR(e, MF_EINPUT, "%s:%d: expected 7 comma-separated finite numbers t,x,y,z,rx,ry,rz", name,
                        lineno);
            break;
        }
        if (t->n && !(r[0] > t->tab[MTABLE_COLS * (t->n - 1)])) {
            st = MF_ERR(e, MF_EINPUT, "%s:%d: time %g s does not increase", name, lineno, r[0]);
            break;
        }
        if (t->n == MTABLE_MAX_ROWS) {
            st = MF_ERR(e, MF_EINPUT, "%s:%d: more than %d rows", name, lineno, MTABLE_MAX_ROWS);
            break;
        }
        if (t->n == cap) {
            cap = cap ? (cap > MTABLE_MAX_ROWS / 2 ? MTABLE_MAX_ROWS : 2 * cap) : 256;
            double *nt = realloc(t->tab, (size_t)cap * MTABLE_COLS * sizeof *nt);
            if (!nt) {
                st = MF_ERR(e, MF_ENOMEM, "out of memory reading %s", name);
                break;
            }
            t->tab = nt;
        }
        for (int a = 4; a < 7; a++)
            r[a] *= PI / 180;
        memcpy(&t->tab[MTABLE_COLS * t->n++], r, sizeof r);
    }
    if (!st && t->n < 2)
        st = MF_ERR(e, MF_EINPUT, "%s: a motion table needs at least 2 rows (has %d)", name, t->n);
    if (st)
        mtable_release(t);
    return st;
}

void mtable_release(mtable *t)
{
    free(t->tab);
    t->tab = NULL;
    t->n = 0;
}
