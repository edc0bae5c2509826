/* heap.h: how this process asks malloc to treat its memory.
 *
 * A first touch of a 4 KB page is a page fault, and on the virtual machines
 * stv runs on a fault costs ~8 us (docs/performance.md): a report's 6.4 MB
 * framebuffers and readbacks were a third of its start-up. So freed blocks
 * stay with the process, and each busy thread asks for transparent huge
 * pages under what it is about to allocate: one fault for 2 MB. */
#ifndef STV_HEAP_H
#define STV_HEAP_H

#include <stddef.h>

/* Big blocks (up to 32 MB) from malloc's arenas, never given back to the
 * kernel on free, so a buffer freed and allocated again keeps its pages.
 * Once a process, before its threads start; nothing under a limit on
 * address space or data (ulimit -v, -d), where the room is what was asked
 * for. */
void stv_heap_keep_freed(void);

/* The calling thread's next `bytes` of malloc'd memory on transparent huge
 * pages where the kernel has them (a hint: without them, nothing changes).
 * Only after stv_heap_keep_freed, which keeps the advised memory in the
 * thread's arena. */
void stv_heap_prefer_huge_pages(size_t bytes);

#endif
