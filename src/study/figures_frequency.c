/* figures_frequency.c: amplitude and phase vs frequency, nominal (figures 11-14) and perturbation
 * families (15-26, shared with 28-39). */
#include "study/figures_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const stv__coord_info coords[STV_NCOORDS] = {
    [STV_COORD_BOUNCE] = {"bounce", "|y| [m]", "φ_y [°]", "bounce amplitude [m]",
                          "bounce phase [deg]", "m", STV_BOUNCE},
    [STV_COORD_PITCH] = {"pitch", "|θ| [rad]", "φ_θ [°]", "pitch amplitude [rad]",
                         "pitch phase [deg]", "rad", STV_PITCH},
    [STV_COORD_FRONT_WHEEL] = {"front wheel", "|z_F| [m]", "φ_{zF} [°]",
                               "front wheel amplitude [m]", "front wheel phase [deg]", "m",
                               STV_GRAY},
    [STV_COORD_REAR_WHEEL] = {"rear wheel", "|z_R| [m]", "φ_{zR} [°]", "rear wheel amplitude [m]",
                              "rear wheel phase [deg]", "m", STV_GRAY},
    [STV_COORD_ABSORBER] = {"absorber", "|x_A| [m]", "φ_{xA} [°]", "absorber amplitude [m]",
                            "absorber phase [deg]", "m", STV_ABSORBER},
};

const stv__coord_info *stv__coord(stv_dof_kind k)
{
    return &coords[k >= STV_NCOORDS ? 0 : k];
}

/* Converted copy of the frequency grid (the study keeps rad/s). */
static double *freq_axis(const stv_study *s, const stv_frf *f)
{
    double *x = malloc((f->points ? f->points : 1) * sizeof *x);
    if (!x) return NULL;
    const double k = stv__freq_scale(s);
    for (size_t i = 0; i < f->points; i++) x[i] = f->omega[i] * k;
    return x;
}

/* The value of arr (on f's grid) at the grid point nearest w; *cursor walks
 * forward, so a whole ascending sweep of w costs one pass. The study's grids
 * all hold the uniform points, so "nearest" is exact to 1e-9 wmax. */
static double value_near(const stv_frf *f, const double *arr, double w, size_t *cursor)
{
    size_t i = *cursor;
    while (i + 1 < f->points && fabs(f->omega[i + 1] - w) <= fabs(f->omega[i] - w)) i++;
    *cursor = i;
    return arr[i];
}

void stv__fig_mark_excitation(stv__figctx *c, stv_axes *ax)
{
    const stv_study *s = c->s;
    const double x = s->omega * stv__freq_scale(s);
    char v[32], label[96];
    stv__fmt_value(v, sizeof v, x);
    /* Labelled through the legend: a text at the line would need the final
     * y limits, which the layout picks later. */
    snprintf(label, sizeof label, "excitation %s = %s %s",
             s->cfg.frequency.unit == STV_UNIT_HZ ? "f" : "ω", v, stv__freq_unit(s));
    stv_fig_vline(
        ax, x,
        &(stv_line_desc){
            .label = label, .color = STV_BLACK, .width = 1.2f, .dash = STV_DASH_DASHED, .z = 4});
}

/* Unbounded peaks (undamped resonances) of coordinate j: a line at each and
 * one note; returns how many. */
static int mark_unbounded(const stv_study *s, stv_axes *ax, const stv_frf *f, int j)
{
    int n = 0;
    const double k = stv__freq_scale(s);
    for (int p = 0; p < f->npeaks[j]; p++) {
        if (isfinite(f->peaks[j][p].amplitude)) continue;
        stv_fig_vline(ax, f->peaks[j][p].omega * k,
                      &(stv_line_desc){.color = STV_BLACK, .width = 1.0f, .dash = STV_DASH_DOTTED});
        n++;
    }
    return n;
}

/* Sets the amplitude y range from the curves in l and notes a clipped peak. */
static double amplitude_ylim(stv_axes *ax, stv__ylimit *l, int any_unbounded)
{
    int clipped = 0;
    double top = stv__ylimit_top(l, &clipped);
    if (!isfinite(top) || top <= 0) top = 1;
    /* Headroom above the highest point for the peak labels. */
    top *= clipped ? 1.0 : 1.12;
    stv_axes_ylim(ax, 0, top);
    if (clipped || any_unbounded)
        stv__fig_note(ax, 0.99, 0.97, STV_ALIGN_RIGHT, STV_ALIGN_TOP,
                      "unbounded peak (zero damping): curve clipped");
    return top;
}

/* Peak marker and "2.048 rad/s, 0.00322 m" label; side < 0 puts the label
 * left of the marker. */
static void label_peak(const stv_study *s, stv_axes *ax, const stv_peak *p, const char *unit,
                       int side, double dy)
{
    const double x = p->omega * stv__freq_scale(s);
    char w[32], a[32], label[96];
    stv__fmt_value(w, sizeof w, x);
    stv__fmt_sig(a, sizeof a, p->amplitude, 3);
    /* Spaces and dy keep the text off the marker (text has no pixel offset). */
    if (side < 0)
        snprintf(label, sizeof label, "%s %s, %s %s  ", w, stv__freq_unit(s), a, unit);
    else
        snprintf(label, sizeof label, "  %s %s, %s %s", w, stv__freq_unit(s), a, unit);
    stv_fig_scatter(
        ax, &x, &p->amplitude, 1,
        &(stv_scatter_desc){
            .color = STV_BLACK, .marker = STV_MARKER_CIRCLE, .size = 7, .hollow = 1, .z = 5});
    stv_fig_text(ax, x, p->amplitude + dy, label,
                 &(stv_text_desc){.size = 8.5f,
                                  .halign = side < 0 ? STV_ALIGN_RIGHT : STV_ALIGN_LEFT,
                                  .valign = STV_ALIGN_BOTTOM});
}

/* Figures 11-14: one coordinate of the nominal system. */
int stv__fig_frf_nominal(stv__figctx *c)
{
    const stv_study *s = c->s;
    const int which = c->e->number - 11; /* 0 amp y, 1 amp θ, 2 phase y, 3 phase θ */
    const int j = which & 1, phase = which >= 2;
    const stv__coord_info *ci = stv__coord(stv_model_coord(&s->model, j));
    const stv_frf *f = &s->frf;
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    char title[160];
    if (c->e->number == 13)
        snprintf(title, sizeof title,
                 "%s phase (caption corrected: the thesis repeats Figure 12's)", ci->name);
    else
        snprintf(title, sizeof title, "%s %s, force F_0 = %g N at the CG", ci->name,
                 phase ? "phase" : "amplitude", s->cfg.excitation.force);
    stv_axes *ax =
        stv_fig_axes(c->fig, 0, 0,
                     &(stv_axes_desc){.title = title,
                                      .x = {.label = stv__freq_axis_label(s),
                                            .fixed = 1,
                                            .min = 0,
                                            .max = s->wmax * stv__freq_scale(s)},
                                      .y = {.label = phase ? ci->phase_label : ci->amp_label},
                                      /* Phase: a legend explains the resonance lines. */
                                      .legend = phase ? STV_LEGEND_BEST : STV_LEGEND_NONE});
    double *x = freq_axis(s, f);
    if (!x) return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory");
    const double *y = phase ? f->phase_deg[j] : f->amp[j];
    /* Labelled like a family's single level (amplitude panels show no legend). */
    char curve[96];
    snprintf(curve, sizeof curve, "%s, nominal vehicle", phase ? ci->phase_label : ci->amp_label);
    char *bracket = strstr(curve, " [");
    if (bracket)
        memmove(bracket, bracket + strcspn(bracket, "]") + 1,
                strlen(bracket + strcspn(bracket, "]") + 1) + 1);
    stv_fig_line(ax, x, y, f->points,
                 &(stv_line_desc){.label = curve, .color = ci->color, .width = 2.0f});
    int unb = mark_unbounded(s, ax, f, j);
    if (phase) {
        /* Resonances as faint lines, so phase and amplitude figures read together. */
        char lab[64];
        snprintf(lab, sizeof lab, "amplitude peaks of %s", ci->name);
        for (int p = 0, first = 1; p < f->npeaks[j]; p++)
            if (isfinite(f->peaks[j][p].amplitude)) {
                stv_fig_vline(ax, f->peaks[j][p].omega * stv__freq_scale(s),
                              &(stv_line_desc){.label = first ? lab : NULL,
                                               .color = STV_GRAY,
                                               .width = 1.0f,
                                               .dash = STV_DASH_DOTTED});
                first = 0;
            }
    } else {
        stv__ylimit l = {0};
        stv__ylimit_add(&l, y, f->points);
        const double ytop = amplitude_ylim(ax, &l, unb);
        stv__ylimit_free(&l);
        int nfin = 0;
        for (int p = 0; p < f->npeaks[j]; p++) nfin += isfinite(f->peaks[j][p].amplitude) != 0;
        for (int p = 0, k = 0; p < f->npeaks[j]; p++) {
            const stv_peak *pk = &f->peaks[j][p];
            if (!isfinite(pk->amplitude)) continue;
            /* Two or more peaks: labels of the lower ones to the left, so
             * neighbouring labels grow apart, but only where a label has room
             * (a label is about a quarter of the axis wide); a peak in the
             * right third is labelled to its left. */
            const double at = pk->omega / s->wmax;
            int side = at > 0.7 ? -1 : nfin > 1 && k < nfin - 1 && at > 0.3 ? -1 : 1;
            label_peak(s, ax, pk, ci->unit, side, 0.012 * ytop);
            k++;
        }
    }
    stv__csv_text(c->csv, 0, stv__freq_csv_header(s));
    stv__csv_text(c->csv, 1, phase ? ci->phase_csv : ci->amp_csv);
    stv__csv_end(c->csv);
    for (size_t i = 0; i < f->points; i++) {
        stv__csv_num(c->csv, 0, x[i]);
        stv__csv_num(c->csv, 1, y[i]);
        stv__csv_end(c->csv);
    }
    free(x);
    return 0;
}

/* Figures 15-26: m, kF, cF families; four figures each. */
int stv__fig_frf_perturbation(stv__figctx *c)
{
    static const stv_sweep_kind kinds[3] = {STV_SWEEP_MASS, STV_SWEEP_FRONT_STIFFNESS,
                                            STV_SWEEP_FRONT_DAMPING};
    const int k = (c->e->number - 15) / 4, which = (c->e->number - 15) % 4;
    return stv__fig_frf_family(c, &c->s->sweep[kinds[k]], which & 1, which >= 2, 0);
}

static const char *family_legend_title(const stv_study *s, const stv_sweep *sw)
{
    switch (sw->kind) {
    case STV_SWEEP_MASS:
        return "mass m (I scaled with it)";
    case STV_SWEEP_FRONT_STIFFNESS:
        return "front spring k_F";
    case STV_SWEEP_FRONT_DAMPING:
        return "front damper c_F";
    case STV_SWEEP_ABSORBER_STIFFNESS:
        return "absorber spring k_A";
    default:
        return s->cfg.perturbation.absorber_retune ? "absorber mass ratio μ (k_A re-tuned)"
                                                   : "absorber mass ratio μ (k_A held)";
    }
}

int stv__fig_frf_family(stv__figctx *c, const stv_sweep *sw, int j, int phase, int mark_excitation)
{
    const stv_study *s = c->s;
    const stv__coord_info *ci = stv__coord(stv_model_coord(&sw->level[0].model, j));
    const double kf = stv__freq_scale(s);
    if (sw->nlevels < 1 || !sw->level)
        return stv__fig_empty(c, "no perturbation levels configured");
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    for (int i = 0; i < sw->nlevels; i++)
        if (sw->level[i].frf.n <= j)
            return stv_error_set(c->err, STV_ERR_INPUT, "sweep %s has no coordinate %d", sw->key,
                                 j);

    char title[160];
    const int with_absorber =
        sw->kind == STV_SWEEP_ABSORBER_STIFFNESS || sw->kind == STV_SWEEP_ABSORBER_MASS;
    const char *who = !with_absorber ? ci->name
                      : j == stv_model_absorber_dof(&sw->level[0].model)
                          ? "secondary (absorber x_A)"
                      : j == STV__Y ? "primary bounce"
                                    : "primary pitch";
    snprintf(title, sizeof title, "%s %s for %d levels of %s", who, phase ? "phase" : "amplitude",
             sw->nlevels, sw->symbol);
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){
            .title = title,
            .x = {.label = stv__freq_axis_label(s), .fixed = 1, .min = 0, .max = s->wmax * kf},
            .y = {.label = phase ? ci->phase_label : ci->amp_label},
            .legend_title = family_legend_title(s, sw)});
    stv__ylimit l = {0};
    int unb = 0;
    for (int i = 0; i < sw->nlevels; i++) {
        const stv_sweep_level *lv = &sw->level[i];
        const stv_frf *f = &lv->frf;
        double *x = freq_axis(s, f);
        if (!x) {
            stv__ylimit_free(&l);
            return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory");
        }
        char label[128];
        stv__level_label(s, sw, i, label, sizeof label);
        const int nominal = stv__level_is_nominal(s, sw, i);
        const stv_color col = stv_palette_color(STV_PALETTE_VIRIDIS, i, sw->nlevels);
        const double *y = phase ? f->phase_deg[j] : f->amp[j];
        stv_fig_line(ax, x, y, f->points,
                     /* The nominal thick and underneath: where levels coincide
                      * it shows as a halo instead of hiding them. */
                     &(stv_line_desc){.label = label,
                                      .color = col,
                                      .width = nominal ? 3.2f : 1.5f,
                                      .z = nominal ? 0 : 1});
        if (!phase) {
            stv__ylimit_add(&l, y, f->points);
            /* Each level's refined peaks as small markers of its colour. */
            for (int p = 0; p < f->npeaks[j]; p++) {
                const stv_peak *pk = &f->peaks[j][p];
                if (!isfinite(pk->amplitude)) continue;
                double px = pk->omega * kf;
                stv_fig_scatter(ax, &px, &pk->amplitude, 1,
                                &(stv_scatter_desc){
                                    .color = col, .marker = STV_MARKER_CIRCLE, .size = 5, .z = 3});
            }
        }
        /* Unbounded peaks counted, not lined: a line per level clutters. */
        for (int p = 0; p < f->npeaks[j]; p++) unb += !isfinite(f->peaks[j][p].amplitude);
        free(x);
    }
    if (!phase) amplitude_ylim(ax, &l, unb);
    stv__ylimit_free(&l);
    if (mark_excitation) stv__fig_mark_excitation(c, ax);

    /* CSV on the uniform grid every level's grid contains. */
    const int nl = sw->nlevels < 64 ? sw->nlevels : 64; /* cursors below */
    stv__csv_text(c->csv, 0, stv__freq_csv_header(s));
    for (int i = 0; i < nl; i++) {
        char lab[128], head[192];
        stv__level_csv_label(sw, i, lab, sizeof lab);
        snprintf(head, sizeof head, "%s at %s", phase ? ci->phase_csv : ci->amp_csv, lab);
        stv__csv_text(c->csv, 1 + i, head);
    }
    stv__csv_end(c->csv);
    const int np = s->cfg.frequency.points > 1 ? s->cfg.frequency.points : 2;
    size_t cursor[64] = {0};
    for (int k = 0; k < np; k++) {
        double w = s->wmax * (double)k / (double)(np - 1);
        stv__csv_num(c->csv, 0, w * kf);
        for (int i = 0; i < nl; i++) {
            const stv_frf *f = &sw->level[i].frf;
            stv__csv_num(c->csv, 1 + i,
                         value_near(f, phase ? f->phase_deg[j] : f->amp[j], w, &cursor[i]));
        }
        stv__csv_end(c->csv);
    }
    return 0;
}
