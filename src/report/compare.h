/* compare.h: two studies side by side (`stv compare`): the study-file keys that differ, the key
 * results of both paired by their identity, each change and its rank, as rows for compare.html
 * and compare.json. */
#ifndef STV_REPORT_COMPARE_H
#define STV_REPORT_COMPARE_H

#include "report/key_results.h"
#include "stv/buf.h"
#include "stv/config.h"
#include "stv/report_html.h"

/* One number (or words) of each side and the change. */
typedef struct stv__cmp_row {
    char id[64];       /* key result id ("mode1-f") or study-file key ("vehicle.mass") */
    char group[32];    /* key results: the box's heading; inputs: the section */
    char label[96];    /* key results: the box's label; inputs: "[vehicle] mass" */
    char unit[16];     /* "Hz", "N/m", "" */
    int sig;           /* digits to show */
    int has[2];        /* 0: this side lacks the key (shown as "—") */
    double v[2];       /* base, proposal; NaN: words, see text */
    char text[2][160]; /* each side as shown: "1.234 Hz", "not run", "—" */
    char note[2][200]; /* key results' notes ("bounce", "RMS 12 of 40 mm") */
    double delta, rel; /* proposal − base and delta / |base|; NaN when not two numbers */
    int changed;       /* the sides differ (a value, a text, or one side missing) */
    int rank;          /* 1 = the largest change; 0 unchanged */
    const char *href;  /* key results: the section of `stv report` it summarizes */
} stv__cmp_row;

#define STV__CMP_MAX_ROWS (2 * STV__KEY_MAX)

typedef struct stv__compare {
    int ninputs;
    stv__cmp_row inputs[STV_CONFIG_MAX_KEYS]; /* ranked: largest |Δ%| first */
    int nrows;
    stv__cmp_row rows[STV__CMP_MAX_ROWS]; /* in box order, both sides' rows merged */
    int order[STV__CMP_MAX_ROWS];         /* indices of rows, ranked (changed ones first) */
    int nchanged;                         /* changed rows: order[0 .. nchanged) */
} stv__compare;

/* Fills c from the two configs (inputs) and their key results (base, proposal). */
int stv__compare_build(const stv_config *base, const stv_config *proposal, const stv__key_rows *kb,
                       const stv__key_rows *kp, stv__compare *c, stv_error *err);

/* compare.json: both vehicles, every differing input and every key result with both values,
 * Δ and Δ% (null where there is none) and the rank. Deterministic. */
typedef struct stv__cmp_side {
    const char *source, *vehicle, *digest;
} stv__cmp_side;
int stv__compare_json(const stv__compare *c, const stv__cmp_side side[2], stv_buf *out,
                      stv_error *err);

/* Change text: "+0.123 Hz", "−4.5 %", "—". */
void stv__cmp_delta_text(const stv__cmp_row *r, char *buf, size_t n);
void stv__cmp_rel_text(const stv__cmp_row *r, char *buf, size_t n);

/* compare.html (templates/compare.html with report.css inlined). figs: the rendered figures;
 * omitted: a sentence on the figures left out ("" for none). Every user string is escaped. */
int stv__compare_html(const stv__compare *c, const stv__cmp_side side[2],
                      const stv_report_figure *figs, int nfigs, const char *omitted, int letter,
                      stv_buf *out, stv_error *err);

#endif
