/* optimize.h: suspension tuning for comfort and road holding on an ISO 8608 road, under stroke,
 * travel, sag and body-frequency constraints (docs/ride.md §5). */
#ifndef STV_OPTIMIZE_H
#define STV_OPTIMIZE_H

#include <stddef.h>

#include "stv/error.h"
#include "stv/model.h"
#include "stv/road.h"

/* Free parameters (bits of free_mask, as in the study file's [optimize]). */
enum { STV_OPT_KF = 1, STV_OPT_KR = 2, STV_OPT_CF = 4, STV_OPT_CR = 8 };
#define STV_OPT_NPARAM     4 /* index 0 kF, 1 kR, 2 cF, 3 cR */
#define STV_OPT_MAX_STARTS 64
#define STV_OPT_MAX_SPEEDS 16

/* What is minimized (the speed-weighted mean over the speeds of):
 * comfort, the ISO 2631-1 Wk RMS rider acceleration a_w (m/s²); road holding,
 * the RMS dynamic tyre load over the static wheel load, mean of front and
 * rear (-); or the weighted sum w a_w/a_w,nom + (1 − w) R/R_nom (-). */
typedef enum stv_opt_objective {
    STV_OPT_COMFORT = 0,
    STV_OPT_ROAD_HOLDING = 1,
    STV_OPT_WEIGHTED = 2
} stv_opt_objective;

/* The constraints, each as g = value/limit − 1 <= 0 (worst over speeds). */
enum {
    STV_OPT_C_STROKE_F,  /* RMS front stroke <= stroke_limit */
    STV_OPT_C_STROKE_R,  /* RMS rear stroke <= stroke_limit */
    STV_OPT_C_TRAVEL_F,  /* travel_sigmas × RMS front stroke <= front_travel */
    STV_OPT_C_TRAVEL_R,  /* travel_sigmas × RMS rear stroke <= rear_travel */
    STV_OPT_C_SAG_F,     /* static front sag <= sag_max */
    STV_OPT_C_SAG_R,     /* static rear sag <= sag_max */
    STV_OPT_C_BODY_FREQ, /* every body mode's natural frequency >= body_freq_min */
    STV_OPT_NCON
};

/* The problem. Bounds: bound_lo..bound_hi × nominal for each freed parameter. */
typedef struct stv_opt_problem {
    stv_vehicle nominal;
    stv_absorber absorber; /* mass 0 = none (kept fixed) */
    char road_class;       /* 'A'..'H' */
    int nspeeds;
    double speeds[STV_OPT_MAX_SPEEDS];  /* m/s */
    double weights[STV_OPT_MAX_SPEEDS]; /* >= 0, not all 0 */
    double wheelbase;                   /* m, <= 0: a + b */
    double rider_position;              /* m forward of the CG */
    double f_min, f_max;                /* Hz */
    size_t points;                      /* road grid; 0 = STV_OPT_DEFAULT_POINTS */
    unsigned free_mask;                 /* STV_OPT_* bits */
    double bound_lo, bound_hi;          /* × nominal, 0 < lo <= 1 <= hi typically */
    stv_opt_objective objective;
    double comfort_weight; /* w of STV_OPT_WEIGHTED, 0..1 */
    double stroke_limit;   /* m RMS; <= 0 or inf: unconstrained */
    double travel_sigmas;  /* k of k σ stroke <= [vehicle] travel; 0: off (or no travel given) */
    double sag_max;        /* m of static sag; 0: off */
    double body_freq_min;  /* Hz; 0 means f_min: a body mode below the band is never exploited */
    int starts;            /* 1..STV_OPT_MAX_STARTS; start 0 is the nominal (or start_at) */
    unsigned seed;         /* GSL mt19937 seed for the other starts */
    double max_work;       /* budget in evaluations at one speed; 0 = STV_OPT_DEFAULT_MAX_WORK */
    double max_seconds;    /* wall-clock budget of the search, s; 0 = STV_OPT_DEFAULT_MAX_SECONDS */
    /* Called after each start with its objective J, for progress; NULL: none. */
    void (*on_start)(void *ctx, int start, int starts, double objective, int feasible);
    void *on_start_ctx;
    const stv_vehicle *start_at; /* optional first start instead of the nominal (Pareto) */
} stv_opt_problem;

#define STV_OPT_DEFAULT_POINTS 801
/* The whole search stops after this many evaluations-equivalent (one
 * evaluation costs nspeeds x points/801 of them): the thesis problem needs
 * ~3e5; 200 m/s or 64 starts needed millions (minutes). Deterministic,
 * unlike a clock: the same input gives the same optimum. */
#define STV_OPT_DEFAULT_MAX_WORK 1e6
/* And after this many seconds whatever the evaluations: a backstop on a
 * slow or loaded machine (the MT-07 needs about 1 s). Only a search that
 * reaches it depends on the clock (time_exhausted says so). */
#define STV_OPT_DEFAULT_MAX_SECONDS 30.0

/* One evaluation of a candidate vehicle. */
typedef struct stv_opt_eval {
    double objective;              /* J: m/s² (comfort) or - (road holding, weighted) */
    double comfort;                /* speed-weighted a_w, m/s² */
    double holding;                /* speed-weighted RMS tyre load / static, mean of both */
    double aw[STV_OPT_MAX_SPEEDS]; /* a_w at each speed, m/s² */
    double stroke_rms[2];          /* worst over speeds: front, rear, m */
    double tyre_ratio[2];          /* worst RMS dynamic / static tyre load: front, rear */
    double sag[2];                 /* static suspension sag, m */
    double body_freq;              /* lowest body-mode natural frequency, Hz */
    double margin[2];              /* stroke_limit − stroke_rms (>= 0: holds) */
    int con_on[STV_OPT_NCON];      /* which constraints the problem has */
    double con_value[STV_OPT_NCON], con_limit[STV_OPT_NCON]; /* SI (m, Hz) */
    double g[STV_OPT_NCON]; /* value/limit − 1 (<= 0 holds; body freq: 1 − f/f_min) */
} stv_opt_eval;

/* "RMS front stroke", ... and the unit of con_value ("m", "Hz"). */
const char *stv_opt_constraint_name(int k);
const char *stv_opt_constraint_unit(int k);
const char *stv_opt_objective_name(stv_opt_objective o); /* "comfort", ... */
/* Constraint k's margin in its unit (>= 0 holds), 0 within the solver's
 * tolerance (|g| <= 1e-6): an active constraint, not a violation. */
double stv_opt_margin(const stv_opt_eval *e, int k);

int stv_opt_evaluate(const stv_opt_problem *p, const stv_vehicle *v, stv_opt_eval *out,
                     stv_error *err);

/* Vehicle parameter i (0 kF, 1 kR, 2 cF, 3 cR): get and set. */
double stv_opt_param_get(const stv_vehicle *v, int i);
void stv_opt_param_set(stv_vehicle *v, int i, double value);
const char *stv_opt_param_name(int i);   /* "front_stiffness", ... (study-file keys) */
const char *stv_opt_param_short(int i);  /* "kF", ... (as [optimize] free lists them) */
const char *stv_opt_param_symbol(int i); /* "k_F", ... (figure markup) */
const char *stv_opt_param_unit(int i);   /* "N/m" or "N s/m" */

typedef struct stv_opt_result {
    stv_vehicle best;               /* nominal with the freed parameters at the optimum */
    double params0[STV_OPT_NPARAM]; /* nominal kF, kR, cF, cR */
    double params[STV_OPT_NPARAM];  /* optimum (= nominal where not freed) */
    stv_opt_eval before, after;     /* nominal, optimum */
    double improvement_pct;         /* 100 (1 − J_after / J_before) */
    int at_bound[STV_OPT_NPARAM];   /* −1 on its lower bound, +1 upper, 0 interior or held */
    int active[STV_OPT_NCON];       /* constraint active at the optimum (|g| <= 1e-6) */
    double lambda[STV_OPT_NCON];    /* its augmented-Lagrangian multiplier (scaled objective) */
    int feasible;                   /* every constraint holds at the optimum (g <= 1e-6) */
    int starts;                     /* starts run */
    int same_optimum;               /* starts whose J is within 1e-4 relative of the best */
    int best_start;                 /* which start found it */
    double start_objective[STV_OPT_MAX_STARTS]; /* each start's final J */
    double start_params[STV_OPT_MAX_STARTS][STV_OPT_NPARAM];
    int start_feasible[STV_OPT_MAX_STARTS]; /* its final point meets the limit */
    long evaluations;                       /* objective evaluations in total */
    int budget_exhausted;                   /* stopped at max_work: the best point found so far */
    int time_exhausted;                     /* ... at max_seconds (budget_exhausted is set too) */
    int starts_abandoned;                   /* starts left early as infeasible (see stv_optimize) */
} stv_opt_result;

/* Multistart Nelder-Mead (GSL nmsimplex2). Each freed parameter is searched
 * in log space as its position t in [0, 1] between the bounds,
 *     ln(p/p_nom) = ln lo + (ln hi − ln lo) t;
 * outside [0, 1] the vehicle uses the clamped t and the distance outside is
 * added to the objective (no flat spot at a bound, unlike a sine map).
 * The stroke limit is handled by an augmented Lagrangian (Nocedal & Wright
 * §17.4) on g = s/limit − 1 <= 0: J/J_nom + Σ (max(0, λ + ρg)² − λ²)/(2ρ),
 * ρ = 1000, multipliers updated λ ← max(0, λ + ρg) until the excess is
 * <= 1e-8 relative and λ has settled; ρ ×10 when the excess does not drop.
 * Unlike a plain penalty its optimum is feasible at finite ρ; a large ρ from
 * the start keeps the first subproblem near the feasible set (a small one lets
 * it wander into an infeasible basin at very soft springs). Each subproblem
 * restarts the simplex from its best point until it stops improving. Starts:
 * the nominal (clamped into the bounds), then uniform in log space within
 * the bounds (mt19937, seed). STV_ERR_INPUT if nothing is freed or the
 * problem is malformed; STV_ERR_NUMERIC for a degenerate optimum (J at or
 * near 0: bound_lo lets every spring and damper vanish, and the "best" is
 * no vehicle at all). The search ends at the max_work or max_seconds budget
 * at the latest (budget_exhausted, time_exhausted). A start after the first
 * still infeasible by more than 1e-3 after three multiplier rounds, no longer
 * halving its excess and scoring no better than the best start so far, is
 * left there (starts_abandoned): it cannot win. */
int stv_optimize(const stv_opt_problem *p, stv_opt_result *out, stv_error *err);

/* The Pareto front of comfort against road holding: the weighted objective
 * for npoints weights w from 1 (comfort) to 0 (road holding), each started
 * from its neighbour's optimum (and the nominal), the problem's constraints
 * held. Arrays owned by the struct. */
typedef struct stv_opt_pareto {
    int npoints;
    double *weight;                   /* w */
    double *comfort, *holding;        /* a_w (m/s²) and R (-) of each optimum */
    double (*params)[STV_OPT_NPARAM]; /* kF, kR, cF, cR of each */
    int *feasible;
    double nominal_comfort, nominal_holding;
    int budget_exhausted; /* a point stopped at its budget (max_seconds is for the whole front) */
} stv_opt_pareto;
int stv_opt_pareto_compute(const stv_opt_problem *p, int npoints, stv_opt_pareto *out,
                           stv_error *err);
void stv_opt_pareto_free(stv_opt_pareto *pf);

/* The classic suspension carpet: a_w and R over an nk × nc grid of kF × cF
 * (log-spaced over the bounds × nominal), the other parameters at the nominal. */
typedef struct stv_opt_carpet {
    int nk, nc;
    double *kf, *cf;           /* [nk], [nc] */
    double *comfort, *holding; /* [i * nc + j] for kf[i], cf[j] */
} stv_opt_carpet;
int stv_opt_carpet_compute(const stv_opt_problem *p, int nk, int nc, stv_opt_carpet *out,
                           stv_error *err);
void stv_opt_carpet_free(stv_opt_carpet *c);

/* Objective along one freed parameter through a point (the optimum), the
 * others held: for "objective vs parameter" figures. Values log-spaced over
 * bound_lo..bound_hi × nominal, with the point's own value inserted.
 * Arrays owned by the struct. */
typedef struct stv_opt_scan {
    int param; /* 0 kF, 1 kR, 2 cF, 3 cR */
    size_t points;
    double *value;                      /* parameter value, SI */
    double *objective;                  /* J, m/s² */
    double *stroke_front, *stroke_rear; /* worst RMS stroke over speeds, m */
    size_t at_index;                    /* index of the point's own value */
} stv_opt_scan;

int stv_opt_scan_param(const stv_opt_problem *p, const stv_vehicle *at, int param, size_t points,
                       stv_opt_scan *out, stv_error *err);
void stv_opt_scan_free(stv_opt_scan *s); /* NULL/zeroed: no-op */

#endif
