/* figures_compare.h: the figures of `stv compare`: two studies' results -> one figure spec each,
 * the base vehicle dashed grey under the proposal in colour, and the numbers of both as CSV. */
#ifndef STV_FIGURES_COMPARE_H
#define STV_FIGURES_COMPARE_H

#include "stv/figures.h"

int stv_compare_figures_count(void);
const stv_figure_entry *stv_compare_figures_entry(int i); /* i in 0..count-1, else NULL */

/* 1 if figure i has something to show for this pair (stability: one of the
 * two study files has [stability]). */
int stv_compare_figures_applies(const stv_study *base, const stv_study *proposal, int i);

/* "cmpNN-slug" into buf (no extension). */
void stv_compare_figures_basename(const stv_figure_entry *e, char *buf, size_t size);

/* Builds figure i from both studies (axes in the base's [frequency] unit);
 * like stv_figures_build: pure, safe from several threads at once. */
int stv_compare_figures_build(const stv_study *base, const stv_study *proposal, int i,
                              const stv_figure_style *st, stv_figure **fig, stv_buf *csv,
                              stv_error *err);

#endif
