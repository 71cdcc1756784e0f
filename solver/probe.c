/* probe.c - sensor estimators.  See probe.h. */
#include "probe.h"

#include <math.h>
#include <stdlib.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The top of the water column in h[n] (heights of the fluid particles on the gauge line, tank
 * frame, m): stacked up from the floor, each next particle at most WAVE_GAP l0 above the last;
 * a drop or jet above a longer gap is not the column.  -inf when nothing stands within the gap
 * of the floor (a dry gauge).  Sorts h. */
#define WAVE_GAP 2.0
static double column_top(double *h, int n, double l0)
{
    qsort(h, (size_t)n, sizeof *h, cmp_double);
    double top = 0;
    int any = 0;
    for (int k = 0; k < n && h[k] - top <= WAVE_GAP * l0; k++)
        top = h[k], any = 1;
    return any ? top : -INFINITY;
}

void probe_sample(const mf_case *c, const mps_sys *s, const motion *mo, double t, const double *where, double *val)
{
    double R[9], d[3];
    motion_pose(mo, t, R, d);
    int dim = c->dim;
    for (int k = 0; k < c->nprobe; k++) {
        const case_probe *pr = &c->probe[k];
        if (pr->type == PROBE_DISPLACEMENT)
            continue;
        const double *pos = where ? &where[3 * k] : pr->pos;
        double sw = 0, swp = 0, top = -INFINITY;
        int nh = 0;
        double *h = pr->type == PROBE_WAVE ? malloc(((size_t)s->np + 1) * sizeof *h) : NULL;
        for (int i = 0; i < s->np; i++) {
            if (s->type[i] != PT_FLUID) /* both estimators read fluid particles only */
                continue;
            double X[3];
            motion_to_tank(R, d, mo->a, &s->x[3 * i], X);
            if (pr->type == PROBE_PRESSURE) {
                double r2 = 0;
                for (int a = 0; a < dim; a++)
                    r2 += (X[a] - pos[a]) * (X[a] - pos[a]);
                double w = kernel_w(sqrt(r2), pr->radius);
                sw += w;
                swp += w * mps_acting_pressure(s, i);
            } else {
                double h2 = (X[0] - pos[0]) * (X[0] - pos[0]);
                if (dim == 3)
                    h2 += (X[2] - pos[2]) * (X[2] - pos[2]);
                if (h2 < pr->radius * pr->radius) {
                    if (h)
                        h[nh++] = X[1];
                    else if (X[1] > top) /* no buffer (out of memory): the highest particle */
                        top = X[1];
                }
            }
        }
        if (h) {
            top = column_top(h, nh, c->l0);
            free(h);
        }
        if (pr->type == PROBE_PRESSURE)
            val[k] = sw > 0 ? swp / sw : 0;
        else
            val[k] = isfinite(top) ? top + 0.5 * c->l0 : 0;
    }
}
