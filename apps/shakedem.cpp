// shakedem: the command-line program. One subcommand per job; every option has
// its unit in its help text. Bad input: one line naming the option or key, the
// value, its unit and what is allowed, exit code 2, and no partial output.
// Exit codes: 0 done, 1 internal error, 2 bad input, 3 the simulation stopped
// (NaN, runaway overlap), 4 an external program (gnuplot) is missing or
// failed (the tables are kept), 130 / 143 interrupted by SIGINT / SIGTERM
// (finished results are kept).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/io/gnuplot.hpp"

namespace {
std::atomic<bool> g_interrupted{false};
volatile std::sig_atomic_t g_signal = 0;
// SIGINT (Ctrl-C) and SIGTERM (kill, a batch system's time limit): the run
// stops at its next check, keeps what finished and writes its checkpoint.
extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_interrupted.store(true);
  std::signal(sig, SIG_DFL);  // a second one ends the program at once
}
// 130 for SIGINT, 143 for SIGTERM (128 + the signal, as shells report it).
int interrupted_code() { return g_signal == SIGTERM ? 143 : 130; }
}  // namespace

int main(int argc, char** argv) {
  using namespace shakedem;
  CLI::App app{"shakedem: discrete element laboratory for vibrated granular matter (SI units throughout)"};
  app.set_version_flag("--version", std::string(SHAKEDEM_VERSION) + " (" + SHAKEDEM_GIT_DESCRIBE + ")");
  app.require_subcommand(1);
  cli::Commands commands(app, g_interrupted);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "shakedem: {}\n", e.what());
    return 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const int code = commands.run();
    return code == 130 ? interrupted_code() : code;
  } catch (const ParameterError& e) {
    fmt::print(stderr, "shakedem: {}\n", e.what());
    return 2;
  } catch (const SimulationError& e) {
    fmt::print(stderr, "shakedem: simulation stopped: {}\n", e.what());
    return 3;
  } catch (const ToolError& e) {
    fmt::print(stderr, "shakedem: {}\n", e.what());
    return g_interrupted.load() ? interrupted_code() : 4;  // Ctrl-C while drawing stops gnuplot too
  } catch (const Cancelled&) {
    fmt::print(stderr, "shakedem: interrupted\n");
    return interrupted_code();
  } catch (const std::exception& e) {
    fmt::print(stderr, "shakedem: internal error: {}\n", e.what());
    return 1;
  }
}
