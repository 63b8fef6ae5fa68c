// The tangential law frictionless: no tangential force.
// Registered in model/model.cpp (one row).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "shakedem/base/error.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/model/contact_spec.hpp"

namespace shakedem {

// No tangential force: smooth grains (used by the energy-conservation test).
struct Frictionless {
  static constexpr const char* keyword = "frictionless";
  static constexpr bool kHistory = false;
  static constexpr std::array<LawParam, 0> kParams{};  // none
  void validate() const {}
  template <int D>
  Vec<D> force(const Vec<D>&, double) const {
    return Vec<D>{};
  }
};

}  // namespace shakedem
