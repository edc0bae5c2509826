/* study.c: runs the stages of docs/model.md §2 in order: config -> models -> results. */
#include "stv/study.h"

#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "stv/heap.h"
#include "stv/outdir.h"

#include "study/optimize_stage.h"
#include "study/ride.h"
#include "study/stability_stage.h"
#include "study/sweeps.h"

int stv_study_frf(const stv_model *m, const stv_modal *md, double wmax, int points, stv_frf *out,
                  stv_error *err)
{
    double *grid;
    size_t n;
    int rc = stv_frf_modal_grid(md, wmax, (size_t)points, &grid, &n, err);
    if (rc) return rc;
    rc = stv_frf_compute(m, grid, n, out, err);
    free(grid);
    return rc;
}

/* `auto` excitation: the first undamped natural frequency. A rigid-body or
 * unstable system has none that is positive: take the first positive one,
 * else the first mode's |s|, else 1 rad/s, and say so (omega_fallback). */
static void resolve_excitation(stv_study *s)
{
    const stv_config *c = &s->cfg;
    if (!c->excitation.frequency_auto) {
        s->omega = c->excitation.frequency;
        return;
    }
    for (int i = 0; i < s->model.n; i++)
        if (s->modal.undamped_wn[i] > 0) {
            s->omega = s->modal.undamped_wn[i];
            s->omega_fallback = i > 0;
            return;
        }
    s->omega_fallback = 1;
    const stv_pole *p = stv_modal_mode(&s->modal, 0);
    s->omega = p ? p->wn : 1.0;
}

static void resolve_axis(stv_study *s)
{
    if (!s->cfg.frequency.max_auto) {
        s->wmax = s->cfg.frequency.max;
        return;
    }
    double top = 0;
    for (int k = 0; k < s->modal.npoles; k++) top = fmax(top, s->modal.pole[k].wn);
    for (int k = 0; k < s->modal_abs.npoles; k++) top = fmax(top, s->modal_abs.pole[k].wn);
    top = fmax(top, s->omega);
    s->wmax = top > 0 ? 3 * top : 10.0;
}

static void free_timeseries(stv_timeseries *ts)
{
    free(ts->t);
    for (int j = 0; j < STV_MAX_DOF; j++) free(ts->x[j]);
    memset(ts, 0, sizeof *ts);
}

/* Time response from the configured initial state; the closed form is
 * cross-checked against integration and the deviation kept for the report. */
static int time_response(const stv_model *m, const stv_modal *md, const stv_time_case *tc,
                         const stv_config *c, stv_timeseries *ts, stv_error *err)
{
    memset(ts, 0, sizeof *ts);
    ts->n = m->n;
    ts->samples = (size_t)c->time.samples;
    ts->t = malloc(ts->samples * sizeof(double));
    double *ode[STV_MAX_DOF] = {0};
    int ok = ts->t != NULL;
    for (int j = 0; j < m->n && ok; j++) {
        ts->x[j] = malloc(ts->samples * sizeof(double));
        ode[j] = malloc(ts->samples * sizeof(double));
        ok = ts->x[j] && ode[j];
    }
    int rc = ok ? 0 : stv_error_set(err, STV_ERR_NOMEM, "out of memory for the time response");
    if (!rc) {
        for (size_t k = 0; k < ts->samples; k++)
            ts->t[k] = c->time.duration * (double)k / (double)(ts->samples - 1);
        rc = stv_time_response(m, md, tc, ts->t, ts->samples, ts->x, &ts->method, err);
    }
    ts->ode_deviation = NAN;
    if (!rc && ts->method == STV_TIME_ANALYTIC &&
        stv_time_integrate(m, tc, ts->t, ts->samples, ode, NULL) == 0) {
        double worst = 0, peak = 0;
        for (int j = 0; j < m->n; j++)
            for (size_t k = 0; k < ts->samples; k++) {
                worst = fmax(worst, fabs(ts->x[j][k] - ode[j][k]));
                peak = fmax(peak, fabs(ode[j][k]));
            }
        ts->ode_deviation = peak > 0 ? worst / peak : 0;
    }
    for (int j = 0; j < STV_MAX_DOF; j++) free(ode[j]);
    if (rc) free_timeseries(ts);
    return rc;
}

static int param_sweep(const stv_study *s, stv_param p, stv_param_sweep *ps, stv_error *err)
{
    /* 41 parameter values; each locates its peaks on a 401-point grid plus its
     * own pole frequencies (then refines them), a fifth of the figure grid. */
    enum { POINTS = 41, GRID = 401 };
    double grid[GRID];
    for (int k = 0; k < GRID; k++) grid[k] = s->wmax * k / (GRID - 1);
    memset(ps, 0, sizeof *ps);
    ps->param = p;
    ps->points = POINTS;
    ps->x = malloc(POINTS * sizeof(double));
    int ok = ps->x != NULL;
    for (int i = 0; i < s->sens.nresults && ok; i++)
        ok = (ps->R[i] = malloc(POINTS * sizeof(double))) != NULL;
    if (!ok) return stv_error_set(err, STV_ERR_NOMEM, "out of memory for the sensitivity sweep");
    const double x0 = stv_param_get(&s->cfg.vehicle, p);
    for (int k = 0; k < POINTS; k++) {
        stv_vehicle v = s->cfg.vehicle;
        ps->x[k] = x0 * (0.5 + (double)k / (POINTS - 1));
        stv_param_set(&v, p, ps->x[k]);
        double vals[STV_MAX_RESULTS];
        /* A level where a mode turns over-damped, or a peak vanishes, is NaN:
         * the curve has a gap there rather than a mislabelled value. */
        stv_sensitivity_evaluate(&s->sens, &v, s->cfg.excitation.force, grid, GRID, vals);
        for (int i = 0; i < s->sens.nresults; i++) ps->R[i][k] = vals[i];
    }
    return 0;
}

static void free_param_sweep(stv_param_sweep *ps)
{
    free(ps->x);
    for (int i = 0; i < STV_MAX_RESULTS; i++) free(ps->R[i]);
    memset(ps, 0, sizeof *ps);
}

/* Models and modes, the vehicle's and with the absorber. */
static int modes_stage(const stv_config *cfg, stv_study *out, stv_error *err)
{
    memset(out, 0, sizeof *out);
    out->cfg = *cfg;
    const stv_config *c = &out->cfg;
    const double F0 = c->excitation.force;
    int rc;

    stv_model_vehicle(&out->model, &c->vehicle, F0);
    if ((rc = stv_modal_analyze(&out->model, &out->modal, err))) return rc;
    resolve_excitation(out);

    out->absorber = (stv_absorber){
        .mass = c->absorber.mass_ratio * c->vehicle.mass,
        .damping = c->absorber.damping,
        .position = c->absorber.position,
    };
    out->absorber.stiffness = c->absorber.stiffness_auto
                                  ? stv_absorber_tuned_stiffness(out->absorber.mass, out->omega)
                                  : c->absorber.stiffness;
    stv_model_with_absorber(&out->model_abs, &c->vehicle, &out->absorber, F0);
    if ((rc = stv_modal_analyze(&out->model_abs, &out->modal_abs, err))) return rc;
    resolve_axis(out);
    return 0;
}

int stv_study_modes(const stv_config *cfg, stv_study *out, stv_error *err)
{
    int rc = modes_stage(cfg, out, err);
    if (rc) return rc;
    stv__ride_band_note(out, out->ride.band_note, sizeof out->ride.band_note);
    return 0;
}

/* ---- The stages after the modes, as independent tasks -------------------
 * Each task writes its own fields of the study and reads only the modes
 * stage (and, within a task, what the task made before), so two threads
 * can take them in any order and the results are the same bits as in one.
 * Heaviest first, so the two threads end together. */
enum {
    T_RIDE,
    T_SENS,
    T_TIME,
    T_TIME_ABS,
    T_SWEEP0,
    T_FRF_ABS = T_SWEEP0 + STV_NSWEEPS,
    T_STAB,
    NTASKS
};

/* The time response without the absorber (absorber 0) or with it: two tasks,
 * each ~13 % of the study (the closed form and its cross-check), which one
 * thread ran back to back while the other had finished. */
static int time_task(stv_study *out, int absorber, stv_error *err)
{
    const stv_config *c = &out->cfg;
    stv_time_case tc = {.omega = out->omega,
                        .x0 = {c->time.bounce0, c->time.pitch0},
                        .v0 = {c->time.bounce_rate0, c->time.pitch_rate0}};
    if (!absorber) return time_response(&out->model, &out->modal, &tc, c, &out->time, err);
    if (stv_model_absorber_dof(&out->model_abs) < 0) return 0;
    /* The absorber starts unstretched and at rest: xA(0) = y0 − e θ0. */
    tc.x0[stv_model_absorber_dof(&out->model_abs)] =
        c->time.bounce0 - out->absorber.position * c->time.pitch0;
    return time_response(&out->model_abs, &out->modal_abs, &tc, c, &out->time_abs, err);
}

static int run_task(stv_study *out, int t, stv_error *err)
{
    const stv_config *c = &out->cfg;
    int rc;
    switch (t) {
    case T_RIDE: /* the optimization reads the ride */
        if ((rc = stv__ride_run(out, err)) || (rc = stv__references_run(out, err))) return rc;
        return stv__optimize_run(out, err);
    case T_SENS:
        if ((rc = stv_study_frf(&out->model, &out->modal, out->wmax, c->frequency.points, &out->frf,
                                err)))
            return rc;
        /* The nominal peaks are located on the figure grid (which carries the
         * nominal poles); the central differences track them from there. */
        if ((rc = stv_sensitivity_compute(&c->vehicle, c->excitation.force, out->frf.omega,
                                          out->frf.points, c->sensitivity.uncertainty, &out->sens,
                                          err)))
            return rc;
        if ((rc = param_sweep(out, STV_P_KF, &out->psweep[0], err))) return rc;
        return param_sweep(out, STV_P_MASS, &out->psweep[1], err);
    case T_TIME:
        return time_task(out, 0, err);
    case T_TIME_ABS:
        return time_task(out, 1, err);
    case T_FRF_ABS:
        return stv_study_frf(&out->model_abs, &out->modal_abs, out->wmax, c->frequency.points,
                             &out->frf_abs, err);
    case T_STAB:
        return stv__stability_run(out, err);
    default:
        return stv_sweep_run(out, (stv_sweep_kind)(t - T_SWEEP0), &out->sweep[t - T_SWEEP0], err);
    }
}

typedef struct task_pool {
    stv_study *out;
    atomic_int next;
    int rc[NTASKS];
    stv_error err[NTASKS];
} task_pool;

static void *task_worker(void *p_)
{
    task_pool *p = p_;
    for (int t; (t = atomic_fetch_add(&p->next, 1)) < NTASKS;)
        p->rc[t] = run_task(p->out, t, &p->err[t]);
    return NULL;
}

/* The second core's thread: its arena on huge pages first (stv/heap.h). */
#define TASK_HEAP_BYTES (8u * 1024 * 1024)
static void *task_thread(void *p)
{
    stv_heap_prefer_huge_pages(TASK_HEAP_BYTES);
    return task_worker(p);
}

int stv_study_run(const stv_config *cfg, stv_study *out, stv_error *err)
{
    int rc = modes_stage(cfg, out, err);
    if (rc) goto fail;
    task_pool *p = calloc(1, sizeof *p);
    if (!p) {
        rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory for the study");
        goto fail;
    }
    p->out = out;
    atomic_init(&p->next, 0);
    /* The second core takes tasks too; signals stay with the main thread
     * (docs/limits.md: Ctrl-C ends a run), and no thread means one core. */
    pthread_t th;
    int threaded = 0;
    if (sysconf(_SC_NPROCESSORS_ONLN) > 1) {
        sigset_t saved;
        stv_outdir_block_signals(&saved);
        threaded = pthread_create(&th, NULL, task_thread, p) == 0;
        pthread_sigmask(SIG_SETMASK, &saved, NULL);
    }
    task_worker(p);
    if (threaded) pthread_join(th, NULL);
    /* The sweeps' nominal levels, copied from the study's own response. */
    for (int k = 0; k < STV_NSWEEPS; k++) {
        const int nominal_task = stv_sweep_with_absorber((stv_sweep_kind)k) ? T_FRF_ABS : T_SENS;
        if (!p->rc[T_SWEEP0 + k] && !p->rc[nominal_task])
            p->rc[T_SWEEP0 + k] =
                stv_sweep_fill_nominal(out, &out->sweep[k], &p->err[T_SWEEP0 + k]);
    }
    /* The first failure in the order the stages ran in one thread before
     * (figure grid, time, sweeps, sensitivities, ride), whichever thread met it. */
    static const int order[NTASKS] = {T_SENS,       T_FRF_ABS,    T_TIME,       T_TIME_ABS,
                                      T_SWEEP0,     T_SWEEP0 + 1, T_SWEEP0 + 2, T_SWEEP0 + 3,
                                      T_SWEEP0 + 4, T_RIDE,       T_STAB};
    for (int k = 0; k < NTASKS && !rc; k++)
        if ((rc = p->rc[order[k]]) && err) *err = p->err[order[k]];
    free(p);
    if (!rc) return 0;
fail:
    stv_study_free(out);
    return rc;
}

void stv_study_free(stv_study *s)
{
    if (!s) return;
    stv_frf_free(&s->frf);
    stv_frf_free(&s->frf_abs);
    free_timeseries(&s->time);
    free_timeseries(&s->time_abs);
    for (int k = 0; k < STV_NSWEEPS; k++) stv_sweep_free(&s->sweep[k]);
    for (int k = 0; k < 2; k++) free_param_sweep(&s->psweep[k]);
    stv__ride_free(&s->ride);
    stv__optimize_free(&s->opt);
    stv__stability_free(&s->stab);
}
