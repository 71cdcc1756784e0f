/* post_info.c - snapshot summaries.  See post_info.h. */
#include "post_info.h"

#include <math.h>

static void widen(post_range *r, double v)
{
    if (!isfinite(v))
        return;
    if (v < r->min)
        r->min = v;
    if (v > r->max)
        r->max = v;
}

post_range post_range_of(const double *a, size_t n, size_t stride)
{
    post_range r = {INFINITY, -INFINITY};
    for (size_t i = 0; i < n; i++)
        widen(&r, a[i * stride]);
    return r;
}

void post_snap_stats_of(const runio_snapdata *d, post_snap_stats *s)
{
    *s = (post_snap_stats){{0}, 0, 0, 0, {INFINITY, -INFINITY}, {INFINITY, -INFINITY}, {INFINITY, -INFINITY}};
    for (int i = 0; i < d->np; i++) {
        const double *x = d->x + 3 * (size_t)i, *v = d->v + 3 * (size_t)i;
        int t = d->type[i];
        if (t >= 0 && t < 4)
            s->count[t]++;
        else
            s->nother++;
        s->nsurface += d->surface[i] != 0;
        double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!isfinite(x[0] + x[1] + x[2]) || !isfinite(speed) || !isfinite(d->p[i]))
            s->nonfinite++;
        widen(&s->pressure, d->p[i]);
        widen(&s->speed, speed);
        widen(&s->type, t);
    }
}
