#pragma once
// Transparent huge pages under the C library's heap, for a program this process starts next.
//
// glibc reads its tunables once, while a program loads (GLIBC_TUNABLES), so this takes effect in
// an exec that follows: rbcshape's own second start (cli/main.cpp) and a sweep's cases
// (app/sweep.cpp). With glibc.malloc.hugetlb=1 the heap is advised for huge pages as it grows,
// and a run touches its fresh memory a 2 MB page at a time instead of 4 kB (on the benchmark
// machine, a virtual one, each first touch of a page costs ~11 µs). Needs the kernel's
// transparent_hugepage setting to be `madvise` or `always`; with `never` nothing changes.

namespace rbc::heap_pages {

/// Adds glibc.malloc.hugetlb=1 to GLIBC_TUNABLES, unless the variable names that tunable already
/// (the user's word stands).
void ask_for_next_program();

}  // namespace rbc::heap_pages
