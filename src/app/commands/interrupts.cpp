#include "app/commands/interrupts.hpp"

#include <csignal>

namespace buoy {
namespace {

std::atomic<int> g_interrupts{0};

extern "C" void on_interrupt(int signal) {
    g_interrupts.fetch_add(signal == SIGTERM ? 2 : 1);
}

}  // namespace

void install_interrupt_handler() {
    g_interrupts = 0;
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

int interrupts() {
    return g_interrupts.load();
}

}  // namespace buoy
