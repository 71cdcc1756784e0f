/* motion.c - tank motion laws.  See motion.h. */
#include "motion.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

mf_status motion_init(motion *m, const mf_case *c, const mtable *tab, mf_err *e)
{
    memset(m, 0, sizeof *m);
    m->type = c->motion;
    m->ramp = c->ramp;
    memcpy(m->a, c->axis_point, sizeof m->a);
    m->theta0 = c->amplitude;
    m->T = c->period;
    if (m->type != MOTION_TABLE)
        return MF_OK;
    if (!tab || tab->n < 2 || !tab->tab)
        return MF_ERR(e, MF_EINPUT,
                      "the case moves the tank by a table but the model holds none (%d rows): rebuild it with mpsfem-pre",
                      tab ? tab->n : 0);
    m->tab = malloc((size_t)tab->n * MTABLE_COLS * sizeof *m->tab);
    if (!m->tab)
        return MF_ERR(e, MF_ENOMEM, "out of memory for the motion table (%d rows)", tab->n);
    memcpy(m->tab, tab->tab, (size_t)tab->n * MTABLE_COLS * sizeof *m->tab);
    m->n = tab->n;
    return MF_OK;
}

void motion_release(motion *m)
{
    free(m->tab);
    m->tab = NULL;
    m->n = 0;
}

double motion_roll_angle(const motion *m, double t)
{
    if (m->type != MOTION_ROLL)
        return 0;
    double w = 2 * PI / m->T;
    double alpha = m->ramp == RAMP_TANH && t < m->T ? 0.5 * (1 + tanh(w * t - PI)) : 1.0;
    return alpha * m->theta0 * sin(w * t);
}

static void rot_xyz(double rx, double ry, double rz, double R[9])
{
    double cx = cos(rx), sx = sin(rx), cy = cos(ry), sy = sin(ry), cz = cos(rz), sz = sin(rz);
    /* R = Rz Ry Rx */
    R[0] = cz * cy;
    R[1] = cz * sy * sx - sz * cx;
    R[2] = cz * sy * cx + sz * sx;
    R[3] = sz * cy;
    R[4] = sz * sy * sx + cz * cx;
    R[5] = sz * sy * cx - cz * sx;
    R[6] = -sy;
    R[7] = cy * sx;
    R[8] = cy * cx;
}

void motion_pose(const motion *m, double t, double R[9], double d[3])
{
    d[0] = d[1] = d[2] = 0;
    if (m->type == MOTION_ROLL) {
        rot_xyz(0, 0, motion_roll_angle(m, t), R);
        return;
    }
    if (m->type == MOTION_TABLE) {
        const double *tab = m->tab;
        int n = m->n, k = 0;
        double r[7];
        if (t <= tab[0])
            memcpy(r, tab, sizeof r);
        else if (t >= tab[7 * (n - 1)])
            memcpy(r, &tab[7 * (n - 1)], sizeof r);
        else {
            int lo = 0, hi = n - 1; /* bisection: tab[lo].t <= t < tab[hi].t */
            while (hi - lo > 1) {
                k = (lo + hi) / 2;
                if (tab[7 * k] <= t)
                    lo = k;
                else
                    hi = k;
            }
            double s = (t - tab[7 * lo]) / (tab[7 * hi] - tab[7 * lo]);
            for (int q = 0; q < 7; q++)
                r[q] = (1 - s) * tab[7 * lo + q] + s * tab[7 * hi + q];
        }
        d[0] = r[1];
        d[1] = r[2];
        d[2] = r[3];
        rot_xyz(r[4], r[5], r[6], R);
        return;
    }
    rot_xyz(0, 0, 0, R);
}

void motion_to_earth(const double R[9], const double d[3], const double a[3], const double X[3], double x[3])
{
    double r[3] = {X[0] - a[0], X[1] - a[1], X[2] - a[2]};
    for (int i = 0; i < 3; i++)
        x[i] = R[3 * i] * r[0] + R[3 * i + 1] * r[1] + R[3 * i + 2] * r[2] + a[i] + d[i];
}

void motion_to_tank(const double R[9], const double d[3], const double a[3], const double x[3], double X[3])
{
    double r[3] = {x[0] - a[0] - d[0], x[1] - a[1] - d[1], x[2] - a[2] - d[2]};
    for (int i = 0; i < 3; i++)
        X[i] = R[i] * r[0] + R[3 + i] * r[1] + R[6 + i] * r[2] + a[i];
}

#define POSE_H 1e-7 /* s: the central difference of the pose that gives point velocities */

void motion_frame_at(const motion *m, double t, motion_frame *f)
{
    const double h = POSE_H;
    f->moving = m->type != MOTION_NONE;
    memcpy(f->a, m->a, sizeof f->a);
    motion_pose(m, t, f->R[0], f->d[0]);
    motion_pose(m, t + h, f->R[1], f->d[1]);
    motion_pose(m, t - h, f->R[2], f->d[2]);
}

void motion_frame_point(const motion_frame *f, const double X[3], double x[3], double v[3])
{
    const double h = POSE_H;
    double xp[3], xm[3];
    motion_to_earth(f->R[0], f->d[0], f->a, X, x);
    if (!f->moving) {
        v[0] = v[1] = v[2] = 0;
        return;
    }
    motion_to_earth(f->R[1], f->d[1], f->a, X, xp);
    motion_to_earth(f->R[2], f->d[2], f->a, X, xm);
    for (int i = 0; i < 3; i++)
        v[i] = (xp[i] - xm[i]) / (2 * h);
}

void motion_point(const motion *m, double t, const double X[3], double x[3], double v[3])
{
    motion_frame f;
    motion_frame_at(m, t, &f);
    motion_frame_point(&f, X, x, v);
}
