// A small worker pool: independent jobs over threads, with a progress poll on the calling thread.
#pragma once
#include <cstddef>
#include <functional>

namespace edwards {

/// Runs job(0) ... job(n - 1), each exactly once, on worker threads that take the next index
/// from a shared counter. `threads` <= 0 means std::thread::hardware_concurrency(); there are
/// never more threads than jobs, and the calling thread runs none. While jobs run, it calls
/// `poll` (when set) about every 200 ms, so a progress line is only ever touched from one thread.
///
/// A throwing job does not stop the others. When all have ended: if a job threw anything other
/// than edwards::Interrupted, the failure of the lowest job index is rethrown; otherwise, if a
/// job threw Interrupted, the one of the lowest index is rethrown. A stop request thus never
/// hides a real failure.
void run_parallel(std::size_t n, int threads, const std::function<void(std::size_t)>& job,
                  const std::function<void()>& poll = nullptr);

}  // namespace edwards
