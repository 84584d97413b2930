#pragma once
// SIGINT/SIGTERM set a flag that long loops poll; they then stop cleanly, so the run can write a
// consistent summary marked "interrupted" instead of dying half-way through a write.
#include <atomic>

namespace rbc {

/// Installs the handlers (idempotent).
void install_interrupt_handlers();
bool interrupt_requested();
/// For tests: raise or clear the flag without a signal.
void set_interrupt(bool on);

}  // namespace rbc
