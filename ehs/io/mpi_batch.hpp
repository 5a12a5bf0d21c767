#pragma once
/// \file A batch across MPI ranks (Debian's OpenMPI), each with its own threads: `mpirun -np N
/// ehsctl montecarlo ...`. Rank 0 hands out run indices in chunks as ranks ask for them
/// (dynamic load balancing: a saturating or diverging run costs more), runs some itself, and
/// receives every other rank's results; only rank 0 writes, so the outputs are those of a
/// single process. Without mpirun (no launcher in the environment) MPI is never initialised
/// and a batch is the threads of one process, as before.

#include <cstddef>
#include <functional>
#include <string>

namespace ehs::io::mpi {

/// Whether ehsctl was built with MPI.
[[nodiscard]] bool built_with_mpi() noexcept;

/// Whether this process was started by an MPI launcher (mpirun, srun) with more than one
/// rank, going by the launcher's environment.
[[nodiscard]] bool launched_across_ranks() noexcept;

/// Initialises MPI (threads: the main thread alone talks to MPI) when launched across ranks
/// and built with MPI. Returns false, with `why` set, when launched across ranks without MPI
/// built in. Call first thing in main().
[[nodiscard]] bool init(int& argc, char**& argv, std::string& why);
/// MPI_Finalize, when init() initialised it.
void finalize();
/// Ends every rank after a fatal error (MPI_Abort); a no-op when MPI is not running.
void abort(int code);

/// Whether MPI is running with more than one rank.
[[nodiscard]] bool active() noexcept;
[[nodiscard]] int rank() noexcept;
[[nodiscard]] int size() noexcept;

/// Gives every rank rank 0's `bytes` (MPI_Bcast); a no-op on one process.
void broadcast(std::string& bytes);

/// Runs items [first, n): compute(i) on any rank's `threads` threads (0: one per core),
/// consume(i, result) on rank 0 only, for every item exactly once, in any order, from one
/// thread at a time (consume must not call MPI). On one process it is a thread pool. The
/// first exception of compute on any rank is rethrown on rank 0 (and ends the other ranks).
void distribute(std::size_t first, std::size_t n, unsigned threads,
                const std::function<std::string(std::size_t)>& compute,
                const std::function<void(std::size_t, std::string&&)>& consume);

}  // namespace ehs::io::mpi
