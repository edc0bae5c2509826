/* heap_pages.c: how much of what a thread allocates after stv_heap_prefer_huge_pages lands on
 * huge pages, in a thread's arena and in the main one. Built and run by test_report_hugepages.sh
 * with the system compiler and glibc's malloc (a sanitizer's allocator ignores the hints).
 * Prints each arena's share and exits 1 if either is under 95 %, or if any
 * mapping but a heap was advised. */
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stv/heap.h"

enum { BIG = 3, SMALL = 2000 };

/* Resident and huge-page kB of the mappings that hold any of the blocks. */
static double huge_share(char *const *blocks, int n)
{
    FILE *f = fopen("/proc/self/smaps", "r");
    if (!f) return -1;
    char line[512];
    long rss = 0, huge = 0, kb;
    int in = 0;
    while (fgets(line, sizeof line, f)) {
        unsigned long lo, hi;
        if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2) {
            in = 0;
            for (int i = 0; i < n && !in; i++)
                in = (uintptr_t)blocks[i] >= lo && (uintptr_t)blocks[i] < hi;
        } else if (in && sscanf(line, "Rss: %ld kB", &kb) == 1) {
            rss += kb;
        } else if (in && sscanf(line, "AnonHugePages: %ld kB", &kb) == 1) {
            huge += kb;
        }
    }
    fclose(f);
    return rss ? (double)huge / (double)rss : -1;
}

/* What a rendering thread does at its first figure, in small: three 6.4 MB
 * buffers (framebuffer, readback, image) and many small blocks, all written. */
static double allocate_and_measure(void)
{
    /* more than a thread's heap holds: the advice must stop at its end */
    stv_heap_prefer_huge_pages(256u << 20);
    static _Thread_local char *blocks[BIG + SMALL];
    int n = 0;
    for (int i = 0; i < BIG; i++) blocks[n++] = malloc(6400000);
    for (int i = 0; i < SMALL; i++) blocks[n++] = malloc(1000);
    for (int i = 0; i < n; i++) {
        if (!blocks[i]) return -1;
        memset(blocks[i], 1, i < BIG ? 6400000 : 1000);
    }
    double share = huge_share(blocks, n);
    for (int i = 0; i < n; i++) free(blocks[i]);
    return share;
}

/* Mappings advised for huge pages that no arena owns: a file's, a stack, or
 * one named by the kernel ([vdso], ...). The hint is only for the calling
 * thread's own heap (under `ulimit -s unlimited` the kernel lays mappings
 * out below brk, and a test of "below brk" advised libc, ld.so, stacks). */
static int foreign_advised(void)
{
    FILE *f = fopen("/proc/self/smaps", "r");
    if (!f) return -1;
    char line[512], name[512] = "";
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        unsigned long lo, hi;
        int at = 0;
        if (sscanf(line, "%lx-%lx %*s %*s %*s %*s%n", &lo, &hi, &at) == 2 && at > 0) {
            const char *p = line + at;
            while (*p == ' ') p++;
            snprintf(name, sizeof name, "%s", p); /* "\n" for an anonymous mapping */
        } else if (!strncmp(line, "VmFlags:", 8) && strstr(line, " hg") && name[0] != '\n' &&
                   strncmp(name, "[heap]", 6) != 0) {
            fprintf(stderr, "advised, not a heap: %s", name);
            n++;
        }
    }
    fclose(f);
    return n;
}

static void *in_thread(void *out)
{
    *(double *)out = allocate_and_measure();
    return NULL;
}

int main(void)
{
    stv_heap_keep_freed();
    double thread = -1;
    pthread_t t;
    if (pthread_create(&t, NULL, in_thread, &thread) || pthread_join(t, NULL)) return 2;
    double main_arena = allocate_and_measure();
    const int foreign = foreign_advised();
    printf("on huge pages: a thread's arena %.0f %%, the main arena %.0f %%; %d other mappings "
           "advised\n",
           100 * thread, 100 * main_arena, foreign);
    return thread >= 0.95 && main_arena >= 0.95 && foreign == 0 ? 0 : 1;
}
