#pragma once
// SuiteSparse's blocks of 2 MB and more (a level-4 Gauss–Newton factor is 12 MB) on mappings of
// their own, 2 MB-aligned and advised for transparent huge pages (madvise(MADV_HUGEPAGE): the
// kernel's `madvise` setting honours it, `always` needs no advice, `never` ignores it). A factor's
// first touch of its fresh memory then costs a fault per 2 MB instead of one per 4 kB: on the
// benchmark machine, a virtual machine, a fault costs ~11 µs, and the level-4 stability
// certificate touched 20 MB of fresh memory in CHOLMOD alone (docs/stability.md, "Memory first
// touched"). Smaller blocks go to malloc as before.
namespace rbc::solver {

/// Installs the allocator into SuiteSparse_config, once per process, if its hooks are still the C
/// library's own (a program that set its own keeps them). Blocks allocated before stay valid:
/// the allocator frees what it did not map with free.
void use_huge_pages_for_cholmod();

}  // namespace rbc::solver
