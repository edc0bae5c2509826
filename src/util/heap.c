/* heap.c: freed memory kept, and huge pages under a thread's allocations
 * (heap.h). Both are hints to glibc's malloc and the kernel: with another
 * allocator (a sanitizer's) or without transparent huge pages they change
 * nothing but the speed. */
#include "stv/heap.h"

#include <malloc.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#define HUGE_PAGE   ((uintptr_t)2 * 1024 * 1024)
#define ARENA_BLOCK (32 * 1024 * 1024) /* glibc's largest mmap threshold */
/* glibc gives a thread's arena heaps of this size, each reserved whole
 * (PROT_NONE past what is in use) and aligned to it. */
#define THREAD_HEAP ((uintptr_t)64 * 1024 * 1024)

static atomic_int kept;

/* Under a limit on address space (ulimit -v) or data (ulimit -d) memory kept
 * and arenas grown ahead would take the room the GL library and the figures
 * need: there, malloc keeps its defaults. */
static int limited(int resource)
{
    struct rlimit r;
    return getrlimit(resource, &r) || r.rlim_cur != RLIM_INFINITY;
}

/* Under strict overcommit (vm.overcommit_memory = 2) every writable page
 * mapped counts against the commit limit, touched or not: thread heaps made
 * writable whole (64 MB each, M_TOP_PAD below) took -j16 from 774 to 1189 MB
 * of commit, and where that passed the limit llvmpipe crashed. */
static int strict_overcommit(void)
{
    FILE *f = fopen("/proc/sys/vm/overcommit_memory", "r");
    int mode = 0;
    if (f) {
        if (fscanf(f, "%d", &mode) != 1) mode = 0;
        fclose(f);
    }
    return mode == 2;
}

/* Where brk's heap (the main arena) began: /proc/self/stat's field 47. */
static uintptr_t brk_start;

static void find_brk_start(void)
{
    FILE *f = fopen("/proc/self/stat", "r");
    char line[1024];
    if (!f) return;
    size_t n = fread(line, 1, sizeof line - 1, f);
    fclose(f);
    line[n] = '\0';
    const char *p = strrchr(line, ')'); /* the command name may hold spaces */
    unsigned long long v = 0;
    for (int field = 2; p && *p; p++)
        if (*p == ' ' && ++field == 47) {
            if (sscanf(p + 1, "%llu", &v) == 1) brk_start = (uintptr_t)v;
            break;
        }
}

static void keep_freed_once(void)
{
    if (limited(RLIMIT_AS) || limited(RLIMIT_DATA) || strict_overcommit()) return;
    find_brk_start();
    /* without these, a block past 128 KB is mmapped and unmapped on free, or
     * an arena is trimmed with MADV_DONTNEED: either way the next figure
     * faults its pages in again (measured 0.40 -> 0.26 s of system time per
     * thesis report when they were first set) */
    mallopt(M_MMAP_THRESHOLD, ARENA_BLOCK); /* bigger blocks still mmap */
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
    /* An arena grows by this much past what is asked: a thread's heap is
     * made read-write whole (64 MB) at once, and brk moves in 64 MB steps.
     * Address space, not memory; but a huge page is only given where the
     * whole 2 MB is already mapped when first touched, and an arena grown a
     * little at a time is touched at its edge (stv_heap_prefer_huge_pages). */
    mallopt(M_TOP_PAD, THREAD_HEAP);
    atomic_store(&kept, 1);
}

/* main calls this, and so does the render pool for programs that are not
 * stv's own (the benchmarks, the tests): decided once, the limits and
 * /proc read once. */
void stv_heap_keep_freed(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, keep_freed_once);
}

/* Advises the huge pages wholly inside [lo, hi). */
static void advise(uintptr_t lo, uintptr_t hi)
{
    lo = (lo + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
    hi &= ~(HUGE_PAGE - 1);
    if (hi > lo) (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
}

/* Blocks that only fill the stretch from where an arena's top begins to
 * the next huge-page boundary, which would otherwise be handed out first,
 * on small pages (measured: about 450 faults in each of the two threads of
 * `stv results`). Never touched past their headers and never freed, they
 * hold address space, not memory. Kept reachable here, in a volatile array:
 * a store the program never reads back is dead to the compiler, and so is
 * the malloc it came from (gcc -O2 dropped both). */
static void *volatile pads[64];
static atomic_int npads;

void stv_heap_prefer_huge_pages(size_t bytes)
{
    /* brk's heap unknown: which arena the thread is in could not be told */
    if (!atomic_load(&kept) || !bytes || !brk_start) return;
    /* A huge page is given at a first touch only if its 2 MB are advised
     * and already mapped, and have no small page yet. So, in this order:
     * 1. A block taken from the top of the calling thread's arena and given
     *    back tells where the top begins, and grows the arena past what
     *    will be advised (with M_TOP_PAD, to the end of a thread's heap, or
     *    64 MB past brk). The two headers it writes fall below the boundary
     *    and past the advised range.
     * 2. A pad makes the top begin on the boundary.
     * 3. The next `bytes` are advised, up to where the arena is mapped.
     * Advising whole blocks after allocating them, as before, lost a 2 MB
     * stretch wherever the next block's header fell: ~1,400 small-page
     * faults of each rendering thread's 7,000. */
    const size_t cap = ARENA_BLOCK - 2 * HUGE_PAGE; /* the probe stays under the mmap threshold */
    char *probe = malloc((bytes < cap ? bytes : cap) + HUGE_PAGE);
    if (!probe) return;
    const uintptr_t at = (uintptr_t)probe;
    free(probe);
    const uintptr_t boundary = (at + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
    const size_t gap = (size_t)(boundary - at);
    if (gap >= 64 * 1024) { /* less is not worth a pad */
        const int k = atomic_fetch_add(&npads, 1);
        /* a chunk of gap bytes: its request plus malloc's 8-byte size field,
         * rounded up to 16, so the next chunk's memory begins at the
         * boundary */
        if (k < (int)(sizeof pads / sizeof *pads)) pads[k] = malloc(gap - 2 * sizeof(size_t));
    }
    /* The main arena is mapped up to brk; a thread's heap to its end. brk's
     * heap is told by its bounds, not by lying below the threads' heaps:
     * under `ulimit -s unlimited` the kernel puts mappings below it. */
    const uintptr_t brk_end = (uintptr_t)sbrk(0);
    const uintptr_t mapped =
        at >= brk_start && at < brk_end ? brk_end : (at & ~(THREAD_HEAP - 1)) + THREAD_HEAP;
    const uintptr_t want = boundary + bytes;
    advise(boundary, want < mapped ? want : mapped);
}
