/* The finite two-rail track's size estimate (src/tracktd/plan.c), for the run's estimates
 * (src/run/estimate_track.c). */
#ifndef FT_TTD_ESTIMATE_H
#define FT_TTD_ESTIMATE_H

#include "floqtrack/track_time_domain.h"
#include "util/util.h"

/* The plan ft_track_td_plan_create(cell, rq) would make and one run at every speed of rq,
 * estimated in floating point before the track is built (ft__estimate: util.h; only the
 * cell's sleeper types are built, small); FT_ERR_INVALID for what the plan would refuse, its
 * message in the thread's channel. */
ft_status ft__ttd_estimate(const ft_track_cell *cell, const ft_track_td_request *rq,
                           ft__estimate *e);

#endif
