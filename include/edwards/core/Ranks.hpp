// The processes of a distributed run (MPI ranks): which rank runs which job, and the results every
// rank then holds. Built without MPI, or started without mpirun, there is one rank and every call
// here is trivial.
//
// The model: every rank reads the same scene and computes the same decisions; a loop of independent
// jobs runs each job on one rank (round robin), and its result is then shared, bitwise, with every
// rank (run_distributed, Distributed.hpp). So after each such loop all ranks hold the same data, and
// rank 0 writes the run's files. A failure on any rank stops every rank with the same kind of error.
#pragma once
#include <cstddef>
#include <exception>
#include <string>
#include <vector>

namespace edwards {

/// Starts and ends MPI for the process (MPI_Init_thread / MPI_Finalize; the main thread is the only
/// one that calls MPI) when a launcher (mpirun) started it (EDWARDS_RANKS=0: ignore the launcher); otherwise the process is one rank and MPI
/// is not started. Built without MPI, it refuses a process started by mpirun with more than one rank
/// (InputError): each copy would run the whole scene and write the same files.
class RanksSession {
public:
    RanksSession(int& argc, char**& argv);
    ~RanksSession();
    RanksSession(const RanksSession&) = delete;
    RanksSession& operator=(const RanksSession&) = delete;
};

/// Whether this build can run on several ranks.
bool ranks_built();
/// This process's rank, 0 ... rank_count() - 1 (0 without MPI).
int rank_index();
/// The number of ranks (1 without MPI or mpirun).
int rank_count();
inline bool is_root_rank() { return rank_index() == 0; }
/// The rank that runs job k of a distributed loop: k mod rank_count().
inline int job_rank(std::size_t k) { return static_cast<int>(k % static_cast<std::size_t>(rank_count())); }

/// Collective: every rank passes the exception its work ended with (or none). If no rank failed, it
/// returns. Else every rank throws: the failing rank of the lowest index rethrows its own exception,
/// the others throw the same kind (InputError, PhysicsError, Interrupted, else std::runtime_error)
/// with the same message.
void agree_or_throw(std::exception_ptr local);
/// Runs `work` on every rank and agrees on its outcome (agree_or_throw): a failure on any rank is
/// thrown on all. For work outside run_distributed whose error one rank alone may meet (its files).
template <class Work>
void agreed(Work&& work) {
    std::exception_ptr e;
    try {
        work();
    } catch (...) {
        e = std::current_exception();
    }
    agree_or_throw(e);
}
/// After the error `e` on this rank: unless agree_or_throw raised it on every rank (others may wait in
/// a collective), end all ranks (MPI_Abort with `code`). Without MPI, or on one rank, nothing.
void end_ranks_unless_agreed(std::exception_ptr e, int code);
/// Whether `e` is the exception agree_or_throw last raised on every rank (rank 0 reports it for all).
bool failure_agreed(std::exception_ptr e);
/// Collective: blobs[k] is filled on the rank owner[k]; afterwards every rank holds every blob.
void share_blobs(std::vector<std::string>& blobs, const std::vector<int>& owner);
/// Collective: rank `root`'s `bytes` on every rank.
void broadcast_from(int root, std::string& bytes);
/// Collective: rank 0's value on every rank (a clock reading that must be agreed on).
double root_value(double v);
/// Collective: true on every rank if `flag` is true on any.
bool any_rank(bool flag);
/// Seconds spent in this process's collectives so far (communication cost), and how many there were.
double rank_comm_seconds();
long rank_comm_calls();

}  // namespace edwards
