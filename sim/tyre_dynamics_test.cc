// The MuJoCo vehicles with the Magic Formula tyres against vehicle-dynamics theory and the measured
// KITTI coefficients (issue 10): the linear single-track model, the ISO 4138 understeer gradient,
// the slip coefficient K = m_rear / C_alpha,rear at Vo, the pitch (vertical) coefficient, the roll
// centre, and stability over a long drive and at standstill. Figures in models/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "sim/drive_simulator.h"
#include "sim/mujoco_drive.h"
#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_terrain.h"
#include "sim/mujoco_vehicle.h"
#include "sim/random_stream.h"
#include "sim/tyre_forces.h"

namespace vfe::sim {
namespace {

constexpr double kGravity = 9.81;
constexpr double kRadToDeg = 57.29577951308232;

DriveConfig Config(const std::string& vehicle, const std::string& name, double speed, double radius,
                   double duration) {
  DriveConfig c;
  c.vehicle = vehicle;
  c.terrain = "flat";
  c.duration_s = duration;
  c.manoeuvre.name = name;
  c.manoeuvre.speed_mps = speed;
  c.manoeuvre.radius_m = radius;
  return c;
}

// The linear single-track (bicycle) model computed from the vehicle model's own parameters: the
// static axle loads of the settled car (its mass and CG position), the tyres' cornering stiffness
// at those loads (sim/pacejka_tyre.h), and the two things the bicycle model has to be told about
// the multibody: the pneumatic trail (each axle's force acts t behind its contact point) and the
// steering servo's stiffness k (the aligning torque t F_y turns each front wheel by t F_y / k, so
// the front axle's effective stiffness is C_f / (1 + C_f t / (2 k))). Gillespie (1992), ch. 6.
struct SingleTrack {
  double mass = 0, wheelbase = 0, a = 0, b = 0;  // CG behind the front axle (a), ahead of Vo (b)
  double c_front = 0, c_rear = 0;  // axle cornering stiffness, N/rad (front effective)
  double trail = 0;
  // Steady state at speed v and lateral acceleration a_y.
  double FrontForce(double ay) const { return mass * ay * (b + trail) / wheelbase; }
  double RearForce(double ay) const { return mass * ay * (a - trail) / wheelbase; }
  double RearSlip(double ay) const { return RearForce(ay) / c_rear; }
  double CgSideslip(double v, double ay) const { return -RearSlip(ay) + b * ay / (v * v); }
  double Steer(double v, double ay) const {
    return wheelbase * ay / (v * v) + FrontForce(ay) / c_front - RearSlip(ay);
  }
  double UndersteerGradient() const {  // rad per m/s^2
    return mass * ((b + trail) / c_front - (a - trail) / c_rear) / wheelbase;
  }
};

SingleTrack SingleTrackOf(const std::string& vehicle) {
  const auto scene = GetMujocoScene(vehicle, "flat", 0.005);
  const mjModel* m = scene->model.get();
  MjDataPtr data(mj_makeData(m));
  PlaceVehicle(*scene, data.get(), 0.0, 0.0, 0.0, 0.0, 0.0);
  SettleVehicle(*scene, data.get(), 3.0, 0.0, 0.0);
  std::array<TyreState, kNumWheels> tyres;
  mj_step1(m, data.get());
  ApplyTyreForces(m, data.get(), scene->vehicle, scene->road, m->opt.timestep, &tyres);
  const double front = tyres[kFrontLeft].fz_n + tyres[kFrontRight].fz_n;
  const double rear = tyres[kRearLeft].fz_n + tyres[kRearRight].fz_n;
  const PacejkaTyreParams& p = scene->vehicle.tyre;
  SingleTrack s;
  s.mass = (front + rear) / kGravity;
  s.wheelbase = scene->vehicle.params.wheelbase_m;
  s.a = s.wheelbase * rear / (front + rear);
  s.b = s.wheelbase - s.a;
  s.trail = p.trail0_m;
  const double kp = m->actuator_gainprm[mjNGAIN * scene->vehicle.steer_actuator[0]];
  const double c_f = 2.0 * CorneringStiffness(p, tyres[kFrontLeft].fz_n);
  s.c_front = c_f / (1.0 + c_f * s.trail / (2.0 * kp));
  s.c_rear = 2.0 * CorneringStiffness(p, tyres[kRearLeft].fz_n);
  return s;
}

struct Means {
  double v = 0, r = 0, vy = 0, steer = 0;
};
Means SteadyMeans(const Drive& drive, double from_s) {
  Means a;
  int n = 0;
  for (const VehicleState& s : drive.states) {
    if (s.t < from_s) continue;
    a.v += s.v_V.x();
    a.r += s.w_V.z();
    a.vy += s.v_V.y();
    a.steer += s.steer_rad;
    ++n;
  }
  a.v /= n;
  a.r /= n;
  a.vy /= n;
  a.steer /= n;
  return a;
}

// Linear range (a_y = 1.5 m/s^2 <= 2): steady-state yaw-rate gain r / delta, CG sideslip and rear
// slip angle within 5 % of the single-track model at 10, 20 and 30 m/s (issue 10).
TEST(TyreDynamicsTest, LinearRangeMatchesTheSingleTrackModel) {
  const SingleTrack st = SingleTrackOf("car");
  for (double v : {10.0, 20.0, 30.0}) {
    SCOPED_TRACE(v);
    const double ay = 1.5;
    const Means a =
        SteadyMeans(SimulateDrive(Config("car", "circle", v, v * v / ay, 30.0), 1), 20.0);
    const double ay_measured = a.v * a.r;
    ASSERT_NEAR(ay_measured, ay, 0.1);
    const double gain = a.r / a.steer,
                 gain_model = (ay_measured / a.v) / st.Steer(a.v, ay_measured);
    const double rear_slip = -a.vy / a.v;  // Vo is the rear-axle centre
    const double cg_sideslip = (a.vy + st.b * a.r) / a.v;
    EXPECT_NEAR(gain / gain_model, 1.0, 0.05);
    EXPECT_NEAR(rear_slip / st.RearSlip(ay_measured), 1.0, 0.05);
    EXPECT_NEAR(cg_sideslip / st.CgSideslip(a.v, ay_measured), 1.0, 0.05);
    RecordProperty("yaw_rate_gain_ratio_" + std::to_string(int(v)),
                   std::to_string(gain / gain_model));
  }
}

// Driving straight across a crossfall, the tyres hold the car against the road's gravity
// component m g sin(phi) as they would hold it in a turn of a_y = g sin(phi): the rear axle slides
// downhill at the single-track model's rear slip angle (v_y(Vo) = -v alpha_r) and the driver
// steers uphill by its understeer angle (no Ackermann term on a straight line). Within 10 % at
// 5 % crossfall, 15 m/s, on the level road's path; once the path controller has taken over from
// the car settled at rest on the slope (4 s), the lateral offset stays under 0.1 m.
TEST(TyreDynamicsTest, OnACrossfallTheRearAxleSlidesDownhillAsInATurn) {
  const SingleTrack st = SingleTrackOf("car");
  DriveConfig c = Config("car", "straight", 15.0, 25.0, 16.0);
  c.manoeuvre.accel_mps2 = 0.01;  // the first speed change is 6 s in and 0.01 m/s^2 slow
  c.road.crossfall_percent = 5.0;
  const Drive drive = SimulateDrive(c, 1);
  const Means a = SteadyMeans(drive, 6.0);
  const double ay_equivalent = kGravity * std::sin(std::atan(0.05));
  const double rear_slip = st.RearSlip(ay_equivalent);
  const double steer = st.FrontForce(ay_equivalent) / st.c_front - rear_slip;
  EXPECT_LT(a.vy, 0.0);
  EXPECT_NEAR(-a.vy / a.v / rear_slip, 1.0, 0.1) << "v_y " << a.vy << " m/s";
  EXPECT_NEAR(a.steer / steer, 1.0, 0.1) << "steer " << a.steer << " rad";
  for (const VehicleState& s : drive.states) {
    if (s.t >= 4.0) {
      ASSERT_LT(std::abs(s.p_WVo_W.y()), 0.1) << s.t;
    }
  }
  RecordProperty("crossfall_rear_slip_ratio", std::to_string(-a.vy / a.v / rear_slip));
  RecordProperty("crossfall_steer_ratio", std::to_string(a.steer / steer));
}

// ISO 4138 constant-radius method: on a circle of R = 100 m, the steer angle against the lateral
// acceleration at increasing speeds (a_y 1-4 m/s^2); at constant radius the Ackermann angle L/R is
// constant, so the slope is the understeer gradient. Production passenger cars: a few deg/g, about
// 1-5 deg/g (docs/vehicle_dynamics.md cites the sources); the SUV more than the car.
TEST(TyreDynamicsTest, UndersteerGradientInThePublishedRange) {
  double gradient_deg_per_g[2];
  const char* const vehicles[2] = {"car", "suv"};
  for (int k = 0; k < 2; ++k) {
    std::vector<double> ay, steer;
    for (double v : {10.0, 14.0, 17.0, 20.0}) {
      const Means a =
          SteadyMeans(SimulateDrive(Config(vehicles[k], "circle", v, 100.0, 25.0), 1), 15.0);
      ay.push_back(a.v * a.r);
      steer.push_back(a.steer);
    }
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < ay.size(); ++i) mx += ay[i] / ay.size(), my += steer[i] / ay.size();
    for (std::size_t i = 0; i < ay.size(); ++i) {
      sxy += (ay[i] - mx) * (steer[i] - my);
      sxx += (ay[i] - mx) * (ay[i] - mx);
    }
    gradient_deg_per_g[k] = sxy / sxx * kGravity * kRadToDeg;
    EXPECT_GT(gradient_deg_per_g[k], 1.0) << vehicles[k];
    EXPECT_LT(gradient_deg_per_g[k], 5.0) << vehicles[k];
    // The linear model from the same parameters agrees within 10 % (load transfer adds a little).
    EXPECT_NEAR(gradient_deg_per_g[k] /
                    (SingleTrackOf(vehicles[k]).UndersteerGradient() * kGravity * kRadToDeg),
                1.0, 0.1);
    RecordProperty(std::string("understeer_deg_per_g_") + vehicles[k],
                   std::to_string(gradient_deg_per_g[k]));
  }
  EXPECT_GT(gradient_deg_per_g[1], gradient_deg_per_g[0]);
}

// K: the lateral velocity at Vo regressed on v a_y (v_y = -K v a_y, a_y = v w_z) over noise-free
// figure-eights of radius 40 m. Real cars: K = m_rear / C_alpha,rear is a property of the car, the
// same at every speed; KITTI's Passat: 0.0036-0.0081 s^2/m (issue 10). Within 15 % over 5-15 m/s.
TEST(TyreDynamicsTest, SlipCoefficientIsSpeedIndependentAndInTheKittiRange) {
  std::vector<double> k_values;
  for (double v : {5.0, 10.0, 15.0}) {
    const Drive drive = SimulateDrive(Config("car", "figure-eight", v, 40.0, 120.0), 1);
    double sxy = 0, sxx = 0;
    for (const VehicleState& s : drive.states) {
      const double x = s.v_V.x() * s.v_V.x() * s.w_V.z();
      sxy += s.v_V.y() * x;
      sxx += x * x;
    }
    k_values.push_back(-sxy / sxx);
    EXPECT_GT(k_values.back(), 0.0036) << v;
    EXPECT_LT(k_values.back(), 0.0081) << v;
    RecordProperty("K_s2pm_" + std::to_string(int(v)), std::to_string(k_values.back()));
  }
  const auto [lo, hi] = std::minmax_element(k_values.begin(), k_values.end());
  EXPECT_LT(*hi / *lo, 1.15);
}

// The vertical coefficient: v_z at Vo regressed on v a_x (a_x the rate of change of v_x) over
// straight drives with braking and accelerating at 1.5 m/s^2. The body pitches nose-down under
// braking, so V's z axis tilts back and the forward velocity shows up as v_z > 0 when a_x < 0: the
// coefficient is minus the pitch gradient (rad per m/s^2), reduced by anti-dive and anti-squat.
// KITTI's Passat: -0.0045 to -0.0051 s^2/m on all three drives (issue 10); here within
// -0.003 to -0.0075 (the pitch gradient of passenger cars, 1-3 deg/g braking, is 0.0018-0.0053 rad
// per m/s^2 before anti-dive: CONVENTIONS.md).
TEST(TyreDynamicsTest, VerticalCoefficientHasTheKittiSignAndMagnitude) {
  const Drive drive = SimulateDrive(Config("car", "straight", 15.0, 25.0, 120.0), 1);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 1; i + 1 < drive.states.size(); ++i) {
    const VehicleState& s = drive.states[i];
    const double ax =
        (drive.states[i + 1].v_V.x() - drive.states[i - 1].v_V.x()) / (2.0 * drive.sample_period_s);
    const double x = s.v_V.x() * ax;
    sxy += s.v_V.z() * x;
    sxx += x * x;
  }
  const double kz = sxy / sxx;
  EXPECT_LT(kz, -0.003);
  EXPECT_GT(kz, -0.0075);
  RecordProperty("Kz_s2pm", std::to_string(kz));
}

// Roll centre: a slow roll transient (a sinusoidal roll moment on the body of the car at rest)
// rotates the body about the rear roll centre relative to the rear axle: Vo (at road height) moves
// sideways relative to the midpoint of the rear wheels by h_rc times the suspension roll angle.
// Both measured in MuJoCo's state: the wheel centres in V, the suspension roll from their height
// difference. Within 10 % of the configured height (the suspension geometry,
// sim/suspension_geometry.h).
TEST(TyreDynamicsTest, BodyRollsAboutTheConfiguredRollCentre) {
  for (const char* vehicle : {"car", "suv"}) {
    SCOPED_TRACE(vehicle);
    const auto scene = GetMujocoScene(vehicle, "flat", 0.005);
    const mjModel* m = scene->model.get();
    MjDataPtr data(mj_makeData(m));
    mjData* d = data.get();
    PlaceVehicle(*scene, d, 0.0, 0.0, 0.0, 0.0, 0.0);
    SettleVehicle(*scene, d, 2.0, 0.0, 0.0);
    const WheelTorques brakes = HoldingBrakes(scene->vehicle);
    const int body = scene->vehicle.chassis_body;
    const int rl = scene->vehicle.wheel_body[kRearLeft], rr = scene->vehicle.wheel_body[kRearRight];
    double sxy = 0, sxx = 0;
    for (int i = 0; i < 1600; ++i) {  // 8 s, two periods of 0.25 Hz
      d->xfrc_applied[6 * body + 3] = 3000.0 * std::sin(2.0 * M_PI * 0.25 * i * 0.005);
      StepVehicle(*scene, d, brakes);
      mj_kinematics(m, d);
      const VehicleState s = ReadVehicleState(m, d, scene->vehicle);
      const Eigen::Map<const Eigen::Vector3d> p_l(d->xipos + 3 * rl), p_r(d->xipos + 3 * rr);
      const Eigen::Vector3d l_V = s.R_WV.transpose() * (p_l - s.p_WVo_W);
      const Eigen::Vector3d r_V = s.R_WV.transpose() * (p_r - s.p_WVo_W);
      const double roll = (r_V.z() - l_V.z()) / (l_V.y() - r_V.y());  // body up on the left
      const double vo_y = -0.5 * (l_V.y() + r_V.y());                 // Vo relative to the axle
      sxy += vo_y * roll;
      sxx += roll * roll;
    }
    const double h_rc = m->numeric_data[m->numeric_adr[mj_name2id(
        m, mjOBJ_NUMERIC, "vfe_roll_centre_height_rear_m")]];
    EXPECT_NEAR(sxy / sxx / h_rc, 1.0, 0.1);
    RecordProperty(std::string("roll_centre_m_") + vehicle, std::to_string(sxy / sxx));
  }
}

// Robustness (issue 10): 10 minutes from 0 to 35 m/s with stops, on an ISO 8608 class C road: a
// gentle random path (|curvature| <= 1/200 m, a_y <= 6 m/s^2 at 35 m/s) and a speed profile drawn
// from the seed: accelerate at 1.5-3 m/s^2 to 5-35 m/s, cruise 5-30 s, then brake at 2-4 m/s^2 to
// a new speed or to a stop held for 4-10 s, starting off again from standstill. The drive never
// diverges, stays on the road (Vo within 0.12 m of the road surface below it, the suspension's
// travel: Vo is a body point, it squats 3 cm when starting off at 3 m/s^2 and the road under the
// centre line differs from the road under the wheels; body tilt < 10 deg) and
// the car stands still at every stop (speed < 1 mm/s and no creep over the last 2 s of each stop).
TEST(TyreDynamicsTest, TenMinutesWithStopsStayOnTheRoadAndHoldAtRest) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double step = 0.5, duration = 600.0;
  std::vector<double> speed{0.0};
  std::vector<std::pair<double, double>> stops;  // [begin, end] of the held stops, manoeuvre time
  double v = 0.0;
  while (speed.size() * step < duration + kLeadInS + 10.0) {
    const bool stop = u(rng) < 0.4;
    const double target = stop ? 0.0 : 5.0 + 30.0 * u(rng);
    const double rate = target > v ? 1.5 + 1.5 * u(rng) : 2.0 + 2.0 * u(rng);
    while (std::abs(target - v) > 1e-9) {
      v += std::clamp(target - v, -rate * step, rate * step);
      speed.push_back(v);
    }
    const double hold = stop ? 4.0 + 6.0 * u(rng) : 5.0 + 25.0 * u(rng);
    const double begin = (speed.size() - 1) * step;  // the profile reaches the target here
    for (double t = 0.0; t < hold; t += step) speed.push_back(v);
    if (stop) stops.emplace_back(begin, (speed.size() - 1) * step);  // until the last zero sample
  }
  Manoeuvre manoeuvre;  // manoeuvre time 0 = the first recorded sample; at rest before it
  manoeuvre.speed = SpeedProfile(step, speed);
  manoeuvre.path = PathFromCurvature(20000.0, 0.5, [](double s) {
    return (std::sin(2.0 * M_PI * s / 900.0) + 0.5 * std::sin(2.0 * M_PI * s / 370.0)) / 300.0;
  });
  const DriveConfig c = Config("car", "iso-c", 0.0, 25.0, duration);
  const Drive drive = SimulateMujocoDrive(c, manoeuvre, 5);
  ASSERT_FALSE(drive.states.empty());
  // The road under Vo: the roughness' origin where sim/mujoco_drive.cc puts it for this seed (its
  // kDrive stream's first two draws).
  const auto scene = GetMujocoScene("car", "iso-c", 0.005);
  MjDataPtr road_data(mj_makeData(scene->model.get()));
  RandomEngine terrain_rng = MakeStream(5, 0, 1, RandomPurpose::kDrive);
  std::uniform_real_distribution<double> tile_offset(0.0, kRoughRoadOriginRangeM);
  road_data->mocap_pos[3 * scene->vehicle.terrain_tile_mocap] = tile_offset(terrain_rng);
  road_data->mocap_pos[3 * scene->vehicle.terrain_tile_mocap + 1] = tile_offset(terrain_rng);
  double max_tilt = 0.0, max_speed = 0.0, max_height = 0.0;
  for (const VehicleState& s : drive.states) {
    ASSERT_TRUE(s.v_V.allFinite() && s.w_V.allFinite()) << s.t;
    max_tilt = std::max(max_tilt, std::acos(std::clamp(s.R_WV(2, 2), -1.0, 1.0)));
    max_speed = std::max(max_speed, s.v_V.x());
    const double road = scene->road.At(road_data.get(), s.p_WVo_W.x(), s.p_WVo_W.y()).z_m;
    max_height = std::max(max_height, std::abs(s.p_WVo_W.z() - road));
  }
  EXPECT_LT(max_tilt * kRadToDeg, 10.0);
  EXPECT_LT(max_height, 0.12);
  EXPECT_GT(max_speed, 30.0);
  ASSERT_GE(stops.size(), 3u);
  double max_stop_speed = 0.0, max_creep = 0.0;
  int stops_checked = 0;
  for (const auto& [begin, end] : stops) {
    if (end > duration) break;
    const VehicleState* first = nullptr;
    for (const VehicleState& s : drive.states) {
      if (s.t < end - 2.0 || s.t > end) continue;
      if (!first) first = &s;
      max_stop_speed = std::max(max_stop_speed, s.v_V.norm());
      max_creep = std::max(max_creep, (s.p_WVo_W - first->p_WVo_W).norm());
    }
    ++stops_checked;
  }
  EXPECT_GE(stops_checked, 3);
  EXPECT_LT(max_stop_speed, 1e-3);
  EXPECT_LT(max_creep, 1e-3);
  RecordProperty("stops_max_speed_creep",
                 std::to_string(max_stop_speed) + " " + std::to_string(max_creep));
  RecordProperty("max_height_above_road_m", std::to_string(max_height));
}

// Parked on a 6 % grade with the brakes on, the car does not creep (1 mm in 60 s).
TEST(TyreDynamicsTest, ParkedOnAGradeTheCarHolds) {
  const auto scene = GetMujocoScene("car", "grade", 0.005);
  MjDataPtr data(mj_makeData(scene->model.get()));
  PlaceVehicle(*scene, data.get(), 0.0, 0.0, 0.0, 0.0, 0.0);
  SettleVehicle(*scene, data.get(), 3.0, 0.0, 0.0);
  const Eigen::Vector3d start(data->qpos[0], data->qpos[1], data->qpos[2]);
  SettleVehicle(*scene, data.get(), 60.0, 0.0, 0.0);
  const Eigen::Vector3d end(data->qpos[0], data->qpos[1], data->qpos[2]);
  EXPECT_LT((end - start).norm(), 1e-3);
  RecordProperty("parked_creep_m", std::to_string((end - start).norm()));
}

}  // namespace
}  // namespace vfe::sim
