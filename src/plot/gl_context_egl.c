/* gl_context_egl.c: surfaceless EGL (Mesa) GL context behind the backend
 * seam; the drop-in for Mesa >= 25.1, which removed OSMesa. */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>
#include <stdlib.h>

#include "plot/plot.h"

typedef struct egl {
    EGLDisplay dpy;
    EGLContext ctx;
} egl;

static int egl_create(void **out, double need, stv_error *err)
{
    (void)need; /* a GPU driver fails cleanly when it runs out */
    *out = NULL;
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_display) return stv_error_set(err, STV_ERR_GL, "gl: eglGetPlatformDisplayEXT missing");
    egl *e = calloc(1, sizeof *e);
    if (!e) return stv_error_set(err, STV_ERR_NOMEM, "gl: out of memory");
    e->dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint major, minor;
    if (e->dpy == EGL_NO_DISPLAY || !eglInitialize(e->dpy, &major, &minor)) {
        free(e);
        return stv_error_set(err, STV_ERR_GL, "gl: no surfaceless EGL display");
    }
    const EGLint cfg_attr[] = {EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_NONE};
    EGLConfig cfg;
    EGLint n = 0;
    if (!eglChooseConfig(e->dpy, cfg_attr, &cfg, 1, &n) || n < 1 || !eglBindAPI(EGL_OPENGL_API)) {
        /* no eglTerminate: the display is shared (see egl_destroy) */
        free(e);
        return stv_error_set(err, STV_ERR_GL, "gl: no EGL config for desktop OpenGL");
    }
    e->ctx = eglCreateContext(e->dpy, cfg, EGL_NO_CONTEXT, NULL);
    if (e->ctx == EGL_NO_CONTEXT) {
        /* no eglTerminate: the display is shared (see egl_destroy) */
        free(e);
        return stv_error_set(err, STV_ERR_GL, "gl: eglCreateContext failed (0x%x)",
                             (unsigned)eglGetError());
    }
    *out = e;
    return 0;
}

static int egl_make_current(void *p, stv_error *err)
{
    egl *e = p;
    if (!eglBindAPI(EGL_OPENGL_API) ||
        !eglMakeCurrent(e->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, e->ctx))
        return stv_error_set(err, STV_ERR_GL, "gl: eglMakeCurrent failed (0x%x)",
                             (unsigned)eglGetError());
    return 0;
}

/* GL 1.x entry points from the linked libGL; eglGetProcAddress returns
 * core ones only with EGL_KHR_get_all_proc_addresses. */
static void *egl_get_proc(const char *name)
{
    void *f = dlsym(RTLD_DEFAULT, name);
    return f ? f : (void *)eglGetProcAddress(name);
}

static void egl_destroy(void *p)
{
    egl *e = p;
    if (!e) return;
    if (eglGetCurrentContext() == e->ctx)
        eglMakeCurrent(e->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(e->dpy, e->ctx);
    /* eglTerminate is per display and the display is shared by every
     * renderer of the process: terminating would kill the other threads'
     * contexts, so it is released only with the process. */
    eglReleaseThread();
    free(e);
}

const stv__gl_backend stv__gl_backend_default = {
    "EGL", NULL, egl_create, egl_make_current, egl_get_proc, egl_destroy};
