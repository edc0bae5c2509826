/* compare_html.c: the comparison rows -> the template context -> compare.html, with the tables
 * and figures partials and the stylesheet of report.html. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "report/compare.h"
#include "report/report_tables.h"
#include "stv/template.h"

/* templates/compare.html, and report.html's stylesheet and partials (report_assets.c). */
extern const char stv__compare_html_tpl[], stv__report_css[];
extern const size_t stv__compare_html_tpl_len;

/* A section object with the lists the partials read. */
static stv_tval *section(stv_tval *root, const char *key, stv_tval **tables, stv_tval **facts)
{
    stv_tval *o = stv_tval_set_object(root, key);
    *tables = stv_tval_set_list(o, "tables");
    *facts = stv_tval_set_list(o, "facts");
    stv_tval_set_list(o, "figures");
    return o;
}

/* The value of one side, with its note after it ("1.2 Hz · bounce"). */
static void side_cell(stv_tval *cells, const stv__cmp_row *r, int s)
{
    char text[340];
    snprintf(text, sizeof text, "%s%s%s", r->text[s], r->note[s][0] ? " · " : "", r->note[s]);
    stv__rpt_cell_numtext(cells, text);
}

static void change_cells(stv_tval *cells, const stv__cmp_row *r)
{
    char d[STV__RPT_NUM + 24], p[STV__RPT_NUM];
    stv__cmp_delta_text(r, d, sizeof d);
    stv__cmp_rel_text(r, p, sizeof p);
    stv__rpt_cell_numtext(cells, d);
    stv__rpt_cell_numtext(cells, p);
}

/* The columns after the key: both values and the change. */
static void value_columns(stv__rpt_table *t)
{
    static const char *const head[] = {"base", "proposal", "Δ", "Δ%"};
    for (int i = 0; i < 4; i++) stv__rpt_table_col(t, head[i], 1);
}

static void inputs_section(const stv__compare *c, stv_tval *root)
{
    stv_tval *tables, *facts;
    section(root, "inputs", &tables, &facts);
    if (!c->ninputs) {
        stv__rpt_para(facts, "note", "The two study files give every key the same value.");
        return;
    }
    stv__rpt_para(facts, "",
                  "%d study-file key%s differ%s (values in SI units as read; "
                  "“—”: the key is not given in that file), the largest relative change first.",
                  c->ninputs, c->ninputs == 1 ? "" : "s", c->ninputs == 1 ? "s" : "");
    stv__rpt_table t =
        stv__rpt_table_new(tables, "input-differences", "Study-file keys that differ");
    stv__rpt_table_col(&t, "key", 0);
    stv__rpt_table_col(&t, "unit", 0);
    value_columns(&t);
    for (int i = 0; i < c->ninputs; i++) {
        const stv__cmp_row *r = &c->inputs[i];
        stv_tval *cells = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(cells, r->label);
        stv__rpt_cell(cells, r->unit);
        side_cell(cells, r, 0);
        side_cell(cells, r, 1);
        change_cells(cells, r);
    }
}

static void ranked_section(const stv__compare *c, stv_tval *root)
{
    stv_tval *tables, *facts;
    section(root, "ranked", &tables, &facts);
    if (!c->nchanged) {
        stv__rpt_para(facts, "note", "No key result differs.");
        return;
    }
    stv__rpt_table t =
        stv__rpt_table_new(tables, "ranked-changes", "Key results that differ, ranked");
    stv__rpt_table_col(&t, "rank. result", 0);
    value_columns(&t);
    for (int i = 0; i < c->nchanged; i++) {
        const stv__cmp_row *r = &c->rows[c->order[i]];
        stv_tval *cells = stv__rpt_table_row(&t, "");
        char label[160];
        snprintf(label, sizeof label, "%d. %s", r->rank, r->label);
        stv__rpt_cell_head(cells, label);
        stv__rpt_cell_numtext(cells, r->text[0]);
        stv__rpt_cell_numtext(cells, r->text[1]);
        change_cells(cells, r);
    }
}

/* One table per group of the key-results box. */
static void sides_section(const stv__compare *c, stv_tval *root)
{
    stv_tval *tables, *facts;
    section(root, "sides", &tables, &facts);
    stv__rpt_table t = {0};
    for (int i = 0; i < c->nrows; i++) {
        const stv__cmp_row *r = &c->rows[i];
        if (i == 0 || strcmp(r->group, c->rows[i - 1].group) != 0) {
            char id[48];
            snprintf(id, sizeof id, "side-by-side-%d", i + 1);
            t = stv__rpt_table_new(tables, id, r->group);
            stv__rpt_table_col(&t, "result", 0);
            value_columns(&t);
        }
        stv_tval *cells = stv__rpt_table_row(&t, r->changed ? "changed" : "");
        stv__rpt_cell_head(cells, r->label);
        side_cell(cells, r, 0);
        side_cell(cells, r, 1);
        change_cells(cells, r);
    }
}

static void figures_section(const stv_report_figure *figs, int nfigs, const char *omitted,
                            stv_tval *root)
{
    stv_tval *tables, *facts;
    stv_tval *o = section(root, "figs", &tables, &facts);
    stv_tval *list = stv_tval_set_list(o, "figures");
    if (omitted && omitted[0]) stv__rpt_para(facts, "note", "%s", omitted);
    for (int i = 0; i < nfigs; i++) stv__rpt_figure_value(list, &figs[i]);
}

static const char *file_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

static void header_values(const stv__cmp_side side[2], int letter, stv_tval *root)
{
    static const char *const names[2] = {"base", "proposal"};
    char title[2200], key[48], shortd[16];
    /* The same vehicle twice (a proposal made from a copy): the files tell them apart. */
    const int same = !strcmp(side[0].vehicle, side[1].vehicle);
    if (same)
        snprintf(title, sizeof title, "%s: %s → %s", side[0].vehicle, file_name(side[0].source),
                 file_name(side[1].source));
    else
        snprintf(title, sizeof title, "%s → %s", side[0].vehicle, side[1].vehicle);
    stv_tval_set_str(root, "title", title);
    for (int s = 0; s < 2; s++) {
        snprintf(key, sizeof key, "%s_vehicle", names[s]);
        stv_tval_set_str(root, key, side[s].vehicle);
        snprintf(key, sizeof key, "%s_source", names[s]);
        stv_tval_set_str(root, key, side[s].source);
        snprintf(key, sizeof key, "%s_digest", names[s]);
        stv_tval_set_str(root, key, side[s].digest);
        snprintf(key, sizeof key, "%s_digest_short", names[s]);
        snprintf(shortd, sizeof shortd, "%.12s", side[s].digest);
        stv_tval_set_str(root, key, shortd);
    }
    stv_tval_set_str(root, "version", STV_VERSION);
    stv_tval_set_str(root, "paper", letter ? "letter" : "A4");
    /* Raw ({{{css}}}): our own compiled-in stylesheet, never user text. */
    stv_tval_set_str(root, "css", stv__report_css);
}

int stv__compare_html(const stv__compare *c, const stv__cmp_side side[2],
                      const stv_report_figure *figs, int nfigs, const char *omitted, int letter,
                      stv_buf *out, stv_error *err)
{
    stv_tval *root = stv_tval_object();
    header_values(side, letter, root);
    inputs_section(c, root);
    ranked_section(c, root);
    sides_section(c, root);
    figures_section(figs, nfigs, omitted, root);
    int rc = stv__rpt_render(stv__compare_html_tpl, stv__compare_html_tpl_len, "compare.html", root,
                             out, err);
    stv_tval_free(root);
    return rc;
}
