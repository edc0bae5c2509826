/* gl_context_osmesa.c: the OSMesa (llvmpipe) GL context behind the backend
 * seam.
 *
 * libOSMesa is opened with dlopen when the first renderer is made, not
 * linked: it pulls in libLLVM and libgallium (~0.1-0.25 s of loading and
 * relocation), which `stv --version`, `modes`, `check` and `results` never
 * need. GL entry points come from the same handle (dlsym, then
 * OSMesaGetProcAddress). */
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <malloc.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <unistd.h>

#include "plot/plot.h"

/* The soname found at build time (CMake), then the usual ones. */
#ifndef STV_OSMESA_SONAME
#define STV_OSMESA_SONAME "libOSMesa.so.8"
#endif

static struct {
    void *lib;
    __typeof__(OSMesaCreateContextAttribs) *CreateContextAttribs;
    __typeof__(OSMesaMakeCurrent) *MakeCurrent;
    __typeof__(OSMesaGetCurrentContext) *GetCurrentContext;
    __typeof__(OSMesaDestroyContext) *DestroyContext;
    __typeof__(OSMesaGetProcAddress) *GetProcAddress;
    char error[200];
} osmesa;
static pthread_once_t osmesa_once = PTHREAD_ONCE_INIT;
static atomic_int osmesa_done; /* the load has ended, loaded or not */

static void osmesa_load(void)
{
    const char *names[] = {STV_OSMESA_SONAME, "libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"};
    for (size_t i = 0; i < sizeof names / sizeof *names && !osmesa.lib; i++)
        osmesa.lib = dlopen(names[i], RTLD_NOW | RTLD_LOCAL);
    if (!osmesa.lib) {
        const char *e = dlerror();
        snprintf(osmesa.error, sizeof osmesa.error, "cannot load %s (%s)", STV_OSMESA_SONAME,
                 e ? e : "not found");
        return;
    }
    *(void **)&osmesa.CreateContextAttribs = dlsym(osmesa.lib, "OSMesaCreateContextAttribs");
    *(void **)&osmesa.MakeCurrent = dlsym(osmesa.lib, "OSMesaMakeCurrent");
    *(void **)&osmesa.GetCurrentContext = dlsym(osmesa.lib, "OSMesaGetCurrentContext");
    *(void **)&osmesa.DestroyContext = dlsym(osmesa.lib, "OSMesaDestroyContext");
    *(void **)&osmesa.GetProcAddress = dlsym(osmesa.lib, "OSMesaGetProcAddress");
    if (!osmesa.CreateContextAttribs || !osmesa.MakeCurrent || !osmesa.GetCurrentContext ||
        !osmesa.DestroyContext || !osmesa.GetProcAddress) {
        snprintf(osmesa.error, sizeof osmesa.error, "%s lacks the OSMesa entry points",
                 STV_OSMESA_SONAME);
        osmesa.CreateContextAttribs = NULL;
    }
}

static void osmesa_load_once(void)
{
    osmesa_load();
    atomic_store(&osmesa_done, 1);
}

static int osm_loaded(void)
{
    return atomic_load(&osmesa_done);
}

/* OSMesa needs a colour buffer to make a context current; everything is
 * drawn into FBOs, so a tiny one is enough. */
typedef struct osm {
    OSMesaContext ctx;
    unsigned char buf[4 * 4 * 4];
} osm;

/* What an llvmpipe context takes besides the caller's buffers: the context
 * and its JIT-compiled shaders (measured: ~7 MB, and a few MB of JIT
 * code), and per raster thread a stack (RLIMIT_STACK) and a little more. */
#define LLVMPIPE_CONTEXT_BYTES (16.0 * 1048576)
#define THREAD_EXTRA_BYTES     (1.0 * 1048576)

static double vm_bytes(void)
{
    long pages = 0;
    FILE *fp = fopen("/proc/self/statm", "r");
    if (fp) {
        if (fscanf(fp, "%ld", &pages) != 1) pages = 0;
        fclose(fp);
    }
    return (double)pages * (double)sysconf(_SC_PAGESIZE);
}

/* Under an address-space limit (ulimit -v) llvmpipe does not fail, it
 * crashes: OSMesaCreateContextAttribs segfaults, LLVM aborts when its JIT
 * gets no section memory, and raster threads it cannot start leave it
 * waiting for ever. So a context is made only when the limit leaves room
 * for it (the library is loaded by then: a failed load is a clean error). */
static int room_for_context(double need, stv_error *err)
{
    struct rlimit as, st;
    if (getrlimit(RLIMIT_AS, &as) || as.rlim_cur == RLIM_INFINITY) return 0;
    /* Each new thread's malloc arena reserves 64 MB of address space: under
     * a limit, the raster threads' arenas would take the room the next
     * raster thread's stack needs (and llvmpipe would wait for it for ever).
     * New threads share the existing arenas instead. */
    mallopt(M_ARENA_MAX, 1);
    double stack = 8.0 * 1048576;
    if (!getrlimit(RLIMIT_STACK, &st) && st.rlim_cur != RLIM_INFINITY) stack = (double)st.rlim_cur;
    const char *lp = getenv("LP_NUM_THREADS");
    long threads = lp && *lp ? strtol(lp, NULL, 10) : sysconf(_SC_NPROCESSORS_ONLN);
    if (threads < 0) threads = 0;
    if (threads > 16) threads = 16; /* llvmpipe's maximum */
    double want = need + LLVMPIPE_CONTEXT_BYTES + (double)threads * (stack + THREAD_EXTRA_BYTES);
    double limit = (double)as.rlim_cur, left = limit - vm_bytes();
    if (left >= want) return 0;
    const double mib = 1048576;
    return stv_error_set(err, STV_ERR_GL,
                         "gl: the address-space limit (ulimit -v %.0f KiB) leaves %.0f MiB, and "
                         "an llvmpipe context%s needs about %.0f MiB: raise the limit%s",
                         limit / 1024, left > 0 ? left / mib : 0.0,
                         threads ? " with its raster threads" : "", want / mib,
                         threads ? " or set LP_NUM_THREADS=0" : ", or use fewer jobs (-j)");
}

static int osm_create(void **out, double need, stv_error *err)
{
    *out = NULL;
    pthread_once(&osmesa_once, osmesa_load_once);
    if (!osmesa.CreateContextAttribs) return stv_error_set(err, STV_ERR_GL, "gl: %s", osmesa.error);
    /* renderers open one at a time (render.c), so this sees what the
     * contexts before it took */
    int rc = room_for_context(need, err);
    if (rc) return rc;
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
    o->ctx = osmesa.CreateContextAttribs(attribs, NULL);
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
    if (!osmesa.MakeCurrent(o->ctx, o->buf, GL_UNSIGNED_BYTE, 4, 4))
        return stv_error_set(err, STV_ERR_GL, "gl: OSMesaMakeCurrent failed");
    return 0;
}

static void *osm_get_proc(const char *name)
{
    void *f = dlsym(osmesa.lib, name);
    return f ? f : (void *)osmesa.GetProcAddress(name);
}

static void osm_destroy(void *p)
{
    osm *o = p;
    if (!o) return;
    if (osmesa.GetCurrentContext() == o->ctx)
        osmesa.MakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
    osmesa.DestroyContext(o->ctx);
    free(o);
}

const stv__gl_backend stv__gl_backend_default = {"OSMesa",         osm_loaded,   osm_create,
                                                 osm_make_current, osm_get_proc, osm_destroy};

/* LeakSanitizer: libOSMesa keeps a per-process framebuffer list and
 * per-thread state it never frees (Mesa's, not ours; same with any OSMesa
 * program). Suppressed by library name only, so our own leaks still show.
 * Without ASan this function is simply never called. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libOSMesa.so\n";
}
