// Heap tuning of the celkit executables (not of the library: a host program keeps its own). glibc's
// malloc gives every block of 128 KB-32 MB fresh mmap'd pages and returns them at free, so each 4x
// segmentation grid, distance field and dense fragment image (5-90 MB) was faulted in page by page
// again: 20-40% of `celkit extract` and `compose`. Blocks up to 256 MB now come from the heap, and up to
// 1 GB of freed heap is kept for the next one (extract 0.78 -> 0.52 s, compose 3.2 -> 1.8 s on the
// Beethoven sample, CPU backend; README, "Segmentation cache"). One arena for every thread: a thread's
// own arena grows in 64 MB heaps (larger blocks are mmap'd whatever the threshold) and gives freed pages
// back, so the viewer's composition worker faulted its fragments in again (extraction 0.6 s vs 0.2 s on
// the main thread); the viewer's threads seldom allocate at once.
//
// And the heap on transparent huge pages (glibc.malloc.hugetlb=1: madvise(MADV_HUGEPAGE) where the heap
// grows, for kernels whose THP mode is "madvise"): a first touch then faults 2 MB instead of 4 KB
// (warm compose 1.05 -> 0.64 s, extract 0.54 -> 0.23 s). glibc reads that tunable only at exec, so the
// process runs itself again once with it added to GLIBC_TUNABLES (a user's own tunables are kept;
// CELKIT_NO_REEXEC=1 turns the re-run off).
#pragma once

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace celkit::cli {

inline void tune_heap_for_images(char** argv)
{
    constexpr const char* kHugePages = "glibc.malloc.hugetlb=1";
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    const char* off = std::getenv("CELKIT_NO_REEXEC");
    if ((!tunables || !std::strstr(tunables, "glibc.malloc.hugetlb")) && !(off && std::strcmp(off, "0") != 0)) {
        const std::string value = tunables && *tunables ? std::string(tunables) + ":" + kHugePages : std::string(kHugePages);
        if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) == 0) {
            ::execv("/proc/self/exe", argv);  // returns only when it failed: go on without
            if (tunables) ::setenv("GLIBC_TUNABLES", tunables, 1);
            else ::unsetenv("GLIBC_TUNABLES");
        }
    }
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_ARENA_MAX, 1);
}

}  // namespace celkit::cli
