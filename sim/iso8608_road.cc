#include "sim/iso8608_road.h"

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kN0 = 0.1;  // cycles/m

// Signed frequency index of DFT bin i (0..N-1).
int Signed(int i) { return i <= kIsoRoadCells / 2 ? i : i - kIsoRoadCells; }

}  // namespace

double Iso8608DisplacementPsd(char road_class) {
  switch (road_class) {
    case 'A':
      return 16e-6;
    case 'B':
      return 64e-6;
    case 'C':
      return 256e-6;
    case 'D':
      return 1024e-6;
    default:
      throw std::invalid_argument(std::string("ISO 8608 road class '") + road_class +
                                  "': expected A, B, C or D");
  }
}

double Iso8608Psd(char road_class, double n) {
  return Iso8608DisplacementPsd(road_class) * (kN0 / n) * (kN0 / n);
}

Iso8608Road::Iso8608Road(char road_class, std::uint64_t seed) : road_class_(road_class) {
  const int N = kIsoRoadCells;
  const double dn = 1.0 / kIsoRoadPeriodM;
  const double g0 = Iso8608DisplacementPsd(road_class);
  // Isotropic 2D two-sided PSD times the cell dn dm, per signed bin pair (0 at DC).
  auto iso = [&](int i, int j) {
    const double kappa = std::hypot(Signed(i) * dn, Signed(j) * dn);
    return kappa > 0.0 ? g0 * kN0 * kN0 / (4.0 * kappa * kappa * kappa) * dn * dn : 0.0;
  };
  // Separable correction so that the profile along x (and, by symmetry, y) has the two-sided line
  // PSD G_d(|n|) / 2 per bin: sum_m iso(n, m) r(n) r(m) = G_d(|n|) / 2 dn, by fixed-point iteration
  // (r ~ 1 at low frequency, where the tile holds all of the 2D spectrum that matters).
  std::vector<double> r(N, 1.0), target(N, 0.0);
  std::vector<double> row_sum(N);
  for (int i = 1; i < N; ++i)
    target[i] = 0.5 * Iso8608Psd(road_class, std::abs(Signed(i)) * dn) * dn;
  for (int iteration = 0; iteration < 8; ++iteration) {
    for (int i = 1; i < N; ++i) {
      double sum = 0.0;
      for (int j = 0; j < N; ++j) sum += iso(i, j) * r[j];
      row_sum[i] = sum;
    }
    for (int i = 1; i < N; ++i) r[i] = std::sqrt(r[i] * target[i] / row_sum[i]);
  }
  // Hermitian spectrum with random phases; bins that are their own mirror (DC, Nyquist) stay 0.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  std::vector<std::complex<double>> spectrum(static_cast<std::size_t>(N) * N);
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      const int mi = (N - i) % N, mj = (N - j) % N;
      if (mi == i && mj == j) continue;
      if (i * N + j > mi * N + mj) continue;  // filled from its mirror
      const double amplitude = std::sqrt(iso(i, j) * r[i] * r[j]);
      const std::complex<double> h = std::polar(amplitude, phase(rng));
      spectrum[i * N + j] = h;
      spectrum[mi * N + mj] = std::conj(h);
    }
  }
  // h(x, y) = sum H e^{2 pi i (n x + m y)}: unscaled inverse DFTs along rows, then columns.
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  std::vector<std::complex<double>> line(N), out(N);
  for (int i = 0; i < N; ++i) {  // i: x frequency; transform over j (y) first
    for (int j = 0; j < N; ++j) line[j] = spectrum[i * N + j];
    fft.inv(out, line);
    for (int j = 0; j < N; ++j) spectrum[i * N + j] = out[j];  // now (x-frequency i, y-node j)
  }
  heights_.assign(static_cast<std::size_t>(N) * N, 0.0f);
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < N; ++i) line[i] = spectrum[i * N + j];
    fft.inv(out, line);
    for (int i = 0; i < N; ++i) heights_[j * N + i] = static_cast<float>(out[i].real());  // row y
  }
}

double Iso8608Road::HeightAndSlope(double x, double y, double* dh_dx, double* dh_dy) const {
  const int N = kIsoRoadCells;
  const double h = spacing_m();
  const double u = x / h, v = y / h;
  const double fu = std::floor(u), fv = std::floor(v);
  const double a = u - fu, b = v - fv;
  const int c0 = static_cast<int>(static_cast<long long>(fu) % N + N) % N, c1 = (c0 + 1) % N;
  const int r0 = static_cast<int>(static_cast<long long>(fv) % N + N) % N, r1 = (r0 + 1) % N;
  const double h00 = node(r0, c0), h01 = node(r0, c1), h10 = node(r1, c0), h11 = node(r1, c1);
  *dh_dx = ((1.0 - b) * (h01 - h00) + b * (h11 - h10)) / h;
  *dh_dy = ((1.0 - a) * (h10 - h00) + a * (h11 - h01)) / h;
  return (1.0 - b) * ((1.0 - a) * h00 + a * h01) + b * ((1.0 - a) * h10 + a * h11);
}

}  // namespace vfe::sim
