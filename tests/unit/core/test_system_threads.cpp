// for_each_chunk: every chunk once on any thread count, the lowest failing chunk rethrown, bad counts refused;
// any_chunk: the any-of of its chunks on any thread count.
#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/core/SystemThreads.hpp"

using namespace edwards;

TEST_CASE("for_each_chunk runs every chunk once, on any number of system threads", "[threads]") {
    for (int t : {1, 2, 3, 8}) {
        set_system_threads(t);
        for (std::size_t n : {0u, 1u, 8192u, 8193u, 30000u}) {
            CAPTURE(t, n);
            std::vector<std::atomic<int>> seen(n);
            for_each_item(n, [&](std::size_t i) { ++seen[i]; });
            for (std::size_t i = 0; i < n; ++i) REQUIRE(seen[i].load() == 1);
        }
    }
    set_system_threads(1);
}

TEST_CASE("for_each_chunk rethrows the lowest failing chunk after all chunks ran", "[threads]") {
    set_system_threads(2);
    std::atomic<int> ran{0};
    try {
        for_each_chunk(5 * chunk_rows, [&](std::size_t c) {
            ++ran;
            if (c == 1 || c == 3) throw std::runtime_error("chunk " + std::to_string(c));
        });
        FAIL("no exception");
    } catch (const std::runtime_error& e) {
        CHECK(std::string(e.what()) == "chunk 1");
    }
    CHECK(ran.load() == 5);
    set_system_threads(1);
}

TEST_CASE("any_chunk is true exactly when some chunk answers yes, on any number of system threads", "[threads]") {
    for (int t : {1, 2, 3, 8}) {
        set_system_threads(t);
        for (std::size_t n : {0u, 1u, 8192u, 8193u, 30000u}) {
            CAPTURE(t, n);
            const std::size_t chunks = chunk_count(n);
            std::atomic<int> asked{0};
            CHECK_FALSE(any_chunk(n, [&](std::size_t) { return ++asked, false; }));
            CHECK(asked.load() == static_cast<int>(chunks));  // a no asks every chunk
            for (std::size_t k = 0; k < chunks; ++k) {
                CAPTURE(k);
                CHECK(any_chunk(n, [&](std::size_t c) { return c == k; }));  // one yes, wherever it is
                CHECK(any_chunk(n, [&](std::size_t c) { return c >= k; }));  // several
            }
        }
    }
    set_system_threads(1);
}

TEST_CASE("set_system_threads refuses counts outside [1, 1024]", "[threads]") {
    CHECK_THROWS_AS(set_system_threads(0), InputError);
    CHECK_THROWS_AS(set_system_threads(2000), InputError);
    CHECK(system_threads() == 1);
}
