/* png_simd.c: which vector instructions the PNG encoder's inner loops use.
 *
 * The run scan and the misses' nearest entry (png_palette.c) and the match
 * length (png_deflate.c) each have a plain C version, an SSE2 one (every
 * x86-64 has SSE2) and an AVX2 one compiled with the target attribute, so
 * the build needs no -m flag and runs anywhere: the widest that this CPU
 * has (libgcc's CPUID check, which also asks the OS for the AVX state) is
 * taken at the first call. Each gives the same bytes; tests run every
 * level the CPU has through stv__png_simd(level) and compare. No AVX-512:
 * valgrind (which the instruction counts of docs/output-formats.md come
 * from) cannot run it, and its 512-bit forms can lower the clock of the
 * core that llvmpipe draws on next. */
#include <pthread.h>

#include "plot/plot.h"

static pthread_once_t once = PTHREAD_ONCE_INIT;
static int best, chosen; /* chosen changes only by a call with a level (tests, one thread) */

static void detect(void)
{
#if STV__PNG_X86
    __builtin_cpu_init();
    best = __builtin_cpu_supports("avx2") ? STV__SIMD_AVX2 : STV__SIMD_SSE2;
#else
    best = STV__SIMD_C;
#endif
    chosen = best;
}

int stv__png_simd(int want)
{
    pthread_once(&once, detect); /* renderers on several threads ask at once */
    if (want >= 0) chosen = want < best ? want : best;
    return chosen;
}
