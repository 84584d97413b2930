#include "util/interrupt.h"

#include <csignal>

namespace rbc {
namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) {
  g_interrupted.store(true);
}
}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}
bool interrupt_requested() {
  return g_interrupted.load();
}
void set_interrupt(bool on) {
  g_interrupted.store(on);
}

}  // namespace rbc
