/* tests/fuzz — the data readers: any bytes as a measured profile (time domain,
 * ft_time_domain_profile_read_csv and the loader's check of rail_surface.file) or as measured
 * receptances / decay rates of a fit (the loader's fit.measured reader). The first byte picks
 * the reader, the rest is the file. Messages are one printable line and quote at most a short
 * excerpt of the file. */
#include "floqtrack/time_domain.h"
#include "fuzz_common.h"

#define TRACK                                                                                      \
    "rail: {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60.0, A: 7.69e-3, G: 8.1e10,\n"        \
    "       kappa: 0.4, loss_factor: 0.02}\n"                                                      \
    "support:\n"                                                                                   \
    "  pad:     {stiffness: 120e6, loss_factor: 0.25}\n"                                           \
    "  sleeper: {mass: 140}\n"                                                                     \
    "  ballast: {stiffness: 50e6, loss_factor: 1.0}\n"                                             \
    "layout: {kind: classic, spacing: 0.6}\n"

static const char profile_study[] =
    TRACK "analyses:\n"
          "  time_domain:\n"
          "    speeds: {min: 40, max: 60, step: 10, unit: km/h}\n"
          "    vehicle: {wheel_mass: 586, hertz_constant: 9.3e10}\n"
          "    rail_surface: {kind: measured, file: data.csv}\n"
          "    track_length: 60\n";

static const char fit_study[] =
    TRACK "analyses: {receptance: {f_min: 30, f_max: 2000, points: 20}}\n"
          "fit:\n"
          "  parameters:\n"
          "    support.pad.stiffness: {min: 30e6, max: 1e9, log: true}\n"
          "  measured:\n"
          "    - {file: data.csv, load_at: support}\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    const int which = data[0] % 3;
    fz_write("data.csv", data + 1, size - 1);
    if (which == 0) {
        ft_time_domain_profile prof;
        char err[1024];
        if (ft_time_domain_profile_read_csv(fz_path("data.csv"), &prof, err, sizeof err) == FT_OK)
            ft_time_domain_profile_free(&prof);
        else
            fz_check_message("profile reader message", err);
    } else if (which == 1) {
        fz_load(fz_write("profile.yaml", profile_study, sizeof profile_study - 1), NULL, 0);
    } else {
        fz_load(fz_write("fit.yaml", fit_study, sizeof fit_study - 1), NULL, 0);
    }
    return 0;
}
