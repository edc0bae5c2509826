/* cairo_lazy.c: libcairo opened on first use (cairo_lazy.h). */
#define STV__CAIRO_LAZY_IMPL
#include "plot/cairo_lazy.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>

/* The soname found at build time (CMake), then the usual one. */
#ifndef STV_CAIRO_SONAME
#define STV_CAIRO_SONAME "libcairo.so.2"
#endif

stv__cairo_fns stv__cairo;
static pthread_once_t once = PTHREAD_ONCE_INIT;
static char failure[200];

static void load(void)
{
    const char *names[] = {STV_CAIRO_SONAME, "libcairo.so.2", "libcairo.so"};
    void *lib = NULL;
    for (size_t i = 0; i < sizeof names / sizeof *names && !lib; i++)
        lib = dlopen(names[i], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        const char *e = dlerror();
        snprintf(failure, sizeof failure, "cannot load %s (%s)", STV_CAIRO_SONAME,
                 e ? e : "not found");
        return;
    }
    stv__cairo_fns f;
#define X(name)                                                                                    \
    *(void **)&f.name = dlsym(lib, #name);                                                         \
    if (!f.name) {                                                                                 \
        snprintf(failure, sizeof failure, "%s lacks %s", STV_CAIRO_SONAME, #name);                 \
        return;                                                                                    \
    }
    STV__CAIRO_FNS(X)
#undef X
    stv__cairo = f;
}

int stv__cairo_load(stv_error *err)
{
    pthread_once(&once, load);
    if (failure[0])
        return stv_error_set(err, STV_ERR_GL, "pdf: %s: PDF output needs cairo", failure);
    return 0;
}
