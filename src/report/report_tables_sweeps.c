/* report_tables_sweeps.c: the perturbation tables (thesis ch. 4 and 5) and the absorber study. */
#include "report/report_tables.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "stv/freqresp.h"

/* ---- Shared with the conclusions ---------------------------------------------- */

static double rel(double x, double ref)
{
    return (x - ref) / fabs(ref);
}

void stv__rpt_sweep_peak_shift(const stv_sweep *sw, const stv_frf *ref, int j, double *dfreq,
                               double *damp)
{
    *dfreq = *damp = 0;
    const stv_peak *p0 = stv_frf_highest_peak(ref, j);
    for (int i = 0; i < sw->nlevels; i++) {
        const stv_peak *p = stv_frf_highest_peak(&sw->level[i].frf, j);
        if (!p0 || !p) {
            *dfreq = *damp = NAN;
            return;
        }
        *dfreq = fmax(*dfreq, fabs(rel(p->omega, p0->omega)));
        *damp = fmax(*damp, fabs(rel(p->amplitude, p0->amplitude)));
    }
}

void stv__rpt_absorber_split(const stv_study *s, const stv_peak **below, const stv_peak **above)
{
    *below = *above = NULL;
    const stv_frf *f = &s->frf_abs;
    if (f->n < 3) return;
    for (int k = 0; k < f->npeaks[RPT_BOUNCE]; k++) {
        const stv_peak *p = &f->peaks[RPT_BOUNCE][k];
        if (p->omega < s->omega)
            *below = p; /* ascending: the last one below wins */
        else if (p->omega > s->omega && !*above)
            *above = p;
    }
}

/* ---- Sweeps ---------------------------------------------------------------- */

static int is_absorber_sweep(const stv_sweep *sw)
{
    return sw->kind == STV_SWEEP_ABSORBER_STIFFNESS || sw->kind == STV_SWEEP_ABSORBER_MASS;
}

static const char *sweep_title(const stv_study *s, const stv_sweep *sw)
{
    switch (sw->kind) {
    case STV_SWEEP_MASS:
        return "Mass m (pitch inertia I scaled alike)";
    case STV_SWEEP_FRONT_STIFFNESS:
        return "Front spring kF";
    case STV_SWEEP_FRONT_DAMPING:
        return "Front damper cF";
    case STV_SWEEP_ABSORBER_STIFFNESS:
        return "Absorber spring kA (× tuned)";
    default:
        return s->cfg.perturbation.absorber_retune ? "Absorber mass ratio μ (kA re-tuned to mA ω²)"
                                                   : "Absorber mass ratio μ (kA held)";
    }
}

static const char *value_symbol(const stv_sweep *sw)
{
    return sw->kind == STV_SWEEP_ABSORBER_MASS        ? "mA"
           : sw->kind == STV_SWEEP_ABSORBER_STIFFNESS ? "kA"
           : sw->kind == STV_SWEEP_MASS               ? "m"
           : sw->kind == STV_SWEEP_FRONT_STIFFNESS    ? "kF"
                                                      : "cF";
}

static int same_model(const stv_model *a, const stv_model *b)
{
    if (a->n != b->n) return 0;
    for (int i = 0; i < a->n; i++)
        for (int j = 0; j < a->n; j++) {
            const double x[3] = {a->M[i][j], a->C[i][j], a->K[i][j]};
            const double y[3] = {b->M[i][j], b->C[i][j], b->K[i][j]};
            for (int k = 0; k < 3; k++)
                if (fabs(x[k] - y[k]) > 1e-12 * fmax(fabs(x[k]), fabs(y[k]))) return 0;
        }
    return 1;
}

/* The first two cells of a level row: level and swept value. */
static stv_tval *level_row(stv__rpt_table *t, const stv_sweep *sw, const stv_model *nominal, int i)
{
    const stv_sweep_level *lv = &sw->level[i];
    const int nom = same_model(&lv->model, nominal);
    stv_tval *r = stv__rpt_table_row(t, nom ? "nominal" : "");
    char b[STV__RPT_NUM + 32], v[STV__RPT_NUM];
    stv__rpt_fmt_val(v, sizeof v, lv->factor, 4);
    if (sw->kind == STV_SWEEP_ABSORBER_MASS)
        snprintf(b, sizeof b, "μ = %s%s", v, nom ? " (nominal)" : "");
    else
        snprintf(b, sizeof b, "× %s%s", v, nom ? " (nominal)" : "");
    stv__rpt_cell_head(r, b);
    stv__rpt_cell_num(r, lv->value, 5);
    return r;
}

static void level_cols(stv__rpt_table *t, const stv_sweep *sw)
{
    char h[64];
    stv__rpt_table_col(t, "level", 0);
    snprintf(h, sizeof h, "%s [%s]", value_symbol(sw),
             sw->kind == STV_SWEEP_ABSORBER_MASS ? "kg" : sw->unit);
    stv__rpt_table_col(t, h, 1);
}

static void modes_table(stv_tval *tables, const stv_study *s, const stv_sweep *sw,
                        const stv_modal *ref, const stv_model *nominal)
{
    char id[64], cap[160], h[64];
    snprintf(id, sizeof id, "sweep-%s-modes", sw->key);
    snprintf(cap, sizeof cap, "%s: natural frequency and damping ratio of each mode",
             sweep_title(s, sw));
    stv__rpt_table t = stv__rpt_table_new(tables, id, cap);
    stv_tval_set_str(t.obj, "heading", sweep_title(s, sw));
    level_cols(&t, sw);
    const int nm = nominal->n;
    for (int k = 0; k < nm; k++) {
        const char *sym = s->cfg.frequency.unit == STV_UNIT_HZ ? "fn" : "ωn";
        snprintf(h, sizeof h, "%s%d [%s]", sym, k + 1, stv__rpt_freq_unit(s));
        stv__rpt_table_col(&t, h, 1);
        snprintf(h, sizeof h, "Δ%s%d", sym, k + 1);
        stv__rpt_table_col(&t, h, 1);
        snprintf(h, sizeof h, "ζ%d", k + 1);
        stv__rpt_table_col(&t, h, 1);
    }
    for (int i = 0; i < sw->nlevels; i++) {
        stv_tval *r = level_row(&t, sw, nominal, i);
        for (int k = 0; k < nm; k++) {
            const stv_pole *p = stv_modal_mode(&sw->level[i].modal, k);
            const stv_pole *p0 = stv_modal_mode(ref, k);
            stv__rpt_cell_num(r, p ? stv__rpt_freq(s, p->wn) : NAN, 5);
            stv__rpt_cell_pct(r, p && p0 ? rel(p->wn, p0->wn) : NAN);
            stv__rpt_cell_num(r, p ? p->zeta : NAN, 4);
        }
    }
    stv__rpt_table_note(&t, "Δ: shift from the nominal system. —: the mode does not exist at this "
                            "level (over-damped).");
}

static void peak_cells(stv_tval *r, const stv_study *s, const stv_frf *f, const stv_frf *ref, int j)
{
    const stv_peak *p = stv_frf_highest_peak(f, j), *p0 = stv_frf_highest_peak(ref, j);
    const double sc = stv__rpt_amp_scale(j);
    stv__rpt_cell_num(r, p ? stv__rpt_freq(s, p->omega) : NAN, 5);
    stv__rpt_cell_num(r, p ? p->amplitude * sc : NAN, 4);
    stv__rpt_cell_pct(r, p && p0 ? rel(p->omega, p0->omega) : NAN);
    stv__rpt_cell_pct(r, p && p0 ? rel(p->amplitude, p0->amplitude) : NAN);
}

static void peaks_table(stv_tval *tables, const stv_study *s, const stv_sweep *sw,
                        const stv_frf *ref, const stv_model *nominal)
{
    char id[64], cap[160], h[64];
    snprintf(id, sizeof id, "sweep-%s-peaks", sw->key);
    snprintf(cap, sizeof cap,
             "%s: highest resonance peak of each coordinate (at: its frequency, %s)",
             sweep_title(s, sw), stv__rpt_freq_unit(s));
    stv__rpt_table t = stv__rpt_table_new(tables, id, cap);
    /* Four columns per coordinate: with the absorber, 14 in all. */
    stv_tval_set_str(t.obj, "wcls", nominal->n > 2 ? "wide" : "");
    level_cols(&t, sw);
    static const char *const symbols[STV_NCOORDS] = {"y", "θ", "zF", "zR", "xA"};
    for (int j = 0; j < nominal->n; j++) {
        const char *sym = symbols[stv_model_coord(nominal, j)];
        snprintf(h, sizeof h, "%s peak at", sym);
        stv__rpt_table_col(&t, h, 1);
        snprintf(h, sizeof h, "|%s| [%s]", sym, stv__rpt_amp_unit(j));
        stv__rpt_table_col(&t, h, 1);
        stv__rpt_table_col(&t, "Δ at", 1);
        snprintf(h, sizeof h, "Δ|%s|", sym);
        stv__rpt_table_col(&t, h, 1);
    }
    for (int i = 0; i < sw->nlevels; i++) {
        stv_tval *r = level_row(&t, sw, nominal, i);
        for (int j = 0; j < nominal->n; j++) peak_cells(r, s, &sw->level[i].frf, ref, j);
    }
    char note[200];
    snprintf(note, sizeof note,
             "Forcing %g N at the CG. Δ: shift of the highest peak from the "
             "nominal system, in frequency and in amplitude.",
             s->cfg.excitation.force);
    stv__rpt_table_note(&t, note);
}

static void sweep_tables(stv_tval *tables, const stv_study *s, const stv_sweep *sw)
{
    const int abs = is_absorber_sweep(sw);
    const stv_modal *md = abs ? &s->modal_abs : &s->modal;
    const stv_frf *f = abs ? &s->frf_abs : &s->frf;
    const stv_model *m = abs ? &s->model_abs : &s->model;
    if (sw->nlevels == 0) return;
    modes_table(tables, s, sw, md, m);
    peaks_table(tables, s, sw, f, m);
}

void stv__rpt_sec_perturbation(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_study *s = in->study;
    for (int k = STV_SWEEP_MASS; k <= STV_SWEEP_FRONT_DAMPING; k++)
        sweep_tables(sec->tables, s, &s->sweep[k]);
}

/* ---- Absorber -------------------------------------------------------------- */

static void effect_row(stv__rpt_table *t, const char *name, double without, double with, int sig,
                       const char *unit)
{
    stv_tval *r = stv__rpt_table_row(t, "");
    stv__rpt_cell_head(r, name);
    stv__rpt_cell_val(r, without, sig);
    stv__rpt_cell_val(r, with, sig);
    stv__rpt_cell(r, unit);
}

static void absorber_effect_table(stv_tval *tables, const stv_study *s)
{
    stv__rpt_table t =
        stv__rpt_table_new(tables, "absorber-effect", "The absorber at the excitation frequency");
    stv_tval_set_str(t.obj, "heading", "Tuning and effect");
    stv__rpt_table_col(&t, "quantity", 0);
    stv__rpt_table_col(&t, "without absorber", 1);
    stv__rpt_table_col(&t, "with absorber", 1);
    stv__rpt_table_col(&t, "unit", 0);
    const double w = s->omega;
    effect_row(&t, "absorber mass mA = μ m", NAN, s->absorber.mass, 6, "kg");
    effect_row(&t, "absorber spring kA", NAN, s->absorber.stiffness, 5, "N/m");
    effect_row(&t, "absorber damper cA", NAN, s->absorber.damping, 4, "N s/m");
    effect_row(&t, "absorber position e", NAN, s->absorber.position, 4, "m");
    /* Frequencies in the [frequency] unit, as every table. */
    const char *fu = stv__rpt_freq_unit(s), *fs = stv__rpt_freq_sym(s);
    char name_w[64];
    effect_row(&t, "tuning √(kA/mA)", NAN,
               s->absorber.mass > 0
                   ? stv__rpt_freq(s, sqrt(s->absorber.stiffness / s->absorber.mass))
                   : NAN,
               5, fu);
    snprintf(name_w, sizeof name_w, "excitation frequency %s", fs);
    effect_row(&t, name_w, stv__rpt_freq(s, w), stv__rpt_freq(s, w), 5, fu);
    for (int j = 0; j < 3; j++) {
        /* Bounce, pitch, then the absorber (the last coordinate of model_abs). */
        const int ja = j < 2 ? j : stv_model_absorber_dof(&s->model_abs);
        char name[64];
        snprintf(name, sizeof name, "%s amplitude at %s",
                 stv__rpt_coord_name(j < 2 ? (stv_dof_kind)j : STV_COORD_ABSORBER), fs);
        const double without = j < 2 ? stv_frf_amplitude(&s->model, j, w) : NAN;
        const double with = ja >= 0 ? stv_frf_amplitude(&s->model_abs, ja, w) : NAN;
        effect_row(&t, name, without * stv__rpt_amp_scale(j), with * stv__rpt_amp_scale(j), 4,
                   stv__rpt_amp_unit(j));
    }
    const stv_peak *lo, *hi;
    stv__rpt_absorber_split(s, &lo, &hi);
    const stv_peak *p0 = stv_frf_highest_peak(&s->frf, RPT_BOUNCE);
    snprintf(name_w, sizeof name_w, "bounce resonance below %s", fs);
    effect_row(&t, name_w, NAN, lo ? stv__rpt_freq(s, lo->omega) : NAN, 5, fu);
    snprintf(name_w, sizeof name_w, "bounce resonance above %s", fs);
    effect_row(&t, name_w, NAN, hi ? stv__rpt_freq(s, hi->omega) : NAN, 5, fu);
    effect_row(&t, "highest bounce peak", p0 ? p0->amplitude : NAN,
               stv_frf_highest_peak(&s->frf_abs, RPT_BOUNCE)
                   ? stv_frf_highest_peak(&s->frf_abs, RPT_BOUNCE)->amplitude
                   : NAN,
               4, "m");
    stv__rpt_table_note(
        &t, "—: not applicable. The bounce resonances nearest the excitation frequency on "
            "either side are taken as the two the absorber introduces.");
}

void stv__rpt_sec_absorber(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_study *s = in->study;
    if (stv_model_absorber_dof(&s->model_abs) < 0) {
        stv__rpt_para(sec->facts, "", "No absorber in this study (μ = 0).");
        return;
    }
    const double tuning = sqrt(s->absorber.stiffness / s->absorber.mass);
    /* In the [frequency] unit: √(kA/mA)/2π and f in Hz. */
    const int hz = s->cfg.frequency.unit == STV_UNIT_HZ;
    const char *root = hz ? "√(kA/mA)/2π" : "√(kA/mA)";
    char tv[STV__RPT_NUM], wv[STV__RPT_NUM];
    stv__rpt_fmt_num(tv, sizeof tv, stv__rpt_freq(s, tuning), 5);
    stv__rpt_fmt_num(wv, sizeof wv, stv__rpt_freq(s, s->omega), 5);
    if (s->cfg.absorber.stiffness_auto)
        stv__rpt_para(sec->facts, "", "Here kA is tuned: %s = %s = %s %s.", root,
                      stv__rpt_freq_sym(s), tv, stv__rpt_freq_unit(s));
    else
        stv__rpt_para(sec->facts, "",
                      "Here kA is set in the study file: %s = %s %s against %s = %s %s (%s).", root,
                      tv, stv__rpt_freq_unit(s), stv__rpt_freq_sym(s), wv, stv__rpt_freq_unit(s),
                      fabs(tuning / s->omega - 1) < 1e-9 ? "tuned" : "not tuned to the excitation");
    absorber_effect_table(sec->tables, s);
    char cap[96];
    snprintf(cap, sizeof cap, "Poles of the vehicle with the absorber (%d degrees of freedom)",
             s->model_abs.n);
    stv__rpt_poles_table(sec->tables, s, &s->modal_abs, "poles-absorber", "Poles with the absorber",
                         cap);
    for (int k = STV_SWEEP_ABSORBER_STIFFNESS; k <= STV_SWEEP_ABSORBER_MASS; k++)
        sweep_tables(sec->tables, s, &s->sweep[k]);
}
