#include "ehs/io/mpi_batch.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "ehs/io/parallel.hpp"

#ifdef EHS_HAVE_MPI
#include <mpi.h>
#endif

namespace ehs::io::mpi {

namespace {

bool g_initialised = false;
int g_rank = 0;
int g_size = 1;

// The one-process batch: a thread pool, consume serialised.
void distribute_local(std::size_t first, std::size_t n, unsigned threads,
                      const std::function<std::string(std::size_t)>& compute,
                      const std::function<void(std::size_t, std::string&&)>& consume) {
  std::mutex mutex;
  parallel_for(n - first, threads, [&](std::size_t k) {
    std::string r = compute(first + k);
    const std::lock_guard<std::mutex> lock(mutex);
    consume(first + k, std::move(r));
  });
}

}  // namespace

bool built_with_mpi() noexcept {
#ifdef EHS_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool launched_across_ranks() noexcept {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS"}) {
    const char* v = std::getenv(var);
    if (v != nullptr && std::atoi(v) > 1) {
      // Under Slurm, SLURM_NTASKS alone is the allocation, not a launch: srun sets PMI_SIZE.
      if (std::strcmp(var, "SLURM_NTASKS") == 0 && std::getenv("SLURM_STEP_ID") == nullptr) continue;
      return true;
    }
  }
  return false;
}

bool init(int& argc, char**& argv, std::string& why) {
  if (!launched_across_ranks()) return true;
#ifdef EHS_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  g_initialised = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  if (provided < MPI_THREAD_FUNNELED) {
    why = "the MPI library does not support threads (MPI_THREAD_FUNNELED)";
    return false;
  }
  return true;
#else
  (void)argc;
  (void)argv;
  why = "this ehsctl was built without MPI, so it cannot run across the ranks mpirun started; install Debian's "
        "libopenmpi-dev and openmpi-bin (bash scripts/install-deps.sh) and rebuild (scripts/build.sh; CMake finds "
        "MPI and turns EHS_MPI on), or run ehsctl without mpirun";
  return false;
#endif
}

void finalize() {
#ifdef EHS_HAVE_MPI
  if (g_initialised) MPI_Finalize();
  g_initialised = false;
#endif
}

void abort(int code) {
#ifdef EHS_HAVE_MPI
  if (g_initialised) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  (void)code;
}

bool active() noexcept { return g_initialised && g_size > 1; }
int rank() noexcept { return g_rank; }
int size() noexcept { return g_size; }

#ifdef EHS_HAVE_MPI
namespace {

enum Tag : int { kRequest = 1, kAssign = 2, kResults = 3, kError = 4 };

void append_u64(std::string& buf, std::uint64_t v) { buf.append(reinterpret_cast<const char*>(&v), sizeof v); }
std::uint64_t read_u64(const char* p) {
  std::uint64_t v = 0;
  std::memcpy(&v, p, sizeof v);
  return v;
}

void send(const std::string& bytes, int dest, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

// A rank other than 0: asks for chunks, computes them on its threads, sends the results back.
void worker(unsigned threads, const std::function<std::string(std::size_t)>& compute) {
  const unsigned k = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads;
  std::string request;
  append_u64(request, k);
  send(request, 0, kRequest);
  for (;;) {
    std::uint64_t assign[2] = {0, 0};
    MPI_Recv(assign, 2 * static_cast<int>(sizeof(std::uint64_t)), MPI_BYTE, 0, kAssign, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (assign[1] == 0) return;
    // The next chunk is asked for before this one is computed, so that its answer is waiting
    // when the threads are free: no rank idles on a round trip.
    send(request, 0, kRequest);
    std::vector<std::string> out(assign[1]);
    try {
      parallel_for(assign[1], k, [&](std::size_t j) { out[j] = compute(assign[0] + j); });
    } catch (const std::exception& e) {
      send(e.what(), 0, kError);
      // The request already sent is answered; take the answer so that nothing is left in flight.
      MPI_Recv(assign, 2 * static_cast<int>(sizeof(std::uint64_t)), MPI_BYTE, 0, kAssign, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      return;
    }
    std::string packed;
    for (std::size_t j = 0; j < out.size(); ++j) {
      append_u64(packed, assign[0] + j);
      append_u64(packed, out[j].size());
      packed.append(out[j]);
    }
    send(packed, 0, kResults);
  }
}

// Rank 0: computes on its own threads and serves the other ranks from the same dispenser.
void coordinator(std::size_t first, std::size_t n, unsigned threads,
                 const std::function<std::string(std::size_t)>& compute,
                 const std::function<void(std::size_t, std::string&&)>& consume) {
  std::atomic<std::size_t> next{first};
  std::mutex mutex;  // consume, and the first error
  std::exception_ptr first_error;
  const unsigned k = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads;
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < k; ++t) {
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < n; i = next++) {
        try {
          std::string r = compute(i);
          const std::lock_guard<std::mutex> lock(mutex);
          consume(i, std::move(r));
        } catch (...) {
          const std::lock_guard<std::mutex> lock(mutex);
          if (!first_error) first_error = std::current_exception();
          next = n;
        }
      }
    });
  }
  // A rank is done when it has been answered "nothing left"; the results of chunks handed out
  // may still be on their way then, so the loop also waits for every chunk's results.
  int workers = g_size - 1;
  std::size_t chunks_out = 0;
  std::size_t chunks_in = 0;
  std::string buf;
  while (workers > 0 || chunks_in < chunks_out) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag == 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    buf.resize(static_cast<std::size_t>(count));
    MPI_Recv(buf.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (status.MPI_TAG == kRequest) {
      const std::uint64_t want = read_u64(buf.data());
      const std::size_t start = next.fetch_add(want);
      std::uint64_t assign[2] = {start, start < n ? std::min<std::uint64_t>(want, n - start) : 0};
      if (assign[1] == 0) {
        --workers;
      } else {
        ++chunks_out;
      }
      MPI_Send(assign, 2 * static_cast<int>(sizeof(std::uint64_t)), MPI_BYTE, status.MPI_SOURCE, kAssign,
               MPI_COMM_WORLD);
    } else if (status.MPI_TAG == kResults) {
      ++chunks_in;
      std::size_t at = 0;
      const std::lock_guard<std::mutex> lock(mutex);
      while (at < buf.size()) {
        const std::size_t index = read_u64(buf.data() + at);
        const std::size_t len = read_u64(buf.data() + at + 8);
        consume(index, buf.substr(at + 16, len));
        at += 16 + len;
      }
    } else if (status.MPI_TAG == kError) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!first_error) {
        first_error = std::make_exception_ptr(
            std::runtime_error("rank " + std::to_string(status.MPI_SOURCE) + ": " + buf));
      }
      next = n;
      ++chunks_in;  // the failed chunk's results will not come; its rank's next request is answered
    }
  }
  for (auto& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace
#endif

void broadcast(std::string& bytes) {
#ifdef EHS_HAVE_MPI
  if (!active()) return;
  std::uint64_t size = bytes.size();
  MPI_Bcast(&size, static_cast<int>(sizeof size), MPI_BYTE, 0, MPI_COMM_WORLD);
  bytes.resize(size);
  MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
#else
  (void)bytes;
#endif
}

void distribute(std::size_t first, std::size_t n, unsigned threads,
                const std::function<std::string(std::size_t)>& compute,
                const std::function<void(std::size_t, std::string&&)>& consume) {
#ifdef EHS_HAVE_MPI
  if (active()) {
    if (g_rank == 0) {
      coordinator(first, n, threads, compute, consume);
    } else {
      worker(threads, compute);
    }
    return;
  }
#endif
  distribute_local(first, n, threads, compute, consume);
}

}  // namespace ehs::io::mpi
