// The Sampler: a chosen list of observables (rows of kObservables,
// observe/observables.hpp) as CSV columns, sampled every k steps. It writes
// the header once and appends one row per sample to a caller's string; after
// construction a sample allocates nothing beyond the growth of that string.
#pragma once

#include <fmt/format.h>

#include <cstdint>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "shakedem/observe/observables.hpp"

namespace shakedem {

template <int D>
class Sampler {
 public:
  // The observables called `names`, in this order, for the grains of `sim`,
  // every `every` steps (>= 1). Throws ParameterError for an unknown name.
  Sampler(const Simulation<D>& sim, std::span<const std::string_view> names, std::int64_t every = 1)
      : grains_(sim.size()), every_(every) {
    if (every < 1) parameter_fail("sampler.every", static_cast<double>(every), "steps", "must be an integer >= 1");
    for (std::string_view name : names) rows_.push_back(&find_observable<D>("observable", name));
  }

  std::int64_t every() const { return every_; }
  // Whether the step just taken is one to sample (step_count() % every == 0).
  bool due(const Simulation<D>& s) const { return s.step_count() % every_ == 0; }

  // The CSV header: the column names, comma separated, with a newline.
  std::string header() const {
    std::string out;
    for (const Observable<D>* o : rows_) {
      if (o->per_grain) {
        for (std::size_t i = 0; i < grains_; ++i) {
          if (!out.empty()) out += ',';
          out += fmt::format(fmt::runtime(o->name), i);
        }
      } else {
        if (!out.empty()) out += ',';
        out += o->name;
      }
    }
    return out + '\n';
  }

  // Appends the observables now as one CSV row, with a newline, to `out`.
  void append_row(const Simulation<D>& s, std::string& out) const {
    auto it = std::back_inserter(out);
    bool first = true;
    for (const Observable<D>* o : rows_) {
      if (o->per_grain) {
        for (std::size_t i = 0; i < grains_; ++i) it = put(it, o->per_grain(s, i), o->digits, first);
      } else {
        it = put(it, o->scalar(s), o->digits, first);
      }
    }
    out += '\n';
  }

 private:
  template <class It>
  static It put(It it, double v, int digits, bool& first) {
    if (!first) *it++ = ',';
    first = false;
    return fmt::format_to(it, "{:.{}g}", v, digits);
  }

  std::vector<const Observable<D>*> rows_;
  std::size_t grains_;
  std::int64_t every_;
};

}  // namespace shakedem
