// The Gauss-Newton NHC estimator of the vehicle-frame extrinsics (docs/seed_derivation.txt,
// docs/CONVENTIONS.md).
//
// Model (seed): v_V = R_VB * (v_B + w_B x l_B). The non-holonomic constraints say rows y and z of
// v_V are zero, up to the vehicle-dynamics terms (docs/vehicle_terms_derivation.txt): rear-tyre
// slip v_y(Vo) = -K_y s a_y with a_y = s w_z(V), squat/dive pitch v_z(Vo) = K_z s (a_x + a_r) (s
// the speed, a_x its smoothed rate of change, a_r the drive resistance), the pitch centre v_z(Vo) =
// x_pc (w_y(V) - beta w_z(V) - gamma s w_z(V)^2) (beta the yaw rate's share that a roll error puts
// into the pitch rate, gamma the body roll's), the cornering rise v_z(Vo) = K_c s a_y^2 and the
// cornering dive v_z(Vo) = K_d s w_z(V)^2 and the roll axis's shift in turns v_z(Vo) = K_r a_y
// w_x(V). Parameters x = (e, l_B, K_y, K_z, x_pc, K_c, K_d, K_r): e are
// small 3-1-2 Euler angles about the V axes with R_VB = euler312(e) * Rbar_VB, l_B is the lever arm
// p_BoVo_B. Measurement: rows 2-3 of euler312(e) * Rbar_VB * (v_B + w_B x l_B) minus the terms = 0
// + w (nhc_measurement.h). Jacobians at e = 0 with a = Rbar_VB (v_B + w_B x lbar_B): the seed's H1
// = [[a3, 0, -a1], [-a2, a1, 0]] and H2 = rows 2-3 of Rbar_VB [w_B x], plus the vehicle terms'
// (nhc_measurement.h). Each Gauss-Newton step solves the stacked weighted least squares and applies
// Rbar_VB <- euler312(e_hat) Rbar_VB, lbar_B <- l_hat_B, k <- k_hat.
//
// Options -> Solve -> Summary: a failed solve is a Summary with a Status and a message, never an
// exception.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "estimator/imu_sample.h"
#include "estimator/observability.h"
#include "estimator/revisit_clusters.h"
#include "estimator/sample_moments.h"

namespace vfe {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Parameter order everywhere (vectors, covariances, files): roll, pitch, yaw as rotations e about
// the V axes (rad), then lever arm l_B x, y, z (m).
inline constexpr const char* kParameterNames[6] = {"roll",        "pitch",       "yaw",
                                                   "lever_arm_x", "lever_arm_y", "lever_arm_z"};

struct NoiseModel {
  double velocity_sigma_mps = 0.05;  // white noise on each axis of v_B
  // white noise on each axis of w_B (0.25 deg/sqrt(h) MEMS at 100 Hz)
  double gyro_sigma_radps = 7.3e-4;
  double nhc_sigma_mps = 0.05;  // NHC violations at Vo (tyre slip, suspension), each of y and z
};

// Gaussian priors on the parameters, centred on the nominal (R0_VB, l0_B): R_VB = R1(d1) R2(d2)
// R3(d3) R0_VB, the prior says d ~ N(0, diag(sigma^2)); l_B - l0_B ~ N(0, diag(sigma^2)). Infinity
// means no prior.
struct Prior {
  // 1 deg: roll is unobservable from the NHC (CONVENTIONS fact 1)
  double roll_sigma_rad = 0.0174532925199432957;
  double pitch_sigma_rad = std::numeric_limits<double>::infinity();
  double yaw_sigma_rad = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lever_arm_sigma_m =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
};

// The vehicle-dynamics terms of the measurement model (docs/vehicle_terms.md). Prior defaults from
// the vehicle-dynamics literature: K_y is the rear axle's cornering compliance, alpha_r / a_y =
// m_rear / C_alpha,rear, 2-4 deg/g on production cars (Bundorf & Leffert, SAE 760713, 1976;
// Gillespie, Fundamentals of Vehicle Dynamics, 1992, ch. 6), i.e. 0.0036-0.0071 s^2/m; K_z = -(the
// pitch gradient), 1-3 deg/g under braking and acceleration (Gillespie ch. 7; Milliken & Milliken,
// Race Car Vehicle Dynamics, 1995, ch. 18), i.e. -(0.0018-0.0053) s^2/m. Weak priors: sigma equal
// to the mean's magnitude, so a car without slip (K = 0) is one sigma away. x_pc: where the body
// pitches about (its pitch centre), ahead of Vo; a body on front and rear springs of similar rates
// pitches about a point near mid-wheelbase (Gillespie ch. 5, bounce and pitch centres), half a
// 2.7 m wheelbase, with a sigma of a wheelbase's half. K_c: in a turn the body rolls by phi =
// R_phi a_y, which turns the rear axle's sideslip v_y(Vo) = -K_y v a_y into its z axis, v_z(Vo) =
// R_phi K_y v a_y^2 (roll gradients 3-7 deg/g, Gillespie ch. 8: 0.0053-0.0125 rad per m/s^2, so
// 1.9e-5 to 8.9e-5 s^4/m^2), and the cornering drag K_y a_y^2 squats it as the drive resistance
// does (K_z K_y, -0.6e-5 to -3.8e-5 s^4/m^2, of either sign where anti-squat geometry reverses
// it); the MuJoCo car's, by regression of its truth at Vo, is 8e-5 (with K_d beside it). Weak
// prior: 5e-5 +- 1e-4. K_d: the steered front wheels turn their lateral force m_f a_y by the steer
// angle delta = L w_z / v (Ackermann), a drag m_f a_y delta = m_f L w_z^2 that the drive holds the
// speed against; the pair of forces pitches the body as braking and driving do, by a share of the
// pitch gradient that the drive layout and the anti-dive and anti-squat geometry set, of either
// sign: v_z(Vo) = K_d v w_z^2, |K_d| ~ |K_z| (m_f / m) L (Gillespie ch. 6, cornering drag; ch. 7,
// anti-dive/anti-squat), 0.001-0.007 m on a 2.7 m wheelbase; the MuJoCo car's, by regression of its
// truth at Vo over circles at 5-14 m/s, is 0.009 m (docs/vehicle_terms.md). Weak prior: 0 +- 0.01.
// K_r: the axis the body rolls about moves sideways as the turn loads the outer wheels (roll-centre
// migration, Milliken & Milliken ch. 17: tens of centimetres at 0.5 g on double-wishbone and
// MacPherson axles), so a roll rate in a turn moves Vo vertically by w_x(V) y_r with y_r = K_r a_y:
// v_z(Vo) = K_r a_y w_x(V); the MuJoCo car's, by regression of its truth on the bumpy road, is 0.1
// s^2 (m per m/s^2). Weak prior: 0 +- 0.1 s^2.
struct VehicleDynamicsOptions {
  // false: K_y, K_z, x_pc, K_c, K_d, K_r held at their prior means and considered (Schmidt)
  bool estimate = true;
  double K_y_prior_mean = 0.005;  // s^2/m
  // s^2/m, > 0 (inf: no prior)
  double K_y_prior_sigma = 0.005;
  double K_z_prior_mean = -0.0035;  // s^2/m
  // s^2/m, > 0 (inf: no prior)
  double K_z_prior_sigma = 0.0035;
  double pitch_centre_x_prior_mean_m = 1.4;
  // > 0 (inf: no prior)
  double pitch_centre_x_prior_sigma_m = 1.5;
  double K_c_prior_mean = 5e-5;  // s^4/m^2
  // s^4/m^2, > 0 (inf: no prior)
  double K_c_prior_sigma = 1e-4;
  double K_d_prior_mean_m = 0.0;
  // > 0 (inf: no prior)
  double K_d_prior_sigma_m = 0.01;
  double K_r_prior_mean_s2 = 0.0;
  // s^2, > 0 (inf: no prior)
  double K_r_prior_sigma_s2 = 0.1;
  // a_x: central difference of the speed over +- this, s. Its noise is sqrt(2) sigma_v / (2 h): at
  // 0.25 s and 0.05 m/s, 0.14 m/s^2, and the errors in this regressor scattered the lever arm's y
  // and yaw 30-50 % beyond what the white-noise covariance says; 1 s (0.035 m/s^2) keeps squat
  // and dive, which last as long as a braking does (KITTI: K_z changes by 4-8 %).
  double accel_half_window_s = 1.0;
  // The cornering features of K_d and K_c (s w_z(V)^2, s a_y^2) use the yaw rate's local quadratic
  // fit over +- this, s (a Savitzky-Golay filter; 0: each sample's own, which K_r's a_y w_x(V) and
  // the slip's saturation factor always use). The cornering terms are the body's quasi-static
  // response to the manoeuvre's lateral acceleration; a rough road adds yaw-rate fluctuations at
  // the body's 1-2 Hz ride modes (the tyres' load, and with it their cornering force, varies over
  // the bumps) that correlate with the bumps' own vertical velocity at Vo, and the cornering dive
  // K_d took them up, its regressor's mean then charged to the pitch: the bumpy slalom's pitch
  // +0.076 deg against a 0.035 deg sigma (docs/vehicle_terms.md). At +-0.6 s the fit passes the yaw
  // rate within 1.4 % up to 0.375 Hz (a 2.7 s slalom period) and halves it at 1 Hz.
  double cornering_half_window_s = 0.6;
  // The drive resistance a_r: at constant speed the tyres push against rolling resistance and
  // aerodynamic drag, and the body squats under that force as under an acceleration, so the squat
  // term is K_z s (a_x + a_r) (docs/vehicle_terms_derivation.txt, "Drive resistance"). Without it
  // a cruising car's constant squat K_z a_r is charged to the mounting pitch. a_r = a_0 + c_d v^2:
  // the rolling resistance a_0, 0.010-0.015 g on passenger-car tyres (0.10-0.15 m/s^2; Gillespie
  // ch. 4, Wong, Theory of Ground Vehicles, 2008, ch. 1), and the aerodynamic drag rho C_d A v^2 /
  // 2m, c_d = 2.6e-4 /m for C_d A = 0.65 m^2 and 1500 kg (0.03 m/s^2 at 10 m/s, 0.23 at 30 m/s;
  // C_d A 0.5-0.9 m^2 and 1200-2500 kg span 1.2e-4 to 4.5e-4). The drive's a_r is evaluated at
  // its speed, v^2 = sum s^4 / sum s^2 over the samples used (the squat's regressor is s a_r: the
  // least-squares constant for c_d s^2 there); a constant a_r at every speed put a highway drive's
  // (30 m/s) squat 4 sigma from the assumed one. The sigma of a_0 also covers a pitch gain under
  // the resistance that differs from K_z's: the resistance acts at the contact patches and pitches
  // the body through the suspension's anti-dive and anti-squat geometry and the drive layout, with
  // no load transfer, where an acceleration's inertial force acts at the centre of mass (the
  // bench's car pitches 1.7 times K_z a_r at cruise, its SUV 0.72 times; docs/vehicle_terms.md,
  // "2026-12-25: the tyres' rolling resistance"). With the gain 1 +- 0.55 and a_0's own 0.025
  // (0.010-0.015 g): sigma_0^2 = (0.12 * 0.55)^2 + 0.025^2 (1 + 0.55^2), 0.072, rounded to 0.075.
  // Not estimated (a constant squat is a mounting pitch); considered, with sigma^2 = sigma_0^2 +
  // (sigma_c v^2)^2.
  double drive_resistance_prior_mean_mps2 = 0.12;    // a_0
  double drive_resistance_prior_sigma_mps2 = 0.075;  // >= 0
  double aero_drag_prior_mean_per_m = 2.6e-4;        // c_d, 1/m (a_aero = c_d v^2)
  double aero_drag_prior_sigma_per_m = 1.3e-4;       // >= 0
  // The road's cross slope in the car's frame, rise over run (0.02: 2 %), 1 sigma about level: the
  // tyres hold the car against gravity's share g c as against a lateral acceleration, so the rear
  // slip has a part -K_y g c s, a lateral velocity proportional to the speed, which is the yaw's
  // own (v psi): yaw is off by K_y g c (0.06 deg for 2 % and K_y 0.005 s^2/m) and no drive
  // separates them. Roads are built with 2-2.5 % cross slopes for drainage (AASHTO, A Policy on
  // Geometric Design of Highways and Streets, 2018, sec. 4.2.2: 1.5-2 % on high-type surfaces, to 3
  // % and beyond on lower types) falling from the crown to the edge, so a car kept on one side sees
  // the same sign in both directions of travel. Not estimated; considered (sigma budget "road
  // crossfall"). 0: the road is level (a test area known to be level; the experiments add the
  // simulated road's slope magnitude to what their config states, ResolvedEstimatorOptions).
  double road_crossfall_sigma = 0.02;
  // The road's mean grade over the drive, rise over run along V's x, 1 sigma about level: the tyres
  // push against g times it as against the drive resistance, so the squat term's force is a_x +
  // a_r + g grade, and the constant squat K_z g grade is the pitch's own (0.03 deg for 0.5 % and
  // K_z -0.0035 s^2/m; a one-way drive's mean grade is its height change over its length, a loop's
  // 0). Not estimated; considered (sigma budget "road grade"). 0: a level road (the experiments add
  // the simulated road's slope magnitude, as for the cross slope).
  double road_grade_sigma = 0.005;
  // The tyres' lateral relaxation length: the slip regressor is s L[s w_B] (sample_moments.h),
  // 0: no lag. Passenger-car tyres: 0.3-0.7 m at rated load (Pacejka, Tyre and Vehicle Dynamics,
  // 2012, ch. 7).
  double tyre_relaxation_length_m = 0.5;
  // The tyres' saturation kappa: the slip angle grows faster than the lateral force near the grip
  // limit, alpha = (F / C_alpha) (1 + kappa (a_y / g)^2), and the slip regressor's input is s w_B
  // (1 + kappa (s w_z(V) / g)^2) (sample_moments.h). The Magic Formula F = D sin(C atan(B alpha))
  // inverted to third order gives kappa = (1/3 + C^2/6) / (C^2 mu^2): 0.45 for the lateral shape
  // factor C = 1.3 and mu = 0.9 (Pacejka, Tyre and Vehicle Dynamics, 2012, ch. 4); the MuJoCo car
  // regresses to 0.59 (docs/vehicle_terms.md). Without it, turns at two speeds and lateral
  // accelerations took the slip's 10 % rise at 0.66 g for speed and put x_V 0.13 m off against a
  // 20 mm sigma (plan_example.toml). 0: a linear tyre.
  double tyre_saturation = 0.45;
  // Its uncertainty, considered (a model constant, like the drive resistance): mu 0.8-1.1 on dry
  // roads and C 1.2-1.5 give kappa 0.30-0.57. The lever arm's x moves by about 0.24 m per unit of
  // kappa on turns at 0.41 and 0.66 g (plan_example.toml), so a car's kappa off by 0.15 is 36 mm
  // there. 0: kappa taken as exact.
  double tyre_saturation_sigma = 0.15;
  // The rear axle's load transfer eps = h / (g l_f), s^2/m (h the centre of mass's height, l_f its
  // distance behind the front axle): under a longitudinal acceleration a_x the rear load is the
  // fraction q = 1 + eps a_x of its static value (braking unloads it), and the rear slip needed for
  // the same lateral force grows as the cornering stiffness falls with the load, C_alpha ~ F_z^p
  // (kCorneringStiffnessLoadExponent), and the saturation rises with the utilisation a_y / (g q):
  // the slip regressor's factor is q^-p (1 + kappa (a_y / (g q))^2) (sample_moments.h). Passenger
  // cars: h 0.5-0.6 m, l_f 0.95-1.3 m give 0.04-0.064; 0.05 s^2/m is the middle (the MuJoCo car:
  // 0.55 / (9.81 x 1.14) = 0.049). Without it, braking at 2 m/s^2 out of a 0.65 g turn raised the
  // rear slip 12-19 % over the model's and put yaw 0.011 deg off against a 0.006 deg sigma in
  // every trial (plan_example.toml, ratio 2.02). 0: the slip independent of a_x.
  double rear_load_transfer_s2pm = 0.05;
  // Its uncertainty, considered as the saturation's is (it also stands for the load exponent's,
  // 0.4-0.9 for a Magic Formula tyre near its rated load). 0: eps taken as exact.
  double rear_load_transfer_sigma_s2pm = 0.02;
  // The slip's lag is uncertain beyond the tyres' relaxation length: the length itself (0.3-0.8 m
  // for passenger-car tyres, growing with load) and the rear axle's own lag, its slip following
  // its own lateral acceleration, which adds K_y v^2 to the length (docs/vehicle_terms.md, "The 15
  // m/s z_V, traced": 0.5 m at 10 m/s for K_y 0.005 s^2/m). Built into the regressor, K_y v^2
  // made the held K_y resemble the roll rate's regressor and spread its prior over y_V and z_V;
  // considered, with this sigma added to the length, the estimate's sensitivity to the lag enters
  // the reported sigma where the turns' transients carry the information (a one-way turn's yaw,
  // z_V at 15 m/s). 0: the relaxation length taken as exact.
  double tyre_relaxation_sigma_m = 0.5;
  // The rear roll centre's height above Vo: under body roll the point without lateral velocity is
  // the roll axis, which the NHC cannot tell from the lever arm along V's z axis (only roll rate
  // excites it, CONVENTIONS fact 3). The estimate is moved down by the mean along the determined
  // lever-arm directions and the sigma added there (docs/vehicle_terms.md). Passenger cars:
  // 0.05-0.4 m above the road at the rear axle (Gillespie ch. 8; Milliken & Milliken ch. 17). 0, 0:
  // none (a rigid body, e.g. the kinematic backend).
  double roll_centre_height_prior_mean_m = 0.15;
  double roll_centre_height_prior_sigma_m = 0.1;
  // A term the data put further than this many prior sigmas from its prior mean is outside the
  // physical range the prior describes: held at the prior (VehicleTermSource::kImplausible).
  double max_prior_sigmas = 3.0;
};

// Gross-outlier rejection (docs/vehicle_terms.md): samples with |v_B| > max_speed_mps or |w_B| >
// max_rate_radps are rejected before the fit; after it, samples whose whitened residual exceeds
// threshold_sigmas robust sigmas (sigma^2 = median(r^T W r) / (2 ln 2), the chi-square(2) median)
// are rejected and the fit is repeated from its estimate, at most max_rounds times.
struct OutlierOptions {
  bool reject = true;
  double threshold_sigmas = 10.0;
  double max_speed_mps = 150.0;
  double max_rate_radps = 20.0;
  int max_rounds = 3;
};

struct EstimatorOptions {
  NoiseModel noise;
  Prior prior;
  VehicleDynamicsOptions vehicle;
  OutlierOptions outliers;
  // Nominal mounting; also the centre of the priors. Without R_VB the estimator initialises from
  // the data.
  std::optional<Eigen::Matrix3d> nominal_R_VB;
  Eigen::Vector3d nominal_l_B = Eigen::Vector3d::Zero();
  // How well the nominal lever arm is known, m per axis of B (1 sigma, >= 0; inf: not stated). A
  // lever-arm direction the drive does not determine is held at the nominal (without a prior); its
  // error still moves pitch and yaw where it is confounded with them (on a one-way turn at one
  // speed, yaw by the lever arm's x error over the radius). With a finite sigma that move is
  // considered in their sigma (Schmidt; sigma budget source "nominal lever arm"), else their sigma
  // is conditional on the held lever arm, and the text says so. The held direction itself stays
  // not determined. (A lever-arm prior, Prior::lever_arm_sigma_m, is information instead: the
  // direction is then estimated.)
  Eigen::Vector3d nominal_lever_arm_sigma_m =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  // samples with |v_B| below this are not used (no angle information at standstill)
  double min_speed_mps = 1.0;
  bool robust = false;  // Huber loss by iteratively reweighted least squares
  // Huber's k, in units of the residual's sigma (Mahalanobis norm of the y,z pair)
  double huber_threshold = 2.0;
  int max_iterations = 50;
  // The log is noise-free (a simulated drive without sensor errors; `vfe predict`): no
  // errors-in-variables correction, no outlier screen, and the covariance is the one the
  // NoiseModel's white velocity and gyro noise would give (the sandwich with that noise in its
  // middle) instead of the HAC estimate from the residuals. The estimate's error is then the
  // drive's systematic bias and the sigma the predicted scatter.
  bool noise_free_input = false;
  // Scale the errors-in-variables correction down where the log varies less than the stated noise
  // allows (NoiseShareScale: a filtered GNSS/INS velocity, a simulated log without noise), so that
  // the corrected moment stays positive semidefinite. Off, the full expected share is removed even
  // where that leaves the moment indefinite along directions the drive does not excite (harmless
  // while the step's normal equations stay positive definite); Solve turns it on and solves again
  // when they do not.
  bool scale_noise_share = false;
  // Converged when |delta e|_inf < angle_tolerance_rad, |delta l_B|_inf and |delta x_pc| <
  // lever_arm_tolerance_m and |delta K|_inf < vehicle_term_tolerance_s2pm; or when the step's
  // Gauss-Newton decrement -g^T dx / 2 = dx^T H dx / 2 (the cost it is predicted to remove; H ~ the
  // inverse covariance, so the step is sqrt(2 decrement) sigmas long) is at most
  // decrement_tolerance * (1 + |cost|). Needed because the weights follow the lever arm (the
  // iteration then converges linearly) and a direction held by a weak prior never gets an absolute
  // step below 1e-12. A step that needs ten halvings to lower the cost (the model no longer
  // predicts the cost, flat at its minimum within round-off) converges at 1000 times that, or when
  // the full step is shorter than 0.05 sigma (sqrt(2 decrement)).
  double angle_tolerance_rad = 1e-12;
  double lever_arm_tolerance_m = 1e-12;
  double vehicle_term_tolerance_s2pm = 1e-12;
  double decrement_tolerance = 1e-9;
  int min_samples = 20;  // fewer moving samples than this: Status::kNotEnoughMotion
  // A lever-arm direction is determined when its excitation (gyro second moment with the noise's
  // expected share removed) exceeds excitation_sigmas times the share's own statistical fluctuation
  // (CONVENTIONS fact 3).
  double excitation_sigmas = 5.0;
  // ... and when estimating it alongside pitch and yaw inflates its variance less than this factor
  // (more: it is confounded with them, e.g. by turns in one direction at constant speed, and
  // systematic NHC violations would map into it many times over).
  double max_variance_inflation = 100.0;
  // The HAC middle term clusters the scores by the ground they were recorded on as well as by time
  // batch: cells of this side (m) on the dead-reckoned path, so that NHC violations tied to the
  // road, which repeat on every lap of a closed course, count as correlated between laps
  // (estimator/revisit_clusters.h). 0: by time batch only.
  double revisit_cell_m = kDefaultRevisitCellM;
  // Directions reported weak (estimated, but poorly) when their sigma exceeds these.
  double weak_angle_sigma_rad = 0.0174532925199432957;
  double weak_lever_arm_sigma_m = 0.1;

  // Returns false and explains in *error when an option is out of range.
  bool IsValid(std::string* error) const;
};

enum class Status { kConverged, kMaxIterations, kNotEnoughMotion, kDiverged, kBadInput };
// "converged", "max_iterations", "not_enough_motion", "diverged", "bad_input"
const char* StatusName(Status status);
// The one definition of a usable solve: only a converged one (docs/vehicle_terms.md: `vfe estimate`
// exits with status 3 otherwise; the sweep's statistics take the same trials, TrialRow::Usable).
inline bool IsUsableStatus(Status status) { return status == Status::kConverged; }

// The vehicle-dynamics terms as estimated (or held), with 1 sigma.
struct VehicleDynamicsEstimate {
  // (K_y s^2/m, K_z s^2/m, x_pc m, K_c s^4/m^2, K_d m, K_r s^2)
  VehicleTerms terms = VehicleTerms::Zero();
  // includes the prior's share
  VehicleTerms sigma = VehicleTerms::Zero();
  // false: held at the prior means (option)
  bool estimated = false;
  // The roll-centre height the lever arm was moved down by (along V's z axis, within the
  // determined lever-arm directions), and its sigma (m); 0 when no direction along V's z axis is
  // determined.
  double roll_centre_height_m = 0.0;
  double roll_centre_height_sigma_m = 0.0;
  // The lever arm at which the terms' speed s = |v_B + w_B x l_B| was evaluated (the estimate of
  // the first converged solve; the final solve holds these features fixed).
  Eigen::Vector3d feature_lever_arm_B = Eigen::Vector3d::Zero();
  // ... and the axes of w_z(V) and w_x(V) in the cornering features (unit, in B: rows z and x of
  // the R_VB they were built at)
  Eigen::Vector3d feature_z_axis_B = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d feature_x_axis_B = Eigen::Vector3d::UnitX();
  // beta of the final solve: the yaw rate's share removed from the pitch-centre term's pitch rate
  // (ModelConstants)
  double pitch_rate_yaw_share = 0.0;
  // gamma of the final solve: the body roll's share (rad per m/s^2, ModelConstants)
  double pitch_rate_roll_share = 0.0;
  // The drive resistance a_r = a_0 + c_d v^2 at the drive's speed v (VehicleDynamicsOptions), its
  // sigma (considered) and v (m/s)
  double drive_resistance_mps2 = 0.0;
  double drive_resistance_sigma_mps2 = 0.0;
  double drive_resistance_speed_mps = 0.0;
  std::array<VehicleTermSource, kVehicleTermCount> source{
      VehicleTermSource::kHeld, VehicleTermSource::kHeld, VehicleTermSource::kHeld,
      VehicleTermSource::kHeld, VehicleTermSource::kHeld, VehicleTermSource::kHeld};
};

// The samples rejected as gross outliers.
struct OutlierReport {
  int rejected = 0;           // samples
  int implausible = 0;        // of them, by the speed / rate screen
  double robust_sigma = 0.0;  // robust sigma of the whitened residual at the last screen
  std::vector<std::array<double, 2>> time_ranges_s;  // [first, last] time of each run of rejections
};

// How the covariance was built (docs/vehicle_terms.md, "Covariance").
struct CovarianceReport {
  int hac_batch_samples = 1;  // batch length of the batch-means HAC estimate
  int hac_batches = 0;
  double lag1_correlation = 0.0;  // largest lag-1 autocorrelation of the scores
  double residual_ratio = 0.0;    // RMS whitened residual per component (1: as the noise model)
  // The scale of the sensor noise's expected share that the errors-in-variables correction
  // removed from the final moment (NoiseShareScale): 1 where the log is as noisy as stated, less
  // where it varies less than its stated noise allows (the stated noise is too large).
  double noise_share_scale = 1.0;
  int revisit_cells = 0;    // cells of the dead-reckoned path (0: not clustered by ground)
  int revisited_cells = 0;  // of them, entered more than once
};

// Where the reported variance comes from (docs/vehicle_terms.md, "Sigma budget"): the data (the
// sandwich's HAC middle term), the priors of the estimated parameters (roll's own sigma is its
// prior's) with the move of the others that the roll error admitted by its prior makes through the
// vehicle terms, the drive resistance, each vehicle term held at its prior (K_y, K_z, x_pc, K_c,
// K_d, K_r), the roll-centre height, the tyres' saturation (with the rear load transfer), the
// slip's lag, the nominal lever arm's stated uncertainty along the directions held at it
// (EstimatorOptions::nominal_lever_arm_sigma_m), the road's cross slope and grade
// (VehicleDynamicsOptions::road_crossfall_sigma, road_grade_sigma). The sources are independent, so
// their variances add up to the reported ones.
inline constexpr int kSigmaSourceCount = 9 + kVehicleTermCount;
// "data", "priors", "drive resistance", "K_y" ... "K_r" (held at their priors), "roll centre",
// "tyre saturation", "slip lag", "nominal lever arm", "road crossfall", "road grade"
inline constexpr int kDriveResistanceSource = 2;
inline constexpr int kRollCentreSource = 3 + kVehicleTermCount;
inline constexpr int kTyreSaturationSource = 4 + kVehicleTermCount;
inline constexpr int kSlipLagSource = 5 + kVehicleTermCount;
inline constexpr int kNominalLeverArmSource = 6 + kVehicleTermCount;
inline constexpr int kRoadCrossfallSource = 7 + kVehicleTermCount;
inline constexpr int kRoadGradeSource = 8 + kVehicleTermCount;
const char* SigmaSourceName(int source);
// The sources that are vehicle terms held at their priors (K_y ... K_r).
inline bool IsHeldTermSource(int source) { return source >= 3 && source < 3 + kVehicleTermCount; }
struct SigmaBudget {
  // Per source, the variance of (e about V's axes, rad^2; the lever arm along V's axes, m^2, as
  // LeverArmInVehicleAxes: l_V = R_VB l_B with R_VB's uncertainty); NaN where not determined.
  std::array<Vector6d, kSigmaSourceCount> variance{};
  // Per source, its share of the covariance of (e, l_B) (the shares sum to `covariance`).
  std::array<Matrix6d, kSigmaSourceCount> covariance{};
};

struct EstimatorSummary {
  Status status = Status::kBadInput;
  std::string message;  // human-readable: why it stopped, what is not determined

  Eigen::Matrix3d R_VB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d l_B = Eigen::Vector3d::Zero();               // m
  Eigen::Vector3d mounting_rpy_rad = Eigen::Vector3d::Zero();  // R_BV = euler312(roll, pitch, yaw)
  // of (e about V axes, l_B); +inf on the diagonal where undetermined
  Matrix6d covariance = Matrix6d::Zero();
  Vector6d sigma = Vector6d::Zero();  // sqrt of the covariance's diagonal
  // Of (e, l_B, K_y, K_z, x_pc, K_c, K_d, K_r): the top-left 6 x 6 is `covariance`.
  ParamMatrix covariance_full = ParamMatrix::Zero();
  // With EstimatorOptions::noise_free_input only: the scatter the modelled sensor noise alone gives
  // the estimate (A^-1 B_noise A^-1, no prior information in the middle, nothing considered, no
  // roll-centre sigma), of (e, l_B); +inf where undetermined. A prediction that draws the priors'
  // centres and holds the car's true vehicle terms fixed, as the Monte Carlo does, adds the rest
  // as the scatter of its solves (experiments/sweep/predict.h).
  Matrix6d noise_covariance = Matrix6d::Zero();
  VehicleDynamicsEstimate vehicle;
  SigmaBudget sigma_budget;
  Observability observability;
  OutlierReport outliers;
  CovarianceReport covariance_report;

  int iterations = 0;
  // 0.5 * sum of squared whitened residuals (robust-weighted if robust) plus the priors' cost
  double final_cost = 0.0;
  // RMS over used samples of the (y, z) residual pair, per component
  double residual_rms_mps = 0.0;
  int samples_total = 0;
  int samples_used = 0;

  bool IsSolutionUsable() const { return IsUsableStatus(status); }
};

EstimatorSummary Solve(const EstimatorOptions& options, const ImuLog& log);

// The sigma of a share of the variance: its square root, a round-off below zero as 0, NaN (not
// determined) kept.
inline double SigmaOfShare(double variance) { return variance < 0.0 ? 0.0 : std::sqrt(variance); }

// The source carrying the largest share of parameter k's variance in `variance` (a SigmaBudget's,
// or SigmaBudgetAlong's per source) and that share; source -1 where the variance is not finite
// or zero.
struct SigmaShare {
  int source = -1;
  double share = 0.0;
};
SigmaShare LargestSigmaSource(const std::array<Vector6d, kSigmaSourceCount>& variance, int k);

// Source `source`'s share of the variance of (e about V's axes; the lever arm along the axes of a
// given R_VB, R_VB C_l R_VB^T without its uncertainty: the true V axes of a Monte Carlo, whose
// lever_arm_error_V is along them); NaN where not determined.
Vector6d SigmaBudgetAlong(const EstimatorSummary& summary, int source, const Eigen::Matrix3d& R_VB);

// The one-line status message of a summary: "converged in 5 iterations", "stopped after 50
// iterations without converging", or the failure's reason.
std::string StatusSentence(const EstimatorSummary& summary);

}  // namespace vfe
