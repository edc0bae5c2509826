/* figures_internal.h: what the figure builders (src/study/figures*.c) share: the build context,
 * axis units, legend labels and CSV helpers. */
#ifndef STV_STUDY_FIGURES_INTERNAL_H
#define STV_STUDY_FIGURES_INTERNAL_H

#include <stddef.h>

#include "stv/figures.h"
#include "stv/study.h"

/* Coordinates of x = (y, θ, xA), short for the builders' index arithmetic. */
enum { STV__Y = STV_DOF_BOUNCE, STV__TH = STV_DOF_PITCH };

/* Everything one builder needs; one per call, so builders run in parallel. */
typedef struct stv__figctx {
    const stv_study *s;
    const stv_figure_entry *e;
    const stv_figure_style *st;
    stv_figure *fig; /* created by stv__fig_new, handed to the caller */
    stv_buf *csv;
    stv_error *err;
} stv__figctx;

typedef int (*stv__fig_builder)(stv__figctx *c);

/* Builders, one per figure group file. */
int stv__fig_springs(stv__figctx *c);                /* 1 */
int stv__fig_dampers(stv__figctx *c);                /* 2 */
int stv__fig_absorber_resonance(stv__figctx *c);     /* 3 */
int stv__fig_schematic(stv__figctx *c);              /* 4 */
int stv__fig_time_response(stv__figctx *c);          /* 5 */
int stv__fig_poles(stv__figctx *c);                  /* 6 */
int stv__fig_mode(stv__figctx *c);                   /* 7..10 */
int stv__fig_frf_nominal(stv__figctx *c);            /* 11..14 */
int stv__fig_frf_perturbation(stv__figctx *c);       /* 15..26 */
int stv__fig_time_response_absorber(stv__figctx *c); /* 27 */
int stv__fig_frf_absorber(stv__figctx *c);           /* 28..39 */
int stv__fig_sensitivity(stv__figctx *c);            /* 40, 41 */
/* Beyond the thesis (figures_ride.c). */
int stv__fig_road_spectra(stv__figctx *c);     /* 42 */
int stv__fig_road_frf(stv__figctx *c);         /* 43 */
int stv__fig_response_spectra(stv__figctx *c); /* 44 */
int stv__fig_comfort_speed(stv__figctx *c);    /* 45 */
int stv__fig_stroke_speed(stv__figctx *c);     /* 46 */
int stv__fig_absorber_damped(stv__figctx *c);  /* 47 */
int stv__fig_opt_responses(stv__figctx *c);    /* 48 */
int stv__fig_opt_scans(stv__figctx *c);        /* 49 */
/* Out-of-plane stability (figures_stability.c). */
int stv__fig_stability_speed(stv__figctx *c); /* 50 */
int stv__fig_stability_locus(stv__figctx *c); /* 51 */
int stv__fig_stability_trail(stv__figctx *c); /* 52 */
int stv__fig_stability_tilt(stv__figctx *c);  /* 53 */
int stv__fig_opt_pareto(stv__figctx *c);      /* 54 */
int stv__fig_opt_carpet(stv__figctx *c);      /* 55 */

/* The figure with title "Figure N: caption", the vehicle's name as footer,
 * the style's size and source; rows x cols panels. Sets c->fig. */
int stv__fig_new(stv__figctx *c, int rows, int cols);

/* Final status check: the figure's sticky error and the CSV's allocation. */
int stv__fig_finish(stv__figctx *c);

/* A centred boxed note in the middle of a panel (e.g. "no absorber
 * configured"), for figures that have nothing to draw. */
int stv__fig_note_center(stv_axes *ax, const char *text);

/* A note in a corner of the panel, in axes coordinates (0..1). */
int stv__fig_note(stv_axes *ax, double ax_x, double ax_y, stv_align halign, stv_align valign,
                  const char *text);

/* A key (what the line styles mean) at the bottom left, on the footer's
 * line: for grids of small panels where an inside legend hides data. */
int stv__fig_key(stv__figctx *c, const char *text);

/* A whole figure that only says why it is empty (one frameless panel). */
int stv__fig_empty(stv__figctx *c, const char *why);

/* ---- labels that avoid markers and each other
 * A builder does not know pixels, but a panel with fixed limits maps data to
 * pixels nearly linearly: the placer estimates boxes from the figure size
 * and the share of it the plot takes, keeps every marker and label placed so
 * far, and puts each new label on the first free side of its point (the
 * layout check then verifies the real boxes). */
typedef struct stv__placer {
    double x0, x1, y0, y1; /* data limits of the panel */
    double sx, sy;         /* estimated px per data unit */
    double dpi;
    int n;
    double box[96][4]; /* taken boxes, px from the plot's bottom-left: x0, y0, x1, y1 */
    int nseg;
    double seg[1024][4]; /* lines labels should not cross, px: x0, y0, x1, y1 */
} stv__placer;
void stv__placer_init(stv__placer *p, const stv__figctx *c, double x0, double x1, double y0,
                      double y1, double frac_w, double frac_h);
/* A marker of `pt` points at (x, y) that labels must not cover. */
void stv__placer_block(stv__placer *p, double x, double y, double pt);
/* The lines x = 0 and y = 0, drawn pt points wide, that labels must not
 * cross (the axes of the s-plane). */
void stv__placer_block_axes(stv__placer *p, double pt);
/* A line (data coordinates, n points, NaN breaks it) that labels should
 * not cross: guides a label would hide a stretch of, and text over a line
 * reads badly. A label goes over one only when every spot crosses some. */
void stv__placer_block_line(stv__placer *p, const double *x, const double *y, size_t n);
/* A text drawn elsewhere (anchor, alignment as stv_fig_text) that labels
 * must not cover. */
void stv__placer_block_text(stv__placer *p, double x, double y, const char *text, float pt,
                            stv_align ha, stv_align va);
/* Places text of size pt next to (x, y) (below, above, right, left, then
 * farther out) clear of everything taken and inside the limits; draws it and
 * returns 1, or draws nothing and returns 0 when no spot is free. */
int stv__placer_text(stv__placer *p, stv_axes *ax, double x, double y, const char *text, float pt,
                     stv_color color);

/* ---- frequency axis: SI rad/s inside, the configured unit at the edge */
double stv__freq_scale(const stv_study *s);           /* 1 or 1/(2π) */
const char *stv__freq_axis_label(const stv_study *s); /* "ω [rad/s]" / "f [Hz]" */
const char *stv__freq_unit(const stv_study *s);       /* "rad/s" / "Hz" */
const char *stv__freq_csv_header(const stv_study *s); /* "frequency [rad/s]" ... */

/* ---- numbers in labels */
/* A value for a legend or note: 3 to 4 significant digits, integers from 100. */
void stv__fmt_value(char *buf, size_t size, double v);
/* %.*g with a typographic minus. */
void stv__fmt_sig(char *buf, size_t size, double v, int digits);

/* ---- perturbation families */
/* Legend label of level i of sweep sw, e.g. "m = 641 kg (×1.125)",
 * "μ = 0.15, k_A = 359 N/m", with " (nominal)" on the nominal level. */
void stv__level_label(const stv_study *s, const stv_sweep *sw, int i, char *buf, size_t size);
/* The same with full precision for CSV headers: "m = 641.25 kg". */
void stv__level_csv_label(const stv_sweep *sw, int i, char *buf, size_t size);
/* 1 if level i is the configured (nominal / tuned) value. */
int stv__level_is_nominal(const stv_study *s, const stv_sweep *sw, int i);

/* ---- CSV: RFC 4180 fields; col 0 starts a row */
void stv__csv_text(stv_buf *b, int col, const char *text);
void stv__csv_num(stv_buf *b, int col, double v);
void stv__csv_end(stv_buf *b);

/* ---- frequency responses (figures_frequency.c) */
/* Coordinate j's display names: "bounce", "|y| [m]", "φ_y [°]", CSV headers. */
typedef struct stv__coord_info {
    const char *name;        /* "bounce", "pitch", "absorber" */
    const char *amp_label;   /* axis markup "|y| [m]" */
    const char *phase_label; /* axis markup "φ_y [°]" */
    const char *amp_csv;     /* "bounce amplitude [m]" */
    const char *phase_csv;   /* "bounce phase [deg]" */
    const char *unit;        /* "m", "rad" */
    stv_color color;
} stv__coord_info;
const stv__coord_info *stv__coord(stv_dof_kind k);

/* Amplitude (phase = 0) or phase of coordinate j for every level of sweep
 * sw in one panel of a new 1 x 1 figure, one curve per level, and the
 * CSV with one column per level on the uniform frequency grid. With
 * mark_excitation a vertical line marks the excitation frequency. */
int stv__fig_frf_family(stv__figctx *c, const stv_sweep *sw, int j, int phase, int mark_excitation);

/* Excitation-frequency marker line with its label at the top of the panel. */
void stv__fig_mark_excitation(stv__figctx *c, stv_axes *ax);

/* ---- time responses (figures_modal.c) */
/* One panel per coordinate of ts (y, θ, and xA if present) in a new figure,
 * with `reference` (may be NULL) drawn thin and grey for comparison, and
 * the CSV with t and every coordinate of both. */
int stv__fig_time_panels(stv__figctx *c, const stv_timeseries *ts, const stv_timeseries *reference);

/* ---- amplitude axes with unbounded peaks
 * y maximum for amplitude curves: the largest finite value, unless a curve
 * is unbounded (non-finite values, or a top far above the bulk), then the
 * 99th percentile of the finite data × 1.5. Feed curves with _add; _clipped
 * says whether a limit below the data maximum was chosen. */
typedef struct stv__ylimit {
    double *vals;
    size_t n, cap;
    int nonfinite;
    int failed;
} stv__ylimit;
void stv__ylimit_add(stv__ylimit *l, const double *y, size_t n);
double stv__ylimit_top(stv__ylimit *l, int *clipped); /* NaN if no finite data */
void stv__ylimit_free(stv__ylimit *l);

#endif
