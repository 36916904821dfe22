#include "experiments/estimate/estimate_output.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "estimator/mounting_angles.h"
#include "estimator/nhc_normal_equations.h"
#include "estimator/rotation.h"
#include "experiments/io/output_file.h"

namespace vfe {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

std::string Format(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

template <typename Derived>
nlohmann::json MatrixJson(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(VectorJson(m.row(i)));
  return out;
}

std::string Sigma(double sigma, double scale, const char* unit) {
  if (!std::isfinite(sigma)) return "not determined";
  return Format("+/- %.3g %s", sigma * scale, unit);
}

// One line of the sigma budget: parameter k's sigma (angles about V's axes, the lever arm along
// them) and the sources carrying at least 1 % of its variance, largest first.
std::string SigmaBudgetLine(const SigmaBudget& b, int k) {
  static const char* kName[6] = {"roll ", "pitch", "yaw  ", "x_V  ", "y_V  ", "z_V  "};
  double total = 0.0;
  for (const Vector6d& v : b.variance) total += v[k];
  if (!(total > 0.0) || !std::isfinite(total)) return "";
  const bool angle = k < 3;
  std::string line = Format("    %s %8.4g %s:", kName[k],
                            std::sqrt(total) * (angle ? kDegPerRad : 1e3), angle ? "deg" : "mm ");
  std::vector<std::pair<double, int>> parts;
  for (int i = 0; i < kSigmaSourceCount; ++i) parts.push_back({b.variance[i][k] / total, i});
  std::sort(parts.begin(), parts.end(),
            [](const auto& a, const auto& c) { return a.first > c.first; });
  const char* sep = " ";
  for (const auto& [share, i] : parts) {
    if (share < 0.01) break;
    line += Format("%s%s%s %.0f %%", sep, SigmaSourceName(i), IsHeldTermSource(i) ? " held" : "",
                   100.0 * share);
    sep = ", ";
  }
  return line + "\n";
}

// A note after a lever-arm component that the data do not determine.
const char* LeverSource(const Observability& obs, int k) {
  if (!obs.determined[k]) return "  (has a component along an undetermined direction)";
  if (!obs.from_data[k]) return "  (prior only)";
  return "";
}

// A note after mounting angle k: which rotations about the V axes it depends on (J =
// MountingRpyJacobian) that the data do not determine. For a sideways IMU the vehicle's
// (unobservable) roll is the mounting pitch.
std::string AngleSource(const Observability& obs, const Eigen::Matrix3d& J, int k) {
  static const char* kAxis[3] = {"vehicle roll", "vehicle pitch", "vehicle yaw"};
  std::string held;
  for (int i = 0; i < 3; ++i) {
    if (obs.from_data[i] || std::abs(J(k, i)) < 0.1) continue;
    held +=
        std::string(held.empty() ? "" : ", ") + kAxis[i] + (obs.determined[i] ? " prior" : " held");
  }
  return held.empty() ? "" : "  (from the " + held + ")";
}

nlohmann::json OptionsJson(const EstimatorOptions& o) {
  nlohmann::json j;
  j["velocity_noise_mps"] = o.noise.velocity_sigma_mps;
  j["gyro_noise_radps"] = o.noise.gyro_sigma_radps;
  j["nhc_sigma_mps"] = o.noise.nhc_sigma_mps;
  j["roll_prior_rad"] = NumberOrNull(o.prior.roll_sigma_rad);
  j["pitch_prior_rad"] = NumberOrNull(o.prior.pitch_sigma_rad);
  j["yaw_prior_rad"] = NumberOrNull(o.prior.yaw_sigma_rad);
  j["lever_arm_prior_m"] = VectorJson(o.prior.lever_arm_sigma_m);
  j["nominal_lever_arm_sigma_m"] = VectorJson(o.nominal_lever_arm_sigma_m);
  if (o.nominal_R_VB) {
    j["nominal_R_VB"] = MatrixJson(*o.nominal_R_VB);
    j["nominal_rpy_deg"] = VectorJson(MountingRpyFromR_VB(*o.nominal_R_VB) * kDegPerRad);
  } else {
    j["nominal_R_VB"] = nullptr;
    j["nominal_rpy_deg"] = nullptr;
  }
  j["nominal_lever_arm_B"] = VectorJson(o.nominal_l_B);
  j["vehicle_dynamics"] = {
      {"estimate", o.vehicle.estimate},
      {"K_y_prior_mean", o.vehicle.K_y_prior_mean},
      {"K_y_prior_sigma", NumberOrNull(o.vehicle.K_y_prior_sigma)},
      {"K_z_prior_mean", o.vehicle.K_z_prior_mean},
      {"K_z_prior_sigma", NumberOrNull(o.vehicle.K_z_prior_sigma)},
      {"pitch_centre_x_prior_mean_m", o.vehicle.pitch_centre_x_prior_mean_m},
      {"pitch_centre_x_prior_sigma_m", NumberOrNull(o.vehicle.pitch_centre_x_prior_sigma_m)},
      {"K_c_prior_mean", o.vehicle.K_c_prior_mean},
      {"K_c_prior_sigma", NumberOrNull(o.vehicle.K_c_prior_sigma)},
      {"K_d_prior_mean_m", o.vehicle.K_d_prior_mean_m},
      {"K_d_prior_sigma_m", NumberOrNull(o.vehicle.K_d_prior_sigma_m)},
      {"K_r_prior_mean_s2", o.vehicle.K_r_prior_mean_s2},
      {"K_r_prior_sigma_s2", NumberOrNull(o.vehicle.K_r_prior_sigma_s2)},
      {"roll_centre_height_prior_mean_m", o.vehicle.roll_centre_height_prior_mean_m},
      {"roll_centre_height_prior_sigma_m", o.vehicle.roll_centre_height_prior_sigma_m},
      {"tyre_relaxation_length_m", o.vehicle.tyre_relaxation_length_m},
      {"tyre_saturation", o.vehicle.tyre_saturation},
      {"tyre_saturation_sigma", o.vehicle.tyre_saturation_sigma},
      {"tyre_relaxation_sigma_m", o.vehicle.tyre_relaxation_sigma_m},
      {"rear_load_transfer_s2pm", o.vehicle.rear_load_transfer_s2pm},
      {"rear_load_transfer_sigma_s2pm", o.vehicle.rear_load_transfer_sigma_s2pm},
      {"max_prior_sigmas", NumberOrNull(o.vehicle.max_prior_sigmas)},
      {"accel_half_window_s", o.vehicle.accel_half_window_s},
      {"cornering_half_window_s", o.vehicle.cornering_half_window_s},
      {"drive_resistance_prior_mean_mps2", o.vehicle.drive_resistance_prior_mean_mps2},
      {"drive_resistance_prior_sigma_mps2", o.vehicle.drive_resistance_prior_sigma_mps2},
      {"aero_drag_prior_mean_per_m", o.vehicle.aero_drag_prior_mean_per_m},
      {"aero_drag_prior_sigma_per_m", o.vehicle.aero_drag_prior_sigma_per_m},
      {"road_crossfall_sigma", o.vehicle.road_crossfall_sigma},
      {"road_grade_sigma", o.vehicle.road_grade_sigma}};
  j["outlier_rejection"] = {{"enabled", o.outliers.reject},
                            {"threshold_sigmas", o.outliers.threshold_sigmas},
                            {"max_speed_mps", o.outliers.max_speed_mps},
                            {"max_rate_radps", o.outliers.max_rate_radps}};
  j["min_speed_mps"] = o.min_speed_mps;
  j["robust"] = o.robust;
  j["huber_threshold"] = o.huber_threshold;
  j["revisit_cell_m"] = o.revisit_cell_m;
  j["max_iterations"] = o.max_iterations;
  j["min_samples"] = o.min_samples;
  return j;
}

std::string TimeRangesText(const OutlierReport& o) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(o.time_ranges_s.size(), 8);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& r = o.time_ranges_s[i];
    out +=
        (i ? ", " : "") + (r[0] == r[1] ? Format("%.2f", r[0]) : Format("%.2f-%.2f", r[0], r[1]));
  }
  if (o.time_ranges_s.size() > shown)
    out += Format(" and %zu more ranges", o.time_ranges_s.size() - shown);
  return out;
}

}  // namespace

double ExpectedResidualSigma(const NoiseModel& noise, const Eigen::Matrix3d& R_VB,
                             const Eigen::Vector3d& l_B) {
  const Eigen::Matrix2d C = ResidualCovariance(noise.velocity_sigma_mps, noise.gyro_sigma_radps,
                                               noise.nhc_sigma_mps, R_VB, l_B);
  return std::sqrt(0.5 * C.trace());
}

std::string FormatEstimateText(const EstimateRun& run) {
  const EstimatorSummary& s = run.summary;
  const Observability& obs = s.observability;
  std::string out;
  out += Format("vfe estimate: %s (%s, %zu rows", run.path.c_str(), run.read.format.c_str(),
                run.read.rows_total);
  if (run.read.rows_skipped > 0) out += Format(", %zu bad rows skipped", run.read.rows_skipped);
  out += ")\n";
  if (run.read.rows_skipped > 0) {
    out += Format("  skipped %s (%.1f%% of the data rows)\n", SkippedRangesText(run.read).c_str(),
                  100.0 * run.read.rows_skipped / run.read.rows_total);
  }
  for (const std::string& m : run.read.skip_messages) out += "  skipped: " + m + "\n";
  if (run.read.rows_skipped > run.read.skip_messages.size()) {
    out += Format("  ... and %zu more skipped rows\n",
                  run.read.rows_skipped - run.read.skip_messages.size());
  }
  out += Format("status: %s: %s\n", StatusName(s.status), s.message.c_str());
  const bool usable = s.IsSolutionUsable();
  if (!usable) {
    out += Format(
        "NOT USABLE (%s): no parameter below is determined; the values are the start, not an "
        "estimate (exit status 3).\n",
        StatusName(s.status));
  }

  const Eigen::Matrix3d cov_e = s.covariance.topLeftCorner<3, 3>();
  const Eigen::Vector3d rpy_sigma = MountingRpySigma(s.R_VB, cov_e);
  const Eigen::Matrix3d J = MountingRpyJacobian(s.R_VB);
  static const char* kAngle[3] = {"roll ", "pitch", "yaw  "};
  out +=
      "\nMounting of the IMU in the vehicle, R_BV = euler312(roll, pitch, yaw) (CONVENTIONS.md):\n";
  for (int k = 0; k < 3; ++k) {
    out += Format("  %s %9.4f deg  %-22s%s\n", kAngle[k], s.mounting_rpy_rad[k] * kDegPerRad,
                  Sigma(rpy_sigma[k], kDegPerRad, "deg").c_str(), AngleSource(obs, J, k).c_str());
  }
  out += Format("  1 sigma as rotations about the vehicle axes x, y, z: %s, %s, %s\n",
                Sigma(s.sigma[0], kDegPerRad, "deg").c_str(),
                Sigma(s.sigma[1], kDegPerRad, "deg").c_str(),
                Sigma(s.sigma[2], kDegPerRad, "deg").c_str());
  out += "\nLever arm l_B = p_BoVo_B, from the IMU to the vehicle reference point, in IMU axes:\n";
  static const char* kAxis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    out += Format("  %s     %9.4f m    %-22s%s\n", kAxis[k], s.l_B[k],
                  Sigma(s.sigma[3 + k], 1.0, "m").c_str(), LeverSource(obs, 3 + k));
  }
  const LeverArmV lv = LeverArmInVehicleAxes(s);
  out += "  in vehicle axes, R_VB l_B (x forward, y left, z up): ";
  for (int k = 0; k < 3; ++k)
    out += Format("%s %.4f m %s%s", kAxis[k], lv.l_V[k], Sigma(lv.sigma[k], 1.0, "m").c_str(),
                  k < 2 ? ", " : "\n");
  out +=
      "\nVehicle dynamics (docs/vehicle_terms.md): v_y(Vo) = -K_y v a_y + h w_x(V), v_z(Vo) = "
      "K_z v (a_x + a_r), a_r = a_0 + c_d v^2, + x_pc (w_y(V) - beta w_z(V) - gamma v w_z(V)^2) + "
      "K_c v a_y^2 + K_d v "
      "w_z(V)^2 + K_r a_y w_x(V)\n";
  static const char* kTerm[kVehicleTermCount] = {
      "K_y (rear-tyre slip)      ", "K_z (squat/dive pitch)    ", "x_pc (pitch centre)       ",
      "K_c (cornering rise)      ", "K_d (cornering dive)      ", "K_r (roll-axis shift)     "};
  static const char* kUnit[kVehicleTermCount] = {"s^2/m  ", "s^2/m  ", "m      ",
                                                 "s^4/m^2", "m      ", "s^2    "};
  for (int t = 0; t < kVehicleTermCount; ++t) {
    const VehicleTermSource src = s.vehicle.source[t];
    static const char* kSigmaUnit[kVehicleTermCount] = {"s^2/m",   "s^2/m", "m",
                                                        "s^4/m^2", "m",     "s^2"};
    out +=
        Format(t == 3 ? "  %s %9.2e %s  %-22s  (%s)\n" : "  %s %9.5f %s  %-22s  (%s)\n", kTerm[t],
               s.vehicle.terms[t], kUnit[t], Sigma(s.vehicle.sigma[t], 1.0, kSigmaUnit[t]).c_str(),
               !usable                               ? "not determined"
               : src == VehicleTermSource::kFromData ? "from the data"
               : src == VehicleTermSource::kHeld     ? "held at its prior"
                                                     : "held at its prior");
  }
  out += Format(
      "  h (roll centre above Vo)  %9.5f m        +/- %.3g m (prior; lever arm moved down by it)\n",
      s.vehicle.roll_centre_height_m, s.vehicle.roll_centre_height_sigma_m);
  out += Format(
      "  a_r (drive resistance)    %9.5f m/s^2    +/- %.3g m/s^2 (prior a_0 + c_d v^2 at the "
      "drive's "
      "v = %.1f m/s; not estimated)\n",
      s.vehicle.drive_resistance_mps2, s.vehicle.drive_resistance_sigma_mps2,
      s.vehicle.drive_resistance_speed_mps);
  out += "\nR_VB (maps IMU components to vehicle components, x_V = R_VB x_B):\n";
  for (int i = 0; i < 3; ++i) {
    out += Format("  [%10.7f %10.7f %10.7f]\n", s.R_VB(i, 0), s.R_VB(i, 1), s.R_VB(i, 2));
  }

  out += "\nWhat this drive does not determine:\n";
  // Not usable: nothing is determined or held at a value worth quoting (a solve stopped at
  // max_iterations still has its last iterate's terms, which are not their priors).
  if (!usable)
    out += Format("  - everything: the solve is not usable (%s)\n", StatusName(s.status));
  else
    for (const std::string& u : obs.unobservable) out += "  - " + u + "\n";
  if (usable && !obs.weak.empty()) {
    out += "Weakly determined:\n";
    for (const std::string& w : obs.weak) out += "  - " + w + "\n";
  }
  out += Format("Information: rank %d of 6, condition number %.3g (pitch, yaw, lever arm)\n",
                obs.rank, obs.condition_number);

  const double expected = ExpectedResidualSigma(run.options.noise, s.R_VB, s.l_B);
  out += Format(
      "\nResidual RMS %.4f m/s per component (y, z); the noise model expects %.4f m/s (NHC %g, "
      "velocity %g "
      "m/s, gyro %g rad/s)\n",
      s.residual_rms_mps, expected, run.options.noise.nhc_sigma_mps,
      run.options.noise.velocity_sigma_mps, run.options.noise.gyro_sigma_radps);
  if (usable && s.residual_rms_mps > 1.5 * expected) {
    out += Format(
        "  the residuals are %.2gx the assumed noise: real NHC violations; the covariance comes "
        "from the residuals themselves (--nhc-sigma-mps %.2g would match the weights)\n",
        s.residual_rms_mps / expected, s.residual_rms_mps);
  }
  if (usable && s.covariance_report.noise_share_scale < 1.0) {
    out += Format(
        "  the log varies less than the stated sensor noise allows along directions the drive does "
        "not excite: the noise correction (errors in variables) removed %.2g of the noise's "
        "expected share; the log is less noisy than --velocity-noise-mps %g / --gyro-noise-radps "
        "%g "
        "say (a filtered or simulated log?): state its own noise\n",
        s.covariance_report.noise_share_scale, run.options.noise.velocity_sigma_mps,
        run.options.noise.gyro_sigma_radps);
  }
  if (usable) {
    const CovarianceReport& c = s.covariance_report;
    out += Format(
        "Covariance: sandwich with a HAC middle term, batch means of %d samples (%d batches; "
        "largest lag-1 score correlation %.3f)",
        c.hac_batch_samples, c.hac_batches, c.lag1_correlation);
    if (c.revisit_cells > 0)
      out += Format(
          ", with the correlation between visits of the same ground (%d cells of %g m on the "
          "dead-reckoned path, %d entered more than once)",
          c.revisit_cells, run.options.revisit_cell_m, c.revisited_cells);
    out += "\n";
    out +=
        "  what sets each sigma (its variance by source; docs/vehicle_terms.md, \"Sigma "
        "budget\"):\n";
    for (int k = 0; k < 6; ++k) out += SigmaBudgetLine(s.sigma_budget, k);
  }
  if (run.options.outliers.reject) {
    const OutlierReport& o = s.outliers;
    if (o.rejected == 0) {
      out += "Outliers: none rejected\n";
    } else {
      out += Format("Outliers: %d samples rejected (%d with implausible speed or rate", o.rejected,
                    o.implausible);
      if (o.robust_sigma > 0.0)
        out +=
            Format(", the others beyond %g robust sigmas", run.options.outliers.threshold_sigmas);
      out += ") at t = " + TimeRangesText(o) + " s\n";
    }
  } else {
    out += "Outliers: rejection off (--no-outlier-rejection)\n";
  }
  const std::size_t not_used = static_cast<std::size_t>(s.samples_total - s.samples_used);
  out += Format("Samples: %d used of %d; %zu not used (%zu slower than %g m/s", s.samples_used,
                s.samples_total, not_used, run.samples_slow, run.options.min_speed_mps);
  if (not_used > run.samples_slow)
    out += Format(", %zu rejected as outliers", not_used - run.samples_slow);
  out += ")\n";
  out += Format("Time: read %.3f s, solve %.3f s\n", run.read_seconds, run.solve_seconds);
  return out;
}

nlohmann::json SigmaBudgetJson(const std::array<Vector6d, kSigmaSourceCount>& variance) {
  nlohmann::json sources = nlohmann::json::array(), sigma = nlohmann::json::array();
  for (int i = 0; i < kSigmaSourceCount; ++i) {
    sources.push_back(SigmaSourceName(i));
    sigma.push_back(VectorJson(variance[static_cast<std::size_t>(i)].unaryExpr(&SigmaOfShare)));
  }
  return {{"sources", sources}, {"sigma", sigma}};
}

nlohmann::json EstimateToJson(const EstimateRun& run) {
  const EstimatorSummary& s = run.summary;
  const Observability& obs = s.observability;
  nlohmann::json j;
  j["vfe_version"] = VFE_VERSION;
  j["input"] = {{"path", run.path},
                {"format", run.read.format},
                {"rows_total", run.read.rows_total},
                {"rows_skipped", run.read.rows_skipped},
                {"skip_messages", run.read.skip_messages},
                {"skipped_ranges", run.read.skipped_ranges}};
  j["parameters"] = {kParameterNames[0], kParameterNames[1], kParameterNames[2],
                     kParameterNames[3], kParameterNames[4], kParameterNames[5]};
  j["R_VB"] = MatrixJson(s.R_VB);
  j["rpy_deg"] = VectorJson(s.mounting_rpy_rad * kDegPerRad);
  j["rpy_std_deg"] =
      VectorJson(MountingRpySigma(s.R_VB, s.covariance.topLeftCorner<3, 3>()) * kDegPerRad);
  j["lever_arm_B"] = VectorJson(s.l_B);
  const LeverArmV lv = LeverArmInVehicleAxes(s);
  j["lever_arm_V"] = VectorJson(lv.l_V);
  j["lever_arm_V_std"] = VectorJson(lv.sigma);
  j["std"] = VectorJson(s.sigma);
  j["covariance"] = MatrixJson(s.covariance);
  j["covariance_full"] = MatrixJson(s.covariance_full);
  j["vehicle_dynamics"] = {
      {"K_y", s.vehicle.terms[0]},
      {"K_z", s.vehicle.terms[1]},
      {"pitch_centre_x_m", s.vehicle.terms[2]},
      {"K_y_std", NumberOrNull(s.vehicle.sigma[0])},
      {"K_z_std", NumberOrNull(s.vehicle.sigma[1])},
      {"pitch_centre_x_std_m", NumberOrNull(s.vehicle.sigma[2])},
      {"K_c", s.vehicle.terms[3]},
      {"K_c_std", NumberOrNull(s.vehicle.sigma[3])},
      {"K_d_m", s.vehicle.terms[4]},
      {"K_d_std_m", NumberOrNull(s.vehicle.sigma[4])},
      {"K_r_s2", s.vehicle.terms[5]},
      {"K_r_std_s2", NumberOrNull(s.vehicle.sigma[5])},
      {"roll_centre_height_m", s.vehicle.roll_centre_height_m},
      {"roll_centre_height_std_m", s.vehicle.roll_centre_height_sigma_m},
      {"pitch_rate_yaw_share", s.vehicle.pitch_rate_yaw_share},
      {"pitch_rate_roll_share", s.vehicle.pitch_rate_roll_share},
      {"drive_resistance_mps2", s.vehicle.drive_resistance_mps2},
      {"drive_resistance_std_mps2", s.vehicle.drive_resistance_sigma_mps2},
      {"drive_resistance_speed_mps", s.vehicle.drive_resistance_speed_mps},
      {"estimated", s.vehicle.estimated},
      {"source",
       {VehicleTermSourceName(s.vehicle.source[0]), VehicleTermSourceName(s.vehicle.source[1]),
        VehicleTermSourceName(s.vehicle.source[2]), VehicleTermSourceName(s.vehicle.source[3]),
        VehicleTermSourceName(s.vehicle.source[4]), VehicleTermSourceName(s.vehicle.source[5])}}};
  nlohmann::json ranges = nlohmann::json::array();
  for (const auto& r : s.outliers.time_ranges_s) ranges.push_back({r[0], r[1]});
  j["outliers"] = {{"rejected", s.outliers.rejected},
                   {"implausible", s.outliers.implausible},
                   {"robust_sigma", s.outliers.robust_sigma},
                   {"time_ranges_s", ranges}};
  j["sigma_budget"] = SigmaBudgetJson(s.sigma_budget.variance);
  j["covariance_method"] = {{"hac_batch_samples", s.covariance_report.hac_batch_samples},
                            {"hac_batches", s.covariance_report.hac_batches},
                            {"lag1_correlation", s.covariance_report.lag1_correlation},
                            {"revisit_cells", s.covariance_report.revisit_cells},
                            {"revisited_cells", s.covariance_report.revisited_cells},
                            {"residual_ratio", s.covariance_report.residual_ratio},
                            {"noise_share_scale", s.covariance_report.noise_share_scale}};
  j["converged"] = s.status == Status::kConverged;
  j["usable"] = s.IsSolutionUsable();
  j["exit_status"] = s.IsSolutionUsable() ? 0 : 3;
  j["status"] = StatusName(s.status);
  j["message"] = s.message;
  j["iterations"] = s.iterations;
  j["samples_used"] = s.samples_used;
  j["samples_total"] = s.samples_total;
  j["samples_slow"] = run.samples_slow;
  j["rows_skipped"] = run.read.rows_skipped;
  j["residual_rms_mps"] = NumberOrNull(s.residual_rms_mps);
  j["residual_rms_expected_mps"] =
      NumberOrNull(ExpectedResidualSigma(run.options.noise, s.R_VB, s.l_B));
  j["final_cost"] = NumberOrNull(s.final_cost);
  nlohmann::json o;
  o["eigenvalues"] = VectorJson(obs.eigenvalues);
  o["condition_number"] = NumberOrNull(obs.condition_number);
  o["rank"] = obs.rank;
  o["determined"] = obs.determined;
  o["from_data"] = obs.from_data;
  o["unobservable"] = obs.unobservable;
  o["weak"] = obs.weak;
  j["observability"] = o;
  j["options"] = OptionsJson(run.options);
  j["timing_s"] = {{"read", run.read_seconds}, {"solve", run.solve_seconds}};
  return j;
}

void WriteJsonFile(const std::string& path, const nlohmann::json& json) {
  WriteTextFileAtomically(path, json.dump(2) + "\n");  // complete or absent (output_file.h)
}

}  // namespace vfe
