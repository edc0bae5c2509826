/* heap.c: freed memory kept, and huge pages under a thread's allocations
 * (heap.h). Both are hints to glibc's malloc and the kernel: with another
 * allocator (a sanitizer's) or without transparent huge pages they change
 * nothing but the speed. */
#include "stv/heap.h"

#include <malloc.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/resource.h>

#define HUGE_PAGE   ((uintptr_t)2 * 1024 * 1024)
#define ARENA_BLOCK (32 * 1024 * 1024) /* glibc's largest mmap threshold */

static atomic_int kept;

/* Under a limit on address space (ulimit -v) or data (ulimit -d) memory kept
 * and arenas grown ahead would take the room the GL library and the figures
 * need: there, malloc keeps its defaults. */
static int limited(int resource)
{
    struct rlimit r;
    return getrlimit(resource, &r) || r.rlim_cur != RLIM_INFINITY;
}

void stv_heap_keep_freed(void)
{
    if (limited(RLIMIT_AS) || limited(RLIMIT_DATA)) return;
    /* without these, a block past 128 KB is mmapped and unmapped on free, or
     * an arena is trimmed with MADV_DONTNEED: either way the next figure
     * faults its pages in again (measured 0.40 -> 0.26 s of system time per
     * thesis report when they were first set) */
    mallopt(M_MMAP_THRESHOLD, ARENA_BLOCK); /* bigger blocks still mmap */
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
    atomic_store(&kept, 1);
}

/* Advises the huge pages wholly inside [p, p + n). */
static void advise(char *p, size_t n)
{
    uintptr_t lo = ((uintptr_t)p + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
    uintptr_t hi = ((uintptr_t)p + n) & ~(HUGE_PAGE - 1);
    if (hi > lo) (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
}

/* The stretch from where the arena's top begins to the next huge-page
 * boundary would be handed out first, on small pages (measured: about 450
 * faults in each of the two threads of `stv results`). A block over it, never
 * touched past its header and never freed, makes what follows begin on the
 * boundary: it holds address space, not memory. Kept reachable here. */
static void *pads[64];
static atomic_int npads;

static void pad_to_boundary(size_t each)
{
    char *b = malloc(each); /* where a block that big begins: the top */
    if (!b) return;
    const uintptr_t at = (uintptr_t)b;
    free(b);
    const size_t gap = (size_t)(((at + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1)) - at);
    if (gap < 64 * 1024) return; /* too little to matter */
    const int k = atomic_fetch_add(&npads, 1);
    /* a chunk of gap bytes: its request plus malloc's 8-byte size field,
     * rounded up to 16, so the next chunk's memory begins at the boundary */
    if (k < (int)(sizeof pads / sizeof *pads)) pads[k] = malloc(gap - 2 * sizeof(size_t));
}

void stv_heap_prefer_huge_pages(size_t bytes)
{
    if (!atomic_load(&kept) || !bytes) return;
    /* Blocks this big come from the top of the thread's arena, one after
     * the other, and go back to it on free (nothing is trimmed): the
     * arena's next `bytes` are those ranges, advised before any of them is
     * touched. Each block stays under the mmap threshold. */
    enum { MAX_BLOCKS = 8 };
    size_t nblocks = (bytes + ARENA_BLOCK / 2 - 1) / (ARENA_BLOCK / 2);
    if (nblocks > MAX_BLOCKS) nblocks = MAX_BLOCKS;
    size_t each = bytes / nblocks;
    if (each > ARENA_BLOCK / 2) each = ARENA_BLOCK / 2; /* past 128 MB: the first 128 */
    char *block[MAX_BLOCKS];
    size_t got = 0;
    pad_to_boundary(each);
    while (got < nblocks && (block[got] = malloc(each))) advise(block[got++], each);
    while (got) free(block[--got]);
}
