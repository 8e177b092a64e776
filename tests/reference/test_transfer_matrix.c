/* tests/reference — reference 3: transfer matrices of Timoshenko / Rayleigh / EB spans.
 *
 * Source: the transfer-matrix method for periodic beams (E. C. Pestel and F. A. Leckie, Matrix
 * Methods in Elastomechanics, 1963; Mead, J. Sound Vib. 40 (1975) 19-39 for the Bloch
 * eigenvalues). Re-derived in refmath.h/.c from the Timoshenko equations with state
 * y = (w, psi, M, Q): y(L) = expm(A L) y(0), a spring K adds Q+ = Q- + K w; T of the cell is the
 * ordered product; its eigenvalues come in pairs (lambda, 1/lambda) (checked in
 * test_ref_self.c) and give z = lambda + 1/lambda = 2 cosh mu. expm: own scaling-and-squaring
 * Taylor series; eigenvalues: LAPACKE_zgeev.
 *
 * The cut stiffness is also compared: from T, the condensed dynamic stiffness of the cell
 * between x_cut and x_cut + period (dofs w_L, psi_L, w_R, psi_R) follows by partitioning
 * (refmath.c). Entries that do not depend on the sign convention of psi (the diagonal and the
 * moduli of the off-diagonal entries) are compared.
 */
#include "refharness.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NF 200

static ref_beam beam_for(ref_theory th)
{
    return ref_uic60(th);
}

static const char *theory_name(ref_theory th)
{
    return th == REF_EB ? "EB" : th == REF_RAYLEIGH ? "Rayleigh" : "Timoshenko";
}

/* Compare the library on `cell` with the transfer-matrix reference over 10 Hz..5 kHz. */
static void compare_cell(const char *label, const ft_cell *cell, const ref_beam *b, int undamped)
{
    char buf[220];
    ft_floquet *fq = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    if (ft_floquet_create(&fq, cell, &opt) != FT_OK) {
        snprintf(buf, sizeof buf, "%s: %s", label, fq ? ft_floquet_errmsg(fq) : "-");
        ftt_require("ft_floquet_create", 0, buf);
        ft_floquet_destroy(fq);
        return;
    }
    size_t nw = ft_floquet_wave_count(fq);
    if (nw != 2) {
        snprintf(buf, sizeof buf, "%s: %zu", label, nw);
        ftt_require("elastic supports: 2 waves", 0, buf);
        ft_floquet_destroy(fq);
        return;
    }
    ref_worst wz = REF_WORST_INIT, wmu = REF_WORST_INIT;
    int invalid = 0;
    ref_sweep sw = ref_sweep_start(fq, NF, undamped);
    while (ref_sweep_next(&sw)) {
        const double f = sw.f, omega = sw.omega;
        const ft_bloch_wave *w = sw.w;
        invalid += ref_ft_wave_invalid(&w[0]) != NULL;
        invalid += ref_ft_wave_invalid(&w[1]) != NULL;
        cplx zr[2];
        if (ref_ft_tm_z(cell, b, omega, undamped, zr) != 0) {
            sw.n_fail++;
            continue;
        }
        cplx zg[2] = {w[0].z, w[1].z};
        int sw;
        ref_worst_add(&wz, ref_match(zg, zr, 2, 1.0, &sw), f, 0);
        for (int j = 0; j < 2; j++) {
            cplx mur = ref_mu_from_z(zr[sw ? 1 - j : j]);
            if (ref_db_per_m(mur, cell->period) > 0.01 && !undamped)
                ref_worst_add(&wmu, ref_mu_err(w[j].mu, mur, 1e-3), f, j);
        }
    }
    snprintf(buf, sizeof buf, "%s: %d failures, %d invalid waves", label, sw.n_fail, invalid);
    ftt_require("solve succeeds, waves valid", sw.n_fail == 0 && invalid == 0, buf);
    /* Reference precision: ~1e-11 in z (test_ref_self.c: zgeev vs characteristic polynomial,
     * 1.2e-11 worst on a 1.3 m cell at 4 kHz); the library's ~1e-12. 1e-7 (brief) is far above
     * both and far below any modelling difference (a shear coefficient off by 1 % moves z by
     * ~1e-3 at 1 kHz). */
    snprintf(buf, sizeof buf, "%s, at %.1f Hz", label, wz.at);
    ftt_within("transfer matrix: z = 2 cosh mu, both waves", wz.err, 1e-7, buf);
    if (!undamped) {
        snprintf(buf, sizeof buf, "%s, at %.1f Hz wave %d", label, wmu.at, wmu.wave);
        ftt_within("transfer matrix: mu where decay > 0.01 dB/m", wmu.err, 1e-7, buf);
    }
    ft_floquet_destroy(fq);
}

static void classic(ref_theory th, int undamped)
{
    ref_beam b = beam_for(th);
    ft_support sup = ref_ft_classic_support();
    ft_cell cell;
    char label[96];
    snprintf(label, sizeof label, "classic %s %s", theory_name(th), undamped ? "undamped" : "damped");
    if (ref_ft_classic_cell(&cell, &b, &sup, 0.6) != 0) {
        ftt_require("build classic", 0, label);
        return;
    }
    compare_cell(label, &cell, &b, undamped);
    ft_cell_free(&cell);
}

static void biperiodic(void)
{
    ref_beam b = beam_for(REF_TIMOSHENKO);
    ft_rail rail = ref_ft_rail(&b);
    ft_support sup = ref_ft_classic_support();
    ft_layout lay;
    memset(&lay, 0, sizeof lay);
    lay.kind = FT_LAYOUT_BIPERIODIC;
    lay.spacings[0] = 0.5;
    lay.spacings[1] = 0.7;
    ft_cell cell;
    if (ref_ft_build(&cell, &rail, &sup, NULL, &lay) != 0) {
        ftt_require("build bi-periodic", 0, NULL);
        return;
    }
    ftt_require("bi-periodic: period 1.2 m, 2 bodies",
                fabs(cell.period - 1.2) < 1e-12 && cell.n_bodies == 2, NULL);
    /* The reference uses its own positions {0, 0.5} (eigenvalues do not depend on the cut). */
    ft_cell mine;
    double x[2] = {0.0, 0.5};
    ft_support s2[2] = {sup, sup};
    if (ref_ft_hand_cell(&mine, &rail, 1.2, 2, x, s2) == 0) {
        ft_floquet *fq = NULL;
        ft_floquet_options opt = ref_ft_opts(5000.0);
        ref_worst wz = REF_WORST_INIT;
        if (ft_floquet_create(&fq, &cell, &opt) == FT_OK) {
            for (int und = 0; und <= 1; und++)
                for (int i = 0; i < NF; i++) {
                    double f = ftt_logspace(10.0, 5000.0, i, NF), omega = 2 * REF_PI * f;
                    ft_bloch_wave w[2];
                    cplx zr[2];
                    if (ft_floquet_solve(fq, omega, und, w) != FT_OK ||
                        ref_ft_tm_z(&mine, &b, omega, und, zr) != 0) {
                        ref_worst_add(&wz, NAN, f, und);
                        continue;
                    }
                    cplx zg[2] = {w[0].z, w[1].z};
                    ref_worst_add(&wz, ref_match(zg, zr, 2, 1.0, NULL), f, und);
                }
        } else {
            ref_worst_add(&wz, NAN, 0, 0);
        }
        char buf[120];
        snprintf(buf, sizeof buf, "spacings 0.5 + 0.7, Timoshenko, at %.1f Hz %s", wz.at,
                 wz.wave ? "undamped" : "damped");
        /* product of two span/support matrices; same tolerance argument as the classic cell */
        ftt_within("bi-periodic: z vs product of 2 span/support matrices", wz.err, 1e-7, buf);
        ft_floquet_destroy(fq);
        ft_cell_free(&mine);
    }
    ft_cell_free(&cell);
}

static void custom3(void)
{
    ref_beam b = beam_for(REF_TIMOSHENKO);
    ft_rail rail = ref_ft_rail(&b);
    ft_support s0 = ref_ft_classic_support();
    ft_support s1 = ref_ft_pad_support(80e6, 0.15, 2e4);
    ft_support s2 = ref_ft_classic_support();
    s2.sleeper_mass = 200.0;
    s2.ballast.stiffness = 80e6;
    ft_custom_support cs[3] = {{0.1, s0}, {0.45, s1}, {0.8, s2}};
    ft_layout lay;
    memset(&lay, 0, sizeof lay);
    lay.kind = FT_LAYOUT_CUSTOM;
    lay.period = 1.3;
    lay.n_custom = 3;
    lay.custom = cs;
    ft_cell cell;
    if (ref_ft_build(&cell, &rail, &s0, NULL, &lay) != 0) {
        ftt_require("build 3-support custom", 0, NULL);
        return;
    }
    compare_cell("custom 3 supports (0.1, 0.45, 0.8 in 1.3 m), damped", &cell, &b, 0);
    compare_cell("custom 3 supports (0.1, 0.45, 0.8 in 1.3 m), undamped", &cell, &b, 1);
    ft_cell_free(&cell);
}

/* The library's cut stiffness vs the one from the reference transfer matrix. */
static void cut_stiffness(ref_theory th)
{
    ref_beam b = beam_for(th);
    ft_support sup = ref_ft_classic_support();
    ft_cell cell;
    char buf[160];
    if (ref_ft_classic_cell(&cell, &b, &sup, 0.6) != 0)
        return;
    ft_floquet *fq = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    if (ft_floquet_create(&fq, &cell, &opt) != FT_OK) {
        ftt_require("ft_floquet_create", 0, NULL);
        ft_cell_free(&cell);
        return;
    }
    double xcut = ft_floquet_cut_position(fq), d = cell.period;
    ref_worst wd = REF_WORST_INIT, wsym = REF_WORST_INIT;
    for (int und = 0; und <= 1; und++)
        for (int i = 0; i < 60; i++) {
            double f, omega;
            ft_bloch_wave w[2];
            if (!ref_ft_sweep_solve(fq, i, 60, und, &f, &omega, w)) {
                ref_worst_add(&wd, NAN, f, und);
                continue;
            }
            const double complex *Dl = ft_floquet_cut_stiffness(fq);
            /* reference cell from x_cut: the support sits at (x_s - x_cut) mod d */
            double xs = fmod(cell.bodies[0].x[0] - xcut, d);
            if (xs < 0)
                xs += d;
            cplx K = ref_ft_K(&sup, omega, und);
            ref_tm tm;
            ref_tm_init(&tm, &b, und, omega, d, 0.0);
            ref_m4 T;
            ref_tm_cell(&tm, d, 1, &xs, &K, &T);
            cplx Dr[16];
            if (ref_tm_cut_stiffness(&tm, &T, Dr) != 0 || !Dl) {
                ref_worst_add(&wd, NAN, f, und);
                continue;
            }
            /* common units: rotations times d (dofs w, d psi) */
            double sc[4] = {1.0, 1.0 / d, 1.0, 1.0 / d};
            double nrm = 0.0, err = 0.0, asym = 0.0;
            for (int r = 0; r < 4; r++)
                for (int c = 0; c < 4; c++)
                    nrm = fmax(nrm, cabs(Dr[4 * r + c]) * sc[r] * sc[c]);
            for (int r = 0; r < 4; r++)
                for (int c = 0; c < 4; c++) {
                    cplx g = Dl[4 * r + c], want = Dr[4 * r + c];
                    double e = (r == c) ? cabs(g - want) : fabs(cabs(g) - cabs(want));
                    err = fmax(err, e * sc[r] * sc[c] / nrm);
                    asym = fmax(asym, cabs(g - Dl[4 * c + r]) * sc[r] * sc[c] / nrm);
                }
            ref_worst_add(&wd, err, f, und);
            ref_worst_add(&wsym, asym, f, und);
        }
    snprintf(buf, sizeof buf, "%s classic, x_cut %.4g m, at %.1f Hz %s", theory_name(th), xcut,
             wd.at, wd.wave ? "undamped" : "damped");
    /* exact on both sides; normwise in (w, d psi) units. Inverting the 2x2 block T12 costs
     * ~ cond(T12) eps; 1e-7 as for z. */
    ftt_within("cut stiffness: diagonal and |off-diagonal| vs reference", wd.err, 1e-7, buf);
    snprintf(buf, sizeof buf, "%s classic, at %.1f Hz", theory_name(th), wsym.at);
    /* reciprocity (Maxwell-Betti): the condensed dynamic stiffness is complex symmetric */
    ftt_within("cut stiffness symmetric (reciprocity)", wsym.err, 1e-9, buf);
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);
}

int main(void)
{
    for (int th = REF_TIMOSHENKO; th >= REF_EB; th--)
        for (int und = 0; und <= 1; und++)
            classic((ref_theory)th, und);
    biperiodic();
    custom3();
    cut_stiffness(REF_TIMOSHENKO);
    cut_stiffness(REF_EB);
    return ftt_summary("transfer_matrix");
}
