/* floqtrack — the moving-frame dispersion polynomial of a rail on a Winkler foundation, its
 * roots, the classification of propagating waves (ahead / behind the load) and the
 * steady-state response by residues (docs/theory-moving.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/model_internal.h"
#include "moving_internal.h"
#include "util/error.h"
#include "util/util.h"

#define SQRT2 FT__MV_SQRT2

static ft_status fail(char *err, size_t errlen, const char *msg, double value)
{
    ft__set_err(err, errlen, "%s, got %.6g", msg, value);
    return FT_ERR_INVALID;
}

ft_status ft__mv_model_init(ft__mv_model *model, const ft_rail *rail, const ft_spring *foundation,
                           char *err, size_t errlen)
{
    if (err && errlen > 0) {
        err[0] = '\0';
    }
    if (!model || !rail || !foundation) {
        if (err && errlen > 0) {
            snprintf(err, errlen, "moving load: rail and foundation must not be NULL");
        }
        return FT_ERR_INVALID;
    }
    memset(model, 0, sizeof *model);
    if (rail->beam != FT_BEAM_EULER_BERNOULLI && rail->beam != FT_BEAM_RAYLEIGH &&
        rail->beam != FT_BEAM_TIMOSHENKO) {
        return fail(err, errlen, "moving load: unknown beam theory", (double)rail->beam);
    }
    if (!(rail->E > 0.0) || !isfinite(rail->E)) {
        return fail(err, errlen, "moving load: rail E must be > 0 Pa", rail->E);
    }
    if (!(rail->second_moment > 0.0) || !isfinite(rail->second_moment)) {
        return fail(err, errlen, "moving load: rail I must be > 0 m^4", rail->second_moment);
    }
    if (!(rail->mass > 0.0) || !isfinite(rail->mass)) {
        return fail(err, errlen, "moving load: rail mass must be > 0 kg/m", rail->mass);
    }
    if (!(rail->loss_factor >= 0.0) || !isfinite(rail->loss_factor)) {
        return fail(err, errlen, "moving load: rail loss factor must be >= 0",
                    rail->loss_factor);
    }
    if (rail->beam != FT_BEAM_EULER_BERNOULLI && (!(rail->A > 0.0) || !isfinite(rail->A))) {
        return fail(err, errlen, "moving load: rail A must be > 0 m^2 for Rayleigh and "
                    "Timoshenko rails", rail->A);
    }
    if (rail->beam == FT_BEAM_TIMOSHENKO) {
        if (!(rail->G > 0.0) || !isfinite(rail->G)) {
            return fail(err, errlen, "moving load: rail G must be > 0 Pa for a Timoshenko rail",
                        rail->G);
        }
        if (!(rail->kappa > 0.0) || !isfinite(rail->kappa)) {
            return fail(err, errlen, "moving load: rail kappa must be > 0 for a Timoshenko "
                        "rail", rail->kappa);
        }
    }
    if (!(foundation->stiffness > 0.0) || !isfinite(foundation->stiffness)) {
        return fail(err, errlen, "moving load: foundation stiffness must be > 0 N/m^2",
                    foundation->stiffness);
    }
    if (!(foundation->loss_factor >= 0.0) || !isfinite(foundation->loss_factor)) {
        return fail(err, errlen, "moving load: foundation loss factor must be >= 0",
                    foundation->loss_factor);
    }
    if (!(foundation->damping >= 0.0) || !isfinite(foundation->damping)) {
        return fail(err, errlen, "moving load: foundation damping must be >= 0 N s/m^2",
                    foundation->damping);
    }

    ft__rail_props rp;
    ft__rail_props_get(rail, &rp);
    double EI = rp.EI;
    double m = rp.rhoA;
    double c = foundation->stiffness;
    ft_moving_scales *sc = &model->sc;
    sc->length_m = pow(EI / c, 0.25);
    sc->omega_rad_s = sqrt(c / m);
    sc->speed_m_s = pow(4.0 * c * EI / (m * m), 0.25);
    sc->static_deflection_m_per_n = SQRT2 / (4.0 * c * sc->length_m);
    model->s_unit = sc->length_m * sc->omega_rad_s;
    model->beam = rail->beam;
    model->c = c;
    model->alpha = CMPLX(1.0, rail->loss_factor);
    model->beta = 1.0;
    model->fnd = CMPLX(1.0, foundation->loss_factor);
    model->hhat = foundation->damping / sqrt(c * m);
    sc->damping = model->hhat;
    if (rail->beam != FT_BEAM_EULER_BERNOULLI) {
        model->eps = rail->second_moment / (rail->A * sc->length_m * sc->length_m);
        sc->bar_wave_m_s = sqrt(rp.EA / m);
    }
    if (rail->beam == FT_BEAM_TIMOSHENKO) {
        double kGA = rp.kGA;
        model->gam = sqrt(c * EI) / kGA;
        model->beta = CMPLX(1.0, rail->loss_factor);
        sc->V_G = 1.0 / sqrt(model->eps * model->gam);
        sc->shear_wave_m_s = sqrt(kGA / m);
    }
    sc->rotary = model->eps;
    sc->shear = model->gam;
    model->damped = rail->loss_factor > 0.0 || foundation->loss_factor > 0.0 ||
                    foundation->damping > 0.0;
    model->eta_r = rail->loss_factor;
    model->eta_f = foundation->loss_factor;
    model->loss = FT_MOVING_LOSS_CAUSAL;
    if (!isfinite(sc->length_m) || !isfinite(sc->speed_m_s) || !(sc->length_m > 0.0)) {
        return fail(err, errlen, "moving load: rail and foundation give no finite length scale",
                    sc->length_m);
    }
    return FT_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Polynomials
 * ------------------------------------------------------------------------------------------- */

/* P and N for the stiffness factors al (bending), be (shear), fn (foundation) and viscous h. */
static void poly_of(const ft__mv_model *model, double Omega, double s, double complex al,
                    double complex be, double complex fn, double h, double complex P[5],
                    double complex N[3])
{
    double eps = model->eps;
    double gam = model->gam;
    /* Y = Omega + s k, Y^2 = Omega^2 + 2 Omega s k + s^2 k^2 */
    double y0 = Omega * Omega, y1 = 2.0 * Omega * s, y2 = s * s;
    /* A = beta (alpha k^4 - eps k^2 Y^2): degrees 2..4 */
    double complex A2 = -be * eps * y0;
    double complex A3 = -be * eps * y1;
    double complex A4 = be * (al - eps * y2);
    /* B = f + i h Y - Y^2 */
    double complex B0 = fn + FT__MV_I * h * Omega - y0;
    double complex B1 = FT__MV_I * h * s - y1;
    double complex B2 = -y2;
    /* C = beta + alpha gam k^2 - eps gam Y^2 */
    double complex C0 = be - eps * gam * y0;
    double complex C1 = -eps * gam * y1;
    double complex C2 = al * gam - eps * gam * y2;
    P[0] = B0 * C0;
    P[1] = B0 * C1 + B1 * C0;
    P[2] = A2 + B0 * C2 + B1 * C1 + B2 * C0;
    P[3] = A3 + B1 * C2 + B2 * C1;
    P[4] = A4 + B2 * C2;
    N[0] = C0;
    N[1] = C1;
    N[2] = C2;
}

void ft__mv_poly(const ft__mv_model *model, double Omega, double s, int undamped,
                double complex P[5], double complex N[3])
{
    if (undamped) {
        poly_of(model, Omega, s, 1.0, 1.0, 1.0, 0.0, P, N);
    } else {
        poly_of(model, Omega, s, model->alpha, model->beta, model->fnd, model->hhat, P, N);
    }
}

void ft__mv_poly_signed(const ft__mv_model *model, double Omega, double s, int sg,
                        double complex P[5], double complex N[3])
{
    double er = sg * model->eta_r, ef = sg * model->eta_f;
    double complex be = model->gam > 0.0 ? CMPLX(1.0, er) : 1.0;
    poly_of(model, Omega, s, CMPLX(1.0, er), be, CMPLX(1.0, ef), model->hhat, P, N);
}

void ft__mv_g(const ft__mv_model *model, double k, double Y, ft__mv_gderiv *d)
{
    /* G = k^2 (k^2 - eps Y^2) + (1 - Y^2)(1 + gam k^2 - eps gam Y^2) */
    double e = model->eps, g = model->gam;
    double k2 = k * k, Y2 = Y * Y;
    double C = 1.0 + g * k2 - e * g * Y2;
    d->G = k2 * (k2 - e * Y2) + (1.0 - Y2) * C;
    d->Gk = 4.0 * k2 * k - 2.0 * e * k * Y2 + (1.0 - Y2) * 2.0 * g * k;
    d->GY = -2.0 * e * k2 * Y - 2.0 * Y * C + (1.0 - Y2) * (-2.0 * e * g * Y);
    d->Gkk = 12.0 * k2 - 2.0 * e * Y2 + (1.0 - Y2) * 2.0 * g;
    d->GkY = -4.0 * e * k * Y - 4.0 * g * k * Y;
    d->GYY = -2.0 * e * k2 - 2.0 * C + 8.0 * e * g * Y2 - 2.0 * e * g * (1.0 - Y2);
}

/* ---------------------------------------------------------------------------------------------
 * Classification
 * ------------------------------------------------------------------------------------------- */

/* Roots k of the moving-frame polynomial P (degree 4): real = 1 for the undamped polynomial
 * (real coefficients: ft__mv_roots_real on the real parts), else ft__mv_roots_complex. Returns
 * their number, or -1 on failure. */
static int poly_roots(const double complex P[5], int real, double complex roots[4])
{
    if (real) {
        double a[5];
        for (int i = 0; i < 5; i++) {
            a[i] = creal(P[i]);
        }
        return ft__mv_roots_real(a, 4, roots);
    }
    return ft__mv_roots_complex(P, 4, roots);
}

ft_status ft__mv_classify(const ft__mv_model *model, double Omega, double s,
                         ft_moving_region_point *pt)
{
    double complex P[5], N[3];
    ft__mv_poly(model, Omega, s, 1, P, N);
    double complex roots[4];
    int n = poly_roots(P, 1, roots);
    if (n < 0) {
        return FT_ERR_NUMERIC;
    }
    int ahead = 0, behind = 0;
    for (int i = 0; i < n; i++) {
        if (cimag(roots[i]) != 0.0) {
            continue;
        }
        double k = creal(roots[i]);
        ft__mv_gderiv d;
        ft__mv_g(model, k, Omega + s * k, &d);
        double Pk = d.Gk + s * d.GY;
        double POm = d.GY;
        /* moving-frame group velocity dOmega/dk = -P_k / P_Omega = c_g - s */
        double v = -Pk / POm;
        if (v >= 0.0) {
            ahead++;
        } else {
            behind++;
        }
    }
    pt->V0 = s / SQRT2;
    pt->Omega = Omega;
    pt->n_ahead = ahead;
    pt->n_behind = behind;
    pt->n_propagating = ahead + behind;
    pt->region = FT_MOVING_REGION(ahead, behind);
    return FT_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Response by residues
 * ------------------------------------------------------------------------------------------- */

ft_status ft__mv_residues(const double complex P[5], const double complex N[3], int real,
                          const double *xihat, size_t n, double complex *what)
{
    double complex roots[4];
    int nr = poly_roots(P, real, roots);
    if (nr < 2) {
        return FT_ERR_NUMERIC;
    }
    int deg = ft__mv_degree(P, 4);
    double complex res[4];
    for (int j = 0; j < nr; j++) {
        double complex dP;
        ft__mv_horner(P, deg, roots[j], &dP);
        double complex Nk = N[0] + roots[j] * (N[1] + roots[j] * N[2]);
        double im = cimag(roots[j]);
        if (im == 0.0 || fabs(im) <= 1e-13 * (1.0 + cabs(roots[j])) || dP == 0.0) {
            return FT_ERR_INVALID; /* a real (radiating) root: the integral needs damping */
        }
        res[j] = Nk / dP;
    }
    for (size_t i = 0; i < n; i++) {
        double x = xihat[i];
        double complex sum = 0.0;
        if (x >= 0.0) {
            /* close in the lower half-plane (clockwise): -2 pi i sum / 2 pi */
            for (int j = 0; j < nr; j++) {
                if (cimag(roots[j]) < 0.0) {
                    sum += res[j] * cexp(-FT__MV_I * roots[j] * x);
                }
            }
            what[i] = -FT__MV_I * sum;
        } else {
            for (int j = 0; j < nr; j++) {
                if (cimag(roots[j]) > 0.0) {
                    sum += res[j] * cexp(-FT__MV_I * roots[j] * x);
                }
            }
            what[i] = FT__MV_I * sum;
        }
    }
    return FT_OK;
}

ft_status ft__mv_response(const ft__mv_model *model, double Omega, double s, int undamped,
                         const double *xihat, size_t n, double complex *what)
{
    double complex P[5], N[3];
    int lossy = model->eta_r > 0.0 || model->eta_f > 0.0;
    if (!undamped && lossy && model->loss == FT_MOVING_LOSS_CAUSAL) {
        if (s > 0.0) {
            return ft__mv_response_causal(model, Omega, s, xihat, n, what);
        }
        /* V = 0: every wave has the ground frequency Omega >= 0; at Omega = 0 the static
         * stiffness is real (sgn 0 = 0) */
        ft__mv_poly_signed(model, Omega, s, Omega > 0.0 ? 1 : 0, P, N);
        return ft__mv_residues(P, N, 0, xihat, n, what);
    }
    ft__mv_poly(model, Omega, s, undamped, P, N);
    return ft__mv_residues(P, N, undamped, xihat, n, what);
}

/* ---------------------------------------------------------------------------------------------
 * Public single-point functions
 * ------------------------------------------------------------------------------------------- */

ft_status ft_moving_continuous_check(const ft_rail *rail, const ft_spring *foundation,
                                     char *err, size_t errlen)
{
    ft__mv_model model;
    return ft__mv_model_init(&model, rail, foundation, err, errlen);
}

ft_status ft_moving_continuous_scales(const ft_rail *rail, const ft_spring *foundation,
                                      ft_moving_scales *scales)
{
    ft__mv_model model;
    if (!scales) {
        return FT_ERR_INVALID;
    }
    ft_status st = ft__mv_model_init(&model, rail, foundation, NULL, 0);
    if (st != FT_OK) {
        return st;
    }
    *scales = model.sc;
    return FT_OK;
}

static int point_ok(double speed_m_s, double f_hz)
{
    return isfinite(speed_m_s) && isfinite(f_hz) && speed_m_s >= 0.0 && f_hz >= 0.0;
}

ft_status ft_moving_continuous_classify(const ft_rail *rail, const ft_spring *foundation,
                                        double speed_m_s, double f_hz,
                                        ft_moving_region_point *point)
{
    ft__mv_model model;
    ft_status st = ft__mv_model_init(&model, rail, foundation, NULL, 0);
    if (st != FT_OK) {
        return st;
    }
    if (!point || !point_ok(speed_m_s, f_hz)) {
        return FT_ERR_INVALID;
    }
    double Omega = 2.0 * FT__MV_PI * f_hz / model.sc.omega_rad_s;
    double s = speed_m_s / model.s_unit;
    st = ft__mv_classify(&model, Omega, s, point);
    point->speed_m_s = speed_m_s;
    point->f_hz = f_hz;
    return st;
}

ft_status ft_moving_continuous_roots(const ft_rail *rail, const ft_spring *foundation,
                                     double speed_m_s, double f_hz, int undamped,
                                     double complex k_per_m[4], size_t *n)
{
    ft__mv_model model;
    ft_status st = ft__mv_model_init(&model, rail, foundation, NULL, 0);
    if (st != FT_OK) {
        return st;
    }
    if (!k_per_m || !n || !point_ok(speed_m_s, f_hz)) {
        return FT_ERR_INVALID;
    }
    double Omega = 2.0 * FT__MV_PI * f_hz / model.sc.omega_rad_s;
    double s = speed_m_s / model.s_unit;
    double complex P[5], N[3], r[4];
    int damped = !undamped && model.damped;
    ft__mv_poly(&model, Omega, s, !damped, P, N);
    int nr = poly_roots(P, !damped, r);
    if (nr < 0) {
        return FT_ERR_NUMERIC;
    }
    for (int i = 0; i < nr; i++) {
        k_per_m[i] = r[i] / model.sc.length_m;
    }
    *n = (size_t)nr;
    return FT_OK;
}

ft_status ft_moving_continuous_response(const ft_rail *rail, const ft_spring *foundation,
                                        double speed_m_s, double f_hz, double force_n,
                                        const double *xi_m, size_t n, double complex *w_m)
{
    return ft_moving_continuous_response_loss(rail, foundation, FT_MOVING_LOSS_CAUSAL,
                                              speed_m_s, f_hz, force_n, xi_m, n, w_m);
}

ft_status ft_moving_continuous_response_loss(const ft_rail *rail, const ft_spring *foundation,
                                             ft_moving_loss_model loss, double speed_m_s,
                                             double f_hz, double force_n, const double *xi_m,
                                             size_t n, double complex *w_m)
{
    ft__mv_model model;
    ft_status st = ft__mv_model_init(&model, rail, foundation, NULL, 0);
    if (st != FT_OK) {
        return st;
    }
    if ((n > 0 && (!xi_m || !w_m)) || !point_ok(speed_m_s, f_hz) || !isfinite(force_n) ||
        (loss != FT_MOVING_LOSS_CAUSAL && loss != FT_MOVING_LOSS_AS_WRITTEN)) {
        return FT_ERR_INVALID;
    }
    model.loss = loss;
    double Omega = 2.0 * FT__MV_PI * f_hz / model.sc.omega_rad_s;
    double s = speed_m_s / model.s_unit;
    double L = model.sc.length_m;
    double scale = force_n / (model.c * L);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(xi_m[i])) {
            return FT_ERR_INVALID;
        }
    }
    /* Evaluate in chunks so that no allocation is needed. */
    double xh[64];
    double complex wh[64];
    for (size_t i0 = 0; i0 < n; i0 += 64) {
        size_t m = n - i0 < 64 ? n - i0 : 64;
        for (size_t i = 0; i < m; i++) {
            xh[i] = xi_m[i0 + i] / L;
        }
        st = ft__mv_response(&model, Omega, s, !model.damped, xh, m, wh);
        if (st != FT_OK) {
            return st;
        }
        for (size_t i = 0; i < m; i++) {
            w_m[i0 + i] = scale * wh[i];
        }
    }
    return FT_OK;
}

static const char *const region_names[5][5] = {
    {"A0B0", "A0B1", "A0B2", "A0B3", "A0B4"},
    {"A1B0", "A1B1", "A1B2", "A1B3", "A1B4"},
    {"A2B0", "A2B1", "A2B2", "A2B3", "A2B4"},
    {"A3B0", "A3B1", "A3B2", "A3B3", "A3B4"},
    {"A4B0", "A4B1", "A4B2", "A4B3", "A4B4"},
};

const char *ft_moving_region_name(int region)
{
    int a = region / 10, b = region % 10;
    if (region < 0 || a > 4 || b > 4 || a + b > 4) {
        return "invalid";
    }
    return region_names[a][b];
}

static const char *const loss_model_names[] = {"causal", "as-written"};
FT__ENUM_NAMES(ft_moving_loss_model, ft_moving_loss_model, loss_model_names)
