// MPI ranks (EDWARDS_HAVE_MPI) or the one-rank stand-in.
#include "edwards/core/Ranks.hpp"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"

#ifdef EDWARDS_HAVE_MPI
#include <mpi.h>
#endif

namespace edwards {

namespace {

int g_rank = 0, g_count = 1;
[[maybe_unused]] bool g_mpi_started = false;
std::exception_ptr g_agreed;  ///< the last exception agree_or_throw raised on every rank
double g_comm_seconds = 0;
long g_comm_calls = 0;

/// The kind of an exception, as a code every rank can rethrow.
enum Kind : int { none = 0, other = 1, input = 2, physics = 3, interrupted = 4 };

[[maybe_unused]] Kind kind_of(std::exception_ptr e, std::string& message) {
    if (!e) return none;
    try {
        std::rethrow_exception(e);
    } catch (const InputError& x) {
        message = x.what();
        return input;
    } catch (const PhysicsError& x) {
        message = x.what();
        return physics;
    } catch (const Interrupted& x) {
        message = x.what();
        return interrupted;
    } catch (const std::exception& x) {
        message = x.what();
        return other;
    } catch (...) {
        message = "an unknown exception";
        return other;
    }
}

[[maybe_unused]] std::exception_ptr make_kind(Kind k, const std::string& message) {
    switch (k) {
        case input: return std::make_exception_ptr(InputError(message));
        case physics: return std::make_exception_ptr(PhysicsError(message));
        case interrupted: return std::make_exception_ptr(Interrupted(message));
        default: return std::make_exception_ptr(std::runtime_error(message));
    }
}

/// The variables a launcher (Open MPI's mpirun, MPICH's hydra, PMIx) sets in the processes it starts.
constexpr const char* launcher_vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS", "PMIX_SIZE"};

/// How many processes the launcher says it started (0 without one). EDWARDS_RANKS=0 ignores the
/// launcher's variables (an edwards started by a script that itself runs under mpirun inherits them).
[[maybe_unused]] int launcher_size() {
    if (const char* off = std::getenv("EDWARDS_RANKS"); off && std::string(off) == "0") return 0;
    for (const char* var : launcher_vars)
        if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
    return 0;
}

#ifdef EDWARDS_HAVE_MPI
/// Times one collective into the counters.
struct CommTimer {
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    ~CommTimer() {
        g_comm_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++g_comm_calls;
    }
};
#endif

}  // namespace

#ifdef EDWARDS_HAVE_MPI

RanksSession::RanksSession(int& argc, char**& argv) {
    // MPI starts only in a process a launcher started: a plain `edwards` (every test, every tool
    // call) is one rank without MPI_Init's cost (0.6 s for a singleton Open MPI here).
    if (launcher_size() == 0) return;
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    g_mpi_started = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_count);
    // Rank 0 prints the run's tables; the others compute the same and stay silent (errors: report()).
    if (g_rank != 0 && !std::freopen("/dev/null", "w", stdout)) std::fclose(stdout);
}

RanksSession::~RanksSession() {
    if (g_mpi_started) MPI_Finalize();
    g_mpi_started = false;
}

bool ranks_built() { return true; }

void agree_or_throw(std::exception_ptr local) {
    if (g_count == 1) {
        if (local) std::rethrow_exception(local);
        return;
    }
    std::string message;
    const Kind mine = kind_of(local, message);
    int first = mine == none ? g_count : g_rank, lowest = g_count;
    {
        CommTimer t;
        MPI_Allreduce(&first, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    }
    if (lowest == g_count) return;
    int kind = mine;
    std::string shared = g_rank == lowest ? message : std::string();
    {
        CommTimer t;
        MPI_Bcast(&kind, 1, MPI_INT, lowest, MPI_COMM_WORLD);
    }
    broadcast_from(lowest, shared);
    // Every rank throws together: this exception may end the process without MPI_Abort.
    // The same message as on the failing rank (no rank named in it): what a protocol records of an error
    // (a failed search evaluation, say) is then the one-rank run's.
    g_agreed = g_rank == lowest ? local : make_kind(static_cast<Kind>(kind), shared);
    std::rethrow_exception(g_agreed);
}

void end_ranks_unless_agreed(std::exception_ptr e, int code) {
    if (g_count > 1 && !failure_agreed(e)) MPI_Abort(MPI_COMM_WORLD, code);
}

void share_blobs(std::vector<std::string>& blobs, const std::vector<int>& owner) {
    if (g_count == 1) return;
    CommTimer t;
    const std::size_t n = blobs.size();
    // Each rank's blobs in job order, concatenated; their lengths first.
    std::vector<std::uint64_t> len(n, 0), all_len(n, 0);
    std::string mine;
    for (std::size_t k = 0; k < n; ++k)
        if (owner[k] == g_rank) len[k] = blobs[k].size(), mine += blobs[k];
    MPI_Allreduce(len.data(), all_len.data(), static_cast<int>(n), MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    std::vector<std::uint64_t> bytes_of(g_count, 0);
    for (std::size_t k = 0; k < n; ++k) bytes_of[owner[k]] += all_len[k];
    std::uint64_t total = 0;
    for (std::uint64_t b : bytes_of) total += b;
    if (total > static_cast<std::uint64_t>(INT32_MAX))  // the same sum on every rank: all throw together
        throw PhysicsError(fmt::format("share_blobs: {} bytes of results exceed one MPI message (2^31 - 1 bytes); "
                                       "run fewer replicas per scene on ranks", total));
    std::vector<int> counts(g_count, 0), displs(g_count, 0);
    for (int r = 0; r < g_count; ++r) counts[r] = static_cast<int>(bytes_of[r]);
    for (int r = 1; r < g_count; ++r) displs[r] = displs[r - 1] + counts[r - 1];
    std::string all(total, '\0');
    MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_CHAR, all.data(), counts.data(), displs.data(),
                   MPI_CHAR, MPI_COMM_WORLD);
    std::vector<std::size_t> at(displs.begin(), displs.end());
    for (std::size_t k = 0; k < n; ++k) {
        const int r = owner[k];
        if (r != g_rank) blobs[k] = all.substr(at[r], all_len[k]);
        at[r] += all_len[k];
    }
}

void broadcast_from(int root, std::string& bytes) {
    if (g_count == 1) return;
    CommTimer t;
    std::uint64_t len = bytes.size();
    MPI_Bcast(&len, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
    bytes.resize(len);
    MPI_Bcast(bytes.data(), static_cast<int>(len), MPI_CHAR, root, MPI_COMM_WORLD);
}

double root_value(double v) {
    if (g_count == 1) return v;
    CommTimer t;
    MPI_Bcast(&v, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    return v;
}

bool any_rank(bool flag) {
    if (g_count == 1) return flag;
    CommTimer t;
    int in = flag ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out != 0;
}

#else  // one rank

RanksSession::RanksSession(int&, char**&) {
    if (const int n = launcher_size(); n > 1)
        throw InputError(fmt::format(
            "this edwards was built without MPI, but was started as one of {} ranks (mpirun -np {}): each "
            "copy would run the whole scene and write the same files. Rebuild with MPI (Debian: "
            "apt-get install libopenmpi-dev openmpi-bin, then cmake -DEDWARDS_MPI=ON), or run it without mpirun",
            n, n));
}
RanksSession::~RanksSession() = default;
bool ranks_built() { return false; }
void agree_or_throw(std::exception_ptr local) {
    if (local) std::rethrow_exception(local);
}
void share_blobs(std::vector<std::string>&, const std::vector<int>&) {}
void end_ranks_unless_agreed(std::exception_ptr, int) {}

void broadcast_from(int, std::string&) {}
double root_value(double v) { return v; }
bool any_rank(bool flag) { return flag; }

#endif

bool failure_agreed(std::exception_ptr e) { return e && e == g_agreed; }
int rank_index() { return g_rank; }
int rank_count() { return g_count; }
double rank_comm_seconds() { return g_comm_seconds; }
long rank_comm_calls() { return g_comm_calls; }

}  // namespace edwards
