#include "batch/batch.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#ifdef MBL_HAVE_MPI
#include <mpi.h>
#endif

namespace mbl::batch {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

volatile std::sig_atomic_t g_signal = 0;
void OnSignal(int sig) { g_signal = sig; }

// SIGINT and SIGTERM noted (not acted on) for the scope's lifetime.
class SignalScope {
 public:
  SignalScope() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

struct Outcome {
  nlohmann::json result;
  std::string error;  // "" when it ran
  double wall_s = 0;
};

Outcome RunOne(const Hooks& hooks, size_t job) {
  Outcome o;
  const auto t0 = Clock::now();
  try {
    o.result = hooks.run(job);
  } catch (const std::exception& e) {
    o.error = *e.what() ? e.what() : "error";
  } catch (...) {
    o.error = "unknown error";
  }
  o.wall_s = Seconds(Clock::now() - t0);
  return o;
}

#ifdef MBL_HAVE_MPI
constexpr int kTagReport = 1;     // worker -> rank 0: CBOR {thread, pid, [job, result | error, wall_s, wait_s]}
constexpr int kTagAssign = 1000;  // rank 0 -> worker thread t (tag + t): int64 job, -1: no more
constexpr int kMaxReportBytes = 64 << 20;
constexpr int kQueued = 1;  // jobs a remote worker has waiting beside the one it runs
bool g_mpi_initialised = false;
#endif

// Rank 0's side: the queue, what runs where, and the hooks, all under one mutex.
class Dispatcher {
 public:
  Dispatcher(const std::vector<size_t>& jobs, const Hooks& hooks, Place place, int threads)
      : hooks_(hooks), queue_(jobs.begin(), jobs.end()), total_(jobs.size()) {
    remote_ = (place.ranks - 1) * threads;
    stats_.ranks = place.ranks;
    stats_.threads = threads;
  }

  // A worker thread of rank 0.
  void Local() {
    const int pid = static_cast<int>(getpid());
    auto asked = Clock::now();
    for (;;) {
      size_t job = 0;
      {
        const std::lock_guard lock(mutex_);
        if (queue_.empty() || !error_.empty()) return;
        job = Take(0, pid);
        stats_.wait_s.push_back(Seconds(Clock::now() - asked));
      }
      Outcome o = RunOne(hooks_, job);
      asked = Clock::now();
      const std::lock_guard lock(mutex_);
      Finish(job, std::move(o), 0, pid);
      changed_.notify_one();
    }
  }

  // The main thread of rank 0: MPI's messages and signals, until every job has finished.
  Stats Serve(int threads) {
    const SignalScope signals;
    std::vector<std::thread> locals;
    locals.reserve(static_cast<size_t>(threads));
    for (int t = 0; t < threads; ++t) locals.emplace_back([this] { Local(); });
    auto backoff = std::chrono::microseconds(20);
    std::unique_lock lock(mutex_);
    for (;;) {
      if (g_signal) Interrupt(g_signal);
      const bool remote = remote_ > 0 || remote_running_ > 0;
      if (!remote && running_.empty() && (queue_.empty() || !error_.empty())) break;
      bool busy = false;
#ifdef MBL_HAVE_MPI
      if (remote) {
        lock.unlock();
        busy = ServeRemote();
        lock.lock();
      }
#endif
      if (busy) {
        backoff = std::chrono::microseconds(20);
        continue;
      }
      // Without remote ranks nothing needs polling: a local worker's notify wakes this (the
      // timeout only notices signals). With them, MPI is polled, backing off to 1 ms when idle:
      // a remote worker has its next job queued beside it, so this delay is not its wait.
      if (!remote) {
        changed_.wait_for(lock, std::chrono::milliseconds(50));
      } else {
        changed_.wait_for(lock, backoff);
        backoff = std::min(backoff * 2, std::chrono::microseconds(1000));
      }
    }
    lock.unlock();
    for (std::thread& t : locals) t.join();
    if (!error_.empty()) throw std::runtime_error(error_);
    return stats_;
  }

 private:
  // Under mutex_: the next job to `rank`.
  size_t Take(int rank, int pid) {
    const size_t job = queue_.front();
    queue_.pop_front();
    running_[job] = {rank, pid};
    if (rank != 0) ++remote_running_;
    Hook([&] { hooks_.started(job, rank, pid); }, hooks_.started != nullptr);
    return job;
  }

  // Under mutex_: a hook's error (the results log could not be written, a result could not be
  // read) stops the batch as a job's does, rather than end a worker thread.
  template <typename F>
  void Hook(F&& call, bool present) {
    if (!present) return;
    try {
      call();
    } catch (const std::exception& e) {
      if (error_.empty()) error_ = e.what();
    }
  }

  // Under mutex_.
  void Finish(size_t job, Outcome o, int rank, int pid) {
    if (running_.erase(job) && rank != 0) --remote_running_;
    if (!o.error.empty()) {
      if (error_.empty()) error_ = Describe(job) + " failed on rank " + std::to_string(rank) + ": " + o.error;
      return;
    }
    ++finished_;
    Hook([&] { hooks_.finished({job, std::move(o.result), rank, pid, o.wall_s}); }, hooks_.finished != nullptr);
  }

  std::string Describe(size_t job) const {
    return hooks_.describe ? hooks_.describe(job) : "job " + std::to_string(job);
  }

#ifdef MBL_HAVE_MPI
  // Answers every waiting report; true when there was one.
  bool ServeRemote() {
    bool any = false;
    for (;;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &status);
      if (!flag) return any;
      any = true;
      int bytes = 0;
      MPI_Get_count(&status, MPI_BYTE, &bytes);
      const int source = status.MPI_SOURCE;
      std::vector<uint8_t> buffer(static_cast<size_t>(std::clamp(bytes, 0, kMaxReportBytes)));
      if (bytes > kMaxReportBytes || bytes < 0) {
        std::cerr << "error: rank " << source << " sent a report of " << bytes << " bytes (at most " << kMaxReportBytes
                  << ")\n";
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
      MPI_Recv(buffer.data(), bytes, MPI_BYTE, source, kTagReport, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      nlohmann::json report = nlohmann::json::from_cbor(buffer, true, false);
      if (!report.is_object() || !report.contains("thread") || !report["thread"].is_number_integer() ||
          !report.contains("pid")) {
        std::cerr << "error: rank " << source << " sent a malformed report\n";
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
      const int thread = report["thread"].get<int>(), pid = report["pid"].get<int>();
      const std::lock_guard lock(mutex_);
      const auto handling = Clock::now();
      if (report.contains("wait_s")) stats_.wait_s.push_back(report["wait_s"].get<double>());
      if (report.contains("job")) {
        Outcome o;
        o.wall_s = report.value("wall_s", 0.0);
        if (report.contains("error")) {
          o.error = report["error"].get<std::string>();
        } else {
          o.result = std::move(report["result"]);
        }
        Finish(report["job"].get<size_t>(), std::move(o), source, pid);
      }
      // One reply per job wanted: a job, or -1 (no more) once to each worker thread.
      const int wanted = std::clamp(report.value("want", 0), 0, kQueued + 1);
      const std::pair<int, int> worker{source, thread};
      for (int k = 0; k < wanted && !told_.contains(worker); ++k) {
        int64_t next = -1;
        if (!queue_.empty() && error_.empty()) {
          next = static_cast<int64_t>(Take(source, pid));
        } else {
          told_.insert(worker);
          --remote_;
        }
        MPI_Send(&next, 1, MPI_INT64_T, source, kTagAssign + thread, MPI_COMM_WORLD);
      }
      stats_.handle_s.push_back(Seconds(Clock::now() - handling));
    }
  }
#endif

  // Under mutex_: says what had not finished, and exits.
  [[noreturn]] void Interrupt(int signal) {
    std::string text = "error: interrupted (signal " + std::to_string(signal) + "): " + std::to_string(finished_) +
                       " of " + std::to_string(total_) + " jobs finished";
    if (!running_.empty()) {
      text += "; lost (handed out, not finished):";
      for (const auto& [job, where] : running_) {
        text += "\n  " + Describe(job) + " (rank " + std::to_string(where.rank) + ", pid " + std::to_string(where.pid) +
                ")";
      }
    }
    if (!queue_.empty()) text += "\n  and " + std::to_string(queue_.size()) + " not started";
    if (!hooks_.on_interrupt.empty()) text += "\n" + hooks_.on_interrupt;
    std::fprintf(stderr, "%s\n", text.c_str());
    std::fflush(stderr);
    std::_Exit(128 + signal);
  }

  struct Where {
    int rank = 0, pid = 0;
  };
  const Hooks& hooks_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<size_t> queue_;
  std::map<size_t, Where> running_;
  size_t total_ = 0, finished_ = 0;
  int remote_ = 0;                      // remote worker threads not yet told there is no more
  int remote_running_ = 0;              // jobs handed out to remote ranks and not finished
  std::set<std::pair<int, int>> told_;  // (rank, thread) told there is no more
  std::string error_;
  Stats stats_;
};

#ifdef MBL_HAVE_MPI
// A rank other than 0: `threads` workers, asking rank 0 in turn (MPI_THREAD_SERIALIZED). Each
// keeps its next job queued beside the one it runs (it asks for two at first, then for one with
// each result), so that it does not wait for rank 0's poll between jobs.
void Work(const Hooks& hooks, int threads) {
  std::mutex mpi;
  const int pid = static_cast<int>(getpid());
  const auto worker = [&](int thread) {
    std::deque<int64_t> mine;
    bool no_more = false;
    // Sent without waiting for it to be delivered (a blocking send of a few hundred bytes took
    // up to a millisecond over shared memory): the buffer lives until the next send's wait.
    std::vector<uint8_t> sending;
    MPI_Request request = MPI_REQUEST_NULL;
    const auto send = [&](const nlohmann::json& report) {
      MPI_Wait(&request, MPI_STATUS_IGNORE);
      sending = nlohmann::json::to_cbor(report);
      MPI_Isend(sending.data(), static_cast<int>(sending.size()), MPI_BYTE, 0, kTagReport, MPI_COMM_WORLD, &request);
    };
    // Takes the assignments that have arrived; waits for one when there is nothing to run.
    const auto receive = [&] {
      for (;;) {
        int flag = 1;
        if (!mine.empty() || no_more) MPI_Iprobe(0, kTagAssign + thread, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
        if (!flag) return;
        int64_t next = -1;
        MPI_Recv(&next, 1, MPI_INT64_T, 0, kTagAssign + thread, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (next < 0) {
          no_more = true;
        } else {
          mine.push_back(next);
        }
      }
    };
    auto asked = Clock::now();
    {
      const std::lock_guard lock(mpi);
      send({{"thread", thread}, {"pid", pid}, {"want", kQueued + 1}});
    }
    for (;;) {
      {
        const std::lock_guard lock(mpi);
        receive();
      }
      if (mine.empty()) {  // (no_more: receive waits otherwise)
        const std::lock_guard lock(mpi);
        MPI_Wait(&request, MPI_STATUS_IGNORE);
        return;
      }
      const int64_t job = mine.front();
      mine.pop_front();
      const double wait = Seconds(Clock::now() - asked);
      Outcome o = RunOne(hooks, static_cast<size_t>(job));
      asked = Clock::now();
      nlohmann::json report = {{"thread", thread},   {"pid", pid},     {"job", job},
                               {"wall_s", o.wall_s}, {"wait_s", wait}, {"want", no_more ? 0 : 1}};
      if (o.error.empty()) {
        report["result"] = std::move(o.result);
      } else {
        report["error"] = o.error;
      }
      const std::lock_guard lock(mpi);
      send(report);
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(worker, t);
  worker(0);
  for (std::thread& t : workers) t.join();
}
#endif

}  // namespace

bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

Place ThisProcess() {
  if (!LaunchedByMpi()) return {};
#ifdef MBL_HAVE_MPI
  static const Place place = [] {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    g_mpi_initialised = true;
    if (provided < MPI_THREAD_SERIALIZED) {
      std::cerr << "error: this MPI does not allow threads to call it in turn (MPI_THREAD_SERIALIZED)\n";
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
    Place p;
    MPI_Comm_rank(MPI_COMM_WORLD, &p.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &p.ranks);
    return p;
  }();
  return place;
#else
  throw std::runtime_error(
      "started by an MPI launcher (mpirun or srun), but this mbl was built without MPI: every rank would run the "
      "whole batch (install libopenmpi-dev and build again)");
#endif
}

void Shutdown(int exit_code) {
#ifdef MBL_HAVE_MPI
  if (!g_mpi_initialised) return;
  g_mpi_initialised = false;
  // A rank that failed takes the others with it (they may wait for it forever otherwise).
  if (exit_code != 0) MPI_Abort(MPI_COMM_WORLD, exit_code);
  MPI_Finalize();
#else
  (void)exit_code;
#endif
}

Stats Run(const std::vector<size_t>& jobs, int threads, const Hooks& hooks) {
  threads = std::max(threads, 1);
  const Place place = ThisProcess();
  if (place.rank == 0) {
    Dispatcher dispatcher(jobs, hooks, place, threads);
    return dispatcher.Serve(threads);
  }
#ifdef MBL_HAVE_MPI
  Work(hooks, threads);
#endif
  Stats stats;
  stats.ranks = place.ranks;
  stats.threads = threads;
  return stats;
}

std::string DescribeWaits(std::vector<double> v) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
  };
  double sum = 0;
  for (double x : v) sum += x;
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.3f / %.3f / %.3f / %.3f ms", 1e3 * sum / static_cast<double>(v.size()),
                1e3 * at(0.5), 1e3 * at(0.95), 1e3 * v.back());
  return buf;
}

}  // namespace mbl::batch
