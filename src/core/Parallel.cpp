// The worker pool behind run_parallel.
#include "edwards/core/Parallel.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "edwards/core/Error.hpp"

namespace edwards {

void run_parallel(std::size_t n, int threads, const std::function<void(std::size_t)>& job,
                  const std::function<void()>& poll) {
    if (n == 0) return;
    const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t nt = std::min(threads > 0 ? static_cast<std::size_t>(threads) : hw, n);

    std::mutex mutex;  // guards `next` and `done`
    std::condition_variable all_done;
    std::size_t next = 0, done = 0;
    std::vector<std::exception_ptr> errors(n);
    auto worker = [&] {
        for (;;) {
            std::size_t k;
            {
                std::lock_guard<std::mutex> lk(mutex);
                if (next == n) return;
                k = next++;
            }
            try {
                job(k);
            } catch (...) {
                errors[k] = std::current_exception();
            }
            std::lock_guard<std::mutex> lk(mutex);
            if (++done == n) all_done.notify_all();
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(nt);
    for (std::size_t t = 0; t < nt; ++t) pool.emplace_back(worker);
    // The wait ends as soon as the last job does, not at the next 200 ms tick.
    if (poll) {
        std::unique_lock<std::mutex> lk(mutex);
        while (done < n) {
            lk.unlock();
            poll();
            lk.lock();
            all_done.wait_for(lk, std::chrono::milliseconds(200), [&] { return done == n; });
        }
    }
    for (auto& t : pool) t.join();

    // An Interrupted job is reported only if nothing failed for another reason.
    std::exception_ptr interrupted;
    for (const auto& e : errors) {
        if (!e) continue;
        try {
            std::rethrow_exception(e);
        } catch (const Interrupted&) {
            if (!interrupted) interrupted = e;
        } catch (...) {
            throw;
        }
    }
    if (interrupted) std::rethrow_exception(interrupted);
}

}  // namespace edwards
