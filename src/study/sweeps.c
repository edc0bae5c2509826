/* sweeps.c: perturbation levels of m, kF, cF (thesis ch. 4) and kA, μ (ch. 5). */
#include "study/sweeps.h"

#include <stdlib.h>
#include <string.h>

static const struct {
    const char *key, *symbol, *unit;
} kinds[STV_NSWEEPS] = {
    [STV_SWEEP_MASS] = {"mass", "m", "kg"},
    [STV_SWEEP_FRONT_STIFFNESS] = {"front_stiffness", "k_F", "N/m"},
    [STV_SWEEP_FRONT_DAMPING] = {"front_damping", "c_F", "N s/m"},
    [STV_SWEEP_ABSORBER_STIFFNESS] = {"absorber_stiffness", "k_A", "N/m"},
    [STV_SWEEP_ABSORBER_MASS] = {"absorber_mass_ratio", "μ", ""},
};

/* Level i of L in equal steps from lo to hi. */
static double level(double lo, double hi, int i, int L)
{
    return lo + (hi - lo) * (double)i / (double)(L - 1);
}

static void build_level(const stv_study *s, stv_sweep_kind kind, int i, stv_sweep_level *lv)
{
    const stv_config *c = &s->cfg;
    const int L = c->perturbation.levels;
    const double F0 = c->excitation.force;
    stv_vehicle v = c->vehicle;
    stv_absorber ab = s->absorber;
    switch (kind) {
    case STV_SWEEP_MASS:
        lv->factor = level(1, 1 + c->perturbation.mass, i, L);
        v.mass *= lv->factor;
        v.pitch_inertia *= lv->factor; /* constant radius of gyration */
        lv->value = v.mass;
        stv_model_vehicle(&lv->model, &v, F0);
        return;
    case STV_SWEEP_FRONT_STIFFNESS:
        lv->factor = level(1, 1 + c->perturbation.front_stiffness, i, L);
        lv->value = v.front_stiffness *= lv->factor;
        stv_model_vehicle(&lv->model, &v, F0);
        return;
    case STV_SWEEP_FRONT_DAMPING:
        lv->factor = level(1, 1 + c->perturbation.front_damping, i, L);
        lv->value = v.front_damping *= lv->factor;
        stv_model_vehicle(&lv->model, &v, F0);
        return;
    case STV_SWEEP_ABSORBER_STIFFNESS:
        lv->factor = level(c->perturbation.absorber_stiffness_min,
                           c->perturbation.absorber_stiffness_max, i, L);
        lv->value = ab.stiffness *= lv->factor;
        stv_model_with_absorber(&lv->model, &v, &ab, F0);
        return;
    default:
        lv->factor = level(c->perturbation.absorber_mass_ratio_min,
                           c->perturbation.absorber_mass_ratio_max, i, L);
        ab.mass = lv->factor * v.mass;
        if (c->perturbation.absorber_retune)
            ab.stiffness = stv_absorber_tuned_stiffness(ab.mass, s->omega);
        lv->value = ab.mass;
        stv_model_with_absorber(&lv->model, &v, &ab, F0);
        return;
    }
}

int stv_sweep_with_absorber(stv_sweep_kind kind)
{
    return kind == STV_SWEEP_ABSORBER_STIFFNESS || kind == STV_SWEEP_ABSORBER_MASS;
}

static int same_model(const stv_model *a, const stv_model *b)
{
    return a->n == b->n && !memcmp(a->M, b->M, sizeof a->M) && !memcmp(a->C, b->C, sizeof a->C) &&
           !memcmp(a->K, b->K, sizeof a->K) && !memcmp(a->f, b->f, sizeof a->f);
}

int stv_sweep_run(const stv_study *s, stv_sweep_kind kind, stv_sweep *out, stv_error *err)
{
    memset(out, 0, sizeof *out);
    out->kind = kind;
    out->key = kinds[kind].key;
    out->symbol = kinds[kind].symbol;
    out->unit = kinds[kind].unit;
    const int L = s->cfg.perturbation.levels;
    out->level = calloc((size_t)L, sizeof *out->level);
    if (!out->level)
        return stv_error_set(err, STV_ERR_NOMEM, "out of memory for sweep %s", out->key);
    out->nlevels = L;
    for (int i = 0; i < L; i++) {
        stv_sweep_level *lv = &out->level[i];
        build_level(s, kind, i, lv);
        /* The nominal level (× 1, or the study's μ) is the study's own
         * model to the bit: its modes and response are copied from the
         * study's once they are made (stv_sweep_fill_nominal), not made
         * again (five of the 27 responses on the figure grid). */
        if (same_model(&lv->model, stv_sweep_with_absorber(kind) ? &s->model_abs : &s->model))
            continue;
        int rc = stv_modal_analyze(&lv->model, &lv->modal, err);
        if (!rc)
            rc = stv_study_frf(&lv->model, &lv->modal, s->wmax, s->cfg.frequency.points, &lv->frf,
                               err);
        if (rc) {
            stv_error_wrap(err, "%s sweep, level %d", out->key, i + 1);
            stv_sweep_free(out);
            return rc;
        }
    }
    return 0;
}

int stv_sweep_fill_nominal(const stv_study *s, stv_sweep *sw, stv_error *err)
{
    const int abs = stv_sweep_with_absorber(sw->kind);
    for (int i = 0; i < sw->nlevels; i++) {
        stv_sweep_level *lv = &sw->level[i];
        if (lv->frf.omega) continue;
        lv->modal = abs ? s->modal_abs : s->modal;
        if (stv_frf_copy(&lv->frf, abs ? &s->frf_abs : &s->frf))
            return stv_error_set(err, STV_ERR_NOMEM, "out of memory for sweep %s", sw->key);
    }
    return 0;
}

void stv_sweep_free(stv_sweep *sw)
{
    if (!sw) return;
    for (int i = 0; i < sw->nlevels; i++) stv_frf_free(&sw->level[i].frf);
    free(sw->level);
    memset(sw, 0, sizeof *sw);
}
