/* report_tables.h: shared by the report builders (report_html*.c, report_tables*.c): number
 * formatting, the table model of templates/report.html, and one builder per section. */
#ifndef STV_REPORT_TABLES_H
#define STV_REPORT_TABLES_H

#include <stddef.h>

#include "stv/report_html.h"
#include "stv/template.h"

/* ---- Numbers for humans -------------------------------------------------
 * `sig` significant digits; plain decimals for 1e-4 <= |x| < 1e6, else
 * "1.23×10⁻⁵"; NaN (a result that does not exist, e.g. an over-damped
 * mode's frequency) prints "—", ±inf "∞". Buffers of STV__RPT_NUM bytes hold any. */
#define STV__RPT_NUM 48
void stv__rpt_fmt_num(char *buf, size_t n, double x, int sig);
/* A given value (a parameter, a setting, a level) rather than a computed
 * one: trailing zeros would claim a precision nobody stated. */
void stv__rpt_fmt_val(char *buf, size_t n, double x, int sig);
/* Signed percentage with 3 significant digits: "+12.5 %", "−0.031 %". */
void stv__rpt_fmt_pct(char *buf, size_t n, double fraction);
/* "−0.0889 + 2.046i" (imaginary part signed). */
void stv__rpt_fmt_complex(char *buf, size_t n, double re, double im, int sig);

/* The [frequency] unit of the study: rad/s, or Hz (tables follow the figures). */
double stv__rpt_freq(const stv_study *s, double omega);
const char *stv__rpt_freq_unit(const stv_study *s);
const char *stv__rpt_freq_sym(const stv_study *s); /* "ω" or "f" */

/* Coordinate indices (model.h's STV_BOUNCE, ... are shadowed by figure.h's
 * colour macros of the same names, which report_html.h drags in). */
enum { RPT_BOUNCE = 0, RPT_PITCH = 1 };

/* Amplitudes shown in mm (bounce, absorber) or mrad (pitch). */
double stv__rpt_amp_scale(int coordinate);
const char *stv__rpt_amp_unit(int coordinate);
const char *stv__rpt_coord_name(stv_dof_kind k); /* "bounce y", "pitch θ", "absorber xA", ... */

/* ---- Tables -------------------------------------------------------------
 * A table in the template context is an object
 *     {id, caption, note, head: [{text, cls}], rows: [{rcls, cells: [{text, cls, th}]}]}
 * rendered by the one table snippet of report.html. Every member is always
 * set (possibly empty) because template lookups fall back to outer contexts.
 * All functions accept NULL containers (the tree is then marked failed). */
typedef struct stv__rpt_table {
    stv_tval *obj, *head, *rows;
} stv__rpt_table;

stv__rpt_table stv__rpt_table_new(stv_tval *tables, const char *id, const char *caption);
void stv__rpt_table_note(stv__rpt_table *t, const char *note);
/* Column heading; num = 1 right-aligns the column (numbers). */
void stv__rpt_table_col(stv__rpt_table *t, const char *text, int num);
/* New row; cls "" or e.g. "fail", "beyond". Returns its cell list. */
stv_tval *stv__rpt_table_row(stv__rpt_table *t, const char *cls);
void stv__rpt_cell(stv_tval *cells, const char *text); /* text, left */
void stv__rpt_cell_cls(stv_tval *cells, const char *text, const char *cls);
void stv__rpt_cell_head(stv_tval *cells, const char *text); /* <th scope="row"> */
void stv__rpt_cell_num(stv_tval *cells, double x, int sig); /* number, right */
void stv__rpt_cell_pct(stv_tval *cells, double fraction);
void stv__rpt_cell_val(stv_tval *cells, double x, int sig);    /* given value: zeros trimmed */
void stv__rpt_cell_numtext(stv_tval *cells, const char *text); /* preformatted number */

/* Renders a page template with the partials every page shares ({{>body}}: a section's facts,
 * tables and figures; {{>tables}}; {{>figures}}), strictly (report_html.c). */
int stv__rpt_render(const char *tpl, size_t len, const char *name, stv_tval *ctx, stv_buf *out,
                    stv_error *err);

/* A figure into a figures list, as the figures partial reads it (its image, or a PDF alone only
 * linked; the SVG, PDF and CSV links). */
void stv__rpt_figure_value(stv_tval *list, const stv_report_figure *f);

/* A paragraph list item: {text, cls}. */
void stv__rpt_para(stv_tval *list, const char *cls, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* ---- Section builders: each fills the section object `sec` (whose
 * `tables`, `facts` and `figures` lists already exist) from the study. ---- */
typedef struct stv__rpt_section {
    stv_tval *obj, *tables, *facts, *figures;
} stv__rpt_section;

int stv__rpt_vehicle_is_thesis(const stv_study *s);

void stv__rpt_sec_model(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_sec_modal(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_sec_check(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_sec_frequency(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_sec_time(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_sec_perturbation(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_sec_absorber(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_sec_sensitivity(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_sec_ride(const stv_report_input *in,
                       stv__rpt_section *sec); /* report_tables_ride.c */
void stv__rpt_sec_drift(const stv_report_input *in, stv__rpt_section *sec);
/* [stability] present: report_tables_stability.c. */
void stv__rpt_sec_stability(const stv_report_input *in, stv__rpt_section *sec);
/* The damp-style pole table of md (vehicle or absorber model). */
void stv__rpt_poles_table(stv_tval *tables, const stv_study *s, const stv_modal *md, const char *id,
                          const char *heading, const char *caption);
/* report_html_text.c: computed prose. */
void stv__rpt_sec_conclusions(const stv_report_input *in, stv__rpt_section *sec);
void stv__rpt_conventions(const stv_study *s, stv_tval *list);
void stv__rpt_warnings(const stv_study *s, stv_tval *list);

/* Helpers the prose shares with the tables (report_tables_sweeps.c). */
/* Largest |relative change| over the sweep's levels, against the nominal
 * FRF ref, of the highest-peak frequency and amplitude of coordinate j
 * (NaN if a level or the nominal has no finite peak). */
void stv__rpt_sweep_peak_shift(const stv_sweep *sw, const stv_frf *ref, int j, double *dfreq,
                               double *damp);
/* Bounce peaks of the absorber model nearest below and above ω (NULL if none). */
void stv__rpt_absorber_split(const stv_study *s, const stv_peak **below, const stv_peak **above);

#endif
