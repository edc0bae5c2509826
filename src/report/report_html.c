/* report_html.c: stv_report_html: the study -> the template context -> report.html (CSS inlined).
 */
#include "stv/report_html.h"

#include <stdio.h>
#include <string.h>

#include "report/key_results.h"
#include "report/report_tables.h"
#include "stv/model.h"
#include "stv/template.h"

/* templates/report.html and report.css, compiled in (report_assets.c). */
extern const char stv__report_html[], stv__report_css[], stv__report_body[], stv__report_tables[],
    stv__report_figures[];
extern const size_t stv__report_html_len, stv__report_css_len, stv__report_body_len,
    stv__report_tables_len, stv__report_figures_len;

/* The report's sections in the template context, in page order. The
 * catalogue's section keys ("background", "model", ...) name where each
 * figure goes; a key we do not know sends the figure to "other" rather
 * than dropping it. */
enum {
    S_INTRO,
    S_MODEL,
    S_MODAL,
    S_FREQ,
    S_TIME,
    S_PERT,
    S_ABS,
    S_SENS,
    S_RIDE,
    S_STAB,
    S_CONCL,
    S_CONV,
    S_NSEC
};

static const struct {
    const char *key;     /* member of the root context */
    const char *figures; /* catalogue section key whose figures go here */
} section_keys[S_NSEC] = {
    [S_INTRO] = {"intro", "background"}, [S_MODEL] = {"model", "model"},
    [S_MODAL] = {"modal", "modal"},      [S_FREQ] = {"frequency", "frequency"},
    [S_TIME] = {"time", "time"},         [S_PERT] = {"perturbation", "perturbation"},
    [S_ABS] = {"absorber", "absorber"},  [S_SENS] = {"sensitivity", "sensitivity"},
    [S_RIDE] = {"ride", "ride"},         [S_STAB] = {"stability", "stability"},
    [S_CONCL] = {"conclusions", NULL},   [S_CONV] = {"conventions", NULL},
};

/* A section object with the three lists the template reads in it. */
static stv__rpt_section section_new(stv_tval *root, const char *key)
{
    stv__rpt_section s = {0};
    s.obj = stv_tval_set_object(root, key);
    s.tables = stv_tval_set_list(s.obj, "tables");
    s.facts = stv_tval_set_list(s.obj, "facts");
    s.figures = stv_tval_set_list(s.obj, "figures");
    return s;
}

void stv__rpt_figure_value(stv_tval *list, const stv_report_figure *f)
{
    stv_tval *o = stv_tval_list_push_object(list);
    stv_tval_set_fmt(o, "number", "%d", f->entry->number);
    stv_tval_set_str(o, "caption", f->entry->caption ? f->entry->caption : "");
    stv_tval_set_str(o, "src", f->src ? f->src : "");
    stv_tval_set_bool(o, "no_img", f->src == NULL); /* a PDF alone: linked, not shown */
    /* A linked file opens full size (a phone shows the figure small); an
     * inlined one (--embed) is not linked, which would double the page. */
    stv_tval_set_bool(o, "link", f->src && strncmp(f->src, "data:", 5) != 0);
    /* the vector versions beside the data, when written (--format) */
    stv_tval_set_str(o, "svg", f->svg ? f->svg : "");
    stv_tval_set_bool(o, "has_svg", f->svg != NULL);
    stv_tval_set_str(o, "pdf", f->pdf ? f->pdf : "");
    stv_tval_set_bool(o, "has_pdf", f->pdf != NULL);
    stv_tval_set_str(o, "csv", f->csv ? f->csv : "");
    stv_tval_set_bool(o, "has_csv", f->csv && f->csv[0]);
    stv_tval_set_fmt(o, "width", "%d", f->width);
    stv_tval_set_fmt(o, "height", "%d", f->height);
}

/* Each figure into the section its catalogue entry names. Figures without
 * an entry cannot be captioned and are skipped. */
static void place_figures(const stv_report_input *in, stv__rpt_section sec[S_NSEC], stv_tval *root)
{
    stv_tval *other = NULL;
    for (int i = 0; i < in->nfigures; i++) {
        const stv_report_figure *f = &in->figures[i];
        if (!f->entry) continue;
        stv_tval *list = NULL;
        for (int k = 0; k < S_NSEC && !list; k++)
            if (section_keys[k].figures && sec[k].obj && f->entry->section &&
                strcmp(section_keys[k].figures, f->entry->section) == 0)
                list = sec[k].figures;
        if (!list) {
            if (!other) other = stv_tval_set_list(stv_tval_set_object(root, "other"), "figures");
            list = other;
        }
        stv__rpt_figure_value(list, f);
    }
}

/* One line per section for the figures that do not apply to this study (and
 * were chosen): "Figures 27–39 are not drawn: no absorber configured ...". */
static void omitted_figures(const stv_study *s, stv__rpt_section sec[S_NSEC])
{
    unsigned char chosen[STV_FIGURES_MAX_NUMBER + 1];
    char why[128];
    if (stv_figures_select(s->cfg.report.figures, chosen, why, sizeof why)) return;
    for (int k = 0; k < S_NSEC; k++) {
        if (!section_keys[k].figures) continue;
        char list[256] = "";
        size_t len = 0;
        int count = 0, run_start = -1, prev = -10;
        const char *reason = NULL;
        for (int i = 0; i <= stv_figures_count(); i++) {
            const stv_figure_entry *e = stv_figures_entry(i);
            const char *r = e ? stv_figures_omitted(s, i) : NULL;
            const int hit = r && chosen[e->number] && e->section &&
                            !strcmp(e->section, section_keys[k].figures) &&
                            (!reason || !strcmp(r, reason));
            /* Close a run of consecutive numbers when it breaks. */
            if (run_start >= 0 && (!hit || e->number != prev + 1)) {
                if (len < sizeof list)
                    len += (size_t)(prev > run_start
                                        ? snprintf(list + len, sizeof list - len, "%s%d–%d",
                                                   len ? ", " : "", run_start, prev)
                                        : snprintf(list + len, sizeof list - len, "%s%d",
                                                   len ? ", " : "", run_start));
                run_start = -1;
            }
            if (!hit) continue;
            reason = r;
            count++;
            if (run_start < 0) run_start = e->number;
            prev = e->number;
        }
        if (count)
            stv__rpt_para(sec[k].facts, "note", "%s %s %s not drawn: %s.",
                          count == 1 ? "Figure" : "Figures", list, count == 1 ? "is" : "are",
                          reason);
    }
}

static void header_values(const stv_report_input *in, stv_tval *root)
{
    const stv_study *s = in->study;
    const char *digest = in->digest ? in->digest : "";
    char title[256], shortd[16];
    snprintf(title, sizeof title, "Suspension study: %s", s->cfg.vehicle.name);
    snprintf(shortd, sizeof shortd, "%.12s", digest);
    stv_tval_set_str(root, "title", title);
    stv_tval_set_str(root, "vehicle", s->cfg.vehicle.name);
    stv_tval_set_str(root, "source", s->cfg.source);
    stv_tval_set_str(root, "digest", digest);
    stv_tval_set_str(root, "digest_short", shortd);
    stv_tval_set_str(root, "version", STV_VERSION);
    stv_tval_set_str(root, "paper", s->cfg.report.paper ? "letter" : "A4"); /* [report] paper */
    stv_tval_set_bool(root, "thesis_case", stv__rpt_vehicle_is_thesis(s));
    /* wheels on tyres: the 4-DOF model (the introduction and the model say so) */
    stv_tval_set_bool(root, "wheels", stv_vehicle_has_wheels(&s->cfg.vehicle));
    /* Rendered raw ({{{css}}}): our own compiled-in stylesheet, never user text.
     * It is text, so its first NUL (none in a sane file) would end it. */
    stv_tval_set_str(root, "css", stv__report_css);
}

static void warning_values(const stv_study *s, stv_tval *root)
{
    stv_tval *w = stv_tval_set_list(root, "warnings");
    stv__rpt_warnings(s, w);
    stv_tval_set_bool(root, "has_warnings", stv_tval_count(w) > 0);
}

static void check_values(const stv_report_input *in, stv__rpt_section *modal)
{
    if (!in->check) return;
    stv__rpt_section c = section_new(modal->obj, "check");
    stv__rpt_sec_check(in, &c);
    char sum[96];
    if (!in->check->applies)
        snprintf(sum, sizeof sum, "n/a: not the thesis vehicle.");
    else
        snprintf(sum, sizeof sum, "%d of %d within tolerance.",
                 in->check->nitems - in->check->failures, in->check->nitems);
    stv_tval_set_str(c.obj, "summary", sum);
    stv_tval_set_str(c.obj, "summary_cls",
                     !in->check->applies   ? "na"
                     : in->check->failures ? "fail"
                                           : "pass");
}

static void drift_values(const stv_report_input *in, stv_tval *root)
{
    const stv_drift *d = in->drift;
    if (!d) return;
    stv__rpt_section dr = section_new(root, "drift");
    stv__rpt_sec_drift(in, &dr);
    char sum[1400];
    snprintf(sum, sizeof sum,
             "%s%s: %d numbers compared against %s, %d moved, %d drift (beyond both the relative "
             "tolerance %g and the floor of their unit), %d keys on one side only.",
             d->digest_changed ? "Inputs changed (see the first table). " : "",
             d->beyond ? "✗ Drift" : "✓ No drift", d->compared,
             d->baseline_path ? d->baseline_path : "the baseline", d->moved, d->beyond,
             d->tolerance, d->missing);
    stv_tval_set_str(dr.obj, "summary", sum);
    stv_tval_set_str(dr.obj, "summary_cls", d->beyond ? "fail" : "pass");
}

static void intro_facts(const stv_study *s, stv__rpt_section *intro)
{
    if (stv__rpt_vehicle_is_thesis(s))
        stv__rpt_para(intro->facts, "",
                      "The vehicle's parameters are those of the thesis case (docs/model.md §3).");
    else
        stv__rpt_para(intro->facts, "",
                      "The vehicle is not the thesis case: the thesis's printed values "
                      "are shown for reference only.");
}

/* Fills the whole context; failures are sticky in the tree, checked once. */
static stv_tval *build_context(const stv_report_input *in)
{
    stv_tval *root = stv_tval_object();
    stv__rpt_section sec[S_NSEC];
    /* The stability section exists only when [stability] ran (its figures
     * too); the sections after it are numbered on from it. */
    const int stab = in->study->stab.run;
    for (int k = 0; k < S_NSEC; k++)
        sec[k] =
            k == S_STAB && !stab ? (stv__rpt_section){0} : section_new(root, section_keys[k].key);
    stv_tval_set_fmt(root, "n_conclusions", "%d", 10 + stab);
    stv_tval_set_fmt(root, "n_conventions", "%d", 11 + stab);
    stv_tval_set_fmt(root, "n_drift", "%d", 12 + stab);
    header_values(in, root);
    warning_values(in->study, root);
    intro_facts(in->study, &sec[S_INTRO]);
    stv__rpt_sec_model(in, &sec[S_MODEL]);
    stv__rpt_sec_modal(in, &sec[S_MODAL]);
    check_values(in, &sec[S_MODAL]);
    stv__rpt_sec_frequency(in, &sec[S_FREQ]);
    stv__rpt_sec_time(in, &sec[S_TIME]);
    stv__rpt_sec_perturbation(in, &sec[S_PERT]);
    stv__rpt_sec_absorber(in, &sec[S_ABS]);
    stv__rpt_sec_sensitivity(in, &sec[S_SENS]);
    stv__rpt_sec_ride(in, &sec[S_RIDE]);
    if (stab) stv__rpt_sec_stability(in, &sec[S_STAB]);
    stv__rpt_sec_conclusions(in, &sec[S_CONCL]);
    stv__rpt_conventions(in->study, sec[S_CONV].facts);
    drift_values(in, root);
    place_figures(in, sec, root);
    omitted_figures(in->study, sec);
    stv__key_rows keys;
    stv__key_results(in, &keys);
    stv__key_results_values(&keys, root);
    return root;
}

int stv__rpt_render(const char *tpl, size_t len, const char *name, stv_tval *ctx, stv_buf *out,
                    stv_error *err)
{
    if (stv_tval_failed(ctx))
        return stv_error_set(err, STV_ERR_NOMEM, "%s: out of memory building the page", name);
    /* Strict: a name the template asks for and the context lacks is our bug. */
    /* Every section lays out its facts, tables and figures alike: partials. */
    const stv_template_partial partials[] = {
        {"body", stv__report_body, stv__report_body_len},
        {"tables", stv__report_tables, stv__report_tables_len},
        {"figures", stv__report_figures, stv__report_figures_len},
    };
    const stv_template_opts opts = {.name = name,
                                    .strict = 1,
                                    .partials = partials,
                                    .npartials = sizeof partials / sizeof partials[0]};
    return stv_template_render_opts(tpl, len, ctx, &opts, out, err);
}

int stv_report_html(const stv_report_input *in, stv_buf *out, stv_error *err)
{
    if (!in || !in->study || !out)
        return stv_error_set(err, STV_ERR_INPUT, "stv_report_html: no study or no output buffer");
    stv_tval *ctx = build_context(in);
    int rc = stv__rpt_render(stv__report_html, stv__report_html_len, "report.html", ctx, out, err);
    stv_tval_free(ctx);
    return rc;
}
