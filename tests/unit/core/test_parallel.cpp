// Tests of run_parallel: every job once, results independent of the thread count, failures rethrown.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/core/Parallel.hpp"

using edwards::Interrupted;
using edwards::run_parallel;

TEST_CASE("run_parallel: every job runs exactly once", "[parallel]") {
    for (std::size_t n : {0u, 1u, 5u, 100u})
        for (int threads : {1, 2, 8}) {
            CAPTURE(n, threads);
            std::vector<std::atomic<int>> runs(n);
            run_parallel(n, threads, [&](std::size_t k) { ++runs.at(k); });
            for (std::size_t k = 0; k < n; ++k) REQUIRE(runs[k].load() == 1);
        }
}

TEST_CASE("run_parallel: threads <= 0 means all cores and still runs every job once", "[parallel]") {
    for (int threads : {0, -3}) {
        std::vector<std::atomic<int>> runs(37);
        run_parallel(runs.size(), threads, [&](std::size_t k) { ++runs[k]; });
        for (const auto& r : runs) REQUIRE(r.load() == 1);
    }
}

TEST_CASE("run_parallel: results do not depend on the thread count", "[parallel]") {
    auto compute = [](int threads) {
        std::vector<double> out(100);
        run_parallel(out.size(), threads, [&](std::size_t k) {
            double s = 0;
            for (std::size_t i = 1; i <= 1000 + k; ++i) s += 1.0 / double(i * i);
            out[k] = s;
        });
        return out;
    };
    const std::vector<double> one = compute(1);
    // Bitwise on purpose: each job is computed the same way whichever thread runs it.
    REQUIRE(compute(2) == one);
    REQUIRE(compute(8) == one);
}

TEST_CASE("run_parallel: never more threads than jobs", "[parallel]") {
    std::atomic<int> running{0}, peak{0};
    run_parallel(3, 8, [&](std::size_t) {
        const int now = ++running;
        for (int p = peak.load(); now > p && !peak.compare_exchange_weak(p, now);) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        --running;
    });
    REQUIRE(peak.load() <= 3);
}

TEST_CASE("run_parallel: a failure is rethrown even when another job was interrupted", "[parallel]") {
    for (int threads : {1, 2, 8}) {
        CAPTURE(threads);
        std::atomic<int> ran{0};
        // Interrupted has the lower index, so a first-come rethrow would report it.
        auto job = [&](std::size_t k) {
            ++ran;
            if (k == 2) throw Interrupted("stopped");
            if (k == 7) throw std::runtime_error("job 7 failed");
            if (k == 9) throw std::runtime_error("job 9 failed");
        };
        try {
            run_parallel(12, threads, job);
            FAIL("run_parallel did not throw");
        } catch (const Interrupted&) {
            FAIL("Interrupted hid a failure");
        } catch (const std::runtime_error& e) {
            REQUIRE(std::string(e.what()) == "job 7 failed");  // the lowest failing index
        }
        REQUIRE(ran.load() == 12);  // a throwing job does not stop the others
    }
}

TEST_CASE("run_parallel: Interrupted alone is rethrown", "[parallel]") {
    for (int threads : {1, 2, 8}) {
        CAPTURE(threads);
        auto job = [](std::size_t k) {
            if (k == 4) throw Interrupted("stopped at 4");
            if (k == 6) throw Interrupted("stopped at 6");
        };
        try {
            run_parallel(10, threads, job);
            FAIL("run_parallel did not throw");
        } catch (const Interrupted& e) {
            REQUIRE(std::string(e.what()) == "stopped at 4");
        }
    }
}

TEST_CASE("run_parallel: poll is called on the calling thread while jobs run", "[parallel]") {
    const auto caller = std::this_thread::get_id();
    std::atomic<int> polls{0};
    std::atomic<bool> off_thread{false};
    run_parallel(
        2, 2, [](std::size_t) { std::this_thread::sleep_for(std::chrono::milliseconds(1000)); },
        [&] {
            ++polls;
            if (std::this_thread::get_id() != caller) off_thread = true;
        });
    // About every 200 ms over 1 s: a few times, far fewer than a busy loop would.
    REQUIRE(polls.load() >= 2);
    REQUIRE(polls.load() <= 20);
    REQUIRE_FALSE(off_thread.load());
}

TEST_CASE("run_parallel: returns soon after the last job, not at the next poll tick", "[parallel]") {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 10; ++i) run_parallel(1, 1, [](std::size_t) {}, [] {});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    REQUIRE(s < 1.0);  // ten 200 ms waits would take 2 s
}
