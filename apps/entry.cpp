#include "entry.hpp"
#include "shakedem/base/version.hpp"

#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.hpp"
#include "option_errors.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/point_pool.hpp"

namespace shakedem::cli {

namespace {
// One line on stderr; under mpirun from rank 0 only (every rank meets the same bad input).
void say(const std::string& line) {
  if (!is_cluster_worker()) fmt::print(stderr, "shakedem: {}\n", line);
}
}  // namespace

int run_program(int argc, const char* const* argv, const std::atomic<bool>& interrupted, int (*interrupted_code)(),
                void (*after_parse)()) {
  CLI::App app{"shakedem: discrete element laboratory for vibrated granular matter (SI units throughout)"};
  app.set_version_flag("--version", std::string(version_number()) + " (" + git_describe() + ")");
  app.require_subcommand(1);
  Commands commands(app, interrupted);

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
    say(e.what());
    return interrupted.load() ? interrupted_code() : 4;  // Ctrl-C while drawing stops gnuplot too
  } catch (const Cancelled&) {
    say("interrupted");
    return interrupted_code();
  } catch (const std::exception& e) {
    say(fmt::format("internal error: {}", e.what()));
    return 1;
  }
}

}  // namespace shakedem::cli
