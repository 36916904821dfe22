// What a drive determines: the information matrix's spectrum, which lever-arm directions and
// vehicle-dynamics terms the data determine, and the sentences that name what is not determined
// (the only place in the estimator that builds user-facing text about observability).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "estimator/sample_moments.h"

namespace vfe {

struct Observability {
  // Expected information of the data about (e, l_B) in SI units (rad, m), without priors: roll from
  // H1 with a2 = a3 = 0, gyro noise's expected share removed (CONVENTIONS facts 1 and 3).
  // Eigenvalues ascending.
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> eigenvectors = Eigen::Matrix<double, 6, 6>::Zero();  // columns
  double condition_number = 0.0;  // largest / smallest eigenvalue (inf when singular)
  int rank = 0;                   // eigenvalues above 1e-12 of the largest
  // Per parameter: from_data = the data alone determine it; determined = its sigma is finite (from
  // the data or from a prior). A parameter with determined = false is held at the nominal and its
  // sigma is +inf.
  std::array<bool, 6> from_data{};
  std::array<bool, 6> determined{};
  std::vector<std::string> unobservable;  // e.g. "roll: unobservable from NHC, held at prior"
  std::vector<std::string> weak;          // e.g. "yaw: sigma 2.1 deg"
};

// Why a vehicle axis of the lever arm is not determined (CONVENTIONS fact 3).
enum class LeverArmCause { kNoYawOrPitchRate, kNoRollRate, kConfoundedWithAngles };

// Which lever-arm directions the drive excites (CONVENTIONS fact 3). H_expected is the data's
// expected information about (e, l_B) (roll column zero, gyro noise's share removed); H_threshold
// the information that excitation must exceed: excitation_sigmas times the statistical fluctuation
// of the noise's share, plus a floor of 1e-4 rad/s RMS. The lever block's Schur complement (pitch
// and yaw estimated alongside) is split into orthonormal eigenvectors: determined where u^T S u >
// u^T Theta u and the direction is not confounded with pitch/yaw, i.e. the Schur complement keeps
// more than 1 / max_variance_inflation of the information u^T H_ll u it would have alone.
struct LeverArmExcitation {
  Eigen::Matrix<double, 3, Eigen::Dynamic> determined_B;         // orthonormal columns in B
  Eigen::Matrix<double, 3, Eigen::Dynamic> undetermined_B;       // orthonormal columns in B
  std::vector<std::pair<int, LeverArmCause>> undetermined_axes;  // vehicle axis 0..2, cause
};
LeverArmExcitation AnalyzeLeverArmExcitation(const Eigen::Matrix<double, 6, 6>& H_expected,
                                             const Eigen::Matrix<double, 6, 6>& H_threshold,
                                             const Eigen::Matrix3d& R_VB,
                                             double max_variance_inflation);

// Whether the data determine a vehicle-dynamics term (K_y, K_z, x_pc, K_c, K_d, K_r;
// docs/vehicle_terms.md).
enum class VehicleTermSource {
  kFromData,            // the data's information exceeds the prior's, not confounded
  kPriorNoExcitation,   // too little excitation (turns at speed / longitudinal acceleration)
  kConfoundedLeverArm,  // not separable from the lever arm along V's x axis (one speed)
  kConfoundedAngles,    // not separable from pitch/yaw
  // the data put it more than max_prior_sigmas prior sigmas from the prior mean: the drive's NHC
  // violations are not the modelled ones (e.g. bumps), held at the prior
  kImplausible,
  kHeld,  // not estimated (option): held at the prior mean, considered
  // not separable from another vehicle term (K_c from K_d: every turn at one speed)
  kConfoundedTerms,
};

// The source's name in files and JSON, in code order: "from_data", "prior_no_excitation",
// "prior_confounded_lever_arm", "prior_confounded_angles", "prior_implausible", "held",
// "prior_confounded_terms".
const char* VehicleTermSourceName(VehicleTermSource source);
inline constexpr int kVehicleTermSourceCount = 7;

// k = 6 (K_y), ..., 11 (K_r) of the parameters (e, l_B, K_y, K_z, x_pc, K_c, K_d, K_r).
// H_data: the data's expected information; H_prior: the priors' information (k's own is not used:
// prior_information = 1 / sigma_prior^2 is the yardstick); basis: the estimated directions
// (kParamDim x p, orthonormal, k among them). The term is from the data when the Schur complement
// of its information over the other estimated directions exceeds the prior's information and keeps
// more than 1 / max_variance_inflation of its information alone; otherwise the cause is too little
// excitation (its information alone is below the prior's), else the first confounding found: with
// the lever arm (the Schur complement without the lever-arm directions passes both tests), else
// with the angles.
VehicleTermSource ClassifyVehicleTerm(const ParamMatrix& H_data, const ParamMatrix& H_prior,
                                      const Eigen::MatrixXd& basis, int k, double prior_information,
                                      double max_variance_inflation);

// Eigen-decomposition, condition number (over pitch, yaw and lever arm: roll's information is zero
// by construction) and rank of the data's expected information.
void FillSpectrum(const Eigen::Matrix<double, 6, 6>& H_expected, Observability* observability);

// The facts the sentences are built from.
struct ObservabilityFacts {
  double roll_prior_sigma_rad = 0.0;  // inf: no prior
  std::string roll_prior_centre;      // "nominal" or the initialisation's roll source
  std::vector<std::pair<int, LeverArmCause>> lever_undetermined;
  bool lever_prior = false;  // a lever-arm prior holds the undetermined directions
  // the nominal lever arm's uncertainty is stated (EstimatorOptions::nominal_lever_arm_sigma_m)
  bool lever_nominal_sigma_known = false;
  std::array<VehicleTermSource, kVehicleTermCount> vehicle{
      VehicleTermSource::kFromData, VehicleTermSource::kFromData, VehicleTermSource::kFromData};
  // K_y, K_z (s^2/m), x_pc (m)
  std::array<double, kVehicleTermCount> vehicle_value{};
  std::array<double, kVehicleTermCount> vehicle_sigma{};
  double max_prior_sigmas = 3.0;
  std::array<bool, 6> determined{};
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();
  double weak_angle_sigma_rad = 0.0, weak_lever_arm_sigma_m = 0.0;
};

// Fills observability->unobservable and ->weak with the sentences of docs/vehicle_terms.md, e.g.
// "lever arm y (vehicle axis): no roll-rate excitation, held at nominal", "tyre slip K_y and lever
// arm x (vehicle axis) are not separable: the drive has one speed; drive the turns at two speeds
// (K_y rests on its prior)".
void DescribeObservability(const ObservabilityFacts& facts, Observability* observability);

}  // namespace vfe
