#include "shakedem/io/gnuplot.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"
#include "shakedem/base/escape.hpp"

extern char** environ;

namespace shakedem {

namespace {

std::atomic<const std::atomic<bool>*> g_interrupted{nullptr};

struct SpawnResult {
  bool started = false;
  int error = 0;  // errno when it did not start
  int status = -1;
  std::string output;  // stdout and stderr together
  bool timed_out = false;
  bool interrupted = false;  // a signal to us ended the wait
};

// PATH's absolute entries: a relative one (".", an empty entry, "plots") would be
// resolved in the folder gnuplot runs in, the result folder, where anything may lie.
std::vector<std::string> absolute_path_entries() {
  std::vector<std::string> out;
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "";
  std::size_t from = 0;
  for (;;) {
    const std::size_t at = path.find(':', from);
    const std::string entry = path.substr(from, at == std::string::npos ? std::string::npos : at - from);
    if (entry.starts_with('/')) out.push_back(entry);
    if (at == std::string::npos) break;
    from = at + 1;
  }
  return out;
}

// The child's environment: ours with PATH holding only its absolute entries (what
// gnuplot starts, and what that starts, is never looked up in the result folder).
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e)
    if (!std::string_view(*e).starts_with("PATH=")) env.emplace_back(*e);
  std::string path = "PATH=";
  for (const std::string& entry : absolute_path_entries()) path += (path.size() > 5 ? ":" : "") + entry;
  env.push_back(path);
  return env;
}

// The program at an absolute path: `program` itself if absolute, else the first
// executable regular file of that name in PATH's absolute entries; "" if none.
std::string resolve_program(const std::string& program) {
  const auto runnable = [](const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if (program.starts_with('/')) return runnable(program) ? program : "";
  if (program.empty() || program.find('/') != std::string::npos) return "";
  for (const std::string& dir : absolute_path_entries()) {
    const std::string candidate = dir + (dir.ends_with('/') ? "" : "/") + program;
    if (runnable(candidate)) return candidate;
  }
  return "";
}

// Runs argv (argv[0] an absolute path) in its own process group, so that a timeout
// or an interrupt (a signal that ends our wait for it) stops it with everything it
// started.
SpawnResult spawn_and_wait(const std::vector<std::string>& argv, const std::filesystem::path* workdir,
                           double timeout_s) {
  SpawnResult r;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    r.error = errno;
    return r;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  if (workdir) posix_spawn_file_actions_addchdir_np(&actions, workdir->c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);  // its own group, led by itself
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_text = child_environment();
  std::vector<char*> env;
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, &attr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    r.error = rc;
    return r;
  }
  const auto stop = [&] {  // the group while its leader is not reaped: its id cannot be reused yet
    if (::kill(-pid, SIGKILL) != 0) ::kill(pid, SIGKILL);
  };
  // Its output until every process of it closes the pipe, or the deadline: then they are killed.
  char buf[4096];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    pollfd p{fds[0], POLLIN, 0};
    const int ready = left > 0 ? poll(&p, 1, static_cast<int>(std::min(left * 1000.0 + 1.0, 60000.0))) : 0;
    if (ready < 0 && errno == EINTR) {
      // A signal: if it interrupts the program (Ctrl-C, SIGTERM, SIGHUP), gnuplot, in
      // its own group, did not get the terminal's; it stops with us.
      const std::atomic<bool>* flag = g_interrupted.load();
      if (flag && flag->load()) {
        stop();
        r.interrupted = true;
        break;
      }
      continue;
    }
    if (ready == 0 && left <= 0) {
      stop();
      r.timed_out = true;
      break;
    }
    if (ready <= 0) continue;
    const ssize_t k = read(fds[0], buf, sizeof buf);
    if (k > 0) r.output.append(buf, static_cast<std::size_t>(k));
    else if (k == 0 || errno != EINTR) break;
  }
  close(fds[0]);
  while (waitpid(pid, &r.status, 0) < 0 && errno == EINTR) {
  }
  // A program that could not be executed is exit code 127 of the child.
  if (WIFEXITED(r.status) && WEXITSTATUS(r.status) == 127 && r.output.empty()) {
    r.error = ENOENT;
    return r;
  }
  r.started = true;
  return r;
}

// How a finished gnuplot ended, for a message.
std::string ending(int status) {
  if (WIFSIGNALED(status))
    return fmt::format("killed by signal {} ({})", WTERMSIG(status), sigabbrev_np(WTERMSIG(status)) ? sigabbrev_np(WTERMSIG(status)) : "?");
  return fmt::format("exit code {}", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

std::string missing_message() {
  return fmt::format(
      "gnuplot ({}) not found: install it (Debian: apt-get install gnuplot-nox; `make run` does) or set "
      "SHAKEDEM_GNUPLOT to its path (a name is looked up in PATH's absolute folders only)",
      escape::message(gnuplot_program()));
}

}  // namespace

void set_gnuplot_interrupt(const std::atomic<bool>* flag) { g_interrupted.store(flag); }

std::string gnuplot_program() {
  const char* env = std::getenv("SHAKEDEM_GNUPLOT");
  if (!env || !*env) return "gnuplot";
  const std::string p(env);
  if (p.find('/') != std::string::npos && p.front() != '/')
    throw ParameterError(fmt::format(
        "SHAKEDEM_GNUPLOT = {}: must be an absolute path or a program name found in PATH (a relative path would "
        "be looked up in the result folder)",
        escaped(p)));
  return p;
}

double gnuplot_timeout_s() {
  const char* env = std::getenv("SHAKEDEM_GNUPLOT_TIMEOUT");
  if (!env || !*env) return 120.0;
  char* end = nullptr;
  const double t = std::strtod(env, &end);
  if (*end != '\0' || !(t > 0.0 && t <= 86400.0))
    throw ParameterError(fmt::format("SHAKEDEM_GNUPLOT_TIMEOUT = {}: must be a number of seconds in (0, 86400]",
                                     escaped(env)));
  return t;
}

namespace {
std::atomic<FigureStyle> current_style{FigureStyle::screen};
}  // namespace

FigureStyle figure_style_from(const std::string& option, const std::string& value) {
  if (value == "screen") return FigureStyle::screen;
  if (value == "paper") return FigureStyle::paper;
  throw ParameterError(fmt::format("{} = \"{}\": not a figure style; allowed: screen (the default: 1000-1200 px wide), "
                                   "paper (one column, 8.6 cm wide: PNG 1016 px at 300 dpi, SVG 325 px; 8 pt fonts)",
                                   option, escaped(value)));
}

const char* keyword(FigureStyle style) { return style == FigureStyle::paper ? "paper" : "screen"; }

void set_figure_style(FigureStyle style) { current_style.store(style); }

FigureStyle figure_style() { return current_style.load(); }

void run_gnuplot(const std::filesystem::path& workdir, const std::string& prelude, const std::filesystem::path& script,
                 const std::vector<std::string>& args) {
  const std::string program = resolve_program(gnuplot_program());
  if (program.empty()) throw ToolError(missing_message());
  std::vector<std::string> argv{program, "-e", fmt::format("style='{}'", keyword(figure_style()))};
  if (!prelude.empty()) argv.back().append(";").append(prelude);
  argv.push_back("-c");
  argv.push_back(script.string());
  argv.insert(argv.end(), args.begin(), args.end());
  const double timeout = gnuplot_timeout_s();
  const SpawnResult r = spawn_and_wait(argv, &workdir, timeout);
  if (r.timed_out)
    throw ToolError(fmt::format("gnuplot ({}) did not finish {} in {:g} s and was stopped (SHAKEDEM_GNUPLOT_TIMEOUT)",
                                escape::path(program), escape::path(script), timeout));
  if (r.interrupted) throw ToolError(fmt::format("gnuplot ({}) stopped: interrupted", escape::path(program)));
  if (!r.started) {
    if (r.error == ENOENT) throw ToolError(missing_message());
    throw ToolError(fmt::format("cannot start gnuplot ({}): {}", escape::path(program), std::strerror(r.error)));
  }
  if (!WIFEXITED(r.status) || WEXITSTATUS(r.status) != 0)
    throw ToolError(fmt::format("gnuplot ({}) failed on {} in {} ({}){}{}", escape::path(program), escape::path(script),
                                escape::path(workdir), ending(r.status), r.output.empty() ? "" : ":\n", r.output));
}

}  // namespace shakedem
