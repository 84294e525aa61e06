// Independent jobs over ranks and, within a rank, over threads; every result shared with every rank.
#pragma once
#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "edwards/core/Parallel.hpp"
#include "edwards/core/Ranks.hpp"

namespace edwards {

/// job(k) for k = 0 ... n - 1, each on the rank owner(k) (job_rank(k) when not given) (on `threads` threads there, as
/// run_parallel does). Then every rank holds every job's result: pack(k) turns the result of job k
/// into bytes on the rank that ran it, and unpack(k, bytes) restores it on every other rank. The
/// pair must round-trip bitwise, so that what follows is the same on every rank and the same as a
/// one-rank run. On one rank this is run_parallel(n, threads, job, poll), with no packing.
/// Errors: as run_parallel on each rank, then agreed over the ranks (agree_or_throw).
inline void run_distributed(std::size_t n, int threads, const std::function<void(std::size_t)>& job,
                            const std::function<std::string(std::size_t)>& pack,
                            const std::function<void(std::size_t, const std::string&)>& unpack,
                            const std::function<void()>& poll = nullptr,
                            const std::function<int(std::size_t)>& owner = nullptr) {
    if (rank_count() == 1) {
        run_parallel(n, threads, job, poll);
        return;
    }
    std::vector<int> rank_of(n);
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < n; ++k) {
        rank_of[k] = owner ? owner(k) : job_rank(k);
        if (rank_of[k] == rank_index()) mine.push_back(k);
    }
    std::exception_ptr failed;
    std::vector<std::string> blobs(n);
    try {
        run_parallel(mine.size(), threads, [&](std::size_t i) { job(mine[i]); }, poll);
        for (std::size_t k : mine) blobs[k] = pack(k);
    } catch (...) {
        failed = std::current_exception();
    }
    agree_or_throw(failed);
    share_blobs(blobs, rank_of);
    for (std::size_t k = 0; k < n; ++k)
        if (rank_of[k] != rank_index()) unpack(k, blobs[k]);
}

}  // namespace edwards
