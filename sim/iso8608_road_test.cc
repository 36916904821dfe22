// The ISO 8608 road generator (sim/iso8608_road.h): the profile's PSD along the road is the class's
// G_d(n) within 10 % over 0.1-10 cycles/m (third-octave bands, issue 10), parallel tracks a wheel
// track apart are coherent at long wavelengths and not at short ones (the isotropic two-track
// model), the classes scale as their PSD levels, and a seed reproduces its road.
#include "sim/iso8608_road.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>
#include <vector>

namespace vfe::sim {
namespace {

constexpr int kN = kIsoRoadCells;

// Spectra of every row (profiles along x) or every column (along y) of the tile.
std::vector<std::vector<std::complex<double>>> Spectra(const Iso8608Road& road, bool along_x) {
  Eigen::FFT<double> fft;
  std::vector<std::vector<std::complex<double>>> out(kN);
  std::vector<double> line(kN);
  for (int a = 0; a < kN; ++a) {
    for (int b = 0; b < kN; ++b) line[b] = along_x ? road.node(a, b) : road.node(b, a);
    fft.fwd(out[a], line);
  }
  return out;
}

TEST(Iso8608RoadTest, ProfilePsdMatchesTheClassFrom0p1To10CyclesPerMetre) {
  const Iso8608Road road('C', 42);
  const double dn = 1.0 / kIsoRoadPeriodM;
  for (bool along_x : {true, false}) {
    SCOPED_TRACE(along_x ? "along x" : "along y");
    const auto spectra = Spectra(road, along_x);
    // One-sided PSD per bin, averaged over all parallel profiles: G(n_k) = 2 |X_k / N|^2 / dn.
    std::vector<double> psd(kN / 2, 0.0);
    for (const auto& s : spectra)
      for (int k = 1; k < kN / 2; ++k) psd[k] += 2.0 * std::norm(s[k] / double(kN)) / dn / kN;
    // Third-octave bands from 0.1 to 10 cycles/m: mean measured PSD against the mean of G_d.
    for (double lo = 0.1; lo < 10.0; lo *= std::pow(2.0, 1.0 / 3.0)) {
      const double hi = std::min(lo * std::pow(2.0, 1.0 / 3.0), 10.0);
      double measured = 0.0, expected = 0.0;
      for (int k = 1; k < kN / 2; ++k) {
        const double n = k * dn;
        if (n < lo || n >= hi) continue;
        measured += psd[k];
        expected += Iso8608Psd('C', n);
      }
      if (expected == 0.0) continue;
      EXPECT_NEAR(measured / expected, 1.0, 0.1) << "band " << lo << "-" << hi << " cycles/m";
    }
  }
}

TEST(Iso8608RoadTest, TwoTracksAreCoherentAtLongWavelengthsOnly) {
  const Iso8608Road road('B', 7);
  const auto spectra = Spectra(road, true);
  const int offset = 50;  // rows 50 / 32 m = 1.56 m apart: a car's track
  auto coherence = [&](int k) {
    std::complex<double> cross = 0.0;
    double pa = 0.0, pb = 0.0;
    for (int a = 0; a < kN; ++a) {
      const auto& x = spectra[a][k];
      const auto& y = spectra[(a + offset) % kN][k];
      cross += x * std::conj(y);
      pa += std::norm(x);
      pb += std::norm(y);
    }
    return std::norm(cross) / (pa * pb);
  };
  const double dn = 1.0 / kIsoRoadPeriodM;
  EXPECT_GT(coherence(static_cast<int>(0.05 / dn)), 0.5);  // 20 m waves: both wheels see them
  EXPECT_LT(coherence(static_cast<int>(2.0 / dn)), 0.1);   // 0.5 m waves: independent tracks
  RecordProperty("coherence_0p05_2", std::to_string(coherence(int(0.05 / dn))) + " " +
                                         std::to_string(coherence(int(2.0 / dn))));
}

TEST(Iso8608RoadTest, ClassesScaleAndSeedsReproduce) {
  auto rms = [](const Iso8608Road& r) {
    double sum = 0.0;
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) sum += double(r.node(i, j)) * r.node(i, j);
    return std::sqrt(sum / (double(kN) * kN));
  };
  const Iso8608Road a('A', 3), b('B', 3), a_again('A', 3), a_other('A', 4);
  EXPECT_NEAR(rms(b) / rms(a), 2.0, 1e-3);  // G_d(n0) four times larger: twice the RMS
  EXPECT_EQ(a.node(100, 200), a_again.node(100, 200));
  EXPECT_NE(a.node(100, 200), a_other.node(100, 200));
  EXPECT_THROW(Iso8608Road('E', 1), std::invalid_argument);
  // Bilinear between nodes, periodic over the tile.
  double sx, sy;
  EXPECT_NEAR(a.HeightAndSlope(3 * a.spacing_m(), 5 * a.spacing_m(), &sx, &sy), a.node(5, 3), 1e-7);
  EXPECT_NEAR(a.HeightAndSlope(1.23 + kIsoRoadPeriodM, -4.56, &sx, &sy),
              a.HeightAndSlope(1.23, -4.56 + kIsoRoadPeriodM, &sx, &sy), 1e-9);
  RecordProperty("rms_A_m", std::to_string(rms(a)));
}

}  // namespace
}  // namespace vfe::sim
