// Stop requests: SIGINT and SIGTERM set a flag that long runs poll between steps.
#pragma once
#include <atomic>

namespace edwards {

/// The process-wide stop request (lock-free, set from a signal handler).
std::atomic<bool>& stop_flag();
/// The signal that set stop_flag() (SIGINT, SIGTERM), or 0.
int stop_signal();
/// Install handlers for SIGINT and SIGTERM that set stop_flag() while a StopListener exists
/// (a run that polls the flag and checkpoints). Without a listener, or at a second signal while
/// the run is still stopping, the default action ends the process at once.
void install_stop_handlers();

/// While one exists, SIGINT/SIGTERM request a clean stop instead of ending the process.
class StopListener {
public:
    StopListener();
    ~StopListener();
    StopListener(const StopListener&) = delete;
    StopListener& operator=(const StopListener&) = delete;
};

}  // namespace edwards
