/* study.h: the whole study of docs/model.md run from a config into plain results. */
#ifndef STV_STUDY_H
#define STV_STUDY_H

#include <stddef.h>

#include "stv/absorber.h"
#include "stv/config.h"
#include "stv/error.h"
#include "stv/freqresp.h"
#include "stv/modal.h"
#include "stv/model.h"
#include "stv/optimize.h"
#include "stv/road.h"
#include "stv/sensitivity.h"
#include "stv/stability.h"
#include "stv/timeresp.h"

/* The one-at-a-time perturbation families (thesis ch. 4 and 5). */
typedef enum stv_sweep_kind {
    STV_SWEEP_MASS,               /* m, with I scaled alike (constant radius of gyration) */
    STV_SWEEP_FRONT_STIFFNESS,    /* kF */
    STV_SWEEP_FRONT_DAMPING,      /* cF */
    STV_SWEEP_ABSORBER_STIFFNESS, /* kA, × tuned */
    STV_SWEEP_ABSORBER_MASS,      /* μ, kA re-tuned (or held) */
    STV_NSWEEPS
} stv_sweep_kind;

typedef struct stv_sweep_level {
    double factor; /* × nominal; for the absorber mass sweep, μ itself */
    double value;  /* the swept parameter, SI (kg, N/m, N s/m) */
    stv_model model;
    stv_modal modal;
    stv_frf frf; /* on a grid carrying this level's own poles */
} stv_sweep_level;

typedef struct stv_sweep {
    stv_sweep_kind kind;
    const char *key;    /* "mass", "front_stiffness", ... (file names, JSON) */
    const char *symbol; /* "m", "k_F", "k_A", "μ" (figure markup) */
    const char *unit;   /* "kg", "N/m", "N s/m", "" */
    int nlevels;
    stv_sweep_level *level;
} stv_sweep;

typedef struct stv_timeseries {
    int n; /* coordinates */
    size_t samples;
    double *t;              /* s */
    double *x[STV_MAX_DOF]; /* m, rad, m */
    stv_time_method method; /* which solution produced it */
    double ode_deviation;   /* max |analytic − ODE| / peak, NaN if not compared */
} stv_timeseries;

/* One parameter swept 0.5–1.5 × nominal with every sensitivity result
 * (figures 40 and 41). */
typedef struct stv_param_sweep {
    stv_param param;
    int points;
    double *x;                  /* parameter values */
    double *R[STV_MAX_RESULTS]; /* results at each x, same order as sens.r */
} stv_param_sweep;

/* Ride on an ISO 8608 road and the damped absorber (beyond the thesis). */
#define STV_RIDE_SPEEDS 40
typedef struct stv_ride {
    int ok;                               /* 0: not analysed, see note */
    char note[160];                       /* why not (unstable, undamped, ...) */
    stv_road_case road;                   /* configured class, first speed, band */
    stv_road_response response;           /* the vehicle alone */
    stv_road_response response_tmd;       /* with the Den Hartog tuned mass damper */
    double speeds[STV_RIDE_SPEEDS];       /* 1..40 m/s */
    stv_road_sweep sweep;                 /* RMS and a_w against speed, classes A..H */
    stv_absorber_comparison absorber_cmp; /* force input: none, undamped (thesis), tuned */
    char tmd_note[200];                   /* why there is no tuned damper despite an absorber */
    /* At each [road] speed (cfg.road.speeds, the configured class): the
     * rider's a_w (m/s²) and the RMS front and rear strokes (m). */
    double speed_aw[STV_MAX_SPEEDS];
    double speed_stroke[STV_MAX_SPEEDS][2];
    stv_road_static statics; /* static loads and sag (vehicle alone) */
    int lift_off[2];         /* front, rear: 3σ dynamic tyre load > static wheel load */
    int over_travel[2];      /* front, rear: 3σ stroke > [vehicle] travel (when given) */
    char band_note[240];     /* body modes outside [f_min, f_max], or "" */
} stv_ride;

/* Body modes of md (bounce or pitch) outside [f_min, f_max] Hz: writes a
 * sentence naming them into note (or "" when none); returns their count. */
int stv_ride_band_check(const stv_modal *md, double f_min, double f_max, char *note, size_t n);

/* A reference vehicle (a study file compiled in, e.g. a present-day motorcycle)
 * summarised beside the study's own vehicle. */
#define STV_MAX_REFERENCES 4
typedef struct stv_reference {
    char file[64]; /* e.g. "yamaha-mt07.ini" */
    stv_config cfg;
    stv_modal modal;
    double rms_wk; /* a_w on the study's road class and first speed */
    double rms[STV_ROAD_NOUT];
} stv_reference;

/* The suspension optimization of the study file's [optimize] (opt-in:
 * in_report, or `stv report --optimize`), on the vehicle alone. */
typedef struct stv_opt_study {
    int run;        /* 1: result, scans and after are filled */
    char note[600]; /* why not run (off, ride not analysed, refused) */
    stv_opt_problem problem;
    stv_opt_result result;
    int nscans;                        /* one per freed parameter, in kF, kR, cF, cR order */
    stv_opt_scan scan[STV_OPT_NPARAM]; /* objective along each through the optimum */
    stv_road_response after;           /* the optimum on ride.road (before: ride.response) */
    /* With wheels: the same problem on the 2-DOF model (wheels removed), and
     * that answer evaluated on the 4-DOF model: what the 2-DOF study missed. */
    int has_2dof;
    stv_opt_result result_2dof;
    stv_opt_eval eval_2dof_on_4dof;
    stv_opt_pareto pareto; /* comfort against road holding (npoints 0: not computed) */
    stv_opt_carpet carpet; /* a_w and R over kF × cF */
} stv_opt_study;

/* The optimizer's problem from the study file ([road], [optimize]); absorber
 * NULL for the vehicle alone. */
void stv_study_opt_problem(const stv_config *cfg, const stv_absorber *absorber, stv_opt_problem *p);

/* Out-of-plane stability of the [stability] bicycle (beyond the thesis). */
#define STV_STAB_SWEEP_POINTS 41 /* values of each swept parameter, the nominal in the middle */
typedef struct stv_stab_sweep {
    const char *key;    /* "trail", "steer_axis_tilt": the [stability] key swept */
    const char *symbol; /* "c", "λ" (figure markup) */
    const char *unit;   /* "m", "rad" */
    int points;         /* STV_STAB_SWEEP_POINTS */
    double *x;          /* the swept values, SI */
    double *weave;      /* weave speed at each, m/s; NaN where none in 0 .. speed_max */
    double *capsize;    /* capsize speed at each, m/s; NaN likewise */
} stv_stab_sweep;

typedef struct stv_study_stability {
    int run;          /* 1: [stability] present and analysed */
    stv_stability st; /* eigenvalues against speed, tracked and named */
    int nspeeds;      /* report_speeds */
    double speeds[STV_MAX_SPEEDS];
    double complex ev[STV_MAX_SPEEDS][STV_STABILITY_TRACKS]; /* at each, in track order */
    stv_stab_sweep sweep[2];                                 /* [0] trail, [1] steer-axis tilt */
} stv_study_stability;

typedef struct stv_study {
    stv_config cfg;        /* as read */
    double omega;          /* excitation frequency, resolved, rad/s */
    int omega_fallback;    /* 1 if `auto` could not use the first undamped ωn */
    double wmax;           /* frequency axis max, resolved, rad/s */
    stv_absorber absorber; /* resolved (kA tuned when auto) */
    stv_model model, model_abs;
    stv_modal modal, modal_abs;
    stv_frf frf, frf_abs;
    stv_timeseries time, time_abs;
    stv_sweep sweep[STV_NSWEEPS];
    stv_sensitivity sens;
    stv_param_sweep psweep[2]; /* [0] kF (fig. 40), [1] m (fig. 41) */
    stv_ride ride;             /* ISO 8608 road input, ISO 2631-1 comfort */
    int nreferences;
    stv_reference reference[STV_MAX_REFERENCES]; /* other vehicles, for comparison */
    stv_opt_study opt;        /* [optimize] in_report: the optimization (last stage) */
    stv_study_stability stab; /* [stability]: weave, capsize, castering */
} stv_study;

/* ISO 2631-1:1997 Annex C likely comfort reaction to a_w (m/s²): "not
 * uncomfortable" (< 0.315) ... "extremely uncomfortable" (> 2); where two
 * ranges overlap, the higher one. */
const char *stv_comfort_reaction(double aw);

/* The first stage only: the models and their modes (the vehicle's and with
 * the absorber), the excitation, the axis and ride.band_note; what `stv
 * modes` and `stv check` print. Free with stv_study_free. */
int stv_study_modes(const stv_config *cfg, stv_study *out, stv_error *err);

/* Runs every stage. On failure everything allocated is freed. */
int stv_study_run(const stv_config *cfg, stv_study *out, stv_error *err);
void stv_study_free(stv_study *s);

/* A frequency grid over [0, wmax] carrying the poles of md, and the FRF on it. */
int stv_study_frf(const stv_model *m, const stv_modal *md, double wmax, int points, stv_frf *out,
                  stv_error *err);

#endif
