// Stop requests from SIGINT / SIGTERM (see Stop.hpp).
#include "edwards/core/Stop.hpp"

#include <csignal>

namespace edwards {

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_listeners{0};
std::atomic<int> g_signal{0};

extern "C" void on_stop_signal(int sig) {
    if (g_stop.load() || g_listeners.load() == 0) {  // nobody polls, or a second request: end now
        std::signal(sig, SIG_DFL);
        std::raise(sig);
        return;
    }
    g_signal.store(sig);
    g_stop.store(true);
}
}  // namespace

StopListener::StopListener() {
    if (g_listeners++ == 0) {  // a new run: forget a stop request of an earlier one in this process
        g_stop.store(false);
        g_signal.store(0);
    }
}
StopListener::~StopListener() { --g_listeners; }

static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free, "the stop flag must be lock-free for a signal handler");

std::atomic<bool>& stop_flag() { return g_stop; }
int stop_signal() { return g_signal.load(); }

void install_stop_handlers() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace edwards
