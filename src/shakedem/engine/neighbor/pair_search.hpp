// Candidate pairs for the contact loop.
//
// The simulation keeps a Verlet list: every pair closer than R_i + R_j + skin
// when the list was built. It is rebuilt when some grain has moved more than
// skin / 2 since then, so no contact can be missed in between. Building is
// delegated to a PairSearch: AllPairs (O(N^2), the reference) or CellList
// (engine/neighbor/cell_list.hpp, O(N), the same output in the same order), chosen
// by keyword in engine/neighbor/pair_search_choice.hpp. build() runs only on
// rebuilds, so its virtual call is outside the per-contact loop.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

namespace shakedem {

struct Pair {
  std::uint32_t i, j;  // i < j
  friend bool operator==(const Pair&, const Pair&) = default;
};

template <int D>
class PairSearch {
 public:
  virtual ~PairSearch() = default;
  virtual std::string_view name() const = 0;
  // pos: component-major positions (pos[d * n + i]); radius: n radii [m].
  // Appends to `out` (cleared by the caller) every pair with gap < skin
  // [m], in lexicographic (i, j) order with i < j.
  virtual void build(const double* pos, const double* radius, std::size_t n, double skin_m,
                     std::vector<Pair>& out) const = 0;
};

template <int D>
class AllPairs final : public PairSearch<D> {
 public:
  std::string_view name() const override { return "all_pairs"; }
  void build(const double* pos, const double* radius, std::size_t n, double skin_m,
             std::vector<Pair>& out) const override {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        double d2 = 0.0;
        for (int d = 0; d < D; ++d) {
          const double dx = pos[d * n + j] - pos[d * n + i];
          d2 += dx * dx;
        }
        const double reach = radius[i] + radius[j] + skin_m;
        if (d2 < reach * reach) out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
      }
    }
  }
};

}  // namespace shakedem
