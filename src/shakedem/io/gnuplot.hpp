// gnuplot as a subprocess. No shell: the program and its arguments are passed
// as an argument vector (posix_spawn), the working folder is set for the
// child only, and file names never enter gnuplot's command language (the
// scripts read fixed names relative to that folder; values arrive as ARG1..;
// the scripts call no other program).
//
// The program is `gnuplot` on PATH, or $SHAKEDEM_GNUPLOT if set: an absolute
// path or a name looked up in PATH (a relative path would be resolved in the
// result folder, where gnuplot runs: refused, exit 2). PATH's relative entries
// (".", an empty one, "plots") are skipped: the program is started by its
// absolute path, and the child's PATH holds only the absolute entries. It runs
// in its own process group: a gnuplot that has not finished after
// $SHAKEDEM_GNUPLOT_TIMEOUT seconds (default 120) is killed with everything it
// started, and the figures are reported as not drawn (exit 4; the tables are kept).
#pragma once

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace shakedem {

// An external program is missing or failed (exit code 4 in the CLI).
class ToolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The gnuplot program name or path used; a ParameterError for a relative
// SHAKEDEM_GNUPLOT.
std::string gnuplot_program();
// The program's interrupt flag (set by its SIGINT, SIGTERM, SIGHUP handler): a
// gnuplot running when it is set is stopped with its process group.
void set_gnuplot_interrupt(const std::atomic<bool>* flag);
// The longest a gnuplot run may take [s].
double gnuplot_timeout_s();

// The figures' style, shared by every script through plots/style.gp: screen
// (the default: the script's size in pixels) or paper (one column of a
// journal, 8.6 cm wide, 8 pt fonts, thicker lines).
enum class FigureStyle { screen, paper };
// "screen" or "paper"; anything else a ParameterError naming `option`, the value and the allowed ones.
FigureStyle figure_style_from(const std::string& option, const std::string& value);
const char* keyword(FigureStyle style);
// The style of the figures drawn from now on (the commands' --style); run_gnuplot
// passes it to every script as the variable `style`.
void set_figure_style(FigureStyle style);
FigureStyle figure_style();

// Runs `gnuplot -e "style='STYLE'[;PRELUDE]" -c SCRIPT ARGS...` in `workdir`. Throws ToolError
// with gnuplot's messages if it cannot start or exits with an error.
void run_gnuplot(const std::filesystem::path& workdir, const std::string& prelude, const std::filesystem::path& script,
                 const std::vector<std::string>& args);

// The checked-in scripts (plots/*.gp), compiled into the program so that it
// never depends on where it is installed or run from. name: "onset.gp", ...
const std::string& plot_script(const std::string& name);
std::vector<std::string> plot_script_names();

}  // namespace shakedem
