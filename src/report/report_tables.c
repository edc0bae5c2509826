/* report_tables.c: number formatting, the table model, and the tables of the model, modal, check,
 * frequency, time, sensitivity and drift sections. */
#include "report/report_tables.h"

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/drift.h"
#include "stv/fmt_num.h"
#include "stv/freqresp.h"
#include "stv/sensitivity.h"

/* ---- Numbers --------------------------------------------------------------- */

void stv__rpt_fmt_num(char *buf, size_t n, double x, int sig)
{
    stv_fmt_num(buf, n, x, sig, STV_FMT_TABLE);
}

void stv__rpt_fmt_val(char *buf, size_t n, double x, int sig)
{
    stv__rpt_fmt_num(buf, n, x, sig);
    char *dot = strchr(buf, '.');
    if (!dot || strstr(buf, "×")) return;
    char *end = buf + strlen(buf);
    while (end > dot + 1 && end[-1] == '0') *--end = '\0';
    if (end == dot + 1) *dot = '\0';
}

void stv__rpt_fmt_pct(char *buf, size_t n, double fraction)
{
    char v[STV__RPT_NUM - 8]; /* room left in an STV__RPT_NUM buffer for the sign and " %" */
    stv__rpt_fmt_num(v, sizeof v, 100 * fraction, 3);
    snprintf(buf, n, "%s%s\u00a0%%", fraction > 0 ? "+" : "", v);
    if (isnan(fraction)) snprintf(buf, n, "—");
}

void stv__rpt_fmt_complex(char *buf, size_t n, double re, double im, int sig)
{
    char a[STV__RPT_NUM], b[STV__RPT_NUM];
    stv__rpt_fmt_num(a, sizeof a, re, sig);
    stv__rpt_fmt_num(b, sizeof b, fabs(im), sig);
    if (im == 0)
        snprintf(buf, n, "%s", a);
    else
        snprintf(buf, n, "%s %s %si", a, im < 0 ? "-" : "+", b);
}

double stv__rpt_freq(const stv_study *s, double omega)
{
    return s->cfg.frequency.unit == STV_UNIT_HZ ? omega / (2 * M_PI) : omega;
}

const char *stv__rpt_freq_unit(const stv_study *s)
{
    return s->cfg.frequency.unit == STV_UNIT_HZ ? "Hz" : "rad/s";
}

const char *stv__rpt_freq_sym(const stv_study *s)
{
    return s->cfg.frequency.unit == STV_UNIT_HZ ? "f" : "ω";
}

/* Force-response amplitudes in SI, m and rad, as the figures draw them (one
 * unit per quantity throughout the report). */
double stv__rpt_amp_scale(int j)
{
    (void)j;
    return 1;
}
const char *stv__rpt_amp_unit(int j)
{
    return j == RPT_PITCH ? "rad" : "m";
}

const char *stv__rpt_coord_name(stv_dof_kind k)
{
    static const char *const names[STV_NCOORDS] = {"bounce y", "pitch θ", "front wheel zF",
                                                   "rear wheel zR", "absorber xA"};
    return names[k < STV_NCOORDS ? k : STV_COORD_ABSORBER];
}

/* ---- Tables ----------------------------------------------------------------- */

stv__rpt_table stv__rpt_table_new(stv_tval *tables, const char *id, const char *caption)
{
    stv__rpt_table t = {0};
    t.obj = stv_tval_list_push_object(tables);
    stv_tval_set_str(t.obj, "id", id);
    stv_tval_set_str(t.obj, "heading", "");
    stv_tval_set_str(t.obj, "lead", "");
    stv_tval_set_str(t.obj, "caption", caption);
    stv_tval_set_str(t.obj, "note", "");
    stv_tval_set_str(t.obj, "wcls", "");
    t.head = stv_tval_set_list(t.obj, "head");
    t.rows = stv_tval_set_list(t.obj, "rows");
    return t;
}

void stv__rpt_table_note(stv__rpt_table *t, const char *note)
{
    stv_tval_set_str(t->obj, "note", note);
}

void stv__rpt_table_col(stv__rpt_table *t, const char *text, int num)
{
    stv_tval *c = stv_tval_list_push_object(t->head);
    stv_tval_set_str(c, "text", text);
    stv_tval_set_str(c, "cls", num ? "num" : "txt");
}

stv_tval *stv__rpt_table_row(stv__rpt_table *t, const char *cls)
{
    stv_tval *r = stv_tval_list_push_object(t->rows);
    stv_tval_set_str(r, "rcls", cls);
    return stv_tval_set_list(r, "cells");
}

static void cell(stv_tval *cells, const char *text, const char *cls, int th)
{
    stv_tval *c = stv_tval_list_push_object(cells);
    stv_tval_set_str(c, "text", text);
    stv_tval_set_str(c, "cls", cls);
    stv_tval_set_bool(c, "th", th);
}

void stv__rpt_cell(stv_tval *cells, const char *text)
{
    cell(cells, text, "txt", 0);
}
void stv__rpt_cell_cls(stv_tval *cells, const char *text, const char *cls)
{
    cell(cells, text, cls, 0);
}
void stv__rpt_cell_head(stv_tval *cells, const char *text)
{
    cell(cells, text, "txt", 1);
}
void stv__rpt_cell_numtext(stv_tval *cells, const char *text)
{
    cell(cells, text, "num", 0);
}

void stv__rpt_cell_num(stv_tval *cells, double x, int sig)
{
    char b[STV__RPT_NUM];
    stv__rpt_fmt_num(b, sizeof b, x, sig);
    cell(cells, b, "num", 0);
}

void stv__rpt_cell_val(stv_tval *cells, double x, int sig)
{
    char b[STV__RPT_NUM];
    stv__rpt_fmt_val(b, sizeof b, x, sig);
    cell(cells, b, "num", 0);
}

void stv__rpt_cell_pct(stv_tval *cells, double fraction)
{
    char b[STV__RPT_NUM];
    stv__rpt_fmt_pct(b, sizeof b, fraction);
    cell(cells, b, "num", 0);
}

void stv__rpt_para(stv_tval *list, const char *cls, const char *fmt, ...)
{
    char text[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    stv_tval *p = stv_tval_list_push_object(list);
    stv_tval_set_str(p, "text", text);
    stv_tval_set_str(p, "cls", cls);
}

/* ---- The model ---------------------------------------------------------------- */

int stv__rpt_vehicle_is_thesis(const stv_study *s)
{
    return stv_thesis_vehicle(&s->cfg.vehicle);
}

static int built_in(const stv_study *s)
{
    return strcmp(s->cfg.source, "(built-in thesis case)") == 0;
}

/* Where the thesis case's parts come from (docs/model.md §3): the thesis prints
 * matrices, not parts. */
static const char *thesis_origin(stv_param p)
{
    switch (p) {
    case STV_P_MASS:
        return "thesis ch. 3: printed M[1][1]";
    case STV_P_INERTIA:
        return "thesis ch. 3: printed M[2][2]";
    case STV_P_A:
    case STV_P_B:
        return "docs/model.md §3: reproduces the printed K with kR = 1.6 kF";
    case STV_P_KF:
        return "docs/model.md §3: printed K with kR = 1.6 kF (thesis ch. 4: rear 60 % stiffer)";
    case STV_P_KR:
        return "docs/model.md §3: 1.6 kF (thesis ch. 4: rear springs 60 % stiffer)";
    default:
        return "docs/model.md §3: damping proportional to stiffness, printed C = 0.04235 K";
    }
}

static const char *param_name(stv_param p)
{
    static const char *const names[STV_NPARAMS] = {
        "sprung mass m",   "pitch inertia I", "CG to front suspension a", "CG to rear suspension b",
        "front spring kF", "rear spring kR",  "front damper cF",          "rear damper cR"};
    return names[p];
}

static void parameters_table(const stv_study *s, stv_tval *tables)
{
    stv__rpt_table t = stv__rpt_table_new(tables, "parameters", "Vehicle parameters");
    stv_tval_set_str(t.obj, "heading", "Parameters");
    stv__rpt_table_col(&t, "parameter", 0);
    stv__rpt_table_col(&t, "value", 1);
    stv__rpt_table_col(&t, "unit", 0);
    stv__rpt_table_col(&t, "source", 0);
    const stv_vehicle thesis = stv_vehicle_thesis();
    for (int p = 0; p < STV_NPARAMS; p++) {
        double x = stv_param_get(&s->cfg.vehicle, (stv_param)p);
        stv_tval *r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, param_name((stv_param)p));
        stv__rpt_cell_val(r, x, 7);
        stv__rpt_cell(r, stv_param_unit((stv_param)p));
        char src[1200];
        if (built_in(s))
            snprintf(src, sizeof src, "%s", thesis_origin((stv_param)p));
        else
            snprintf(src, sizeof src, "study file %s%s", s->cfg.source,
                     x == stv_param_get(&thesis, (stv_param)p) ? " (thesis value)" : "");
        stv__rpt_cell(r, src);
    }
    /* The wheels on tyres, when the study has them (the 4-DOF model of docs/ride.md §1). */
    const stv_vehicle *v = &s->cfg.vehicle;
    if (!stv_vehicle_has_wheels(v)) return;
    const struct {
        const char *name, *unit;
        double x;
    } wheel[] = {
        {"front unsprung mass mF", "kg", v->front_unsprung_mass},
        {"rear unsprung mass mR", "kg", v->rear_unsprung_mass},
        {"front tyre stiffness ktF", "N/m", v->front_tyre_stiffness},
        {"rear tyre stiffness ktR", "N/m", v->rear_tyre_stiffness},
        {"front tyre damping ctF", "N s/m", v->front_tyre_damping},
        {"rear tyre damping ctR", "N s/m", v->rear_tyre_damping},
    };
    for (size_t i = 0; i < sizeof wheel / sizeof wheel[0]; i++) {
        stv_tval *r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, wheel[i].name);
        stv__rpt_cell_val(r, wheel[i].x, 7);
        stv__rpt_cell(r, wheel[i].unit);
        char src[1200];
        snprintf(src, sizeof src, "study file %s", s->cfg.source);
        stv__rpt_cell(r, src);
    }
}

static void setting(stv__rpt_table *t, const char *name, double x, int sig, const char *unit,
                    const char *note)
{
    stv_tval *r = stv__rpt_table_row(t, "");
    stv__rpt_cell_head(r, name);
    stv__rpt_cell_val(r, x, sig);
    stv__rpt_cell(r, unit);
    stv__rpt_cell(r, note);
}

static void settings_table(const stv_study *s, stv_tval *tables)
{
    const stv_config *c = &s->cfg;
    stv__rpt_table t = stv__rpt_table_new(tables, "settings", "Study settings");
    stv__rpt_table_col(&t, "setting", 0);
    stv__rpt_table_col(&t, "value", 1);
    stv__rpt_table_col(&t, "unit", 0);
    stv__rpt_table_col(&t, "note", 0);
    setting(&t, "forcing amplitude F0", c->excitation.force, 4, "N", "vertical force at the CG");
    setting(&t,
            s->cfg.frequency.unit == STV_UNIT_HZ ? "excitation frequency f"
                                                 : "excitation frequency ω",
            stv__rpt_freq(s, s->omega), 5, stv__rpt_freq_unit(s),
            !c->excitation.frequency_auto ? "set in the study file"
            : s->omega_fallback           ? "auto: fallback (no positive first undamped frequency)"
                                          : "auto: first undamped natural frequency");
    setting(&t, "absorber mass ratio μ", c->absorber.mass_ratio, 4, "", "mA = μ m");
    setting(&t, "absorber spring kA", s->absorber.stiffness, 5, "N/m",
            c->absorber.stiffness_auto ? "auto: tuned, kA = mA ω²" : "set in the study file");
    setting(&t, "absorber damper cA", s->absorber.damping, 4, "N s/m",
            s->absorber.damping == 0 ? "classic undamped absorber" : "tuned mass damper");
    setting(&t, "absorber position e", s->absorber.position, 4, "m", "forward of the CG");
    setting(&t, "time response duration", c->time.duration, 4, "s", "");
    setting(&t, "initial bounce y0", c->time.bounce0, 4, "m", "at rest");
    setting(&t, "initial pitch θ0", c->time.pitch0, 4, "rad", "at rest");
    setting(&t, "frequency axis maximum", stv__rpt_freq(s, s->wmax), 5, stv__rpt_freq_unit(s),
            c->frequency.max_auto ? "auto: 3 × the highest natural frequency"
                                  : "set in the study file");
    setting(&t, "perturbation levels", c->perturbation.levels, 3, "", "nominal included");
    setting(&t, "parameter uncertainty", 100 * c->sensitivity.uncertainty, 3, "%",
            "of every parameter");
}

/* One matrix as assembled beside the thesis's printed one; units of the
 * entries (bounce, bounce), (bounce, pitch), (pitch, pitch) in the caption. */
static void matrix_table(stv_tval *tables, const char *name, const char *units,
                         const double (*A)[STV_MAX_DOF], int n, const double printed[2][2])
{
    /* Every coordinate of the model as configured: with wheels the wheel
     * rows and columns too (the thesis prints the body block only). */
    static const char *const coord[4] = {"y", "θ", "zF", "zR"};
    if (n > 4) n = 4;
    char id[16], cap[160];
    snprintf(id, sizeof id, "matrix-%s", name);
    snprintf(cap, sizeof cap, "%s [%s]", name, units);
    stv__rpt_table t = stv__rpt_table_new(tables, id, cap);
    stv_tval_set_str(t.obj, "wcls", "matrix");
    if (name[0] == 'M') {
        stv_tval_set_str(t.obj, "heading", "Matrices: assembled, and as the thesis prints them");
    }
    stv__rpt_table_col(&t, "", 0);
    for (int j = 0; j < n; j++) stv__rpt_table_col(&t, coord[j], 1);
    stv__rpt_table_col(&t, "thesis y", 1);
    stv__rpt_table_col(&t, "thesis θ", 1);
    for (int i = 0; i < n; i++) {
        stv_tval *r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, coord[i]);
        for (int j = 0; j < n; j++) stv__rpt_cell_num(r, A[i][j], 6);
        for (int j = 0; j < 2; j++) {
            char b[32] = "";
            if (i < 2) snprintf(b, sizeof b, "%.1f", printed[i][j]);
            stv__rpt_cell_cls(r, b, "num printed");
        }
    }
}

void stv__rpt_sec_model(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_study *s = in->study;
    /* The section's prose says which model runs: the thesis's body alone, or with wheels. */
    stv_tval_set_bool(sec->obj, "wheels", stv_vehicle_has_wheels(&s->cfg.vehicle));
    parameters_table(s, sec->tables);
    settings_table(s, sec->tables);
    static const double M[2][2] = {{570.0, 0}, {0, 2051.1}};
    static const double C[2][2] = {{117.0, 61.3}, {61.3, 602.9}};
    static const double K[2][2] = {{2763.4, 1447.6}, {1447.6, 14232.3}};
    const int n = s->model.n;
    matrix_table(sec->tables, "M", "kg; kg m²", s->model.M, n, M);
    matrix_table(sec->tables, "C", "N s/m; N s/rad; N m s/rad", s->model.C, n, C);
    matrix_table(sec->tables, "K", "N/m; N/rad; N m/rad", s->model.K, n, K);
}

/* ---- Modal analysis ---------------------------------------------------------- */

void stv__rpt_poles_table(stv_tval *tables, const stv_study *s, const stv_modal *md, const char *id,
                          const char *heading, const char *caption)
{
    stv__rpt_table t = stv__rpt_table_new(tables, id, caption);
    stv_tval_set_str(t.obj, "heading", heading);
    /* In Hz ([frequency] unit) the poles are shown as s/2π and no column is in rad/s. */
    const int hz = s->cfg.frequency.unit == STV_UNIT_HZ;
    stv__rpt_table_col(&t, "mode", 0);
    stv__rpt_table_col(&t, hz ? "pole s/2π [Hz]" : "pole s [rad/s]", 1);
    stv__rpt_table_col(&t, "ζ", 1);
    if (!hz) stv__rpt_table_col(&t, "ωn [rad/s]", 1);
    stv__rpt_table_col(&t, hz ? "fn [Hz]" : "ωn [Hz]", 1);
    stv__rpt_table_col(&t, hz ? "fd [Hz]" : "ωd [rad/s]", 1);
    stv__rpt_table_col(&t, "τ [s]", 1);
    stv__rpt_table_col(&t, "shape ratio r_y/r_θ [m/rad]", 1);
    for (int k = 0; k < md->npoles; k++) {
        const stv_pole *p = &md->pole[k];
        char mode[32] = "";
        for (int m = 0; m < md->nmodes; m++)
            if (md->mode_pole[m] == k) {
                /* With wheels, say which mode is which (wheel hop or body). */
                if (md->n >= 4)
                    snprintf(mode, sizeof mode, "mode %d (%s)", m + 1, stv_mode_kind_name(p->kind));
                else
                    snprintf(mode, sizeof mode, "mode %d", m + 1);
            }
        if (!mode[0]) snprintf(mode, sizeof mode, cimag(p->s) < 0 ? "conjugate" : "real pole");
        char b[2 * STV__RPT_NUM + 8];
        stv_tval *r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, mode);
        stv__rpt_fmt_complex(b, sizeof b, stv__rpt_freq(s, creal(p->s)),
                             stv__rpt_freq(s, cimag(p->s)), 6);
        stv__rpt_cell_numtext(r, b);
        stv__rpt_cell_num(r, p->zeta, 4);
        if (!hz) stv__rpt_cell_num(r, p->wn, 6);
        stv__rpt_cell_num(r, p->wn / (2 * M_PI), 5);
        stv__rpt_cell_num(r, stv__rpt_freq(s, p->wd), 6);
        stv__rpt_cell_num(r, p->tau, 4);
        double re = creal(p->shape), im = cimag(p->shape);
        /* The imaginary part is numerical dust for proportional damping. */
        if (fabs(im) < 1e-3 * fabs(re)) im = 0;
        stv__rpt_fmt_complex(b, sizeof b, re, im, 4);
        stv__rpt_cell_numtext(r, b);
    }
}

static void undamped_table(stv_tval *tables, const stv_study *s, const stv_modal *md)
{
    const int hz = s->cfg.frequency.unit == STV_UNIT_HZ;
    stv__rpt_table t =
        stv__rpt_table_new(tables, "undamped", "Undamped natural frequencies, K r = ω² M r");
    stv__rpt_table_col(&t, "k", 0);
    if (!hz) stv__rpt_table_col(&t, "ω [rad/s]", 1);
    stv__rpt_table_col(&t, "f [Hz]", 1);
    for (int k = 0; k < md->n; k++) {
        char b[16];
        snprintf(b, sizeof b, "%d", k + 1);
        stv_tval *r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, b);
        if (!hz) stv__rpt_cell_num(r, md->undamped_wn[k], 6);
        stv__rpt_cell_num(r, md->undamped_wn[k] / (2 * M_PI), 5);
    }
    if (isnan(md->undamped_wn[0]))
        stv__rpt_table_note(&t, "— : ω² < 0 (negative stiffness): no real natural frequency.");
}

void stv__rpt_sec_modal(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_study *s = in->study;
    stv__rpt_poles_table(sec->tables, s, &s->modal, "poles", "Poles",
                         "Poles of the vehicle, sorted by |s|, positive imaginary part first");
    undamped_table(sec->tables, s, &s->modal);
}

void stv__rpt_sec_check(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_check *c = in->check;
    if (!c) return;
    stv__rpt_table t =
        stv__rpt_table_new(sec->tables, "check-table", "Printed (thesis ch. 3) against computed");
    stv__rpt_table_col(&t, "quantity", 0);
    stv__rpt_table_col(&t, "unit", 0);
    stv__rpt_table_col(&t, "printed", 1);
    stv__rpt_table_col(&t, "computed", 1);
    stv__rpt_table_col(&t, "deviation", 1);
    stv__rpt_table_col(&t, "measure", 0);
    stv__rpt_table_col(&t, "tolerance", 1);
    stv__rpt_table_col(&t, "result", 0);
    for (int i = 0; i < c->nitems; i++) {
        const stv_check_item *it = &c->item[i];
        stv_tval *r = stv__rpt_table_row(&t, it->pass || !c->applies ? "" : "row-fail");
        stv__rpt_cell_head(r, it->quantity);
        stv__rpt_cell(r, it->unit);
        stv__rpt_cell_numtext(r, it->printed);
        stv__rpt_cell_numtext(r, it->computed);
        stv__rpt_cell_num(r, it->deviation, 3);
        stv__rpt_cell(r, it->measure ? it->measure : "");
        stv__rpt_cell_val(r, it->tolerance, 2);
        if (!c->applies)
            stv__rpt_cell_cls(r, "n/a", "na");
        else
            stv__rpt_cell_cls(r, it->pass ? "✓ pass" : "✗ fail", it->pass ? "pass" : "fail");
    }
    char note[256];
    if (c->applies)
        snprintf(note, sizeof note, "%d of %d within tolerance.", c->nitems - c->failures,
                 c->nitems);
    else
        snprintf(note, sizeof note,
                 "n/a: not the thesis vehicle. The printed values do not apply to it and are "
                 "shown for reference only.");
    stv__rpt_table_note(&t, note);
}

/* ---- Frequency and time response -------------------------------------------- */

static void peak_row(stv__rpt_table *t, const stv_study *s, const stv_model *m, int j,
                     const char *what, double omega, double amp)
{
    char name[64];
    snprintf(name, sizeof name, "%s, %s", stv__rpt_coord_name(stv_model_coord(m, j)), what);
    stv_tval *r = stv__rpt_table_row(t, "");
    stv__rpt_cell_head(r, name);
    stv__rpt_cell_num(r, stv__rpt_freq(s, omega), 6);
    stv__rpt_cell_num(r, amp * stv__rpt_amp_scale(j), 4);
    stv__rpt_cell(r, stv__rpt_amp_unit(j));
}

/* Every resonance peak of each coordinate, then its amplitude at ω. */
static void peaks_table(stv_tval *tables, const stv_study *s, const stv_model *m, const stv_frf *f,
                        const char *id, const char *caption)
{
    stv__rpt_table t = stv__rpt_table_new(tables, id, caption);
    char h[64];
    stv__rpt_table_col(&t, "coordinate", 0);
    snprintf(h, sizeof h, "frequency [%s]", stv__rpt_freq_unit(s));
    stv__rpt_table_col(&t, h, 1);
    stv__rpt_table_col(&t, "amplitude", 1);
    stv__rpt_table_col(&t, "unit", 0);
    for (int j = 0; j < f->n; j++) {
        for (int k = 0; k < f->npeaks[j]; k++) {
            char what[32];
            snprintf(what, sizeof what, "peak %d", k + 1);
            peak_row(&t, s, m, j, what, f->peaks[j][k].omega, f->peaks[j][k].amplitude);
        }
        if (f->npeaks[j] == 0) peak_row(&t, s, m, j, "no peak", NAN, NAN);
        peak_row(&t, s, m, j,
                 s->cfg.frequency.unit == STV_UNIT_HZ ? "at the excitation f"
                                                      : "at the excitation ω",
                 s->omega, stv_frf_amplitude(m, j, s->omega));
    }
    char note[160];
    snprintf(note, sizeof note, "Forcing %g N at the CG; %s = %.5g %s is the excitation frequency.",
             s->cfg.excitation.force, stv__rpt_freq_sym(s), stv__rpt_freq(s, s->omega),
             stv__rpt_freq_unit(s));
    stv__rpt_table_note(&t, note);
}

void stv__rpt_sec_frequency(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_study *s = in->study;
    peaks_table(sec->tables, s, &s->model, &s->frf, "peaks",
                "Resonance peaks of the steady-state amplitude, vehicle");
}

static void time_row(stv__rpt_table *t, const char *name, const stv_timeseries *ts)
{
    stv_tval *r = stv__rpt_table_row(t, "");
    stv__rpt_cell_head(r, name);
    stv__rpt_cell(r,
                  ts->method == STV_TIME_ANALYTIC ? "closed form" : "ODE integration (V singular)");
    stv__rpt_cell_num(r, ts->ode_deviation, 2);
    for (int j = 0; j < 2; j++) {
        double peak = 0, last = ts->samples ? ts->x[j][ts->samples - 1] : NAN;
        for (size_t k = 0; k < ts->samples; k++) peak = fmax(peak, fabs(ts->x[j][k]));
        stv__rpt_cell_num(r, peak * stv__rpt_amp_scale(j), 4);
        stv__rpt_cell_num(r, last * stv__rpt_amp_scale(j), 4);
    }
}

void stv__rpt_sec_time(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_study *s = in->study;
    stv__rpt_table t =
        stv__rpt_table_new(sec->tables, "time-table", "Time response from the initial state");
    stv__rpt_table_col(&t, "system", 0);
    stv__rpt_table_col(&t, "solution", 0);
    stv__rpt_table_col(&t, "max |closed form − ODE| / peak", 1);
    stv__rpt_table_col(&t, "max |y| [m]", 1);
    stv__rpt_table_col(&t, "y(end) [m]", 1);
    stv__rpt_table_col(&t, "max |θ| [mrad]", 1);
    stv__rpt_table_col(&t, "θ(end) [mrad]", 1);
    if (s->time.samples) time_row(&t, "vehicle", &s->time);
    if (s->time_abs.samples) time_row(&t, "with absorber", &s->time_abs);
    char note[256];
    snprintf(note, sizeof note,
             "0 to %g s from y0 = %g m, θ0 = %g rad, at rest; forcing %g N sin(ωt), %s = %.5g %s.",
             s->cfg.time.duration, s->cfg.time.bounce0, s->cfg.time.pitch0, s->cfg.excitation.force,
             stv__rpt_freq_sym(s), stv__rpt_freq(s, s->omega), stv__rpt_freq_unit(s));
    stv__rpt_table_note(&t, note);
}

/* ---- Sensitivity ----------------------------------------------------------- */

/* Parameter order by |S| of result r, largest first (insertion sort: 8 items). */
static void rank_params(const stv_sens_result *r, int order[STV_NPARAMS])
{
    for (int i = 0; i < STV_NPARAMS; i++) {
        int j = i;
        for (; j > 0 && !(fabs(r->S[order[j - 1]]) >= fabs(r->S[i])); j--) order[j] = order[j - 1];
        order[j] = i;
    }
}

static void sens_result_table(stv_tval *tables, const stv_study *s, int i, const char *heading)
{
    const stv_sensitivity *se = &s->sens;
    const stv_sens_result *r = &se->r[i];
    /* Natural frequencies in the [frequency] unit (θ_i and u_R scale alike; S_i does not). */
    const int wn = r->kind == STV_RESULT_WN;
    const double scale = wn ? stv__rpt_freq(s, 1.0) : 1.0;
    const char *runit = wn ? stv__rpt_freq_unit(s) : r->unit;
    char id[48], cap[256], v[STV__RPT_NUM], u[STV__RPT_NUM], name[64];
    if (wn && s->cfg.frequency.unit == STV_UNIT_HZ)
        snprintf(name, sizeof name, "f_n mode %d", r->index + 1);
    else
        snprintf(name, sizeof name, "%s", r->name);
    stv__rpt_fmt_num(v, sizeof v, r->value * scale, 5);
    stv__rpt_fmt_num(u, sizeof u, r->u * scale, 3);
    snprintf(id, sizeof id, "sens-%s", r->key);
    snprintf(cap, sizeof cap, "%s = %s ± %s%s%s (u_R), parameters ranked by |S_i|", name, v, u,
             runit[0] ? " " : "", runit);
    stv__rpt_table t = stv__rpt_table_new(tables, id, cap);
    stv_tval_set_str(t.obj, "heading", heading);
    stv__rpt_table_col(&t, "parameter x_i", 0);
    stv__rpt_table_col(&t, "x_i", 1);
    stv__rpt_table_col(&t, "u_i", 1);
    stv__rpt_table_col(&t, "θ_i = ∂R/∂x_i", 1);
    stv__rpt_table_col(&t, "θ_i (central diff.)", 1);
    stv__rpt_table_col(&t, "unit of θ_i", 0);
    stv__rpt_table_col(&t, "S_i = (x_i/R) θ_i", 1);
    stv__rpt_table_col(&t, "|θ_i u_i|", 1);
    int order[STV_NPARAMS];
    rank_params(r, order);
    for (int k = 0; k < STV_NPARAMS; k++) {
        const int p = order[k];
        char unit[48];
        snprintf(unit, sizeof unit, "%s%sper %s", runit, runit[0] ? " " : "",
                 stv_param_unit((stv_param)p));
        stv_tval *row = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(row, param_name((stv_param)p));
        stv__rpt_cell_num(row, se->x[p], 5);
        stv__rpt_cell_num(row, se->ux[p], 3);
        stv__rpt_cell_num(row, r->theta[p] * scale, 4);
        stv__rpt_cell_num(row, r->theta_fd[p] * scale, 4);
        stv__rpt_cell(row, unit);
        stv__rpt_cell_num(row, r->S[p], 3);
        stv__rpt_cell_num(row, fabs(r->theta[p] * se->ux[p]) * scale, 3);
    }
}

/* Normalized sensitivities of every result at a glance. */
static void sens_matrix_table(stv_tval *tables, const stv_sensitivity *se)
{
    stv__rpt_table t = stv__rpt_table_new(
        tables, "sens-matrix", "Normalized sensitivities S_i (rows: parameters, columns: results)");
    stv_tval_set_str(t.obj, "heading", "Overview");
    stv__rpt_table_col(&t, "parameter", 0);
    for (int i = 0; i < se->nresults; i++) stv__rpt_table_col(&t, se->r[i].name, 1);
    stv__rpt_table_col(&t, "max |S_i|", 1);
    for (int p = 0; p < STV_NPARAMS; p++) {
        stv_tval *row = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(row, param_name((stv_param)p));
        double mx = 0;
        for (int i = 0; i < se->nresults; i++) {
            stv__rpt_cell_num(row, se->r[i].S[p], 3);
            mx = fmax(mx, fabs(se->r[i].S[p]));
        }
        stv__rpt_cell_num(row, mx, 3);
    }
    stv__rpt_table_note(
        &t, "S_i = (x_i/R) ∂R/∂x_i: the relative change of R per relative change of x_i.");
}

void stv__rpt_sec_sensitivity(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_sensitivity *se = &in->study->sens;
    sens_matrix_table(sec->tables, se);
    /* The first per-result table opens the "per result" subsection. */
    for (int i = 0; i < se->nresults; i++)
        sens_result_table(sec->tables, in->study, i, i == 0 ? "Per result, ranked by |S_i|" : "");
}

/* ---- Drift ----------------------------------------------------------------- */

void stv__rpt_sec_drift(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_drift *d = in->drift;
    if (!d) return;
    if (d->digest_changed) {
        stv__rpt_table t =
            stv__rpt_table_new(sec->tables, "drift-inputs", "Inputs changed since the baseline");
        stv__rpt_table_col(&t, "study-file key", 0);
        stv__rpt_table_col(&t, "baseline", 0);
        stv__rpt_table_col(&t, "current", 0);
        for (int i = 0; i < d->ninputs; i++) {
            stv_tval *r = stv__rpt_table_row(&t, "");
            stv__rpt_cell_head(r, d->inputs[i].key);
            stv__rpt_cell(r, d->inputs[i].baseline);
            stv__rpt_cell(r, d->inputs[i].current);
        }
        if (d->ninputs == 0)
            stv__rpt_table_note(&t, "The config digests differ, but no echoed key does.");
    }
    stv__rpt_table t =
        stv__rpt_table_new(sec->tables, "drift-table", "Numbers that moved against the baseline");
    stv__rpt_table_col(&t, "key", 0);
    stv__rpt_table_col(&t, "unit", 0);
    stv__rpt_table_col(&t, "baseline", 1);
    stv__rpt_table_col(&t, "current", 1);
    stv__rpt_table_col(&t, "|current − baseline|", 1);
    stv__rpt_table_col(&t, "limit", 1);
    stv__rpt_table_col(&t, "verdict", 0);
    int shown = 0;
    for (int i = 0; i < d->nrows; i++) {
        const stv_drift_row *row = &d->rows[i];
        if (row->verdict == STV_DRIFT_SAME) continue;
        int bad = row->verdict == STV_DRIFT_BEYOND || row->verdict == STV_DRIFT_ONLY_BASELINE ||
                  row->verdict == STV_DRIFT_ONLY_CURRENT;
        stv_tval *r = stv__rpt_table_row(&t, bad ? "row-beyond" : "");
        stv__rpt_cell_head(r, row->key);
        stv__rpt_cell(r, row->unit);
        stv__rpt_cell_num(r, row->baseline, 10);
        stv__rpt_cell_num(r, row->current, 10);
        stv__rpt_cell_num(r, row->deviation, 3);
        stv__rpt_cell_num(r, row->limit, 3);
        stv__rpt_cell_cls(r, stv_drift_verdict_name(row->verdict), bad ? "fail" : "pass");
        shown++;
    }
    if (shown == 0) stv__rpt_table_note(&t, "No number moved.");
}
