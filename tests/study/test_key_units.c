/* tests/study — the unit of a study key (ft_study_key_unit, ft_study_key_column): the column
 * suffixes of docs/outputs.md for the keys of docs/study-format.md. The expected units are
 * those the loader gave before the units moved into its key descriptors (src/study/schema*.c);
 * they name the columns of cases.csv, so a change here is a change of the user's files. */
#include "study_test.h"

typedef struct unit_case {
    const char *path;
    const char *unit; /* NULL: no suffix */
} unit_case;

static const unit_case cases[] = {
    /* the rail, in any section that holds one */
    {"rail.E", "pa"},
    {"rail.G", "pa"},
    {"rail.I", "m4"},
    {"rail.A", "m2"},
    {"rail.mass", "kg_per_m"},
    {"rail.kappa", NULL},
    {"rail.loss_factor", NULL},
    {"rail.beam", NULL},
    /* supports and the continuous foundation */
    {"foundation.stiffness_per_m", "n_per_m2"},
    {"foundation.damping", "n_s_per_m2"},
    {"foundation.loss_factor", NULL},
    {"support.pad.stiffness", "n_per_m"},
    {"support.pad.damping", "n_s_per_m"},
    {"support.pad.loss_factor", NULL},
    {"support_types.soft.pad.stiffness", "n_per_m"},
    {"support.ballast.stiffness", "n_per_m"},
    {"support.ballast.damping", "n_s_per_m"},
    {"support.ballast.pitch_stiffness", "n_m_per_rad"},
    {"support.sleeper.mass", "kg"},
    {"support.sleeper.pitch_inertia", "kg_m2"},
    /* the layout */
    {"layout.spacing", "m"},
    {"layout.spacings", "m"},
    {"layout.spacings[1]", "m"},
    {"layout.gauge", "m"},
    {"layout.fastener_gap", "m"},
    {"layout.period", "m"},
    {"layout.angle_deg", NULL},
    {"layout.kind", NULL},
    /* the time domain */
    {"analyses.time_domain.track_length", "m"},
    {"analyses.time_domain.dt", "s"},
    {"analyses.time_domain.f_max", "hz"},
    {"analyses.time_domain.damping_frequency", "hz"},
    {"analyses.time_domain.run_in", "s"},
    {"analyses.time_domain.vehicle.wheel_mass", "kg"},
    {"analyses.time_domain.vehicle.body_mass", "kg"},
    {"analyses.time_domain.vehicle.primary_stiffness", "n_per_m"},
    {"analyses.time_domain.vehicle.primary_damping", "n_s_per_m"},
    {"analyses.time_domain.vehicle.hertz_constant", NULL},
    {"analyses.time_domain.vehicle.hertz.wheel_radius", "m"},
    {"analyses.time_domain.vehicle.hertz.rail_profile_radius", "m"},
    {"analyses.time_domain.vehicle.hertz.wheel_profile_radius", "m"},
    {"analyses.time_domain.vehicle.hertz.rail_radius", "m"},
    {"analyses.time_domain.vehicle.hertz.E", "pa"},
    {"analyses.time_domain.vehicle.hertz.poisson", NULL},
    {"analyses.time_domain.rail_surface.amplitude", "m"},
    {"analyses.time_domain.rail_surface.wavelength", "m"},
    {"analyses.time_domain.rail_surface.start", "m"},
    {"analyses.time_domain.rail_surface.end", "m"},
    {"analyses.time_domain.rail_surface.depth", "m"},
    {"analyses.time_domain.rail_surface.depth2", "m"},
    {"analyses.time_domain.rail_surface.length", "m"},
    {"analyses.time_domain.rail_surface.flank", "m"},
    {"analyses.time_domain.rail_surface.offset", "m"},
    {"analyses.time_domain.speeds.min", NULL}, /* the study chooses the unit */
    /* frequency grids and loads */
    {"analyses.bands.f_min", "hz"},
    {"analyses.bands.f_max", "hz"},
    {"analyses.bands.f_step", "hz"},
    {"analyses.bands.points", NULL},
    {"analyses.receptance.f_min", "hz"},
    {"analyses.receptance.f_max", "hz"},
    {"analyses.receptance.points", NULL},
    {"analyses.crosscheck.f_min", "hz"},
    {"analyses.crosscheck.f_max", "hz"},
    {"analyses.crosscheck.track_length", "m"},
    {"analyses.crosscheck.n_cells", NULL},
    {"analyses.moving_load.F", "n"},
    {"analyses.moving_load.F0", "n"},
    {"analyses.moving_load.dimensionless", NULL},
    /* not keys of a section with units, or no key at all */
    {"E", NULL},
    {"spacing", NULL},
    {"mass", NULL},
    {"", NULL},
    {"layout.spacing.extra", NULL},
    {"xrail.E", NULL},
};

int main(void)
{
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *got = ft_study_key_unit(cases[i].path);
        if (cases[i].unit)
            CHECK_STR(got, cases[i].unit);
        else if (got) {
            fprintf(stderr, "%s: unit \"%s\", expected none\n", cases[i].path, got);
            ftt_count(0);
        } else
            ftt_count(1);
    }
    CHECK(ft_study_key_unit(NULL) == NULL);
    char col[64];
    CHECK(ft_study_key_column("support.pad.stiffness", col, sizeof col) == 29);
    CHECK_STR(col, "support.pad.stiffness_n_per_m");
    CHECK(ft_study_key_column("layout.angle_deg", col, sizeof col) == 16);
    CHECK_STR(col, "layout.angle_deg");
    return ftt_summary("study_key_units");
}
