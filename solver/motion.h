/* motion.h - prescribed rigid motion of the tank (docs/method.md section 4).
 *
 * The pose maps a tank-frame point X to the earth frame: x = R(t) (X - a) + a + d(t), a the
 * axis point.  Roll: R = rotation about z by theta(t) = alpha(t) theta0 sin(2 pi t / T),
 * alpha(t) = 0.5 (1 + tanh(2 pi t / T - pi)) for t < T (tanh ramp), 1 after; d = 0.  Table:
 * translation and angles (Rz Ry Rx) interpolated linearly from a CSV time series, parsed by
 * mpsfem-pre and bound into the model (mf_model.motion): the solver never opens the CSV, so an
 * edited or deleted file cannot change a run or its --resume.
 */
#ifndef MF_MOTION_H
#define MF_MOTION_H

#include "case.h"
#include "mtable.h"

typedef struct motion {
    int type, ramp;
    double a[3], theta0, T;
    int n;            /* table rows */
    double *tab;      /* [n][7]: t, x, y, z, rx, ry, rz (s, m, rad) */
} motion;

/* The motion of case c; a table motion copies tab (the model's, mf_model.motion), and a
 * table case without one is MF_EINPUT. */
mf_status motion_init(motion *m, const mf_case *c, const mtable *tab, mf_err *e);
void motion_release(motion *m);

/* R (row-major 3x3) and d at time t. */
void motion_pose(const motion *m, double t, double R[9], double d[3]);
/* Roll angle theta(t) (rad), 0 for other motions (reported in probes/logs). */
double motion_roll_angle(const motion *m, double t);
/* Earth-frame position and velocity of tank point X at t (velocity by a central difference
 * of the pose over h = 1e-7 s: about 1e-9 m/s of round-off for points within a metre of
 * the axis; exact slopes of a piecewise-linear table away from its rows). */
void motion_point(const motion *m, double t, const double X[3], double x[3], double v[3]);
/* The three poses motion_point uses at t (t and t +- h), computed once for many points:
 * motion_frame_point(f, X, ...) gives bitwise what motion_point(m, t, X, ...) gives. */
typedef struct motion_frame {
    int moving;
    double a[3], R[3][9], d[3][3]; /* poses at t, t + h, t - h */
} motion_frame;
void motion_frame_at(const motion *m, double t, motion_frame *f);
void motion_frame_point(const motion_frame *f, const double X[3], double x[3], double v[3]);
/* Earth -> tank frame: X = R^T (x - a - d) + a. */
void motion_to_tank(const double R[9], const double d[3], const double a[3], const double x[3], double X[3]);
void motion_to_earth(const double R[9], const double d[3], const double a[3], const double X[3], double x[3]);

#endif
