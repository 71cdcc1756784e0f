/* kernel.h - the MPS weight function, shared by the fluid (mps.c, probe.c) and the
 * fluid-structure coupling (couple.c), which interpolates with the same kernel (KFBI,
 * docs/method.md sections 1 and 3).  Pure, header-only. */
#ifndef MF_KERNEL_H
#define MF_KERNEL_H

/* Kernel of Zhang, Wan & Hino (2014): W(r) = re / (0.85 r + 0.15 re) - 1 for r < re, else 0.
 * W(0) = 1 / 0.15 - 1 (finite: the kernel interpolations of eqs. 21-22 may hit a point). */
static inline double kernel_w(double r, double re)
{
    return r < re ? re / (0.85 * r + 0.15 * re) - 1.0 : 0.0;
}

#endif
