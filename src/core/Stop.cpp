// Stop requests from SIGINT / SIGTERM (see Stop.hpp).
#include "edwards/core/Stop.hpp"

#include <csignal>

namespace edwards {

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_listeners{0};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
    if (g_stop.load() || g_listeners.load() == 0) {  // nobody polls, or a second request: end now
        std::signal(sig, SIG_DFL);
        std::raise(sig);
        return;
    }
    g_signal = sig;
    g_stop.store(true);
}
}  // namespace

StopListener::StopListener() { ++g_listeners; }
StopListener::~StopListener() { --g_listeners; }

static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free, "the stop flag must be lock-free for a signal handler");

std::atomic<bool>& stop_flag() { return g_stop; }
int stop_signal() { return g_signal; }

void install_stop_handlers() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace edwards
