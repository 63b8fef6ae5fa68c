#include "shakedem/experiment/bed/pictures.hpp"

#include <algorithm>
#include <numeric>

#include <fmt/format.h>

namespace shakedem {

std::size_t BedPictures::frames(double duration_s, int periods) const {
  const int whole = whole_periods(duration_s, period_s_);
  return static_cast<std::size_t>(std::clamp(whole, 1, periods) * per_);  // a run shorter than a period: its first
}

void BedPictures::prepare(std::size_t n, double dt_s, std::int64_t step, bool at_step) {
  n_ = n;
  dt_s_ = dt_s;
  const std::size_t slots = static_cast<std::size_t>(per_ * kept_);
  info_.assign(slots, Info{});
  values_.assign(slots * n * kValues, 0.0);
  period_ = static_cast<std::int64_t>(std::floor(static_cast<double>(step) * dt_s / period_s_)) - 1;
  phase_ = 0;
  if (period_ < 0) period_ = 0;
  while (at_step ? next_step() < step : next_step() <= step)
    if (++phase_ == per_) phase_ = 0, ++period_;
}

void BedPictures::save(CheckpointWriter& w, const std::string& name) const {
  std::vector<double> info;
  for (const Info& i : info_) info.insert(info.end(), {i.period, i.time_s, i.plate_m, i.phase_deg});
  w.put(name + ".info", info);
  w.put(name + ".values", values_);
}

void BedPictures::restore(const CheckpointReader& r, const std::string& name) {
  if (!r.has(name + ".info")) return;  // a checkpoint of a run without them: the periods before it are missing
  const std::vector<double> info = r.f64s(name + ".info", info_.size() * 4);
  values_ = r.f64s(name + ".values", values_.size());
  for (std::size_t k = 0; k < info_.size(); ++k)
    info_[k] = {info[4 * k], info[4 * k + 1], info[4 * k + 2], info[4 * k + 3]};
}

std::string BedPictures::csv(const std::string& index, double duration_s, int periods, bool by_height) const {
  const int whole = whole_periods(duration_s, period_s_);
  const int count = std::min(periods, whole);
  // No whole period (a run shorter than one): the first, as far as it went.
  const int first = count > 0 ? whole - count : 0;
  const int last = count > 0 ? whole - 1 : 0;
  std::string out = index + ",time_s,phase_deg,plate_m,grain,x_m,y_m,z_m,r_m,speed_m_s\n";
  std::vector<std::size_t> order(n_);
  int row = 0;
  for (int p = first; p <= last; ++p)
    for (int j = 0; j < per_; ++j) {
      const std::size_t slot = static_cast<std::size_t>((p % kept_) * per_ + j);
      if (info_[slot].period != p) {
        if (count > 0) return "";  // not recorded (a resumed run's checkpoint without pictures)
        continue;
      }
      const Info& in = info_[slot];
      const double* v = values_.data() + slot * n_ * kValues;
      std::iota(order.begin(), order.end(), std::size_t{0});
      if (by_height)
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) { return v[a * kValues + 2] < v[b * kValues + 2]; });
      for (std::size_t i : order) {
        const double* g = v + i * kValues;
        fmt::format_to(std::back_inserter(out), "{},{:.9g},{:.4f},{:.9g},{},{:.7g},{:.7g},{:.7g},{:.7g},{:.5g}\n",
                       row, in.time_s, in.phase_deg, in.plate_m, i, g[0], g[1], g[2], g[3], g[4]);
      }
      ++row;
    }
  return row > 0 ? out : "";
}

}  // namespace shakedem
