/* Internals of the model shared with the analyses (not installed). */
#ifndef FT_MODEL_INTERNAL_H
#define FT_MODEL_INTERNAL_H

/* x reduced to [0, period): a position along the rail within its cell. */
double ft__wrap(double x, double period);

#endif
