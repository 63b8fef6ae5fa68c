// shakedem._core: what the Python package (python/shakedem/__init__.py) needs
// from C++.
//
// - call(args): one command of the program, in this process (cli::run_program,
//   the code the command line runs), with its stdout and stderr captured and
//   Ctrl-C turned into the program's interrupt: the same checks, messages,
//   exit codes and numbers as `shakedem ARGS...`.
// - Simulation: the engine built from a column or bed scenario, stepped from
//   Python, its state as numpy arrays that follow it. They are mirrors, not
//   the engine's own arrays: Gear-5 writes each step's positions and
//   velocities into spare arrays and swaps them in, so the engine's memory
//   alternates between two buffers. The mirrors are refreshed after every
//   step() call and before each observer call (one copy per call, not per step).
// - default_scenario_toml, check_scenario: the schemas of io/scenario.hpp.
#include <fcntl.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cerrno>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "entry.hpp"
#include "shakedem/base/version.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/base/folder_lock.hpp"
#include "shakedem/base/result_folder.hpp"
#include "shakedem/engine/steps.hpp"
#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/bed/box.hpp"
#include "shakedem/experiment/column/column.hpp"
#include "shakedem/experiment/column/onset.hpp"
#include "shakedem/io/gnuplot.hpp"
#include "shakedem/io/scenario.hpp"

namespace py = pybind11;
using namespace shakedem;

namespace {

// Set by SIGINT while a call runs: the program's interrupt flag.
std::atomic<bool> g_interrupted{false};

// One call at a time: the output capture (file descriptors 1, 2) and the
// SIGINT handler are the process's, and a Simulation is stepped by one thread.
// Taken after the interpreter's lock is released (no lock-order inversion).
std::mutex g_one_call;

extern "C" void on_sigint(int) { g_interrupted.store(true); }

// While alive: SIGINT sets g_interrupted instead of Python's handler (which
// only marks the interpreter, and the interpreter is not running C++ code).
class SigintToFlag {
 public:
  SigintToFlag() {
    g_interrupted.store(false);
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sa.sa_flags = SA_RESTART;  // as std::signal: interrupted system calls go on
    sigemptyset(&sa.sa_mask);
    installed_ = ::sigaction(SIGINT, &sa, &old_) == 0;
  }
  ~SigintToFlag() {
    if (installed_) ::sigaction(SIGINT, &old_, nullptr);
  }
  SigintToFlag(const SigintToFlag&) = delete;
  SigintToFlag& operator=(const SigintToFlag&) = delete;
  bool interrupted() const { return g_interrupted.load(); }

 private:
  struct sigaction old_ {};
  bool installed_ = false;
};

// While alive: file descriptor `fd` (1 or 2) goes to a temporary file; text()
// reads what was written. With `echo`, a thread copies it to where the
// descriptor went before as it comes (progress lines stay live).
class CapturedFd {
 public:
  CapturedFd(int fd, bool echo) : fd_(fd) {
    std::fflush(fd == 1 ? stdout : stderr);
    saved_ = ::dup(fd);
    if (saved_ < 0) throw std::runtime_error("shakedem: cannot capture the output (dup)");
    if (echo) {
      int p[2];
      if (::pipe(p) != 0) throw std::runtime_error("shakedem: cannot capture the output (pipe)");
      ::dup2(p[1], fd);
      ::close(p[1]);
      reader_ = std::thread([this, in = p[0]] {
        char buf[4096];
        for (;;) {
          const ssize_t k = ::read(in, buf, sizeof buf);
          if (k < 0 && errno == EINTR) continue;
          if (k <= 0) break;
          text_.append(buf, static_cast<std::size_t>(k));
          for (ssize_t at = 0; at < k;) {
            const ssize_t w = ::write(saved_, buf + at, static_cast<std::size_t>(k - at));
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) break;
            at += w;
          }
        }
        ::close(in);
      });
    } else {
      file_ = std::tmpfile();
      if (!file_) throw std::runtime_error("shakedem: cannot capture the output (tmpfile)");
      ::dup2(::fileno(file_), fd);
    }
  }
  ~CapturedFd() { restore(); }
  CapturedFd(const CapturedFd&) = delete;
  CapturedFd& operator=(const CapturedFd&) = delete;

  std::string text() {
    restore();
    if (file_) {
      std::rewind(file_);
      char buf[4096];
      std::size_t k;
      while ((k = std::fread(buf, 1, sizeof buf, file_)) > 0) text_.append(buf, k);
      std::fclose(file_);
      file_ = nullptr;
    }
    return text_;
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(fd_ == 1 ? stdout : stderr);
    ::dup2(saved_, fd_);  // closes the pipe's last write end: the reader ends
    if (reader_.joinable()) reader_.join();
    ::close(saved_);
    saved_ = -1;
  }
  int fd_, saved_ = -1;
  std::FILE* file_ = nullptr;
  std::thread reader_;
  std::string text_;
};

int interrupted_code() { return 130; }

// One command of the program: (exit code, stdout, stderr).
py::tuple call(const std::vector<std::string>& args, bool echo_stderr) {
  std::vector<const char*> argv{"shakedem"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  int code = 0;
  std::string out, err;
  {
    py::gil_scoped_release free_python;
    std::lock_guard one(g_one_call);
    SigintToFlag sigint;
    CapturedFd o(1, false), e(2, echo_stderr);
    code = cli::run_program(static_cast<int>(args.size() + 1), argv.data(), g_interrupted, interrupted_code);
    close_result_folders();  // the command is over: its folders are free for the next
    unlock_all_folders();
    out = o.text();
    err = e.text();
  }
  return py::make_tuple(code, out, err);
}

Scenario checked(const std::string& toml) {
  Scenario s = parse_scenario(toml, "scenario");
  use_experiment_defaults(s);
  finalize(s);
  return s;
}

// The engine of a column or bed scenario, stepped from Python.
class PySimulation {
 public:
  // frequency_hz NaN: not given (a bed then takes [bed_run] frequency_hz).
  PySimulation(const std::string& toml, double frequency_hz, const std::string& cache_dir) {
    const Scenario s = checked(toml);
    const bool given = !std::isnan(frequency_hz);
    if (given) require_positive("frequency_hz", frequency_hz, "Hz");
    if (s.experiment == kExperimentColumn) {
      if (!given) throw ParameterError("frequency_hz: required for a column (the drive frequency f [Hz], > 0)");
      const ProtocolRun pr = protocol_run(s.onset, s.amplitude_m, frequency_hz);
      ColumnSpec spec = s.model.column;
      spec.plate_drive = pr.drive;
      auto sim = std::make_unique<Simulation<2>>(s.model.sim, std::vector<Material>{spec.material});
      build_column(*sim, spec, column_equilibrium_overlaps(spec, s.model.sim.gravity_m_s2));
      sim->initialize();
      sim_ = std::move(sim);
      frequency_hz_ = frequency_hz;
    } else if (s.experiment == kExperimentBed) {
      const double f = given ? frequency_hz : s.bed_run.frequency_hz;
      require_positive(given ? "frequency_hz" : "bed_run.frequency_hz", f, "Hz");
      BedModel m = default_bed_model();
      m.bed = s.bed;
      m.bed.material = s.model.column.material;
      m.sim = s.model.sim;
      if (!cache_dir.empty()) m.cache_dir = cache_dir;  // "": the default cache (base/cache_home.hpp)
      shakedem::validate(m.bed);
      const ProtocolRun pr = bed_protocol_run(s.bed_onset, s.amplitude_m, f);
      SettledBed b;
      {  // settling (or the cache) without the interpreter; Ctrl-C: Cancelled -> KeyboardInterrupt
        py::gil_scoped_release free_python;
        std::lock_guard one(g_one_call);
        SigintToFlag sigint;
        SettleReporter rep;
        rep.cancel = &g_interrupted;
        b = settle_bed(m, rep);
      }
      if (m.bed.dimension == 3) sim_ = make_bed<3>(m, b, pr.drive);
      else sim_ = make_bed<2>(m, b, pr.drive);
      frequency_hz_ = f;
    } else {
      throw ParameterError(fmt::format("experiment.kind = {}: a Simulation is built from a column or bed scenario "
                                       "(a collision: shakedem.run)",
                                       s.experiment));
    }
    experiment_ = s.experiment;
    amplitude_m_ = s.amplitude_m;
    const std::size_t n = size(), d = static_cast<std::size_t>(dimension()), r = d == 3 ? 3 : 1;
    pos_ = py::array_t<double>({n, d});
    vel_ = py::array_t<double>({n, d});
    force_ = py::array_t<double>({n, d});
    angvel_ = py::array_t<double>({n, r});
    refresh();
    for (py::array* a : {&pos_, &vel_, &force_, &angvel_}) a->attr("flags").attr("writeable") = false;
  }

  int dimension() const { return std::visit([](const auto& p) { return dim_of(*p); }, sim_); }
  std::size_t size() const { return std::visit([](const auto& p) { return p->state().n; }, sim_); }
  double time() const { return std::visit([](const auto& p) { return p->time(); }, sim_); }
  double dt() const { return std::visit([](const auto& p) { return p->dt(); }, sim_); }
  std::int64_t step_count() const { return std::visit([](const auto& p) { return p->step_count(); }, sim_); }
  double frequency_hz() const { return frequency_hz_; }
  double amplitude_m() const { return amplitude_m_; }
  const std::string& experiment() const { return experiment_; }
  double kinetic_energy() const { return std::visit([](const auto& p) { return p->kinetic_energy(); }, sim_); }

  // n steps; observer(self) after every `every` steps (and after the last).
  // Ctrl-C stops within kCheckSteps steps and raises KeyboardInterrupt.
  std::int64_t step(std::int64_t n, const std::function<void(py::object)>& observer, std::int64_t every,
                    py::object self) {
    if (n < 0 || n > kMaxRunSteps)
      parameter_fail("n", static_cast<double>(n), "steps",
                     "must be an integer in [0, 10^12] (the most steps of one run)");
    if (every < 1) parameter_fail("every", static_cast<double>(every), "steps", "must be an integer >= 1");
    constexpr std::int64_t kCheckSteps = 1000;  // steps between two looks at Ctrl-C
    const std::int64_t chunk = observer ? every : n;
    std::int64_t done = 0;
    while (done < n) {
      const std::int64_t k = std::min(chunk, n - done);
      std::int64_t ran = 0;
      bool stopped = false;
      {
        py::gil_scoped_release free_python;
        std::lock_guard one(g_one_call);
        SigintToFlag sigint;
        std::visit(
            [&](auto& p) {
              ran = p->run_every(k, kCheckSteps,
                                 [](const auto&) { return !g_interrupted.load(std::memory_order_relaxed); });
            },
            sim_);
        stopped = sigint.interrupted();
      }
      done += ran;
      refresh();
      if (stopped) {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        throw py::error_already_set();
      }
      if (observer) observer(self);
    }
    return done;
  }

  const py::array& positions() const { return pos_; }
  const py::array& velocities() const { return vel_; }
  const py::array& forces() const { return force_; }
  const py::array& angular_velocities() const { return angvel_; }
  py::array radii() const {
    return std::visit([](const auto& p) { return py::array(py::cast(p->state().radius)); }, sim_);
  }

 private:
  template <int D>
  static int dim_of(const Simulation<D>&) {
    return D;
  }
  template <int D>
  static std::unique_ptr<Simulation<D>> make_bed(const BedModel& m, const SettledBed& b, const Drive& drive) {
    auto sim = std::make_unique<Simulation<D>>(m.sim, std::vector<Material>{m.bed.material});
    add_container<D>(*sim, m.bed, drive);
    add_grains<D>(*sim, b);
    sim->initialize();
    return sim;
  }
  static void readonly(py::array& a) { a.attr("flags").attr("writeable") = false; }
  // The mirrors, (N, D) row by grain, from the State's component-major arrays.
  void refresh() {
    std::visit(
        [&](const auto& p) {
          const auto& s = p->state();
          // The mirrors are read-only to Python only: written here through their buffer.
          const auto copy = [n = s.n](const std::vector<double>& from, py::array& to) {
            double* m = const_cast<double*>(static_cast<const double*>(to.data()));
            const auto comps = static_cast<std::size_t>(to.shape(1));
            for (std::size_t c = 0; c < comps; ++c)
              for (std::size_t i = 0; i < n; ++i) m[i * comps + c] = from[c * n + i];
          };
          copy(s.pos, pos_);
          copy(s.vel, vel_);
          copy(s.force, force_);
          copy(s.angvel, angvel_);
        },
        sim_);
  }
  py::array pos_, vel_, force_, angvel_;
  std::string experiment_;
  double frequency_hz_ = 0, amplitude_m_ = 0;
  std::variant<std::unique_ptr<Simulation<2>>, std::unique_ptr<Simulation<3>>> sim_;
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "shakedem's C++ core (use the package shakedem)";
  m.attr("version") = git_describe();
  static py::exception<ParameterError> parameter_error(m, "ParameterError", PyExc_ValueError);
  static py::exception<SimulationError> simulation_error(m, "SimulationError", PyExc_RuntimeError);
  static py::exception<ToolError> tool_error(m, "ToolError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParameterError& e) {
      parameter_error(e.what());
    } catch (const OutputError& e) {
      parameter_error(e.what());
    } catch (const SimulationError& e) {
      simulation_error(e.what());
    } catch (const ToolError& e) {
      tool_error(e.what());
    } catch (const Cancelled&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });

  m.def("call", &call, py::arg("args"), py::arg("echo_stderr") = true,
        "Runs `shakedem ARGS...` in this process: (exit code, stdout, stderr).");
  m.def(
      "default_scenario_toml", [](const std::string& kind) { return to_toml(default_scenario_of(kind)); },
      py::arg("kind"), "The built-in default scenario of an experiment (column, bed, collision) as TOML.");
  m.def(
      "check_scenario", [](const std::string& toml) { (void)checked(toml); }, py::arg("toml"),
      "Checks a scenario's TOML against the schemas (raises ParameterError as the command line words it).");

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init<const std::string&, double, const std::string&>(), py::arg("toml"), py::arg("frequency_hz"),
           py::arg("cache_dir"))
      .def_property_readonly("dimension", &PySimulation::dimension)
      .def_property_readonly("size", &PySimulation::size)
      .def_property_readonly("time_s", &PySimulation::time)
      .def_property_readonly("dt_s", &PySimulation::dt)
      .def_property_readonly("steps", &PySimulation::step_count)
      .def_property_readonly("step_count", &PySimulation::step_count)
      .def_property_readonly("experiment", &PySimulation::experiment)
      .def_property_readonly("frequency_hz", &PySimulation::frequency_hz)
      .def_property_readonly("amplitude_m", &PySimulation::amplitude_m)
      .def_property_readonly("kinetic_energy_j", &PySimulation::kinetic_energy)
      .def(
          "step",
          [](py::object self, std::int64_t n, const std::function<void(py::object)>& observer, std::int64_t every) {
            return self.cast<PySimulation&>().step(n, observer, every, self);
          },
          py::arg("n"), py::arg("observer") = nullptr, py::arg("every") = 1)
      .def_property_readonly("positions_m", &PySimulation::positions)
      .def_property_readonly("velocities_m_s", &PySimulation::velocities)
      .def_property_readonly("forces_n", &PySimulation::forces)
      .def_property_readonly("angular_velocities_rad_s", &PySimulation::angular_velocities)
      .def_property_readonly("radii_m", &PySimulation::radii);
}
