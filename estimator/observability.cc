#include "estimator/observability.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>

namespace vfe {
namespace {

std::string Format(const char* fmt, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), fmt, a);
  return buf;
}

// Information of direction k left after the directions in `others` (columns, orthonormal) are
// estimated alongside: the Schur complement of H restricted to span(e_k, others).
double SchurInformation(const ParamMatrix& H, int k, const Eigen::MatrixXd& others) {
  const double h_kk = H(k, k);
  if (others.cols() == 0) return h_kk;
  const Eigen::VectorXd h_ko = others.transpose() * H.col(k);
  const Eigen::MatrixXd H_oo = others.transpose() * H * others;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(H_oo);
  // A singular H_oo (a direction the data do not see, held by its prior) leaves k's information to
  // the directions it does see: regularise by a negligible ridge.
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
    const double ridge = 1e-12 * std::max(1.0, H_oo.diagonal().cwiseAbs().maxCoeff());
    const Eigen::MatrixXd R = H_oo + ridge * Eigen::MatrixXd::Identity(H_oo.rows(), H_oo.cols());
    return h_kk - h_ko.dot(R.ldlt().solve(h_ko));
  }
  return h_kk - h_ko.dot(ldlt.solve(h_ko));
}

// The columns of basis except those along unit vector k and those for which drop(row) holds.
template <typename Drop>
Eigen::MatrixXd OtherColumns(const Eigen::MatrixXd& basis, int k, Drop drop) {
  Eigen::MatrixXd out(kParamDim, basis.cols());
  Eigen::Index n = 0;
  for (Eigen::Index j = 0; j < basis.cols(); ++j) {
    if (std::abs(basis(k, j)) > 0.5 || drop(basis.col(j))) continue;
    out.col(n++) = basis.col(j);
  }
  out.conservativeResize(kParamDim, n);
  return out;
}

}  // namespace

LeverArmExcitation AnalyzeLeverArmExcitation(const Eigen::Matrix<double, 6, 6>& H_expected,
                                             const Eigen::Matrix<double, 6, 6>& H_threshold,
                                             const Eigen::Matrix3d& R_VB,
                                             double max_variance_inflation) {
  // Schur complement of the lever block given pitch and yaw (indices 1, 2); roll carries no data
  // information.
  const Eigen::Matrix2d H_ee = H_expected.block<2, 2>(1, 1);
  const Eigen::Matrix<double, 3, 2> H_le = H_expected.block<3, 2>(3, 1);
  const Eigen::Matrix3d H_ll = H_expected.block<3, 3>(3, 3);
  const Eigen::Matrix3d schur = H_ll - H_le * H_ee.ldlt().solve(H_le.transpose());
  const Eigen::Matrix3d theta = H_threshold.block<3, 3>(3, 3);

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (schur + schur.transpose()));
  LeverArmExcitation result;
  std::vector<int> determined, undetermined;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = eig.eigenvectors().col(k);
    const double lambda = eig.eigenvalues()[k];
    const bool excited =
        lambda > u.dot(theta * u) && lambda * max_variance_inflation > u.dot(H_ll * u);
    (excited ? determined : undetermined).push_back(k);
  }
  result.determined_B.resize(3, static_cast<Eigen::Index>(determined.size()));
  result.undetermined_B.resize(3, static_cast<Eigen::Index>(undetermined.size()));
  for (std::size_t j = 0; j < determined.size(); ++j)
    result.determined_B.col(j) = eig.eigenvectors().col(determined[j]);
  for (std::size_t j = 0; j < undetermined.size(); ++j)
    result.undetermined_B.col(j) = eig.eigenvectors().col(undetermined[j]);

  // Name the undetermined subspace by the vehicle axes it contains.
  if (!undetermined.empty()) {
    const Eigen::MatrixXd U_V = R_VB * result.undetermined_B;
    for (int a = 0; a < 3; ++a) {
      if (U_V.row(a).norm() < 0.5) continue;
      const Eigen::Vector3d u = (R_VB.transpose() * Eigen::Vector3d::Unit(a)).normalized();
      const bool excited_alone = u.dot(H_ll * u) > max_variance_inflation * u.dot(theta * u);
      const LeverArmCause cause = excited_alone ? LeverArmCause::kConfoundedWithAngles
                                  : a == 0      ? LeverArmCause::kNoYawOrPitchRate
                                                : LeverArmCause::kNoRollRate;
      result.undetermined_axes.emplace_back(a, cause);
    }
  }
  return result;
}

const char* VehicleTermSourceName(VehicleTermSource source) {
  switch (source) {
    case VehicleTermSource::kFromData:
      return "from_data";
    case VehicleTermSource::kPriorNoExcitation:
      return "prior_no_excitation";
    case VehicleTermSource::kConfoundedLeverArm:
      return "prior_confounded_lever_arm";
    case VehicleTermSource::kConfoundedAngles:
      return "prior_confounded_angles";
    case VehicleTermSource::kImplausible:
      return "prior_implausible";
    case VehicleTermSource::kHeld:
      return "held";
    case VehicleTermSource::kConfoundedTerms:
      return "prior_confounded_terms";
  }
  return "unknown";
}

VehicleTermSource ClassifyVehicleTerm(const ParamMatrix& H_data, const ParamMatrix& H_prior,
                                      const Eigen::MatrixXd& basis, int k, double prior_information,
                                      double max_variance_inflation) {
  const double alone = H_data(k, k);
  // The other directions' priors hold what the data leave free; k's own prior is the yardstick.
  ParamMatrix H = H_data + H_prior;
  H(k, k) = H_data(k, k);
  const auto none = [](const auto&) { return false; };
  const double with_all = SchurInformation(H, k, OtherColumns(basis, k, none));
  // From the data when they carry more information than the prior with everything else estimated
  // alongside, and estimating the others alongside leaves it more than 1 / max_variance_inflation
  // of its information alone: a term separated only by a small difference between its regressor
  // and another's (e.g. K_y from lever arm x by a few per cent of speed variation) would take up
  // every unmodelled NHC violation along that difference, many times over.
  if (with_all > prior_information && with_all * max_variance_inflation > alone)
    return VehicleTermSource::kFromData;
  if (!(alone > prior_information)) return VehicleTermSource::kPriorNoExcitation;
  // Enough information alone: find what it is confounded with.
  const auto lever = [](const auto& col) { return col.segment(3, 3).norm() > 0.5; };
  const double without_lever = SchurInformation(H, k, OtherColumns(basis, k, lever));
  if (without_lever > prior_information && without_lever * max_variance_inflation > alone)
    return VehicleTermSource::kConfoundedLeverArm;
  const auto term = [](const auto& col) { return col.tail(kVehicleTermCount).norm() > 0.5; };
  const double without_terms = SchurInformation(H, k, OtherColumns(basis, k, term));
  if (without_terms > prior_information && without_terms * max_variance_inflation > alone)
    return VehicleTermSource::kConfoundedTerms;
  return VehicleTermSource::kConfoundedAngles;
}

void FillSpectrum(const Eigen::Matrix<double, 6, 6>& H_expected, Observability* observability) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(
      0.5 * (H_expected + H_expected.transpose()));
  observability->eigenvalues = eig.eigenvalues();
  observability->eigenvectors = eig.eigenvectors();
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  observability->rank = 0;
  for (int k = 0; k < 6; ++k) {
    if (eig.eigenvalues()[k] > 1e-12 * largest) ++observability->rank;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 5, 5>> data_part(
      H_expected.bottomRightCorner<5, 5>());
  const double smallest = data_part.eigenvalues()[0];
  observability->condition_number = smallest > 0.0 ? data_part.eigenvalues()[4] / smallest
                                                   : std::numeric_limits<double>::infinity();
}

void DescribeObservability(const ObservabilityFacts& facts, Observability* obs) {
  constexpr double kDegPerRad = 180.0 / M_PI;
  obs->unobservable.push_back(std::isinf(facts.roll_prior_sigma_rad)
                                  ? "roll: unobservable from NHC, held at the start (no prior)"
                                  : "roll: unobservable from NHC, held at prior (sigma " +
                                        Format("%.3g", facts.roll_prior_sigma_rad * kDegPerRad) +
                                        " deg, centre: " + facts.roll_prior_centre + ")");
  static const char* kAxis[3] = {"x", "y", "z"};
  bool confounded = false;
  for (const auto& [axis, cause] : facts.lever_undetermined) {
    std::string reason = std::string("lever arm ") + kAxis[axis] + " (vehicle axis): ";
    switch (cause) {
      case LeverArmCause::kConfoundedWithAngles:
        reason += "confounded with pitch/yaw (turns in one direction at constant speed?)";
        confounded = true;
        break;
      case LeverArmCause::kNoYawOrPitchRate:
        // The yaw rate counts only in turns (Linearise: the cornering floor), the pitch rate only
        // beyond the pitch centre's regressor when x_pc is free.
        reason +=
            "no yaw- or pitch-rate excitation (the yaw rate counts only in turns, the pitch rate "
            "only beyond the pitch centre's share)";
        break;
      case LeverArmCause::kNoRollRate:
        reason += "no roll-rate excitation";
        break;
    }
    obs->unobservable.push_back(reason +
                                (facts.lever_prior ? ", held at prior" : ", held at nominal"));
  }
  if (confounded && !facts.lever_prior && facts.lever_nominal_sigma_known)
    obs->weak.push_back(
        "pitch, yaw: through the confounded lever arm held at the nominal; their sigma includes "
        "the nominal's stated uncertainty (sigma budget: nominal lever arm)");
  else if (confounded)
    obs->weak.push_back("pitch, yaw: conditional on the confounded lever arm held at the " +
                        std::string(facts.lever_prior ? "prior" : "nominal") +
                        "; their sigma excludes its error");

  // The vehicle-dynamics terms (docs/vehicle_terms.md).
  static const char* kTerm[kVehicleTermCount] = {
      "tyre slip K_y",      "pitch under acceleration K_z", "pitch centre x_pc",
      "cornering rise K_c", "cornering dive K_d",           "roll-axis shift K_r"};
  static const char* kExcitation[kVehicleTermCount] = {
      "turns at speed (lateral acceleration)",
      "speed changes (longitudinal acceleration)",
      "pitch motion (braking, accelerating, bumps)",
      "turns (lateral acceleration)",
      "turns (lateral acceleration)",
      "roll motion in turns (bumps, turn changes)"};
  static const char* kUnit[kVehicleTermCount] = {" s^2/m",   " s^2/m", " m",
                                                 " s^4/m^2", " m",     " s^2"};
  for (int t = 0; t < kVehicleTermCount; ++t) {
    const std::string value = Format("%.3g", facts.vehicle_value[t]) + " +/- " +
                              Format("%.2g", facts.vehicle_sigma[t]) + kUnit[t];
    switch (facts.vehicle[t]) {
      case VehicleTermSource::kFromData:
        break;
      case VehicleTermSource::kHeld:
        obs->unobservable.push_back(std::string(kTerm[t]) + ": not estimated, held at its prior " +
                                    value + " (its uncertainty is inside the other sigmas)");
        break;
      case VehicleTermSource::kPriorNoExcitation:
        obs->unobservable.push_back(std::string(kTerm[t]) + ": the drive has too little " +
                                    kExcitation[t] + " to determine it; held at its prior, " +
                                    value);
        break;
      case VehicleTermSource::kConfoundedLeverArm: {
        static const char* kWhy[kVehicleTermCount] = {
            "tyre slip K_y and lever arm x (vehicle axis) are not separable: the drive has one "
            "speed; drive the turns at two speeds",
            "pitch under acceleration K_z and the lever arm are not separable",
            "pitch centre x_pc and lever arm x (vehicle axis) are not separable: pitch rate is "
            "the only excitation of lever arm x; drive turns (yaw rate)",
            "cornering rise K_c and the lever arm are not separable",
            "cornering dive K_d and the lever arm are not separable",
            "roll-axis shift K_r and lever arm y (vehicle axis) are not separable: the turns are "
            "all one way; drive left and right turns, or straights between them"};
        obs->unobservable.push_back(std::string(kWhy[t]) + " (" + kTerm[t] +
                                    " held at its prior, " + value + ")");
        break;
      }
      case VehicleTermSource::kConfoundedTerms: {
        static const char* kWhy[kVehicleTermCount] = {
            "tyre slip K_y and the other vehicle terms are not separable",
            "pitch under acceleration K_z and the other vehicle terms are not separable",
            "pitch centre x_pc and the other vehicle terms are not separable",
            "cornering rise K_c and cornering dive K_d are not separable: the turns are all at "
            "one speed; drive turns at two speeds",
            "cornering dive K_d and cornering rise K_c are not separable: the turns are all at "
            "one speed; drive turns at two speeds",
            "roll-axis shift K_r and the other vehicle terms are not separable"};
        obs->unobservable.push_back(std::string(kWhy[t]) + " (" + kTerm[t] +
                                    " held at its prior, " + value + ")");
        break;
      }
      case VehicleTermSource::kImplausible:
        obs->unobservable.push_back(std::string(kTerm[t]) +
                                    ": the data put it outside its physical range (more than " +
                                    Format("%g", facts.max_prior_sigmas) +
                                    " prior sigmas from the prior mean): this drive's NHC "
                                    "violations are not the modelled ones; held at its prior, " +
                                    value);
        break;
      case VehicleTermSource::kConfoundedAngles: {
        static const char* kWhy[kVehicleTermCount] = {
            "tyre slip K_y and yaw are not separable: the turns are all in one direction at one "
            "speed; drive left and right turns",
            "pitch under acceleration K_z and pitch are not separable: the speed only ever changes "
            "one way; accelerate and brake",
            "pitch centre x_pc and yaw are not separable",
            "cornering rise K_c and pitch are not separable: every turn is as sharp as the "
            "others and there is no straight; drive straights between the turns, or turns of "
            "different sharpness",
            "cornering dive K_d and pitch are not separable: every turn is as sharp as the "
            "others and there is no straight; drive straights between the turns, or turns of "
            "different sharpness",
            "roll-axis shift K_r and the angles are not separable"};
        obs->unobservable.push_back(std::string(kWhy[t]) + " (" + kTerm[t] +
                                    " held at its prior, " + value + ")");
        break;
      }
    }
  }

  static const char* kNames[6] = {"roll",        "pitch",       "yaw",
                                  "lever_arm_x", "lever_arm_y", "lever_arm_z"};
  for (int k = 1; k < 6; ++k) {
    if (!facts.determined[k] || !std::isfinite(facts.sigma[k])) continue;
    const bool angle = k < 3;
    const double limit = angle ? facts.weak_angle_sigma_rad : facts.weak_lever_arm_sigma_m;
    if (facts.sigma[k] > limit)
      obs->weak.push_back(std::string(kNames[k]) + ": sigma " +
                          (angle ? Format("%.3g deg", facts.sigma[k] * kDegPerRad)
                                 : Format("%.3g m", facts.sigma[k])));
  }
}

}  // namespace vfe
