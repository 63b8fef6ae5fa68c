// shakedem: the command-line program. One subcommand per job; every option has
// its unit in its help text. Bad input: one line naming the option or key, the
// value, its unit and what is allowed, exit code 2, and no partial output.
// The exit codes are listed in apps/entry.hpp and the README.
#include <atomic>
#include <csignal>

#include "entry.hpp"
#include "shakedem/io/point_pool.hpp"

namespace {
std::atomic<bool> g_interrupted{false};
volatile std::sig_atomic_t g_signal = 0;
// SIGINT (Ctrl-C), SIGTERM (kill, a batch system's time limit) and SIGHUP (the
// terminal or ssh session closed; handled as SIGTERM): the run stops at its next
// check, keeps what finished and writes its checkpoint.
extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_interrupted.store(true);
  std::signal(sig, SIG_DFL);  // a second one ends the program at once
}
// 130 for SIGINT, 143 for SIGTERM and SIGHUP (128 + SIGTERM, as shells report it).
int interrupted_code() { return g_signal == SIGTERM || g_signal == SIGHUP ? 143 : 130; }
}  // namespace

int main(int argc, char** argv) {
  // Under mpirun or srun: MPI for the whole run (io/point_pool.hpp); otherwise nothing.
  shakedem::ClusterSession cluster(argc, argv);
  // The signals are caught once the command line is parsed (--help exits before).
  return shakedem::cli::run_program(argc, argv, g_interrupted, interrupted_code, [] {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGHUP, on_signal);
  });
}
