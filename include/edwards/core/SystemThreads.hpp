// Threads inside one system: a fork-join team that runs fixed chunks of a loop, so results never
// depend on how many threads ran them.
#pragma once
#include <atomic>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace edwards {

/// Threads that one system's loops (force pass, list build, integrator) may use, for every system
/// that the calling thread steps. 1 (the default) runs everything on the calling thread. Set by the
/// scene key `system_threads`; replicas that run on their own threads (`*.threads`) each get a team.
void set_system_threads(int threads);
int system_threads();

/// Sets the system threads for a scope and restores the previous count when it ends.
class SystemThreadsScope {
public:
    explicit SystemThreadsScope(int threads) : m_previous(system_threads()) { set_system_threads(threads); }
    ~SystemThreadsScope() { set_system_threads(m_previous); }
    SystemThreadsScope(const SystemThreadsScope&) = delete;
    SystemThreadsScope& operator=(const SystemThreadsScope&) = delete;

private:
    int m_previous;
};

/// Loops split into chunks of this many particles (rows): large enough that few force pairs cross
/// chunks (at N = 64000 one thread pays 12% for the crossings at 8192, 18% at 2048), small enough
/// for 8 chunks at N = 64000. A chunk is the unit of work and of
/// every reduction: per-chunk partial sums are combined in chunk order, so a loop's result is
/// the same for any thread count, and for N <= chunk_rows it is the plain serial loop's.
inline constexpr std::size_t chunk_rows = 8192;

inline std::size_t chunk_count(std::size_t n) { return (n + chunk_rows - 1) / chunk_rows; }
inline std::size_t chunk_begin(std::size_t c) { return c * chunk_rows; }
inline std::size_t chunk_end(std::size_t c, std::size_t n) { return (c + 1) * chunk_rows < n ? (c + 1) * chunk_rows : n; }

namespace detail {
using ChunkBody = void (*)(void* context, std::size_t chunk);
/// Runs body(context, c) for c = 0 .. chunks - 1, each once, on the calling thread and the
/// team's workers. Rethrows the exception of the lowest failing chunk after all have ended.
void run_chunks(std::size_t chunks, ChunkBody body, void* context);
}  // namespace detail

/// body(c) for every chunk c of a loop over n items, on the system threads (serially when
/// system_threads() is 1 or there is one chunk). The body must write only what chunk c owns.
template <class Body>
void for_each_chunk(std::size_t n, Body&& body) {
    const std::size_t chunks = chunk_count(n);
    if (chunks <= 1 || system_threads() <= 1) {
        for (std::size_t c = 0; c < chunks; ++c) body(c);
        return;
    }
    using B = std::remove_reference_t<Body>;
    detail::run_chunks(chunks, [](void* ctx, std::size_t c) { (*static_cast<B*>(ctx))(c); },
                       const_cast<void*>(static_cast<const void*>(&body)));
}

/// True if pred(c) holds for some chunk c of a loop over n items, tested on the system threads. An
/// any-of does not depend on which thread tested which chunk or in what order, so the answer is the
/// same for any thread count. Once some chunk has answered yes, chunks not yet begun are skipped:
/// pred must only read.
template <class Pred>
bool any_chunk(std::size_t n, Pred&& pred) {
    const std::size_t chunks = chunk_count(n);
    if (chunks <= 1 || system_threads() <= 1) {
        for (std::size_t c = 0; c < chunks; ++c)
            if (pred(c)) return true;
        return false;
    }
    // Relaxed is enough: run_chunks returns after every chunk has ended (a release/acquire join).
    std::atomic<bool> found{false};
    for_each_chunk(n, [&](std::size_t c) {
        if (!found.load(std::memory_order_relaxed) && pred(c)) found.store(true, std::memory_order_relaxed);
    });
    return found.load(std::memory_order_relaxed);
}

/// for_each_chunk over items: body(i) for i in [0, n).
template <class Body>
void for_each_item(std::size_t n, Body&& body) {
    for_each_chunk(n, [&](std::size_t c) {
        for (std::size_t i = chunk_begin(c), e = chunk_end(c, n); i < e; ++i) body(i);
    });
}

}  // namespace edwards
