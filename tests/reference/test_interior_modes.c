/* tests/reference — the library at the natural frequencies of its own interior problem.
 *
 * The library condenses every interior degree of freedom onto the cut (floquet.h). That needs
 * the dynamic stiffness of the interior with the cut dofs held fixed to be invertible; it is
 * singular exactly at the natural frequencies of the cell clamped at both cut sections
 * (w = psi = 0 at x_cut and x_cut + period). Nothing physical happens to the Bloch waves
 * there, so a correct solver must be as accurate at those frequencies as anywhere else.
 *
 * The frequencies are found with the reference transfer matrix (test_transfer_matrix.c) of the
 * cell measured from the library's cut: with y(0) = (0, 0, M0, Q0), y(P) has w = psi = 0 iff
 * det [[T02, T03], [T12, T13]] = 0. Undamped, the scaled T is real: scan + bisection to
 * adjacent doubles. For an EB classic cell cut mid-bay these include the K-independent
 * antisymmetric clamped-clamped modes of length d (cos l cosh l = 1, n even), which have a node
 * at the support. At each root, and 1e-9 and 1e-6 relative either side, the library's waves are
 * compared with the reference (undamped), tolerance 1e-7 in z as in test_transfer_matrix.c.
 */
#include "refharness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct cellref {
    const ref_beam *b;
    double period;
    size_t n;
    double x[16];
    cplx K[16];
    const ft_support *sup[16];
} cellref;

/* the cell seen from the cut: supports at (x - x_cut) mod P, sorted */
static void from_cut(cellref *c, const ft_cell *cell, double xcut, const ref_beam *b)
{
    c->b = b;
    c->period = cell->period;
    c->n = cell->n_bodies;
    for (size_t j = 0; j < c->n; j++) {
        double x = fmod(cell->bodies[j].x[0] - xcut, cell->period);
        if (x < 0)
            x += cell->period;
        c->x[j] = x;
        c->sup[j] = &cell->bodies[j].support;
    }
    for (size_t i = 1; i < c->n; i++)
        for (size_t j = i; j > 0 && c->x[j - 1] > c->x[j]; j--) {
            double t = c->x[j];
            c->x[j] = c->x[j - 1];
            c->x[j - 1] = t;
            const ft_support *s = c->sup[j];
            c->sup[j] = c->sup[j - 1];
            c->sup[j - 1] = s;
        }
}

static void cell_T(cellref *c, double omega, ref_m4 *T, ref_tm *tm)
{
    for (size_t j = 0; j < c->n; j++)
        c->K[j] = ref_ft_K(c->sup[j], omega, 1);
    ref_tm_init(tm, c->b, 1, omega, c->period / (double)c->n, 0.0);
    ref_tm_cell(tm, c->period, c->n, c->x, c->K, T);
}

/* clamped-clamped determinant in scaled units: the scaling multiplies it by the positive
 * factor D0 D1 / (D2 D3), so its sign (all that the root search uses) is that of the
 * unscaled determinant */
static double clamped_det(cellref *c, double omega)
{
    ref_m4 T;
    ref_tm tm;
    cell_T(c, omega, &T, &tm);
    cplx g = T.a[0][2] * T.a[1][3] - T.a[0][3] * T.a[1][2];
    return creal(g);
}

static void run(const char *label, const ft_cell *cell, const ref_beam *b)
{
    ft_floquet *fq = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    char buf[200];
    if (ft_floquet_create(&fq, cell, &opt) != FT_OK) {
        ftt_require("ft_floquet_create", 0, label);
        ft_floquet_destroy(fq);
        return;
    }
    cellref c;
    from_cut(&c, cell, ft_floquet_cut_position(fq), b);
    double roots[64];
    int nr = 0;
    const int NS = 6000;
    double wprev = 2 * REF_PI * 10.0, gprev = clamped_det(&c, wprev);
    for (int i = 1; i < NS && nr < 64; i++) {
        double w = 2 * REF_PI * ftt_logspace(10.0, 5000.0, i, NS), g = clamped_det(&c, w);
        if ((g < 0) != (gprev < 0)) {
            double lo = wprev, hi = w, glo = gprev;
            for (int it = 0; it < 200; it++) {
                double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi)
                    break;
                double gm = clamped_det(&c, mid);
                if ((gm < 0) == (glo < 0)) {
                    lo = mid;
                    glo = gm;
                } else {
                    hi = mid;
                }
            }
            /* a pole of the support stiffness (undamped sleeper anti-resonance, K -> infinity)
             * also changes the sign: keep only true zeros, |g| small against the bracket */
            double gr = clamped_det(&c, 0.5 * (lo + hi));
            if (fabs(gr) <= 1e-6 * fmin(fabs(gprev), fabs(g)))
                roots[nr++] = 0.5 * (lo + hi);
        }
        wprev = w;
        gprev = g;
    }
    ref_worst wz;
    ref_worst_init(&wz);
    static const double offs[5] = {0.0, 1e-9, -1e-9, 1e-6, -1e-6};
    for (int r = 0; r < nr; r++)
        for (int k = 0; k < 5; k++) {
            double omega = roots[r] * (1.0 + offs[k]);
            ft_bloch_wave w[2];
            if (ft_floquet_solve(fq, omega, 1, w) != FT_OK) {
                ref_worst_add(&wz, NAN, omega / (2 * REF_PI), k);
                continue;
            }
            ref_m4 T;
            ref_tm tm;
            cell_T(&c, omega, &T, &tm);
            cplx zr[2], zg[2] = {w[0].z, w[1].z};
            ref_tm_z(&T, zr, NULL);
            double e = ref_match(zg, zr, 2, 1.0, NULL);
            if (e > 1e-7)
                printf("     %s: %.10f Hz (root %+.0e): library z %.10g%+.3gi, %.10g%+.3gi; "
                       "reference %.10g%+.3gi, %.10g%+.3gi\n",
                       label, omega / (2 * REF_PI), offs[k], creal(zg[0]), cimag(zg[0]),
                       creal(zg[1]), cimag(zg[1]), creal(zr[0]), cimag(zr[0]), creal(zr[1]),
                       cimag(zr[1]));
            ref_worst_add(&wz, e, omega / (2 * REF_PI), k);
        }
    printf("     %s: cut at %.6g m, %d clamped-cell frequencies in 10..5000 Hz:", label,
           ft_floquet_cut_position(fq), nr);
    for (int r = 0; r < nr; r++)
        printf(" %.4f", roots[r] / (2 * REF_PI));
    printf("\n");
    snprintf(buf, sizeof buf, "%s, at %.7f Hz", label, wz.at);
    ftt_within("z at natural frequencies of the clamped cell (undamped)", nr ? wz.err : NAN, 1e-7,
               buf);
    ft_floquet_destroy(fq);
}

int main(void)
{
    ref_beam eb = ref_uic60(REF_EB), tb = ref_uic60(REF_TIMOSHENKO);
    ft_rail reb = ref_ft_rail(&eb), rtb = ref_ft_rail(&tb);
    ft_support sup = ref_ft_classic_support();
    ft_cell cell;
    ft_layout lay = ref_ft_classic_layout(1.2);
    if (ref_ft_build(&cell, &reb, &sup, NULL, &lay) == 0) {
        run("EB classic 1.2 m", &cell, &eb);
        ft_cell_free(&cell);
    }
    lay = ref_ft_classic_layout(0.6);
    if (ref_ft_build(&cell, &rtb, &sup, NULL, &lay) == 0) {
        run("Timoshenko classic 0.6 m", &cell, &tb);
        ft_cell_free(&cell);
    }
    memset(&lay, 0, sizeof lay);
    lay.kind = FT_LAYOUT_BIPERIODIC;
    lay.spacings[0] = 0.5;
    lay.spacings[1] = 0.7;
    if (ref_ft_build(&cell, &rtb, &sup, NULL, &lay) == 0) {
        run("Timoshenko bi-periodic 0.5 + 0.7 m", &cell, &tb);
        ft_cell_free(&cell);
    }
    return ftt_summary("interior_modes");
}
