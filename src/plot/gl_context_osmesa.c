/* gl_context_osmesa.c: the OSMesa (llvmpipe) GL context behind the backend seam. */
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <stdlib.h>

#include "plot/plot.h"

/* OSMesa needs a colour buffer to make a context current; everything is
 * drawn into FBOs, so a tiny one is enough. */
typedef struct osm {
    OSMesaContext ctx;
    unsigned char buf[4 * 4 * 4];
} osm;

static int osm_create(void **out, stv_error *err)
{
    *out = NULL;
    osm *o = calloc(1, sizeof *o);
    if (!o) return stv_error_set(err, STV_ERR_NOMEM, "gl: out of memory");
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    o->ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!o->ctx) {
        free(o);
        return stv_error_set(err, STV_ERR_GL,
                             "gl: OSMesaCreateContextAttribs failed (no off-screen GL)");
    }
    *out = o;
    return 0;
}

static int osm_make_current(void *p, stv_error *err)
{
    osm *o = p;
    if (!OSMesaMakeCurrent(o->ctx, o->buf, GL_UNSIGNED_BYTE, 4, 4))
        return stv_error_set(err, STV_ERR_GL, "gl: OSMesaMakeCurrent failed");
    return 0;
}

static void *osm_get_proc(const char *name)
{
    return (void *)OSMesaGetProcAddress(name);
}

static void osm_destroy(void *p)
{
    osm *o = p;
    if (!o) return;
    if (OSMesaGetCurrentContext() == o->ctx) OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(o->ctx);
    free(o);
}

const stv__gl_backend stv__gl_backend_default = {"OSMesa", osm_create, osm_make_current,
                                                 osm_get_proc, osm_destroy};

/* LeakSanitizer: libOSMesa keeps a per-process framebuffer list and
 * per-thread state it never frees (Mesa's, not ours; same with any OSMesa
 * program). Suppressed by library name only, so our own leaks still show.
 * Without ASan this function is simply never called. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libOSMesa.so\n";
}
