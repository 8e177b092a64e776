/* floqtrack tests/moving — what the moving-load tests share: the checks of tests/common/ft_test.h
 * (ftt_check, ftt_close, ftt_close_c, ftt_summary) and its continuous-foundation track
 * (ftt_uic60e1, a UIC60-like rail per rail, on ftt_winkler, a ballasted-track foundation).
 *
 * <complex.h>'s I is undefined here so that a stray use fails (the second moment of area is
 * ft_rail.second_moment); the imaginary unit is MT_I. */
#ifndef FT_MTEST_H
#define FT_MTEST_H

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/model.h"
#include "floqtrack/moving_load.h"
#include "ft_test.h"

#undef I
#define MT_I _Complex_I

#endif
