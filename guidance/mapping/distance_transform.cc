#include "guidance/mapping/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evacsim::guidance {
namespace {

// Non-sites get a finite "infinite" cost so that the lower envelope needs no
// special cases; any real site parabola lies far below it.
constexpr double kFar = 1e20;

// Squared-distance transform of f along one line: the lower envelope of the
// parabolas (q - p)^2 + f(p). v, z are scratch of size n and n + 1.
void Transform1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  auto intersect = [&](int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = intersect(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<double> DistanceToSites(const std::vector<bool>& site, int width, int height) {
  const int n = std::max(width, height);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  std::vector<double> out(static_cast<size_t>(width) * height);
  for (int x = 0; x < width; ++x) {  // columns
    for (int y = 0; y < height; ++y) f[y] = site[size_t(y) * width + x] ? 0.0 : kFar;
    Transform1d(f.data(), height, d.data(), v.data(), z.data());
    for (int y = 0; y < height; ++y) out[size_t(y) * width + x] = d[y];
  }
  for (int y = 0; y < height; ++y) {  // rows
    double* row = &out[size_t(y) * width];
    for (int x = 0; x < width; ++x) f[x] = row[x];
    Transform1d(f.data(), width, d.data(), v.data(), z.data());
    for (int x = 0; x < width; ++x) {
      row[x] = d[x] >= 0.5 * kFar ? std::numeric_limits<double>::infinity() : std::sqrt(d[x]);
    }
  }
  return out;
}

}  // namespace evacsim::guidance
