#include "shakedem/io/gnuplot.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"

extern char** environ;

namespace shakedem {

namespace {

struct SpawnResult {
  bool started = false;
  int error = 0;  // errno when it did not start
  int status = -1;
  std::string output;  // stdout and stderr together
  bool timed_out = false;
};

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
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    r.error = rc;
    return r;
  }
  // Its output until it closes the pipe, or the deadline: then it is killed.
  char buf[4096];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    pollfd p{fds[0], POLLIN, 0};
    const int ready = left > 0 ? poll(&p, 1, static_cast<int>(std::min(left * 1000.0 + 1.0, 60000.0))) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0 && left <= 0) {
      kill(pid, SIGKILL);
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
  // posix_spawnp reports a missing program as exit code 127 of the child.
  if (WIFEXITED(r.status) && WEXITSTATUS(r.status) == 127 && r.output.empty()) {
    r.error = ENOENT;
    return r;
  }
  r.started = true;
  return r;
}

std::string missing_message() {
  return fmt::format(
      "gnuplot ({}) not found: install it (Debian: apt-get install gnuplot-nox; `make run` does) or set "
      "SHAKEDEM_GNUPLOT to its path",
      gnuplot_program());
}

}  // namespace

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

bool gnuplot_available() {
  const SpawnResult r = spawn_and_wait({gnuplot_program(), "--version"}, nullptr, gnuplot_timeout_s());
  return r.started && WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0;
}

void run_gnuplot(const std::filesystem::path& workdir, const std::string& prelude, const std::filesystem::path& script,
                 const std::vector<std::string>& args) {
  std::vector<std::string> argv{gnuplot_program()};
  if (!prelude.empty()) argv.push_back("-e"), argv.push_back(prelude);
  argv.push_back("-c");
  argv.push_back(script.string());
  argv.insert(argv.end(), args.begin(), args.end());
  const double timeout = gnuplot_timeout_s();
  const SpawnResult r = spawn_and_wait(argv, &workdir, timeout);
  if (r.timed_out)
    throw ToolError(fmt::format("gnuplot ({}) did not finish {} in {:g} s and was stopped (SHAKEDEM_GNUPLOT_TIMEOUT)",
                                gnuplot_program(), script.string(), timeout));
  if (!r.started) {
    if (r.error == ENOENT) throw ToolError(missing_message());
    throw ToolError(fmt::format("cannot start gnuplot ({}): {}", gnuplot_program(), std::strerror(r.error)));
  }
  if (!WIFEXITED(r.status) || WEXITSTATUS(r.status) != 0)
    throw ToolError(fmt::format("gnuplot failed on {} in {}:\n{}", script.string(), workdir.string(), r.output));
}

}  // namespace shakedem
