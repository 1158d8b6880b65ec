// Heap tuning of the celkit executables (not of the library: a host program keeps its own). glibc's
// malloc gives every block of 128 KB-32 MB fresh mmap'd pages and returns them at free, so each 4x
// segmentation grid, distance field and dense fragment image (5-90 MB) was faulted in page by page
// again: 20-40% of `celkit extract` and `compose`. Blocks up to 256 MB now come from the heap, and up to
// 1 GB of freed heap is kept for the next one (extract 0.78 -> 0.52 s, compose 3.2 -> 1.8 s on the
// Beethoven sample, CPU backend; README, "Segmentation cache"). One arena for every thread: a thread's
// own arena grows in 64 MB heaps (larger blocks are mmap'd whatever the threshold) and gives freed pages
// back, so the viewer's composition worker faulted its fragments in again (extraction 0.6 s vs 0.2 s on
// the main thread); the viewer's threads seldom allocate at once.
#pragma once

#include <malloc.h>

namespace celkit::cli {

inline void tune_heap_for_images()
{
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_ARENA_MAX, 1);
}

}  // namespace celkit::cli
