/* The wheelset of the two-rail time domain (wheelset.c; not installed). */
#ifndef FT_TTD_WHEELSET_H
#define FT_TTD_WHEELSET_H

#include "tracktd/ttd_internal.h"

/* The state (z_a, theta_a[, z_b, theta_b]) and its Newmark matrices. */
typedef struct ttd_wheelset {
    int n;                  /* 2, or 4 with a body share                                    */
    int body;
    double y[2];            /* the contact points across the track                          */
    double M[4];            /* diagonal mass                                                */
    double K[16], C[16];    /* primary springs and dampers (4 x 4 row-major)                */
    double Kinv[16];        /* (K + a0 M + a1 C)^-1                                         */
    double H[4];            /* the wheels' flexibility (2 x 2)                              */
    double fg[4];           /* weights                                                       */
    double z[4], v[4], a[4];
    double dt, a0, a1;
} ttd_wheelset;

/* The matrices for the step (a0 = 4 / dt^2, a1 = 2 / dt); gauge: the track's (contact gauge
 * 0 means it), g the gravity. */
void ft__ttd_wheelset_init(ttd_wheelset *ws, const ft_wheelset *w, double gauge, double g,
                           double a0, double a1, double dt);
/* At rest with the wheels at zw (the body on its statically loaded springs, level with the
 * axle). */
void ft__ttd_wheelset_rest(ttd_wheelset *ws, const double zw[2], const ft_wheelset *w, double g);
/* The predictor without contact forces: the state zA and the wheels' displacements zw. */
void ft__ttd_wheelset_predict(const ttd_wheelset *ws, double zA[4], double zw[2]);
/* The Newmark update under the contact forces P. */
void ft__ttd_wheelset_advance(ttd_wheelset *ws, const double zA[4], const double P[2]);
/* The two-wheel Hertz problem (warm start in P); nonzero if it did not converge. */
int ft__ttd_hertz2(const double d0[2], const double Phi[4], double CH, double P[2]);

#endif
