/* floqtrack — optimisation and calibration, internal interface (include/floqtrack/optimise.h). */
#ifndef FT_OPTIMISE_OPT_INTERNAL_H
#define FT_OPTIMISE_OPT_INTERNAL_H

#include "floqtrack/floqtrack.h"
#include "floqtrack/optimise.h"

/* The study at one point of the search and what has been evaluated on it. */
typedef struct ft__point {
    ft_study_set set;          /* one case                                                   */
    int has_set;
    ft_cell cell;              /* built on first need                                        */
    int has_cell;
    ft_run *run;               /* the runner's figures, on first need                        */
} ft__point;

/* Load the study at the given key values through the source. */
ft_status ft__point_load(ft__point *p, const ft_study_source *src, const ft_override *ov,
                         size_t n);
void ft__point_free(ft__point *p);

/* The probe's value at the point (NaN where it does not exist: a figure the case does not
 * have). A failure of the study or of a solver is an error (message in ft_errmsg()). */
ft_status ft__probe_eval(ft__point *p, const ft_probe *probe, double *value);

/* The cell of the point (built once). */
ft_status ft__point_cell(ft__point *p, const ft_cell **cell);

/* Variables: normalised u in [0, 1] <-> physical values. */
double ft__var_value(const ft_opt_variable *v, double u);
double ft__var_unit(const ft_opt_variable *v, double x);
/* dx/du at u (for the standard errors). */
double ft__var_slope(const ft_opt_variable *v, double u);

/* The key values of a point: the variables, then the ties (texts in values[i], shortest exact
 * form). overrides and values hold n_variables + n_ties entries. */
void ft__key_values(const ft_opt_variable *vars, size_t n_vars, const ft_opt_tie *ties,
                    size_t n_ties, const double *x, ft_override *overrides, char (*values)[40]);

/* The i-th point (i >= 1) of the Halton sequence in dimension d < 16, in (0, 1). */
double ft__halton(size_t i, size_t d);

/* Check variables (paths, bounds) for messages starting with what ("optimise", "fit"). */
ft_status ft__check_variables(const ft_opt_variable *v, size_t n, const char *what);

/* How an NLopt run ended (an nlopt_result) as a stop reason. */
ft_opt_stop ft__stop_of(int nlopt_status);

/* Check an NLopt algorithm name; *alg receives it. */
ft_status ft__nlopt_algorithm(const char *name, const char *what, int *alg);

#endif
