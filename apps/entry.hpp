// The program's work after the signals are set: parse the command line, run
// the subcommand, map what went wrong to the exit code (README: exit codes).
// Shared by apps/shakedem.cpp and the command-line fuzz target.
#pragma once

#include <atomic>

namespace shakedem::cli {

// Exit codes: 0 done, 1 internal error, 2 bad input, 3 the simulation stopped
// (NaN, runaway overlap), 4 an external program (gnuplot) is missing or
// failed (the tables are kept), interrupted_code() (130 / 143) when
// `interrupted` was set by SIGINT / SIGTERM or SIGHUP (finished results are kept).
// after_parse: called once the command line is parsed (the program sets its
// signal handlers there, so --help and parse errors exit as before).
int run_program(int argc, const char* const* argv, const std::atomic<bool>& interrupted, int (*interrupted_code)(),
                void (*after_parse)() = nullptr);

}  // namespace shakedem::cli
