/* cairo_lazy.h: cairo's functions as the PDF painter calls them, through
 * pointers filled by dlopen the first time a PDF is drawn. Linked, cairo
 * and the eleven libraries it pulls in (X11, pixman, brotli, ...) cost
 * every command 1.8 ms of start-up (an empty program linked with and
 * without them: 5.1 against 3.3 ms), for the PDF painter alone.
 * It includes cairo's headers itself: after it, each name below is its
 * pointer. */
#ifndef STV_CAIRO_LAZY_H
#define STV_CAIRO_LAZY_H

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo.h>

#include "stv/error.h"

#define STV__CAIRO_FNS(X)                                                                          \
    X(cairo_arc)                                                                                   \
    X(cairo_clip)                                                                                  \
    X(cairo_close_path)                                                                            \
    X(cairo_create)                                                                                \
    X(cairo_destroy)                                                                               \
    X(cairo_fill)                                                                                  \
    X(cairo_fill_preserve)                                                                         \
    X(cairo_font_face_destroy)                                                                     \
    X(cairo_font_options_create)                                                                   \
    X(cairo_font_options_destroy)                                                                  \
    X(cairo_font_options_set_hint_metrics)                                                         \
    X(cairo_font_options_set_hint_style)                                                           \
    X(cairo_ft_font_face_create_for_pattern)                                                       \
    X(cairo_line_to)                                                                               \
    X(cairo_matrix_init)                                                                           \
    X(cairo_move_to)                                                                               \
    X(cairo_new_path)                                                                              \
    X(cairo_new_sub_path)                                                                          \
    X(cairo_pdf_surface_create_for_stream)                                                         \
    X(cairo_pdf_surface_set_metadata)                                                              \
    X(cairo_rectangle)                                                                             \
    X(cairo_reset_clip)                                                                            \
    X(cairo_restore)                                                                               \
    X(cairo_save)                                                                                  \
    X(cairo_scale)                                                                                 \
    X(cairo_set_dash)                                                                              \
    X(cairo_set_font_face)                                                                         \
    X(cairo_set_font_options)                                                                      \
    X(cairo_set_font_size)                                                                         \
    X(cairo_set_line_cap)                                                                          \
    X(cairo_set_line_join)                                                                         \
    X(cairo_set_line_width)                                                                        \
    X(cairo_set_miter_limit)                                                                       \
    X(cairo_set_source_rgba)                                                                       \
    X(cairo_show_text_glyphs)                                                                      \
    X(cairo_status)                                                                                \
    X(cairo_status_to_string)                                                                      \
    X(cairo_stroke)                                                                                \
    X(cairo_stroke_preserve)                                                                       \
    X(cairo_surface_destroy)                                                                       \
    X(cairo_surface_finish)                                                                        \
    X(cairo_surface_status)                                                                        \
    X(cairo_transform)

typedef struct stv__cairo_fns {
#define X(name) __typeof__(name) *name;
    STV__CAIRO_FNS(X)
#undef X
} stv__cairo_fns;

extern stv__cairo_fns stv__cairo;

/* Loads libcairo once a process (thread-safe); 0, or STV_ERR_GL saying why
 * PDF output is not available. */
int stv__cairo_load(stv_error *err);

#ifndef STV__CAIRO_LAZY_IMPL
#define cairo_arc                             (stv__cairo.cairo_arc)
#define cairo_clip                            (stv__cairo.cairo_clip)
#define cairo_close_path                      (stv__cairo.cairo_close_path)
#define cairo_create                          (stv__cairo.cairo_create)
#define cairo_destroy                         (stv__cairo.cairo_destroy)
#define cairo_fill                            (stv__cairo.cairo_fill)
#define cairo_fill_preserve                   (stv__cairo.cairo_fill_preserve)
#define cairo_font_face_destroy               (stv__cairo.cairo_font_face_destroy)
#define cairo_font_options_create             (stv__cairo.cairo_font_options_create)
#define cairo_font_options_destroy            (stv__cairo.cairo_font_options_destroy)
#define cairo_font_options_set_hint_metrics   (stv__cairo.cairo_font_options_set_hint_metrics)
#define cairo_font_options_set_hint_style     (stv__cairo.cairo_font_options_set_hint_style)
#define cairo_ft_font_face_create_for_pattern (stv__cairo.cairo_ft_font_face_create_for_pattern)
#define cairo_line_to                         (stv__cairo.cairo_line_to)
#define cairo_matrix_init                     (stv__cairo.cairo_matrix_init)
#define cairo_move_to                         (stv__cairo.cairo_move_to)
#define cairo_new_path                        (stv__cairo.cairo_new_path)
#define cairo_new_sub_path                    (stv__cairo.cairo_new_sub_path)
#define cairo_pdf_surface_create_for_stream   (stv__cairo.cairo_pdf_surface_create_for_stream)
#define cairo_pdf_surface_set_metadata        (stv__cairo.cairo_pdf_surface_set_metadata)
#define cairo_rectangle                       (stv__cairo.cairo_rectangle)
#define cairo_reset_clip                      (stv__cairo.cairo_reset_clip)
#define cairo_restore                         (stv__cairo.cairo_restore)
#define cairo_save                            (stv__cairo.cairo_save)
#define cairo_scale                           (stv__cairo.cairo_scale)
#define cairo_set_dash                        (stv__cairo.cairo_set_dash)
#define cairo_set_font_face                   (stv__cairo.cairo_set_font_face)
#define cairo_set_font_options                (stv__cairo.cairo_set_font_options)
#define cairo_set_font_size                   (stv__cairo.cairo_set_font_size)
#define cairo_set_line_cap                    (stv__cairo.cairo_set_line_cap)
#define cairo_set_line_join                   (stv__cairo.cairo_set_line_join)
#define cairo_set_line_width                  (stv__cairo.cairo_set_line_width)
#define cairo_set_miter_limit                 (stv__cairo.cairo_set_miter_limit)
#define cairo_set_source_rgba                 (stv__cairo.cairo_set_source_rgba)
#define cairo_show_text_glyphs                (stv__cairo.cairo_show_text_glyphs)
#define cairo_status                          (stv__cairo.cairo_status)
#define cairo_status_to_string                (stv__cairo.cairo_status_to_string)
#define cairo_stroke                          (stv__cairo.cairo_stroke)
#define cairo_stroke_preserve                 (stv__cairo.cairo_stroke_preserve)
#define cairo_surface_destroy                 (stv__cairo.cairo_surface_destroy)
#define cairo_surface_finish                  (stv__cairo.cairo_surface_finish)
#define cairo_surface_status                  (stv__cairo.cairo_surface_status)
#define cairo_transform                       (stv__cairo.cairo_transform)
#endif

#endif
