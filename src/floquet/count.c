/* Counting natural frequencies (Wittrick and Williams, Q. J. Mech. Appl. Math. 24 (1971)
 * 263-284; docs/theory-bands.md, "Counting natural frequencies"). For an undamped structure
 * assembled from members whose exact dynamic stiffness is known, the number of natural
 * frequencies below omega is J(omega) = J0(omega) + s{K(omega)}: J0 counts those of the members
 * with all their nodes clamped, s{K} the negative eigenvalues of the assembled dynamic
 * stiffness. Condensing a group of degrees of freedom keeps the rule (the inertia of a matrix
 * is that of a block plus that of its Schur complement, Haynsworth 1968), so the cell clamped
 * at its cut has J = J0 + s{K_II}, and the cell closed on itself (periodic or anti-periodic
 * ends) J + s{S_LL + S_RR +- (S_LR + S_RL)}: exact counts, whatever the scan. */
#include <math.h>
#include <stdio.h>

#include "floquet/floquet_internal.h"
#include "floquet/span.h"
#include "model/model_internal.h"
#include "util/error.h"
#include "util/linalg.h"

void ft__floquet_kii_inertia(ft_floquet *fq)
{
    const size_t n = fq->n_int, kl = (size_t)fq->kl, ld = kl + 1;
    double *W = fq->band_work;
    for (size_t j = 0; j < n; j++)
        for (size_t i = j; i < n && i <= j + kl; i++) {
            double complex v;
            if (n <= DENSE_MAX)
                v = fq->Kii[j * n + i]; /* column-major */
            else
                v = fq->Kii[j * (3 * kl + 1) + 2 * kl + i - j];
            W[j * ld + i - j] = creal(v);
        }
    fq->neg_kii = (long)ft__sym_band_negcount(W, n, kl, fq->kii_scale);
}

/* The natural frequencies below omega of a support body with its fasteners clamped: the
 * negative eigenvalues of its sleeper's (heave, pitch) stiffness at omega (springs and masses
 * have no modes of their own: the count is the inertia alone). */
static int body_count(const fq_body *b, double omega)
{
    const ft_support *s = &b->src->support;
    if (s->kind == FT_SUPPORT_RIGID || !s->has_ballast)
        return 0;
    const double w2 = omega * omega;
    const double kp = creal(ft_spring_stiffness(&s->pad, omega, 1));
    const double kb = s->hanging ? 0.0 : creal(ft_spring_stiffness(&s->ballast, omega, 1));
    const double ms = s->has_sleeper ? s->sleeper_mass : 0.0;
    const double Kzz = kb + (double)b->n_f * kp - w2 * ms;
    if (!b->pitch)
        return Kzz < 0.0;
    const double kt = s->hanging ? 0.0 : creal(ft_spring_stiffness(&s->ballast_pitch, omega, 1));
    const double J = s->has_sleeper ? s->sleeper_pitch_inertia : 0.0;
    const double a0 = b->arm[0], a1 = b->arm[1];
    return ft__sym2_neg(Kzz, kp * (a0 + a1), kt + kp * (a0 * a0 + a1 * a1) - w2 * J);
}

ft_status ft__floquet_clamped_count(ft_floquet *fq, double omega, long *count)
{
    ft__beam beam;
    ft__beam_eval(&beam, &fq->beam_c, omega, 1); /* ft__beam_at's bits, from the plan */
    ft__rail_props rp;
    ft__rail_props_get(&fq->cell.rail, &rp);
    long J = fq->neg_kii;
    for (size_t j = 0; j < fq->n_len; j++) {
        long c;
        if (ft__span_clamped_count(&beam, &rp, fq->len[j], omega, &c) != 0) {
            snprintf(fq->errmsg, sizeof fq->errmsg,
                     "a span piece at a clamped-clamped natural frequency (count)");
            return FT_ERR_NUMERIC;
        }
        J += c * fq->len_mult[j];
    }
    for (size_t i = 0; i < fq->n_body; i++)
        J += body_count(&fq->body[i], omega);
    *count = J;
    return FT_OK;
}

/* The periodic (sign +1) or anti-periodic (-1) closure of the real part of S. */
static int closed_neg(const double complex *S, double sign)
{
    const double p = creal(S[0] + S[10] + sign * (S[2] + S[8]));
    const double q = 0.5 * creal(S[1] + S[11] + S[4] + S[14] + sign * (S[3] + S[9] + S[6] + S[12]));
    const double r = creal(S[5] + S[15] + sign * (S[7] + S[13]));
    return ft__sym2_neg(p, q, r);
}

/* Condense, Bloch waves and counts on one cut. */
static ft_status solve_count_on(ft_floquet *fq, double omega, ft_bloch_wave *waves,
                                long counts[2])
{
    ft_status st = ft__floquet_bloch(fq, omega, 1, waves);
    long J = 0;
    if (st == FT_OK)
        st = ft__floquet_clamped_count(fq, omega, &J);
    if (st != FT_OK)
        return st;
    counts[0] = J + closed_neg(fq->S, 1.0);
    counts[1] = J + closed_neg(fq->S, -1.0);
    return FT_OK;
}

ft_status ft__floquet_solve_count(ft_floquet *fq, double omega, ft_bloch_wave *waves,
                                  long counts[2])
{
    if (!(omega > 0.0) || !isfinite(omega)) {
        snprintf(fq->errmsg, sizeof fq->errmsg, "frequency must be > 0");
        return ft__publish(FT_ERR_INVALID, fq->errmsg);
    }
    ft_status st = ft__floquet_condense_cut(fq, omega, 1, 1);
    if (st == FT_OK)
        st = solve_count_on(ft__floquet_cut(fq), omega, waves, counts);
    return ft__publish(ft__floquet_cut_status(fq, st), fq->errmsg);
}
