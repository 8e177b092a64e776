/* floqtrack — umbrella header. */
#ifndef FLOQTRACK_H
#define FLOQTRACK_H

#include "floqtrack/status.h"
#include "floqtrack/model.h"
#include "floqtrack/floquet.h"
#include "floqtrack/bands.h"
#include "floqtrack/study.h"
#include "floqtrack/table.h"
#include "floqtrack/receptance.h"
#include "floqtrack/moving_load.h"
#include "floqtrack/moving_periodic.h"
#include "floqtrack/time_domain.h"
#include "floqtrack/crosscheck.h"

#define FLOQTRACK_VERSION "0.1.0"

const char *ft_version(void);

#endif
