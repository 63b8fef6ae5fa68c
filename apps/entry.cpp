#include "entry.hpp"
#include "shakedem/base/version.hpp"

#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <system_error>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.hpp"
#include "option_errors.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/base/escape.hpp"
#include "shakedem/base/result_folder.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/point_pool.hpp"

namespace shakedem::cli {

namespace {
// One line on stderr; under mpirun from rank 0 only (every rank meets the same bad input).
// Whatever a message quotes (a path, a value typed) it stays one line: escape::message.
void say(const std::string& line) {
  if (!is_cluster_worker()) fmt::print(stderr, "shakedem: {}\n", escape::message(line));
}
// A tool's failure: its first line, then what the tool printed, each line escaped.
void say_lines(const std::string& text) {
  std::size_t from = 0;
  for (std::size_t at; (at = text.find('\n', from)) != std::string::npos; from = at + 1)
    if (at > from) say(text.substr(from, at - from));
  if (from < text.size() || from == 0) say(text.substr(from));
}
// The program's output reached stdout: everything printed is flushed, and no write
// failed (a full disk, `> /dev/full`).
bool stdout_written() {
  std::cout.flush();
  const bool ok = std::fflush(stdout) == 0 && !std::ferror(stdout) && std::cout.good();
  return ok;
}

int run_parsed(int argc, const char* const* argv, const std::atomic<bool>& interrupted, int (*interrupted_code)(),
               void (*after_parse)());

}  // namespace

int run_program(int argc, const char* const* argv, const std::atomic<bool>& interrupted, int (*interrupted_code)(),
                void (*after_parse)()) {
  forget_magnitude_warnings();  // a process that runs several commands (Python): each its own
  const int code = run_parsed(argc, argv, interrupted, interrupted_code, after_parse);
  // Warnings not yet said: after a refusal (exit 2) its one line stands alone; otherwise said now.
  if (code == 2) forget_magnitude_warnings();
  else say_magnitude_warnings();
  // However the command ended, its folders are free again: no lock file stays.
  close_result_folders();
  unlock_all_folders();
  errno = 0;
  if (stdout_written()) return code;
  say(fmt::format("cannot write the output (stdout){}{}", errno ? ": " : "", errno ? std::strerror(errno) : ""));
  return code == 0 ? 2 : code;
}

namespace {

int run_parsed(int argc, const char* const* argv, const std::atomic<bool>& interrupted, int (*interrupted_code)(),
               void (*after_parse)()) {
  CLI::App app{"shakedem: discrete element laboratory for vibrated granular matter (SI units throughout)"};
  app.set_version_flag("--version", std::string(version_number()) + " (" + git_describe() + ")");
  app.require_subcommand(1);
  Commands commands(app, interrupted);
  // gnuplot stops with an interrupt while this call runs (the flag is the caller's).
  struct GnuplotInterrupt {
    explicit GnuplotInterrupt(const std::atomic<bool>* f) { set_gnuplot_interrupt(f); }
    ~GnuplotInterrupt() { set_gnuplot_interrupt(nullptr); }
  } gnuplot_interrupt(&interrupted);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    say(explain_parse_error(app, e, argc > 1 ? argv[1] : ""));
    return 2;
  }

  if (after_parse) after_parse();
  try {
    const int code = commands.run();
    return code == 130 ? interrupted_code() : code;
  } catch (const ParameterError& e) {
    say(e.what());
    return 2;
  } catch (const OutputError& e) {
    say(e.what());
    return 2;
  } catch (const SimulationError& e) {
    say(fmt::format("simulation stopped: {}", e.what()));
    return 3;
  } catch (const ToolError& e) {
    say_lines(e.what());
    return interrupted.load() ? interrupted_code() : 4;  // Ctrl-C while drawing stops gnuplot too
  } catch (const Cancelled&) {
    say("interrupted");
    return interrupted_code();
  } catch (const std::system_error& e) {
    if (std::ferror(stdout)) return 2;  // a failed write of the output: run_program says so
    say(fmt::format("internal error: {}", e.what()));
    return 1;
  } catch (const std::exception& e) {
    say(fmt::format("internal error: {}", e.what()));
    return 1;
  }
}

}  // namespace

}  // namespace shakedem::cli
