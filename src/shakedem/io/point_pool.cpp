#include "shakedem/io/point_pool.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"
#include "shakedem/experiment/column/onset.hpp"  // Cancelled

#ifdef SHAKEDEM_WITH_MPI
#include <mpi.h>
#endif

namespace shakedem {

namespace {

ClusterInfo g_cluster;
[[maybe_unused]] bool g_mpi_started = false;

// What the threads of one process share: the points to hand out, the results' lock,
// the first failure.
struct Shared {
  Shared(const std::vector<std::size_t>& o, const std::atomic<bool>& c,
         const std::function<std::string(std::size_t)>& comp,
         const std::function<void(std::size_t, const std::string&)>& st)
      : order(o), cancel(c), compute(comp), store(st) {}
  const std::vector<std::size_t>& order;
  const std::atomic<bool>& cancel;
  const std::function<std::string(std::size_t)>& compute;
  const std::function<void(std::size_t, const std::string&)>& store;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};  // a failure: hand out nothing more
  std::mutex mu;
  std::exception_ptr failure;
  bool unfinished = false;
  std::size_t computed = 0;

  void fail(std::exception_ptr e) {  // under mu
    if (!failure) failure = e;
    stop = true;
  }
  // The next point's slot in `order`; order.size() once there is none, or after a failure or Ctrl-C.
  std::size_t take() {
    if (stop.load() || cancel.load()) return order.size();
    return std::min(next.fetch_add(1), order.size());
  }
  void keep(std::size_t k, const std::string& text) {
    std::lock_guard lock(mu);
    store(k, text);
    ++computed;
  }
  // One thread: take, compute, store, until nothing is left.
  void work() {
    for (std::size_t slot = take(); slot < order.size(); slot = take()) {
      try {
        keep(order[slot], compute(order[slot]));
      } catch (const Cancelled&) {
        std::lock_guard lock(mu);
        unfinished = true;
        return;
      } catch (...) {
        std::lock_guard lock(mu);
        fail(std::current_exception());
        return;
      }
    }
  }
  PoolOutcome finish() {
    if (failure) std::rethrow_exception(failure);
    return {computed, unfinished || computed < order.size()};
  }
};

// Threads only: every point on this process.
PoolOutcome run_local(Shared& sh, int threads) {
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(1, sh.order.size()))));
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t) pool.emplace_back([&sh] { sh.work(); });
  for (std::thread& t : pool) t.join();
  return sh.finish();
}

#ifdef SHAKEDEM_WITH_MPI
// The kinds of error that cross ranks, by exit code.
enum ErrorKind : char { kInternal = 1, kParameter = 2, kSimulation = 3, kOutput = 4 };

[[noreturn]] void rethrow_as(char kind, const std::string& what) {
  switch (kind) {
    case kParameter: throw ParameterError(what);
    case kSimulation: throw SimulationError(what);
    case kOutput: throw OutputError(what);
    default: throw std::runtime_error(what);
  }
}

// The kind and message of the exception being handled (nullptr: not one of ours).
std::pair<char, std::string> classify(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const ParameterError& x) {
    return {kParameter, x.what()};
  } catch (const SimulationError& x) {
    return {kSimulation, x.what()};
  } catch (const OutputError& x) {
    return {kOutput, x.what()};
  } catch (const std::exception& x) {
    return {kInternal, x.what()};
  } catch (...) {
    return {kInternal, "unknown error"};
  }
}

// The messages between rank 0 and the others.
enum Tag : int {
  kRequest = 1,    // worker -> 0: a point, please (empty)
  kAssign = 2,     // 0 -> worker: int64 point index, or -1: no more
  kResult = 3,     // worker -> 0: int64 index, then the text
  kFailed = 4,     // worker -> 0: int64 index, char kind, then the message
  kCancelled = 5,  // worker -> 0: int64 index (that point was cut off)
  kBye = 6,        // worker -> 0: this rank has finished (empty)
};

std::mutex g_mpi_mutex;  // MPI_THREAD_SERIALIZED: one MPI call at a time per process
bool g_bye_sent = false;
bool g_serialized = true;  // MPI calls from any thread, one at a time
int g_byes = 0;  // rank 0: workers that have finished

void send_bytes(const std::string& bytes, int dest, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

std::string with_index(std::int64_t k, const std::string& rest) {
  std::string b(sizeof k, '\0');
  std::memcpy(b.data(), &k, sizeof k);
  return b + rest;
}

std::int64_t index_of(const std::string& b) {
  std::int64_t k = -1;
  if (b.size() >= sizeof k) std::memcpy(&k, b.data(), sizeof k);
  return k;
}

// Rank 0: one message, if one is waiting. Returns false when none was.
struct Message {
  int source = 0, tag = 0;
  std::string bytes;
};
bool poll(Message& m) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  m.source = st.MPI_SOURCE;
  m.tag = st.MPI_TAG;
  m.bytes.assign(static_cast<std::size_t>(count), '\0');
  MPI_Recv(m.bytes.data(), count, MPI_CHAR, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return true;
}

void assign(int dest, std::int64_t k) { MPI_Send(&k, 1, MPI_INT64_T, dest, kAssign, MPI_COMM_WORLD); }

void idle() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

// Rank 0: hand out `order` to its own threads and to the other ranks, store the results.
PoolOutcome run_root(Shared& sh, int threads) {
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back([&sh] { sh.work(); });
  // This thread serves the other ranks until each has said it has finished.
  Message m;
  while (g_byes < g_cluster.size - 1) {
    if (!poll(m)) {
      idle();
      continue;
    }
    try {
      switch (m.tag) {
        case kRequest: {
          const std::size_t slot = sh.take();
          assign(m.source, slot < sh.order.size() ? static_cast<std::int64_t>(sh.order[slot]) : -1);
          break;
        }
        case kResult: sh.keep(static_cast<std::size_t>(index_of(m.bytes)), m.bytes.substr(sizeof(std::int64_t))); break;
        case kFailed: {
          const std::size_t at = sizeof(std::int64_t);
          const char kind = m.bytes.size() > at ? m.bytes[at] : static_cast<char>(kInternal);
          try {
            rethrow_as(kind, m.bytes.size() > at + 1 ? m.bytes.substr(at + 1) : "");
          } catch (...) {
            std::lock_guard lock(sh.mu);
            sh.fail(std::current_exception());
          }
          break;
        }
        case kCancelled: {
          std::lock_guard lock(sh.mu);
          sh.unfinished = true;
          break;
        }
        case kBye: ++g_byes; break;
        default: break;
      }
    } catch (...) {  // store failed (e.g. the disk is full): keep serving, rethrow at the end
      std::lock_guard lock(sh.mu);
      sh.fail(std::current_exception());
    }
  }
  for (std::thread& t : pool) t.join();
  return sh.finish();
}

// Another rank: ask for points, compute them, send the results, until told there are no more.
PoolOutcome run_worker(int threads, const std::function<std::string(std::size_t)>& compute) {
  auto loop = [&] {
    for (;;) {
      std::int64_t k = -1;
      {
        std::lock_guard lock(g_mpi_mutex);
        MPI_Send(nullptr, 0, MPI_CHAR, 0, kRequest, MPI_COMM_WORLD);
        MPI_Recv(&k, 1, MPI_INT64_T, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      }
      if (k < 0) return;
      std::string reply;
      int tag = kResult;
      try {
        reply = with_index(k, compute(static_cast<std::size_t>(k)));
      } catch (const Cancelled&) {
        reply = with_index(k, "");
        tag = kCancelled;
      } catch (...) {
        const auto [kind, what] = classify(std::current_exception());
        reply = with_index(k, std::string(1, kind) + what);
        tag = kFailed;
      }
      std::lock_guard lock(g_mpi_mutex);
      send_bytes(reply, 0, tag);
    }
  };
  if (g_serialized) {
    std::vector<std::thread> pool;
    for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(loop);
    for (std::thread& t : pool) t.join();
  } else {
    loop();
  }
  std::lock_guard lock(g_mpi_mutex);
  if (!g_bye_sent) MPI_Send(nullptr, 0, MPI_CHAR, 0, kBye, MPI_COMM_WORLD), g_bye_sent = true;
  return {};
}
#endif

}  // namespace

const ClusterInfo& cluster() { return g_cluster; }

int default_threads() {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, g_cluster.local_size));
}

ClusterSession::ClusterSession([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#ifdef SHAKEDEM_WITH_MPI
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  g_mpi_started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_cluster.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_cluster.size);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &g_cluster.local_size);
  MPI_Comm_free(&local);
  // Without MPI_THREAD_SERIALIZED a worker rank asks and computes on its main thread only.
  g_serialized = provided >= MPI_THREAD_SERIALIZED;
#endif
}

ClusterSession::~ClusterSession() {
#ifdef SHAKEDEM_WITH_MPI
  if (!g_mpi_started) return;
  if (g_cluster.rank == 0) {
    // Release the ranks still asking (rank 0 may have stopped before or after handing out).
    Message m;
    while (g_byes < g_cluster.size - 1) {
      if (!poll(m)) {
        idle();
        continue;
      }
      if (m.tag == kRequest) assign(m.source, -1);
      if (m.tag == kBye) ++g_byes;
    }
  } else if (!g_bye_sent) {
    MPI_Send(nullptr, 0, MPI_CHAR, 0, kBye, MPI_COMM_WORLD);
    g_bye_sent = true;
  }
  MPI_Finalize();
#endif
}

PoolOutcome run_points(const std::vector<std::size_t>& order, int threads, const std::atomic<bool>& cancel,
                       const std::function<std::string(std::size_t)>& compute,
                       const std::function<void(std::size_t, const std::string&)>& store) {
  const bool by_machine = threads <= 0;
  if (by_machine) threads = default_threads();
#ifdef SHAKEDEM_WITH_MPI
  if (g_cluster.size > 1 && g_cluster.rank > 0) return run_worker(threads, compute);
#endif
  Shared sh(order, cancel, compute, store);
#ifdef SHAKEDEM_WITH_MPI
  if (g_cluster.size > 1) {
    // What the run uses, once: every rank takes --jobs, or its machine's cores over its ranks there.
    const int rank_threads = g_serialized ? std::max(1, threads) : 1;
    fmt::print(stderr, "shakedem: MPI: {} points on {} ranks ({} on this machine), {} thread{} per rank{}\n",
               order.size(), g_cluster.size, g_cluster.local_size, rank_threads, rank_threads == 1 ? "" : "s",
               !g_serialized  ? " (MPI without MPI_THREAD_SERIALIZED: one on the other ranks)"
               : by_machine ? fmt::format(" (this machine's {} cores over its {} ranks)",
                                          std::max(1u, std::thread::hardware_concurrency()), g_cluster.local_size)
                            : std::string(" (--jobs)"));
    return run_root(sh, threads);
  }
#endif
  return run_local(sh, threads);
}

}  // namespace shakedem
