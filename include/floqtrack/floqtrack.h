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


const char *ft_version(void);

#endif
