/* Names of the time-domain enums (time_domain.h), one table each. */
#include "floqtrack/receptance.h"
#include "floqtrack/time_domain.h"
#include "util/util.h"

static const char *const speed_unit_names[] = {"m/s", "km/h"};
FT__ENUM_NAMES(ft_td_speed_unit, ft_td_speed_unit, speed_unit_names)

static const char *const surface_kind_names[] = {"smooth", "corrugation", "unimodal", "bimodal",
                                                 "measured"};
FT__ENUM_NAMES(ft_td_surface_kind, ft_td_surface_kind, surface_kind_names)

/* A time-domain defect is one of the frequency domain's defect kinds, value for value. */
_Static_assert((int)FT_TD_DEFECT_HANGING == (int)FT_DEFECT_HANGING &&
                   (int)FT_TD_DEFECT_FRACTURED == (int)FT_DEFECT_FRACTURED &&
                   (int)FT_TD_DEFECT_MISSING == (int)FT_DEFECT_MISSING,
               "ft_td_defect_kind and ft_defect_kind share their values");

const char *ft_td_defect_kind_name(ft_td_defect_kind kind)
{
    return ft_defect_kind_name((ft_defect_kind)kind);
}

ft_status ft_td_defect_kind_from_name(const char *name, ft_td_defect_kind *kind)
{
    ft_defect_kind k;
    if (!kind || ft_defect_kind_from_name(name, &k) != FT_OK)
        return FT_ERR_INVALID;
    *kind = (ft_td_defect_kind)k;
    return FT_OK;
}
