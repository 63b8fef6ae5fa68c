// Small fixed-size vectors for D = 2 (discs in a plane) and D = 3 (spheres).
//
// The dimension is a template parameter everywhere in the engine, so 3D is an
// instantiation, not a rewrite. Angular quantities (angular velocity, torque) have kRot<D> components: 1 in 2D (about the axis normal to the
// plane), 3 in 3D. The two cross products below are the only places where the
// dimension changes the algebra.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace shakedem {

template <int D>
inline constexpr int kRot = (D == 2) ? 1 : 3;

template <int N>
struct Vec {
  std::array<double, N> c{};

  constexpr double& operator[](int k) { return c[static_cast<std::size_t>(k)]; }
  constexpr double operator[](int k) const { return c[static_cast<std::size_t>(k)]; }

  constexpr Vec& operator+=(const Vec& o) {
    for (int k = 0; k < N; ++k) (*this)[k] += o[k];
    return *this;
  }
  constexpr Vec& operator-=(const Vec& o) {
    for (int k = 0; k < N; ++k) (*this)[k] -= o[k];
    return *this;
  }
  constexpr Vec& operator*=(double s) {
    for (int k = 0; k < N; ++k) (*this)[k] *= s;
    return *this;
  }
  friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend constexpr Vec operator*(Vec a, double s) { return a *= s; }
  friend constexpr Vec operator*(double s, Vec a) { return a *= s; }
  friend constexpr Vec operator-(Vec a) { return a *= -1.0; }
  friend constexpr bool operator==(const Vec&, const Vec&) = default;
};

template <int N>
constexpr double dot(const Vec<N>& a, const Vec<N>& b) {
  double s = 0.0;
  for (int k = 0; k < N; ++k) s += a[k] * b[k];
  return s;
}

template <int N>
inline double norm(const Vec<N>& a) {
  return std::sqrt(dot(a, a));
}

// Angular vector type for dimension D.
template <int D>
using Ang = Vec<kRot<D>>;

// w x r : velocity of a point at lever r on a body rotating with w.
// 2D: w is the z component, r lies in the plane: w x r = w (-r_y, r_x).
inline constexpr Vec<2> cross(const Vec<1>& w, const Vec<2>& r) {
  return Vec<2>{{-w[0] * r[1], w[0] * r[0]}};
}
inline constexpr Vec<3> cross(const Vec<3>& a, const Vec<3>& b) {
  return Vec<3>{{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
// r x f : torque of force f at lever r. 2D: the z component r_x f_y - r_y f_x.
inline constexpr Vec<1> torque(const Vec<2>& r, const Vec<2>& f) {
  return Vec<1>{{r[0] * f[1] - r[1] * f[0]}};
}
inline constexpr Vec<3> torque(const Vec<3>& r, const Vec<3>& f) { return cross(r, f); }

}  // namespace shakedem
