/* png_simd.c: which vector instructions the PNG encoder's inner loops use.
 *
 * The run scan of png_palette.c (and what else asks here) has a plain C
 * version, an SSE2 one (every x86-64 has SSE2) and an AVX2 one compiled
 * with the target attribute, so the build needs no -m flag and runs
 * anywhere: the widest that this CPU has is taken at the first call. Each
 * gives the same result; tests run every level the CPU has through
 * stv__png_simd(level) and compare. No AVX-512: valgrind (which the
 * instruction counts of docs/output-formats.md come from) cannot run it,
 * and its 512-bit forms can lower the clock of the core that llvmpipe
 * draws on next. */
#include "plot/plot.h"

static int chosen = -1; /* set once, before any encoder runs on a thread (or by a test) */

static int best_level(void)
{
#if STV__PNG_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) return STV__SIMD_AVX2;
    return STV__SIMD_SSE2;
#else
    return STV__SIMD_C;
#endif
}

int stv__png_simd(int want)
{
    int best = best_level();
    if (want >= 0) chosen = want < best ? want : best;
    if (chosen < 0) chosen = best;
    return chosen;
}
