// The pair search by keyword (SimulationOptions::pair_search): all_pairs,
// cell_list, or auto (all_pairs below a crossover grain count, cell_list from
// it on). Both give the same pairs in the same order, so the choice changes
// the cost of a rebuild, never the results.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "shakedem/base/error.hpp"
#include "shakedem/engine/neighbor/cell_list.hpp"
#include "shakedem/engine/neighbor/pair_search.hpp"

namespace shakedem {

// Grain count from which auto uses the cell list. Measured with
// bench/bench_engine.cpp (BM_PairSearch: one build on a random jittered-lattice
// packing at solid fraction 0.5, Release, CPU time, medians of 5; table in
// bench/RESULTS.md): the cell list overtakes AllPairs at N ~ 45 in 2D (0.62
// vs 0.91 us at 30, 1.75 vs 1.59 us at 50) and N ~ 85 in 3D (4.2 vs 4.6 us at
// 75, 8.0 vs 6.3 us at 100). Near the crossover a build costs a few
// microseconds either way (and happens every tens of steps), so one number
// between the two serves both dimensions. The paper's columns (2 and 20
// balls) stay on AllPairs.
inline constexpr std::size_t kPairSearchCrossover = 64;

// The search auto takes for n grains.
inline std::string_view auto_pair_search(std::size_t n) {
  return n < kPairSearchCrossover ? "all_pairs" : "cell_list";
}

// auto: delegates each build by the grain count (fixed during a simulation).
template <int D>
class AutoPairSearch final : public PairSearch<D> {
 public:
  std::string_view name() const override { return "auto"; }
  void build(const double* pos, const double* radius, std::size_t n, double skin_m,
             std::vector<Pair>& out) const override {
    if (n < kPairSearchCrossover) all_.build(pos, radius, n, skin_m, out);
    else cells_.build(pos, radius, n, skin_m, out);
  }

 private:
  AllPairs<D> all_;
  CellList<D> cells_;
};

// `key` names the option in the error message.
template <int D>
std::unique_ptr<PairSearch<D>> make_pair_search(const std::string& keyword, std::string_view key = "pair_search") {
  if (keyword == "auto") return std::make_unique<AutoPairSearch<D>>();
  if (keyword == "all_pairs") return std::make_unique<AllPairs<D>>();
  if (keyword == "cell_list") return std::make_unique<CellList<D>>();
  keyword_fail(key, keyword, "must be one of auto, all_pairs, cell_list");
}

}  // namespace shakedem
