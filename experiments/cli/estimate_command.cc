// `vfe estimate LOG [options]`: the mounting (R_VB, l_B) of the IMU of a logged drive, with what
// the drive could not determine. Parses arguments, maps them onto vfe::EstimatorOptions and calls
// the libraries (experiments/estimate/estimate_run.h, experiments/estimate/estimate_output.h). Bad
// input: UsageError, exit status 2. A result that is not usable (not converged, too few moving
// samples): its report and JSON are written, exit status 3.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimator/convergence.h"
#include "estimator/rotation.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/option_parsing.h"
#include "experiments/estimate/estimate_output.h"
#include "experiments/estimate/estimate_run.h"
#include "experiments/import/log_import_text.h"
#include "experiments/io/output_file.h"

namespace vfe::cli {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

struct EstimateArgs {
  std::string log_path;
  std::string nominal_rpy_deg;
  std::string nominal_lever_arm_m;
  std::string nominal_lever_arm_sigma_m;
  std::optional<double> velocity_noise_mps;
  std::optional<double> gyro_noise_radps;
  std::optional<double> nhc_sigma_mps;
  std::string roll_prior_deg;
  std::optional<double> min_speed_mps;
  std::optional<double> revisit_cell_m;
  bool robust = false;
  std::string ky_prior;
  std::string kz_prior;
  std::string pitch_centre_prior;
  std::string kc_prior;
  std::string kd_prior;
  std::string kr_prior;
  std::string roll_centre_prior;
  std::string drive_resistance_prior;
  std::string aero_drag_prior;
  std::optional<double> tyre_relaxation_length_m;
  std::optional<double> tyre_saturation;
  std::optional<double> tyre_saturation_sigma;
  std::optional<double> tyre_relaxation_sigma_m;
  std::optional<double> rear_load_transfer_s2pm;
  std::optional<double> rear_load_transfer_sigma_s2pm;
  std::optional<double> road_crossfall_sigma_percent;
  std::optional<double> road_grade_sigma_percent;
  std::optional<double> max_prior_sigmas;
  bool no_vehicle_terms = false;
  std::optional<double> accel_half_window_s;
  std::optional<double> cornering_half_window_s;
  bool no_outlier_rejection = false;
  std::optional<double> outlier_threshold_sigmas;
  bool skip_bad_rows = false;
  double max_skip_fraction = 0.1;  // --skip-bad-rows refuses a log with more bad rows
  std::string json_path;
  // --convergence (given with or without a CSV path: count() > 0) and its step
  const CLI::Option* convergence = nullptr;
  std::string convergence_csv;
  std::optional<double> convergence_step_s;
  bool quiet = false;
};

// Shortest readable text of a default value for the help ("0.05", "0.00073", "1").
std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// "MEAN,SIGMA" of a vehicle-dynamics prior (s^2/m; SIGMA > 0 or 'inf').
// MEAN,SIGMA of a prior in `unit`; SIGMA > 0 or 'inf', or >= 0 and finite when zero_sigma_ok.
void ParsePrior(const std::string& text, const char* option, double* mean, double* sigma,
                const char* unit = "s^2/m", const char* example = "0.005,0.005",
                bool zero_sigma_ok = false) {
  const std::vector<std::string_view> fields = SplitOn(text, ',');
  bool ok = fields.size() == 2 && ParseFiniteDouble(fields[0], mean);
  if (ok) {
    if (fields[1] == "inf" && !zero_sigma_ok) {
      *sigma = std::numeric_limits<double>::infinity();
    } else {
      ok = ParseFiniteDouble(fields[1], sigma) && (*sigma > 0.0 || (zero_sigma_ok && *sigma == 0));
    }
  }
  if (!ok) {
    throw UsageError(std::string(option) + " expects MEAN,SIGMA in " + unit +
                     (zero_sigma_ok ? " with SIGMA >= 0" : " with SIGMA > 0 or 'inf'") + ", e.g. " +
                     example + "; got '" + text + "'");
  }
}

EstimatorOptions MakeOptions(const EstimateArgs& a) {
  EstimatorOptions o;
  if (!a.nominal_rpy_deg.empty()) {
    o.nominal_R_VB = R_VB_FromMountingRpy(
        ParseTriple(a.nominal_rpy_deg, "--nominal-rpy-deg", "R,P,Y (deg)") * kRadPerDeg);
  }
  if (!a.nominal_lever_arm_m.empty())
    o.nominal_l_B = ParseTriple(a.nominal_lever_arm_m, "--nominal-lever-arm-m", "X,Y,Z (m)");
  if (!a.nominal_lever_arm_sigma_m.empty()) {
    o.nominal_lever_arm_sigma_m =
        ParseTriple(a.nominal_lever_arm_sigma_m, "--nominal-lever-arm-sigma-m", "X,Y,Z (m)");
    for (int i = 0; i < 3; ++i) {
      if (!(o.nominal_lever_arm_sigma_m[i] >= 0.0))
        throw UsageError(
            "--nominal-lever-arm-sigma-m expects X,Y,Z >= 0 m (inf: not stated), got '" +
            a.nominal_lever_arm_sigma_m + "'");
    }
  }
  if (a.velocity_noise_mps)
    o.noise.velocity_sigma_mps = NonNegative(*a.velocity_noise_mps, "--velocity-noise-mps");
  if (a.gyro_noise_radps)
    o.noise.gyro_sigma_radps = NonNegative(*a.gyro_noise_radps, "--gyro-noise-radps");
  if (a.nhc_sigma_mps) o.noise.nhc_sigma_mps = NonNegative(*a.nhc_sigma_mps, "--nhc-sigma-mps");
  if (!a.roll_prior_deg.empty()) {
    double deg;
    if (a.roll_prior_deg == "inf" || a.roll_prior_deg == "none") {
      o.prior.roll_sigma_rad = std::numeric_limits<double>::infinity();
    } else if (ParseFiniteDouble(a.roll_prior_deg, &deg) && deg > 0.0) {
      o.prior.roll_sigma_rad = deg * kRadPerDeg;
    } else {
      throw UsageError("--roll-prior-deg expects a positive number of degrees or 'inf', got '" +
                       a.roll_prior_deg + "'");
    }
  }
  if (a.min_speed_mps) {
    o.min_speed_mps = NonNegative(*a.min_speed_mps, "--min-speed-mps");
  }
  if (a.revisit_cell_m) o.revisit_cell_m = NonNegative(*a.revisit_cell_m, "--revisit-cell-m");
  o.robust = a.robust;
  if (!a.ky_prior.empty())
    ParsePrior(a.ky_prior, "--ky-prior-s2pm", &o.vehicle.K_y_prior_mean,
               &o.vehicle.K_y_prior_sigma);
  if (!a.kz_prior.empty())
    ParsePrior(a.kz_prior, "--kz-prior-s2pm", &o.vehicle.K_z_prior_mean,
               &o.vehicle.K_z_prior_sigma);
  if (!a.pitch_centre_prior.empty())
    ParsePrior(a.pitch_centre_prior, "--pitch-centre-prior-m",
               &o.vehicle.pitch_centre_x_prior_mean_m, &o.vehicle.pitch_centre_x_prior_sigma_m, "m",
               "1.4,1.5");
  if (!a.kc_prior.empty())
    ParsePrior(a.kc_prior, "--kc-prior-s4pm2", &o.vehicle.K_c_prior_mean,
               &o.vehicle.K_c_prior_sigma, "s^4/m^2", "5e-5,1e-4");
  if (!a.kd_prior.empty())
    ParsePrior(a.kd_prior, "--kd-prior-m", &o.vehicle.K_d_prior_mean_m,
               &o.vehicle.K_d_prior_sigma_m, "m", "0,0.01");
  if (!a.kr_prior.empty())
    ParsePrior(a.kr_prior, "--kr-prior-s2", &o.vehicle.K_r_prior_mean_s2,
               &o.vehicle.K_r_prior_sigma_s2, "s^2", "0,0.1");
  if (!a.roll_centre_prior.empty())
    ParsePrior(a.roll_centre_prior, "--roll-centre-prior-m",
               &o.vehicle.roll_centre_height_prior_mean_m,
               &o.vehicle.roll_centre_height_prior_sigma_m, "m", "0.15,0.1", true);
  if (!a.drive_resistance_prior.empty())
    ParsePrior(a.drive_resistance_prior, "--drive-resistance-prior-mps2",
               &o.vehicle.drive_resistance_prior_mean_mps2,
               &o.vehicle.drive_resistance_prior_sigma_mps2, "m/s^2", "0.12,0.075", true);
  if (!a.aero_drag_prior.empty())
    ParsePrior(a.aero_drag_prior, "--aero-drag-prior-per-m", &o.vehicle.aero_drag_prior_mean_per_m,
               &o.vehicle.aero_drag_prior_sigma_per_m, "1/m", "2.6e-4,1.3e-4", true);
  if (a.tyre_relaxation_length_m)
    o.vehicle.tyre_relaxation_length_m =
        NonNegative(*a.tyre_relaxation_length_m, "--tyre-relaxation-length-m");
  if (a.tyre_saturation)
    o.vehicle.tyre_saturation = NonNegative(*a.tyre_saturation, "--tyre-saturation");
  if (a.tyre_saturation_sigma)
    o.vehicle.tyre_saturation_sigma =
        NonNegative(*a.tyre_saturation_sigma, "--tyre-saturation-sigma");
  if (a.tyre_relaxation_sigma_m)
    o.vehicle.tyre_relaxation_sigma_m =
        NonNegative(*a.tyre_relaxation_sigma_m, "--tyre-relaxation-sigma-m");
  if (a.rear_load_transfer_s2pm)
    o.vehicle.rear_load_transfer_s2pm =
        NonNegative(*a.rear_load_transfer_s2pm, "--rear-load-transfer-s2pm");
  if (a.rear_load_transfer_sigma_s2pm)
    o.vehicle.rear_load_transfer_sigma_s2pm =
        NonNegative(*a.rear_load_transfer_sigma_s2pm, "--rear-load-transfer-sigma-s2pm");
  if (a.road_crossfall_sigma_percent)
    o.vehicle.road_crossfall_sigma =
        0.01 * NonNegative(*a.road_crossfall_sigma_percent, "--road-crossfall-sigma-percent");
  if (a.road_grade_sigma_percent)
    o.vehicle.road_grade_sigma =
        0.01 * NonNegative(*a.road_grade_sigma_percent, "--road-grade-sigma-percent");
  if (a.max_prior_sigmas)
    o.vehicle.max_prior_sigmas = Positive(*a.max_prior_sigmas, "--max-prior-sigmas");
  o.vehicle.estimate = !a.no_vehicle_terms;
  if (a.accel_half_window_s)
    o.vehicle.accel_half_window_s = Positive(*a.accel_half_window_s, "--accel-half-window-s");
  if (a.cornering_half_window_s)
    o.vehicle.cornering_half_window_s =
        NonNegative(*a.cornering_half_window_s, "--cornering-half-window-s");
  o.outliers.reject = !a.no_outlier_rejection;
  if (a.outlier_threshold_sigmas)
    o.outliers.threshold_sigmas =
        Positive(*a.outlier_threshold_sigmas, "--outlier-threshold-sigmas");
  std::string error;
  if (!o.IsValid(&error)) throw UsageError("invalid estimator options: " + error);
  return o;
}

void Run(const EstimateArgs& args) {
  if (!args.json_path.empty()) CheckOutput(args.json_path, "--json");
  if (!args.convergence_csv.empty()) CheckOutput(args.convergence_csv, "--convergence");
  const EstimatorOptions options = MakeOptions(args);
  ImuLogReadOptions read_options;
  read_options.skip_bad_rows = args.skip_bad_rows;
  read_options.max_skip_fraction = args.max_skip_fraction;
  EstimateRun run;
  try {
    run = EstimateFromFile(args.log_path, options, read_options);
  } catch (const ImuLogError& e) {
    throw UsageError(e.what());
  }
  if (!args.quiet) std::fputs(FormatEstimateText(run).c_str(), stdout);
  if (!args.json_path.empty()) WriteJsonFile(args.json_path, EstimateToJson(run));
  if (args.convergence->count() > 0) {
    // The log again (EstimateRun keeps the result, not the samples); the same reader options.
    const ImuLog log = ReadImuLog(args.log_path, read_options);
    const double duration = log.empty() ? 0.0 : log.back().t - log.front().t;
    const double step = args.convergence_step_s
                            ? Positive(*args.convergence_step_s, "--convergence-step-s")
                            : DefaultConvergenceStep(duration);
    const std::vector<ConvergencePoint> curve = ConvergenceCurve(log, options, step);
    if (!args.quiet) {
      std::printf("\nConvergence (sigma versus drive time, %zu prefixes every %g s; V axes):\n",
                  curve.size(), step);
      for (const std::string& line : ConvergenceSentences(curve))
        std::printf("  - %s\n", line.c_str());
    }
    if (!args.convergence_csv.empty())
      WriteTextFileAtomically(args.convergence_csv, ConvergenceCsv(curve));
  }
  if (!run.summary.IsSolutionUsable()) {
    std::fprintf(stderr, "vfe: estimate: the solution is not usable (%s): %s\n",
                 StatusName(run.summary.status), run.summary.message.c_str());
    throw ExitStatus{3};
  }
}

}  // namespace

void AddEstimateCommand(CLI::App& app) {
  auto args = std::make_shared<EstimateArgs>();
  const EstimatorOptions defaults;
  CLI::App* cmd = app.add_subcommand("estimate",
                                     "estimate the IMU mounting (R_VB, lever arm l_B) of a logged "
                                     "drive from the non-holonomic constraints");
  cmd->add_option("LOG", args->log_path,
                  "CSV with header columns t,vx,vy,vz,wx,wy,wz (s, v_B m/s, w_B rad/s; any order, "
                  "extra columns "
                  "ignored) or a vfe HDF5 log (/imu/t, /imu/v_B, /imu/w_B)")
      ->required();
  cmd->add_option("--nominal-rpy-deg", args->nominal_rpy_deg,
                  "R,P,Y: nominal mounting angles in degrees, R_BV = euler312(roll, pitch, yaw); "
                  "also the centre of the roll prior (none: the estimator initialises itself from "
                  "the data)")
      ->default_str("none");
  cmd->add_option("--nominal-lever-arm-m", args->nominal_lever_arm_m,
                  "X,Y,Z: nominal lever arm l_B from the IMU to the vehicle reference point, in "
                  "IMU axes, m; "
                  "held there along directions the drive does not excite")
      ->default_str("0,0,0");
  cmd->add_option("--nominal-lever-arm-sigma-m", args->nominal_lever_arm_sigma_m,
                  "X,Y,Z: how well the nominal lever arm is known, 1 sigma per IMU axis, m; where "
                  "the drive does not determine the lever arm and it is confounded with pitch/yaw "
                  "(a one-way turn at one speed), their sigma then includes its error instead of "
                  "being conditional on it")
      ->default_str("inf,inf,inf (not stated)");
  cmd->add_option("--velocity-noise-mps", args->velocity_noise_mps,
                  "white noise sigma of each axis of v_B, m/s")
      ->default_str(Num(defaults.noise.velocity_sigma_mps));
  cmd->add_option("--gyro-noise-radps", args->gyro_noise_radps,
                  "white noise sigma of each axis of w_B, rad/s")
      ->default_str(Num(defaults.noise.gyro_sigma_radps));
  cmd->add_option("--nhc-sigma-mps", args->nhc_sigma_mps,
                  "sigma of the NHC violations (sideslip, vertical) at the reference point, m/s")
      ->default_str(Num(defaults.noise.nhc_sigma_mps));
  cmd->add_option("--roll-prior-deg", args->roll_prior_deg,
                  "sigma of the roll prior in degrees, or 'inf' for none (roll is unobservable "
                  "from the NHC)")
      ->default_str(Num(defaults.prior.roll_sigma_rad / kRadPerDeg));
  cmd->add_option("--min-speed-mps", args->min_speed_mps,
                  "samples slower than this are not used, m/s")
      ->default_str(Num(defaults.min_speed_mps));
  cmd->add_option("--revisit-cell-m", args->revisit_cell_m,
                  "the covariance adds the correlation between visits of the same ground (laps "
                  "over the same road), for cells of this side on the dead-reckoned path, m (0: "
                  "time batches only)")
      ->default_str(Num(defaults.revisit_cell_m));
  cmd->add_flag("--robust", args->robust,
                "Huber loss (iteratively reweighted least squares) against outliers");
  cmd->add_option("--ky-prior-s2pm", args->ky_prior,
                  "MEAN,SIGMA: prior of the rear-tyre slip coefficient K_y, v_y(Vo) = -K_y v a_y, "
                  "s^2/m (docs/vehicle_terms.md)")
      ->default_str(Num(defaults.vehicle.K_y_prior_mean) + "," +
                    Num(defaults.vehicle.K_y_prior_sigma));
  cmd->add_option("--kz-prior-s2pm", args->kz_prior,
                  "MEAN,SIGMA: prior of the squat/dive pitch coefficient K_z, v_z(Vo) = K_z v (a_x "
                  "+ a_r), s^2/m")
      ->default_str(Num(defaults.vehicle.K_z_prior_mean) + "," +
                    Num(defaults.vehicle.K_z_prior_sigma));
  cmd->add_option(
         "--pitch-centre-prior-m", args->pitch_centre_prior,
         "MEAN,SIGMA: prior of the pitch centre x_pc ahead of Vo, v_z(Vo) = x_pc w_y(V), m")
      ->default_str(Num(defaults.vehicle.pitch_centre_x_prior_mean_m) + "," +
                    Num(defaults.vehicle.pitch_centre_x_prior_sigma_m));
  cmd->add_option("--kc-prior-s4pm2", args->kc_prior,
                  "MEAN,SIGMA: prior of the cornering rise K_c, v_z(Vo) = K_c v a_y^2 (body roll "
                  "times rear slip, squat under the cornering drag), s^4/m^2")
      ->default_str(Num(defaults.vehicle.K_c_prior_mean) + "," +
                    Num(defaults.vehicle.K_c_prior_sigma));
  cmd->add_option("--kd-prior-m", args->kd_prior,
                  "MEAN,SIGMA: prior of the cornering dive K_d, v_z(Vo) = K_d v w_z(V)^2 (the body "
                  "pitching under the steered front wheels' cornering drag), m")
      ->default_str(Num(defaults.vehicle.K_d_prior_mean_m) + "," +
                    Num(defaults.vehicle.K_d_prior_sigma_m));
  cmd->add_option(
         "--kr-prior-s2", args->kr_prior,
         "MEAN,SIGMA: prior of the roll-axis shift K_r, v_z(Vo) = K_r a_y w_x(V) (the axis "
         "the body rolls about moves sideways by K_r a_y in a turn), s^2 (m per m/s^2)")
      ->default_str(Num(defaults.vehicle.K_r_prior_mean_s2) + "," +
                    Num(defaults.vehicle.K_r_prior_sigma_s2));
  cmd->add_option("--roll-centre-prior-m", args->roll_centre_prior,
                  "MEAN,SIGMA: the rear roll centre's height above Vo, m; the lever arm found by "
                  "the NHC ends on the roll axis and is moved down by MEAN (0,0: a rigid body)")
      ->default_str(Num(defaults.vehicle.roll_centre_height_prior_mean_m) + "," +
                    Num(defaults.vehicle.roll_centre_height_prior_sigma_m));
  cmd->add_option("--drive-resistance-prior-mps2", args->drive_resistance_prior,
                  "MEAN,SIGMA: the speed-independent part a_0 of the drive resistance a_r = a_0 + "
                  "c_d v^2 (rolling resistance per unit mass) the tyres push against at constant "
                  "speed, under which the body squats as under an acceleration; m/s^2, not "
                  "estimated, SIGMA considered (0,0: none)")
      ->default_str(Num(defaults.vehicle.drive_resistance_prior_mean_mps2) + "," +
                    Num(defaults.vehicle.drive_resistance_prior_sigma_mps2));
  cmd->add_option("--aero-drag-prior-per-m", args->aero_drag_prior,
                  "MEAN,SIGMA: the aerodynamic part c_d of the drive resistance a_r = a_0 + c_d "
                  "v^2 (rho C_d A / 2m), evaluated at the drive's speed; 1/m, not estimated, SIGMA "
                  "considered (0,0: none)")
      ->default_str(Num(defaults.vehicle.aero_drag_prior_mean_per_m) + "," +
                    Num(defaults.vehicle.aero_drag_prior_sigma_per_m));
  cmd->add_option("--tyre-relaxation-length-m", args->tyre_relaxation_length_m,
                  "the tyres' lateral relaxation length: the slip term lags the lateral "
                  "acceleration by this distance travelled, m (0: no lag)")
      ->default_str(Num(defaults.vehicle.tyre_relaxation_length_m));
  cmd->add_option("--tyre-saturation", args->tyre_saturation,
                  "kappa: the tyres' slip angle grows by 1 + kappa (a_y / g)^2 near the grip "
                  "limit (the Magic Formula's inverse; 0: a linear tyre)")
      ->default_str(Num(defaults.vehicle.tyre_saturation));
  cmd->add_option("--tyre-saturation-sigma", args->tyre_saturation_sigma,
                  "the saturation kappa's uncertainty, considered in the reported sigma (the grip "
                  "limit mu 0.8-1.1 on dry roads; 0: kappa exact)")
      ->default_str(Num(defaults.vehicle.tyre_saturation_sigma));
  cmd->add_option("--tyre-relaxation-sigma-m", args->tyre_relaxation_sigma_m,
                  "the slip lag's uncertainty beyond the tyres' relaxation length (their length, "
                  "and the rear axle's own lag K_y v^2), considered in the reported sigma, m (0: "
                  "the length exact)")
      ->default_str(Num(defaults.vehicle.tyre_relaxation_sigma_m));
  cmd->add_option("--rear-load-transfer-s2pm", args->rear_load_transfer_s2pm,
                  "eps = h / (g l_f): under a longitudinal acceleration a_x the rear axle carries "
                  "1 + eps a_x of its static load, and its slip grows as the load falls, s^2/m "
                  "(0: the slip independent of a_x)")
      ->default_str(Num(defaults.vehicle.rear_load_transfer_s2pm));
  cmd->add_option("--rear-load-transfer-sigma-s2pm", args->rear_load_transfer_sigma_s2pm,
                  "its uncertainty, considered in the reported sigma, s^2/m (0: eps exact)")
      ->default_str(Num(defaults.vehicle.rear_load_transfer_sigma_s2pm));
  cmd->add_option("--road-crossfall-sigma-percent", args->road_crossfall_sigma_percent,
                  "the road's cross slope in the car's frame, 1 sigma about level, %: the rear "
                  "tyres hold the car against it as against a lateral acceleration, a yaw offset "
                  "K_y g c no drive separates (considered in the sigma; 0: a level road)")
      ->default_str(Num(100.0 * defaults.vehicle.road_crossfall_sigma));
  cmd->add_option("--road-grade-sigma-percent", args->road_grade_sigma_percent,
                  "the road's mean grade over the drive, 1 sigma about level, %: the tyres push "
                  "against it as against the drive resistance, a squat K_z g grade no drive "
                  "separates from the pitch (considered in the sigma; 0: a level road or a loop)")
      ->default_str(Num(100.0 * defaults.vehicle.road_grade_sigma));
  cmd->add_option("--max-prior-sigmas", args->max_prior_sigmas,
                  "a vehicle term the data put further than this many prior sigmas from its prior "
                  "mean is implausible (the drive's NHC violations are not the modelled ones) and "
                  "held at its prior")
      ->default_str(Num(defaults.vehicle.max_prior_sigmas));
  cmd->add_flag("--no-vehicle-terms", args->no_vehicle_terms,
                "hold K_y, K_z, x_pc, K_c, K_d, K_r at their prior means instead of estimating "
                "them (their prior "
                "sigma still enters the other sigmas)");
  cmd->add_option("--accel-half-window-s", args->accel_half_window_s,
                  "a_x is the speed's central difference over +- this, s")
      ->default_str(Num(defaults.vehicle.accel_half_window_s));
  cmd->add_option("--cornering-half-window-s", args->cornering_half_window_s,
                  "the cornering terms' yaw rate is its local quadratic fit over +- this, s: the "
                  "manoeuvre's, without a rough road's 1-2 Hz fluctuations (0: each sample's own)")
      ->default_str(Num(defaults.vehicle.cornering_half_window_s));
  cmd->add_flag("--no-outlier-rejection", args->no_outlier_rejection,
                "keep every sample (without it, gross outliers are rejected and listed in the "
                "output)");
  cmd->add_option("--outlier-threshold-sigmas", args->outlier_threshold_sigmas,
                  "reject samples whose whitened residual exceeds this many robust sigmas")
      ->default_str(Num(defaults.outliers.threshold_sigmas));
  cmd->add_flag("--skip-bad-rows", args->skip_bad_rows,
                "skip rows with bad values (non-numeric, NaN/Inf, time not increasing) and count "
                "them in the output, "
                "instead of stopping at the first");
  cmd->add_option("--max-skip-fraction", args->max_skip_fraction,
                  "with --skip-bad-rows: stop (exit 2) when more than this fraction of the data "
                  "rows is bad; 1 accepts any")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--convergence", args->convergence_csv,
                  "also solve every prefix of the drive (every --convergence-step-s) and say when "
                  "each parameter is determined and its sigma after a quarter, half and all of the "
                  "drive; CSV: write "
                  "sigma versus drive time there (angles about V's axes in deg, lever arm along V "
                  "in m)")
      ->expected(0, 1);
  args->convergence = cmd->get_option("--convergence");
  cmd->add_option("--convergence-step-s", args->convergence_step_s,
                  "prefix step of --convergence, s; when not given: the duration / 50 rounded up "
                  "to 1, 2 or 5 x 10^k s");
  cmd->add_option("--json", args->json_path,
                  "also write the result as JSON to this file (keys: docs/real_logs.md)");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on stdout");
  cmd->callback([args] { Run(*args); });
}

}  // namespace vfe::cli
