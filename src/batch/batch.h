#pragma once
// Batches of independent, deterministic jobs (an evaluation's scene x seed runs, a learning
// experiment's arm x seed runs) on this machine's threads or, when mpirun or srun started the
// process, on MPI ranks. Rank 0 hands the jobs out one at a time, in the order given (longest
// expected first, so the slowest does not start last), to its own threads and to every other
// rank's, and receives every result. A job's result is the job's alone: the same whatever the
// number of ranks and threads and the order in which jobs finish.
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mbl::batch {

/// This process's place in the batch.
struct Place {
  int rank = 0;
  int ranks = 1;
};

/// True when an MPI launcher (mpirun, srun) started this process.
bool LaunchedByMpi();
/// Rank 0 of 1, unless launched by MPI: then MPI is initialised on the first call (and finalised
/// at exit) and this is the process's rank. Throws std::runtime_error when launched by MPI but
/// built without it (every rank would run the whole batch).
Place ThisProcess();

/// A finished job, as rank 0 receives it.
struct Finished {
  size_t job = 0;
  nlohmann::json result;
  int rank = 0;
  int pid = 0;
  double wall_s = 0;  ///< the job's own run time
};

struct Hooks {
  /// Runs one job (on any rank, on any of its threads); deterministic in `job`.
  std::function<nlohmann::json(size_t job)> run;
  /// Rank 0, when a job is handed out (one call at a time).
  std::function<void(size_t job, int rank, int pid)> started;
  /// Rank 0, as each job finishes (one call at a time, in the order they finish).
  std::function<void(const Finished&)> finished;
  /// "scene maze2, seed 3": for messages.
  std::function<std::string(size_t job)> describe;
  /// Said after the list of unfinished jobs when the batch is interrupted (e.g. where the
  /// finished ones are and how to resume).
  std::string on_interrupt;
};

/// What the schedule cost.
struct Stats {
  int ranks = 1;
  int threads = 1;  ///< per rank
  /// Per job: the time from a worker's asking for its next job (with the last one's result) to
  /// having it, s: the scheduling overhead.
  std::vector<double> wait_s;
  /// Per report from another rank: rank 0's time to take its result and answer it, s (what
  /// bounds how many ranks one rank 0 can serve).
  std::vector<double> handle_s;
};

/// Ends MPI, if this process started it: MPI_Finalize after `exit_code` 0, else MPI_Abort (a
/// failed rank takes the others with it rather than leave them waiting). Call before exiting.
void Shutdown(int exit_code);

/// Runs `jobs` (job numbers, in the order to hand them out) with `threads` threads per rank.
/// Rank 0 returns when every job has finished; the other ranks when rank 0 has no more for them.
/// A job that throws: no further jobs are handed out, the running ones finish, then rank 0
/// throws std::runtime_error naming the job. SIGINT or SIGTERM on rank 0 (mpirun sends SIGTERM
/// when another rank dies): it names the jobs that had not finished, says `on_interrupt`, and
/// exits with 128 + the signal.
Stats Run(const std::vector<size_t>& jobs, int threads, const Hooks& hooks);

/// Mean, median, 95th percentile and maximum of `v` in ms, as "0.06 / 0.05 / 0.09 / 0.30 ms".
std::string DescribeWaits(std::vector<double> v);

}  // namespace mbl::batch
