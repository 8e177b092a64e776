/* floqtrack tests/moving_periodic — track builders shared by the tests of the periodic-track
 * moving-load module; the checks (ftt_check, ftt_close_c, ftt_le, ftt_summary) and the standard
 * track are those of tests/common/ft_test.h. */
#ifndef FT_MPTEST_H
#define FT_MPTEST_H

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/model.h"
#include "floqtrack/moving_periodic.h"
#include "ft_test.h"

/* The classic UIC60 track of the brief: ftt_uic60 (tests/common/ft_test.h) on its support chain
 * ftt_chain, with a sleeper pitch inertia of 5 kg m^2 (double-fastener sleepers). */
static inline ft_support mpt_support(void)
{
    ft_support s = ftt_chain();
    s.sleeper_pitch_inertia = 5.0;
    return s;
}

/* A layout of the tests: spacing 0.6 m (classic, v-shaped, double-fastener), 0.5 / 0.7 m
 * (bi-periodic), gauge 1.5 m; the v-shaped skew and the fastener gap as given. */
static inline ft_layout mpt_layout(ft_layout_kind kind, double angle_deg, double fastener_gap)
{
    ft_layout L;
    memset(&L, 0, sizeof L);
    L.kind = kind;
    L.spacing = 0.6;
    L.spacings[0] = 0.5;
    L.spacings[1] = 0.7;
    L.angle_deg = angle_deg;
    L.gauge = 1.5;
    L.fastener_gap = fastener_gap;
    return L;
}

/* The UIC60 rail of the given theory on supports s in a layout of the tests (skew 10 deg,
 * fastener gap 0.2 m). */
static inline ft_cell mpt_cell(ft_beam_theory beam, const ft_support *s, ft_layout_kind kind)
{
    ft_rail r = ftt_uic60(beam);
    ft_layout L = mpt_layout(kind, 10.0, 0.2);
    return ftt_cell_or_exit(&r, s, NULL, &L);
}

static inline ft_moving_periodic_request mpt_request(const double *V, size_t nV, const double *f,
                                                     size_t nf)
{
    ft_moving_periodic_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds_m_s = V;
    rq.n_speeds = nV;
    rq.f_hz = f;
    rq.n_freq = nf;
    /* the references of these tests (receptances, the continuous foundation's residues, the
     * GSL tails) are written with k (1 + i eta) at every frequency; the causal model, the
     * library's default, is tested in test_mp_symmetry (a real response, W_-n = conj W_n) and
     * against the continuous module's half-line integrals (test_mp_continuous, causal part) */
    rq.loss_model = FT_MOVING_LOSS_AS_WRITTEN;
    return rq;
}

/* Create a plan or stop the program with the reason. */
static inline ft_moving_periodic_plan *mpt_plan(const ft_cell *c,
                                                const ft_moving_periodic_request *rq)
{
    ft_moving_periodic_plan *p = NULL;
    ft_status st = ft_moving_periodic_plan_create(&p, c, rq);
    if (st != FT_OK) {
        char err[256];
        ft_moving_periodic_check_request(c, rq, err, sizeof err);
        fprintf(stderr, "plan failed (%d): %s\n", (int)st, err);
        exit(2);
    }
    return p;
}

/* One point; stops the program on failure. */
static inline void mpt_eval(ft_moving_periodic_plan *p, double V, double f, double complex *W,
                            double complex *hist, double complex *ex,
                            ft_moving_periodic_point *pt)
{
    ft_status st = ft_moving_periodic_eval(p, V, f, W, hist, ex, pt);
    if (st != FT_OK) {
        fprintf(stderr, "eval V %g f %g failed (%d): %s\n", V, f, (int)st,
                ft_moving_periodic_errmsg(p));
        exit(2);
    }
}

/* One point (V, f) of the request on a plan of its own; a point whose quadrature does not
 * converge fails a check. */
static inline void mpt_eval_once(const ft_cell *c, const ft_moving_periodic_request *rq,
                                 double V, double f, double complex *W, double complex *hist,
                                 double complex *ex)
{
    ft_moving_periodic_plan *p = mpt_plan(c, rq);
    ft_moving_periodic_point pt;
    mpt_eval(p, V, f, W, hist, ex, &pt);
    if (!pt.converged)
        ftt_check(0, "quadrature converged at V %g f %g", V, f);
    ft_moving_periodic_plan_destroy(p);
}

#endif
