// two_core_check: how much a second OpenMP thread can give on this machine,
// independent of shakedem's code (bench/RESULTS.md quotes it next to the
// bed's thread speed-up). Three kernels, each timed with 1 and 2 threads,
// interleaved, REPS times, best time kept:
//   compute  a dependent chain of sqrt per thread (no memory traffic): the
//            ceiling for work that stays in registers;
//   stream   an element-wise update of two arrays of M doubles each (like a
//            Gear-5 or Verlet step), split in halves, a barrier per sweep:
//            what a memory- or cache-bound loop can gain;
//   padded   the same, with 4 KiB between the halves and after the arrays
//            (each thread's range starts a page's worth of doubles after the
//            other's ends): what the hardware prefetcher's run past the end of
//            a thread's range, into lines the other thread writes, costs the
//            unpadded split (bench/RESULTS.md, two_core_check);
//   barrier  an empty loop with one barrier per iteration: its cost [us].
// Usage: two_core_check [M (default 31104 = 5184 grains x 6 components)] [REPS (default 5)]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double compute(int nt, long total) {
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0.0;
#pragma omp parallel num_threads(nt) reduction(+ : sink)
  {
    double x = 1.0 + omp_get_thread_num();
    for (long i = 0; i < total / nt; ++i) x = std::sqrt(x + 1.0);
    sink += x;
  }
  const double s = seconds_since(t0);
  if (sink < 0) std::puts("");  // keep the chain
  return s;
}

// gap: doubles left unused after each thread's range (0: the halves touch).
double stream(int nt, std::size_t m, int sweeps, std::size_t gap = 0) {
  std::vector<double> a(m + gap * static_cast<std::size_t>(nt), 1.0), b(a.size(), 2.0);
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(nt)
  {
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), n = static_cast<std::size_t>(nt);
    const std::size_t lo = m * t / n + gap * t, hi = m * (t + 1) / n + gap * t;
    for (int r = 0; r < sweeps; ++r) {
      for (std::size_t k = lo; k < hi; ++k) {
        a[k] = a[k] * 0.999999 + b[k] * 1e-6;
        b[k] += 1e-9 * a[k];
      }
#pragma omp barrier
    }
  }
  const double s = seconds_since(t0);
  if (a[m / 2] < 0) std::puts("");
  return s;
}

double barrier_us(int iterations) {
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(2)
  for (int r = 0; r < iterations; ++r) {
#pragma omp barrier
  }
  return seconds_since(t0) / iterations * 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t m = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 31104;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  if (m < 2 || reps < 1) {
    std::fprintf(stderr, "usage: two_core_check [M >= 2] [REPS >= 1]\n");
    return 2;
  }
  const long total = 100000000L;
  const int sweeps = static_cast<int>(std::max<std::size_t>(10, 200000000 / (2 * m)));
  constexpr std::size_t kPageDoubles = 4096 / sizeof(double);
  double c1 = 1e300, c2 = 1e300, s1 = 1e300, s2 = 1e300, p2 = 1e300, bar = 1e300;
  for (int r = 0; r < reps; ++r) {
    c1 = std::min(c1, compute(1, total));
    c2 = std::min(c2, compute(2, total));
    s1 = std::min(s1, stream(1, m, sweeps));
    s2 = std::min(s2, stream(2, m, sweeps));
    p2 = std::min(p2, stream(2, m, sweeps, kPageDoubles));
    bar = std::min(bar, barrier_us(100000));
  }
  std::printf("{\"cores\":%d,\"stream_doubles\":%zu,\"stream_bytes\":%zu,\"compute_speedup\":%.3f,"
              "\"stream_speedup\":%.3f,\"padded_stream_speedup\":%.3f,\"barrier_us\":%.2f,\"reps\":%d}\n",
              omp_get_num_procs(), m, 2 * m * sizeof(double), c1 / c2, s1 / s2, s1 / p2, bar, reps);
  return 0;
}
