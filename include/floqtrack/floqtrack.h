/* floqtrack — umbrella header. */
#ifndef FLOQTRACK_H
#define FLOQTRACK_H

#include "floqtrack/version.h"
#include "floqtrack/status.h"
#include "floqtrack/model.h"
#include "floqtrack/floquet.h"
#include "floqtrack/bands.h"
#include "floqtrack/study.h"
#include "floqtrack/table.h"
#include "floqtrack/receptance.h"
#include "floqtrack/moving_load.h"
#include "floqtrack/moving_periodic.h"
#include "floqtrack/moving_analysis.h"
#include "floqtrack/time_domain.h"
#include "floqtrack/time_domain_analysis.h"
#include "floqtrack/run.h"
#include "floqtrack/optimise.h"
#include "floqtrack/track.h"
#include "floqtrack/crosscheck.h"
#include "floqtrack/track_time_domain.h"
#include "floqtrack/batch.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN
/* The library's version text, as FLOQTRACK_VERSION when it was built. */
const char *ft_version(void);
FT_API_END

#ifdef __cplusplus
}
#endif

#endif
