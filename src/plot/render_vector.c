/* render_vector.c: a figure as SVG or PDF with the renderer's font and dpi. */
#include "plot/plot.h"
#include "stv/render.h"

typedef int (*vector_fn)(const stv_figure *, stv__font *, const stv__vector_desc *, stv_buf *,
                         stv_error *);

static int vector(stv_renderer *r, const stv_figure *f, stv_buf *out, vector_fn fn, stv_error *err)
{
    if (!r || !out) return stv_error_set(err, STV_ERR_INPUT, "render: NULL renderer or buffer");
    if (!f) return stv_error_set(err, STV_ERR_INPUT, "render: NULL figure");
    stv__vector_desc d = {stv__renderer_dpi(r), f->title, "stv " STV_VERSION, f->source};
    return fn(f, stv__renderer_font(r), &d, out, err);
}

int stv_render_svg_buf(stv_renderer *r, const stv_figure *f, stv_buf *out, stv_error *err)
{
    return vector(r, f, out, stv__paint_svg, err);
}

int stv_render_pdf_buf(stv_renderer *r, const stv_figure *f, stv_buf *out, stv_error *err)
{
    return vector(r, f, out, stv__paint_pdf, err);
}
