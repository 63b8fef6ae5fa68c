// What an integrator sees of the system it advances: the narrow step
// interface. An integrator (gear5.hpp, velocity_verlet.hpp) is written against
// StepTarget alone: the State's arrays, the step and the time, which
// components move, the forces at a time (with a hook per block of grains),
// and the clock. Simulation hands its integrator a StepView, which forwards
// exactly these and nothing else; a test double (tests/unit_gear_test.cpp)
// is a StepTarget of its own.
//
// Optional hooks, used where the target has them (integrator_threads.hpp):
// parallel_threads() and thread_block(t) (the threaded loop's blocks, which
// the integrator's element-wise loops follow), compute_forces(t, after_block),
// positions_written(t, a, e) and positions_complete().
#pragma once

#include <concepts>
#include <cstddef>
#include <utility>

namespace shakedem {

template <class S>
concept StepTarget = requires(S& s, const S& cs, double t) {
  s.state().pos;
  s.state().vel;
  s.state().force;
  { cs.dt() } -> std::convertible_to<double>;
  { cs.time() } -> std::convertible_to<double>;
  { cs.first_moving_component() } -> std::convertible_to<std::size_t>;
  { cs.rotation_moves() } -> std::convertible_to<bool>;
  s.compute_forces(t);
  s.advance_time();
};

// The step interface of a simulation type Sim (engine/simulation.hpp): a
// reference to it through which only the step interface is reachable.
template <class Sim>
class StepView {
 public:
  explicit StepView(Sim& sim) : sim_(sim) {}
  auto& state() { return sim_.state(); }
  const auto& state() const { return sim_.state(); }
  double dt() const { return sim_.dt(); }
  double time() const { return sim_.time(); }
  std::size_t first_moving_component() const { return sim_.first_moving_component(); }
  bool rotation_moves() const { return sim_.rotation_moves(); }
  void compute_forces(double t) { sim_.compute_forces(t); }
  template <class AfterBlock>
  void compute_forces(double t, AfterBlock&& after_block) {
    sim_.compute_forces(t, std::forward<AfterBlock>(after_block));
  }
  void advance_time() { sim_.advance_time(); }
  int parallel_threads() const { return sim_.parallel_threads(); }
  std::pair<std::size_t, std::size_t> thread_block(int t) const { return sim_.thread_block(t); }
  void positions_written(std::size_t t, std::size_t a, std::size_t e) { sim_.positions_written(t, a, e); }
  void positions_complete() { sim_.positions_complete(); }

 private:
  Sim& sim_;
};

}  // namespace shakedem
