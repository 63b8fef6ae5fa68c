// A short driven run of a settled bed at 1 and at 2 threads, and the check
// that both give the same per-period observables bit for bit (the threaded
// loop against the serial reference, section 11 of docs/model.md).
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "shakedem/experiment/bed/bed.hpp"

namespace shakedem::test {

// 2 periods at 400 Hz, A = 20 um (Gamma = 12.9: the grains move and collide
// within the few steps). Few periods, because OpenMP's spin-waiting makes 2
// threads 10-50 times slower on a busy shared machine (bench/RESULTS.md).
inline void expect_threads_agree(BedModel m, const SettledBed& bed) {
  std::vector<BedRunResult> runs;
  for (int threads : {1, 2}) {
    m.sim.threads = threads;
    m.sim.parallel_min_grains = 1;
    m.sim.adaptive_threads = false;  // the threaded loop, whatever the machine's load
    DriveSpec d;
    d.amplitude_m = 20e-6;
    d.frequency_hz = 400.0;
    d.ramp_time_s = 1.0 / 400.0;
    BedRunOptions ro;
    ro.samples_per_period = 50;
    std::vector<double> sampled;  // on_sample: the progress within a period, at every sample
    ro.on_sample = [&](double t) { sampled.push_back(t); };
    runs.push_back(run_bed(m, bed, Drive(d), 2.0 / 400.0, ro));
    int samples = 0;
    for (const BedPeriod& p : runs.back().periods) samples += p.samples;
    EXPECT_GE(sampled.size(), static_cast<std::size_t>(samples)) << "on_sample at every sample";
    for (std::size_t k = 1; k < sampled.size(); ++k) EXPECT_GT(sampled[k], sampled[k - 1]) << k;
    EXPECT_LE(sampled.back(), 2.0 / 400.0 + 1e-12);
  }
  ASSERT_EQ(runs[0].periods.size(), 2u);
  ASSERT_EQ(runs[1].periods.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const BedPeriod &a = runs[0].periods[k], &b = runs[1].periods[k];
    EXPECT_EQ(a.com_height_m, b.com_height_m) << k;
    EXPECT_EQ(a.temperature_m2_s2, b.temperature_m2_s2) << k;
    EXPECT_EQ(a.airborne_fraction, b.airborne_fraction) << k;
    EXPECT_EQ(a.contacts, b.contacts) << k;
    EXPECT_EQ(a.samples, b.samples) << k;
  }
  EXPECT_GT(runs[0].periods[1].temperature_m2_s2, 0.0);
  EXPECT_GT(runs[0].periods[1].contacts, 0.0);
}

}  // namespace shakedem::test
