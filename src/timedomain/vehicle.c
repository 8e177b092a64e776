/* The vehicle above the wheel-rail contact (docs/theory-time-domain.md, "Vehicle"): the wheel
 * mass, optionally a body on the primary suspension, integrated by the same Newmark rule as the
 * track; and the default omega_ref of the loss-factor mapping for a moving run. */
#include "timedomain/td_run.h"

#include <math.h>
#include <string.h>

double ft__td_auto_omega_ref(const ft_time_domain_plan *p, double V)
{
    const ft_time_domain_surface *s = &p->req.rail_surface;
    double f = 100.0;
    if (s->kind == FT_TD_SURFACE_CORRUGATION || s->kind == FT_TD_SURFACE_UNIMODAL
        || s->kind == FT_TD_SURFACE_BIMODAL)
        f = V / s->wavelength;
    f = fmin(fmax(f, 20.0), p->f_max);
    return 2.0 * M_PI * f;
}

void ft__td_vehicle_init(vehicle_state *vs, const ft_time_domain_vehicle *veh, const td_run *R,
                         double g, double zw0)
{
    memset(vs, 0, sizeof *vs);
    vs->two = veh->body_mass > 0.0;
    vs->Mv[0] = veh->wheel_mass;
    vs->Mv[1] = veh->body_mass;
    vs->kv = vs->two ? veh->primary_stiffness : 0.0;
    vs->cv = vs->two ? veh->primary_damping : 0.0;
    vs->g = g;
    vs->z[0] = zw0;
    vs->z[1] = vs->two ? zw0 + veh->body_mass * g / veh->primary_stiffness : 0.0;
    const double kk = vs->kv + R->a1 * vs->cv;
    vs->Ke[0] = kk + R->a0 * vs->Mv[0];
    vs->Ke[1] = vs->Ke[2] = -kk;
    vs->Ke[3] = kk + R->a0 * vs->Mv[1];
    if (vs->two) {
        const double det = vs->Ke[0] * vs->Ke[3] - vs->Ke[1] * vs->Ke[2];
        vs->Kinv[0] = vs->Ke[3] / det;
        vs->Kinv[1] = -vs->Ke[1] / det;
        vs->Kinv[2] = -vs->Ke[2] / det;
        vs->Kinv[3] = vs->Ke[0] / det;
    } else {
        vs->Kinv[0] = 1.0 / vs->Ke[0];
    }
}

/* Predictor: displacements without contact force zA, and h = the wheel's flexibility. */
void ft__td_vehicle_predict(const vehicle_state *vs, const td_run *R, double zA[2], double *h)
{
    double pz[2], qz[2], rhs[2];
    for (int i = 0; i < 2; i++) {
        pz[i] = R->a0 * vs->z[i] + R->a2 * vs->vz[i] + vs->az[i];
        qz[i] = R->a1 * vs->z[i] + vs->vz[i];
    }
    rhs[0] = vs->Mv[0] * (vs->g + pz[0]) + vs->cv * (qz[0] - qz[1]);
    rhs[1] = vs->Mv[1] * (vs->g + pz[1]) + vs->cv * (qz[1] - qz[0]);
    if (vs->two) {
        zA[0] = vs->Kinv[0] * rhs[0] + vs->Kinv[1] * rhs[1];
        zA[1] = vs->Kinv[2] * rhs[0] + vs->Kinv[3] * rhs[1];
    } else {
        zA[0] = vs->Kinv[0] * rhs[0];
        zA[1] = 0.0;
    }
    *h = vs->Kinv[0];
}

void ft__td_vehicle_advance(vehicle_state *vs, const td_run *R, const double zA[2], double P)
{
    const double zn[2] = {zA[0] - P * vs->Kinv[0], vs->two ? zA[1] - P * vs->Kinv[2] : 0.0};
    for (int i = 0; i < (vs->two ? 2 : 1); i++) {
        const double an = R->a0 * (zn[i] - vs->z[i]) - R->a2 * vs->vz[i] - vs->az[i];
        vs->vz[i] += 0.5 * R->dt * (vs->az[i] + an);
        vs->az[i] = an;
        vs->z[i] = zn[i];
    }
}
