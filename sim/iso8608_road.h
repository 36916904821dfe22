// Random road roughness after ISO 8608:2016 ("Mechanical vibration - Road surface profiles -
// Reporting of measured data"): the displacement PSD of a road class is
//   G_d(n) = G_d(n0) (n / n0)^-2,  n0 = 0.1 cycles/m,
// with G_d(n0) = 16, 64, 256, 1024 x 10^-6 m^3 for the classes A, B, C, D (geometric means of the
// class bands). The road is a 2D surface, isotropic (its profile along any line has this PSD), so
// the left and right wheel tracks are correlated as in the isotropic two-track model (C. J. Dodds
// and J. D. Robson, "The description of road surface roughness", J. Sound Vib. 31(2), 1973; the
// coherence of two parallel tracks follows from the isotropy).
//
// Synthesis: a periodic tile of kIsoRoadCells^2 heights on a kIsoRoadPeriodM square, from a 2D
// spectrum with random phases and deterministic amplitudes (Hermitian, so the heights are real):
// |H(n, m)|^2 = S(n, m) dn dm with the isotropic two-sided 2D PSD S = G_d(n0) n0^2 / (4 kappa^3),
// kappa = |(n, m)|, which integrates over m to G_d(n) / 2. The tile holds frequencies up to its
// Nyquist limit only, which would leave the line PSD short near it; a separable correction
// r(n) r(m) of the spectrum makes the profile along each grid direction carry exactly G_d(n) at
// every frequency 1/period .. Nyquist (16 cycles/m). Between nodes the surface is bilinear.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vfe::sim {

inline constexpr double kIsoRoadPeriodM = 64.0;
inline constexpr int kIsoRoadCells = 2048;  // 1/32 m spacing

// G_d(n0) in m^3 for class 'A'..'D'; throws std::invalid_argument otherwise.
double Iso8608DisplacementPsd(char road_class);

// G_d(n) = G_d(n0) (n / 0.1)^-2 for a class, one-sided, m^2 per (cycle/m).
double Iso8608Psd(char road_class, double n_cycles_per_m);

// A periodic tile of road heights (row-major, rows along y, kIsoRoadCells^2 values, mean 0).
class Iso8608Road {
 public:
  Iso8608Road(char road_class, std::uint64_t seed);

  char road_class() const { return road_class_; }
  double spacing_m() const { return kIsoRoadPeriodM / kIsoRoadCells; }
  float node(int row, int col) const { return heights_[row * kIsoRoadCells + col]; }

  // Bilinear height at (x, y) (any values: the tile repeats) and its slopes.
  double HeightAndSlope(double x, double y, double* dh_dx, double* dh_dy) const;

 private:
  char road_class_;
  std::vector<float> heights_;
};

}  // namespace vfe::sim
