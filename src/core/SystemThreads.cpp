// The fork-join team behind for_each_chunk: one team per calling thread, workers parked between loops.
#include "edwards/core/SystemThreads.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"

namespace edwards {

namespace {

std::atomic<int> g_threads{1};

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

/// Workers that wait for a loop, claim chunks from a shared counter until none is left, and park
/// again. The calling thread claims chunks too, then waits until every worker is done. Waiting is a
/// short spin (a step's loops follow each other within microseconds), then a sleep (workers) or a
/// yield (the caller), so an idle or oversubscribed machine is not kept busy.
class Team {
public:
    explicit Team(int workers) {
        for (int k = 0; k < workers; ++k) m_workers.emplace_back([this] { work(); });
    }
    ~Team() {
        m_quit.store(true);
        {
            std::lock_guard<std::mutex> lk(m_mutex);
            m_generation.fetch_add(1);
        }
        m_wake.notify_all();
        for (auto& t : m_workers) t.join();
    }
    std::size_t workers() const { return m_workers.size(); }

    void run(std::size_t chunks, detail::ChunkBody body, void* ctx) {
        m_errors.assign(chunks, nullptr);
        m_body = body;
        m_ctx = ctx;
        m_chunks = chunks;
        m_next.store(0, std::memory_order_relaxed);
        m_busy.store(m_workers.size(), std::memory_order_relaxed);
        {
            // Under the mutex, so that a worker about to sleep sees the new generation.
            std::lock_guard<std::mutex> lk(m_mutex);
            m_generation.fetch_add(1, std::memory_order_release);
        }
        m_wake.notify_all();
        claim();
        for (int spin = 0; m_busy.load(std::memory_order_acquire) != 0; ++spin) {
            if (spin < k_spin) cpu_relax();
            else std::this_thread::yield();
        }
        for (const auto& e : m_errors)
            if (e) std::rethrow_exception(e);
    }

private:
    static constexpr int k_spin = 20000;

    void claim() {
        for (;;) {
            const std::size_t c = m_next.fetch_add(1, std::memory_order_relaxed);
            if (c >= m_chunks) return;
            try {
                m_body(m_ctx, c);
            } catch (...) {
                m_errors[c] = std::current_exception();
            }
        }
    }
    void work() {
        std::uint64_t seen = 0;
        for (;;) {
            std::uint64_t g = m_generation.load(std::memory_order_acquire);
            for (int spin = 0; g == seen && spin < k_spin; ++spin) {
                cpu_relax();
                g = m_generation.load(std::memory_order_acquire);
            }
            if (g == seen) {
                std::unique_lock<std::mutex> lk(m_mutex);
                m_wake.wait(lk, [&] { return m_generation.load(std::memory_order_acquire) != seen; });
                g = m_generation.load(std::memory_order_acquire);
            }
            seen = g;
            if (m_quit.load()) return;
            claim();
            m_busy.fetch_sub(1, std::memory_order_release);
        }
    }

    std::vector<std::thread> m_workers;
    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::atomic<std::uint64_t> m_generation{0};
    std::atomic<bool> m_quit{false};
    std::atomic<std::size_t> m_busy{0};
    detail::ChunkBody m_body = nullptr;
    void* m_ctx = nullptr;
    std::size_t m_chunks = 0;
    std::atomic<std::size_t> m_next{0};
    std::vector<std::exception_ptr> m_errors;
};

}  // namespace

void set_system_threads(int threads) {
    if (threads < 1 || threads > 1024)
        throw InputError(fmt::format("system_threads must be in [1, 1024], got {}", threads));
    g_threads.store(threads);
}

int system_threads() { return g_threads.load(std::memory_order_relaxed); }

namespace detail {

void run_chunks(std::size_t chunks, ChunkBody body, void* context) {
    // One team per calling thread (replicas stepped on their own threads each have one), rebuilt
    // when the thread count changes.
    thread_local std::unique_ptr<Team> team;
    const int want = system_threads() - 1;
    if (!team || static_cast<int>(team->workers()) != want) {
        team.reset();
        team = std::make_unique<Team>(want);
    }
    team->run(chunks, body, context);
}

}  // namespace detail

}  // namespace edwards
