#include "experiments/sweep/experiment_config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "experiments/sweep/drive_fields.h"
#include "experiments/sweep/drive_segments_toml.h"
#include "sim/drive_plan.h"
#include "sim/manoeuvre_kind.h"
#include "sim/mujoco_terrain.h"

namespace vfe::experiments {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// An enum field, read and written as one of its names (the Choice checks the name is in the
// table).
template <typename Archive, typename Enum, std::size_t N>
void EnumChoice(Archive& a, const char* name, Enum& value, const EnumNames<Enum, N>& names,
                const char* doc) {
  std::string text = NameOf(names, value);
  a.Choice(name, text, NamesOf(names), doc);
  value = EnumFromName(names, text).value_or(value);
}

// THE field list: every key of a sweep point, its unit, allowed range and meaning. Readers and
// writers implement Table, Number, Integer, Boolean, Choice and Dist.
template <typename Archive>
void VisitFields(Archive& a, PointConfig& c) {
  a.Integer("trials_per_drive", c.trials_per_drive, 1, 1000000,
            "trials that share one simulated drive: they differ only in mounting and IMU noise "
            "(the IMU is "
            "massless), so the motion is simulated once per group");
  a.Table("drive", "the simulated drive (sim/drive_config.h)",
          [&] { VisitDriveFields(a, c.drive); });
  a.Table("imu", "the IMU/INS output and its errors (sim/imu_model.h)",
          [&] { VisitImuFields(a, c.imu); });
  a.Table(
      "mounting",
      "the true mounting, drawn per trial: R_BV = euler312(roll, pitch, yaw), l_B = p_BoVo_B (a "
      "number, or "
      "{ distribution = \"normal\", mean, std } / { distribution = \"uniform\", min, max })",
      [&] {
        MountingConfig& m = c.mounting;
        a.Dist("roll_deg", m.roll, kDeg, kAngleDeg, "mounting roll (about V's x axis)");
        a.Dist("pitch_deg", m.pitch, kDeg, kAngleDeg, "mounting pitch");
        a.Dist("yaw_deg", m.yaw, kDeg, kAngleDeg,
               "mounting yaw (+90: IMU x axis to the vehicle's left)");
        a.Dist("lever_arm_x_m", m.lever_arm_x, kMeters, kAnyFinite,
               "lever arm p_BoVo_B, x component in B");
        a.Dist("lever_arm_y_m", m.lever_arm_y, kMeters, kAnyFinite, "lever arm, y component in B");
        a.Dist("lever_arm_z_m", m.lever_arm_z, kMeters, kAnyFinite, "lever arm, z component in B");
      });
  a.Table("nominal", "the nominal mounting given to the estimator (also the centre of its priors)",
          [&] {
            NominalConfig& n = c.nominal;
            EnumChoice(a, "mode", n.mode, kNominalModeNames,
                       "truth_plus_error: R_VB_nominal = R3(e3) R2(e2) R1(e1) R_VB_true, "
                       "l_B_nominal = l_B_true + error; truth_mean: "
                       "the mounting distributions' means; none: the estimator initialises itself "
                       "(l_B from 0)");
            a.Dist("roll_error_deg", n.roll_error, kDeg, kAngleDeg,
                   "nominal error e1 about V's x axis");
            a.Dist("pitch_error_deg", n.pitch_error, kDeg, kAngleDeg,
                   "nominal error e2 about V's y axis");
            a.Dist("yaw_error_deg", n.yaw_error, kDeg, kAngleDeg,
                   "nominal error e3 about V's z axis");
            a.Dist("lever_arm_x_error_m", n.lever_arm_x_error, kMeters, kAnyFinite,
                   "nominal lever-arm error, x in B");
            a.Dist("lever_arm_y_error_m", n.lever_arm_y_error, kMeters, kAnyFinite,
                   "nominal lever-arm error, y in B");
            a.Dist("lever_arm_z_error_m", n.lever_arm_z_error, kMeters, kAnyFinite,
                   "nominal lever-arm error, z in B");
          });
  a.Table("estimator", "vfe::EstimatorOptions (estimator/nhc_estimator.h)", [&] {
    EstimatorOptions& o = c.estimator.options;
    a.Number("min_speed_mps", o.min_speed_mps, kMps, kNonNegative,
             "samples slower than this are not used");
    a.Boolean("robust", o.robust, "Huber loss by iteratively reweighted least squares");
    a.Number("huber_threshold", o.huber_threshold, kOne, kPositive, "Huber's k in residual sigmas");
    a.Integer("max_iterations", o.max_iterations, 1, 100000, "Gauss-Newton iteration limit");
    a.Number("angle_tolerance_rad", o.angle_tolerance_rad, kRad, kNonNegative,
             "converged when |delta e| below");
    a.Number("lever_arm_tolerance_m", o.lever_arm_tolerance_m, kMeters, kNonNegative,
             "converged when |delta l_B| below");
    a.Integer("min_samples", o.min_samples, 1, 1000000000,
              "fewer moving samples: not_enough_motion");
    a.Number("excitation_sigmas", o.excitation_sigmas, kOne, kNonNegative,
             "lever-arm direction determined when its excitation exceeds this many noise sigmas");
    a.Number("max_variance_inflation", o.max_variance_inflation, kOne, kAtLeastOne,
             "lever-arm direction confounded with pitch/yaw (held) when estimating them alongside "
             "inflates "
             "its variance more than this");
    a.Number("revisit_cell_m", o.revisit_cell_m, kMeters, kNonNegative,
             "HAC: adds the correlation between visits of the same ground (laps over the same "
             "road), for cells of this side on the dead-reckoned path (0: time batches only)");
    a.Number("weak_angle_sigma_deg", o.weak_angle_sigma_rad, kDeg, kPositiveOrInf,
             "angle reported weak above");
    a.Number("weak_lever_arm_sigma_m", o.weak_lever_arm_sigma_m, kMeters, kPositiveOrInf,
             "lever-arm component reported weak above");
    a.Table(
        "vehicle_dynamics", "K_y, K_z, x_pc, K_c, K_d, K_r, roll centre (docs/vehicle_terms.md)",
        [&] {
          VehicleDynamicsOptions& v = o.vehicle;
          a.Boolean("estimate", v.estimate, "false: held at the prior means and considered");
          a.Number("K_y_prior_mean", v.K_y_prior_mean, kS2pm, kAnyFinite,
                   "rear-tyre slip prior mean");
          a.Number("K_y_prior_sigma", v.K_y_prior_sigma, kS2pm, kPositiveOrInf, "its sigma");
          a.Number("K_z_prior_mean", v.K_z_prior_mean, kS2pm, kAnyFinite, "squat/dive prior mean");
          a.Number("K_z_prior_sigma", v.K_z_prior_sigma, kS2pm, kPositiveOrInf, "its sigma");
          a.Number("pitch_centre_x_prior_mean_m", v.pitch_centre_x_prior_mean_m, kMeters,
                   kAnyFinite, "pitch centre ahead of Vo, prior mean");
          a.Number("pitch_centre_x_prior_sigma_m", v.pitch_centre_x_prior_sigma_m, kMeters,
                   kPositiveOrInf, "its sigma");
          a.Number("K_c_prior_mean", v.K_c_prior_mean, kS4pm2, kAnyFinite,
                   "cornering rise v_z(Vo) = K_c v a_y^2, prior mean");
          a.Number("K_c_prior_sigma", v.K_c_prior_sigma, kS4pm2, kPositiveOrInf, "its sigma");
          a.Number("K_d_prior_mean_m", v.K_d_prior_mean_m, kMeters, kAnyFinite,
                   "cornering dive v_z(Vo) = K_d v w_z(V)^2, prior mean");
          a.Number("K_d_prior_sigma_m", v.K_d_prior_sigma_m, kMeters, kPositiveOrInf, "its sigma");
          a.Number("K_r_prior_mean_s2", v.K_r_prior_mean_s2, kS2, kAnyFinite,
                   "roll-axis shift v_z(Vo) = K_r a_y w_x(V), prior mean");
          a.Number("K_r_prior_sigma_s2", v.K_r_prior_sigma_s2, kS2, kPositiveOrInf, "its sigma");
          a.Number("roll_centre_height_prior_mean_m", v.roll_centre_height_prior_mean_m, kMeters,
                   kAnyFinite, "rear roll centre above Vo (0, 0: rigid body)");
          a.Number("roll_centre_height_prior_sigma_m", v.roll_centre_height_prior_sigma_m, kMeters,
                   kNonNegative, "its sigma");
          a.Number("tyre_relaxation_length_m", v.tyre_relaxation_length_m, kMeters, kNonNegative,
                   "lag of the slip term (0: none)");
          a.Number("tyre_saturation", v.tyre_saturation, kOne, kNonNegative,
                   "kappa: the slip grows by 1 + kappa (a_y / g)^2 (0: a linear tyre)");
          a.Number("tyre_saturation_sigma", v.tyre_saturation_sigma, kOne, kNonNegative,
                   "its uncertainty, considered (0: kappa exact)");
          a.Number(
              "tyre_relaxation_sigma_m", v.tyre_relaxation_sigma_m, kMeters, kNonNegative,
              "the slip lag's uncertainty beyond the relaxation length, considered (0: exact)");
          a.Number("rear_load_transfer_s2pm", v.rear_load_transfer_s2pm, kS2pm, kNonNegative,
                   "eps = h / (g l_f): the rear load is 1 + eps a_x of its static value (0: none)");
          a.Number("rear_load_transfer_sigma_s2pm", v.rear_load_transfer_sigma_s2pm, kS2pm,
                   kNonNegative, "its uncertainty, considered (0: eps exact)");
          a.Number("max_prior_sigmas", v.max_prior_sigmas, kOne, kPositiveOrInf,
                   "a term further from its prior mean is implausible: held at the prior");
          a.Number("accel_half_window_s", v.accel_half_window_s, kSeconds, kPositive,
                   "a_x: central difference of the speed over +- this");
          a.Number("cornering_half_window_s", v.cornering_half_window_s, kSeconds, kNonNegative,
                   "the cornering features' yaw rate: its local quadratic fit over +- this (0: the "
                   "sample's own)");
          a.Number("drive_resistance_prior_mean_mps2", v.drive_resistance_prior_mean_mps2, kMps2,
                   kAnyFinite,
                   "a_0 of the squat term's drive resistance K_z v (a_x + a_r), a_r = a_0 + c_d "
                   "v^2 (rolling resistance)");
          a.Number("drive_resistance_prior_sigma_mps2", v.drive_resistance_prior_sigma_mps2, kMps2,
                   kNonNegative, "its sigma (considered)");
          a.Number("aero_drag_prior_mean_per_m", v.aero_drag_prior_mean_per_m, kPerMetre,
                   kAnyFinite,
                   "c_d of the drive resistance a_r = a_0 + c_d v^2 (aerodynamic drag)");
          a.Number("aero_drag_prior_sigma_per_m", v.aero_drag_prior_sigma_per_m, kPerMetre,
                   kNonNegative, "its sigma (considered)");
          a.Number("road_crossfall_sigma_percent", v.road_crossfall_sigma, kPercentAsFraction,
                   kNonNegative,
                   "the road's cross slope in the car's frame, 1 sigma about level (considered: "
                   "a yaw offset K_y g c), beyond the simulated road's own slope, whose magnitude "
                   "is added in quadrature");
          a.Number("road_grade_sigma_percent", v.road_grade_sigma, kPercentAsFraction, kNonNegative,
                   "the road's mean grade over the drive, 1 sigma about level (considered: a "
                   "squat K_z g grade), beyond the simulated road's own slope, whose magnitude is "
                   "added in quadrature");
        });
    a.Table("outliers", "gross-outlier rejection", [&] {
      OutlierOptions& r = o.outliers;
      a.Boolean("reject", r.reject, "reject gross outliers");
      a.Number("threshold_sigmas", r.threshold_sigmas, kOne, kPositive,
               "reject beyond this many robust sigmas");
      a.Number("max_speed_mps", r.max_speed_mps, kMps, kPositive, "implausible speed");
      a.Number("max_rate_radps", r.max_rate_radps, kRadps, kPositive, "implausible rate");
    });
    a.Table("noise", "the noise model the estimator assumes", [&] {
      a.Boolean("from_imu", c.estimator.noise_from_imu,
                "take velocity and gyro sigma from [imu] (velocity sqrt(white^2 + markov^2)); "
                "ignored when "
                "imu.enabled = false");
      a.Number("velocity_sigma_mps", o.noise.velocity_sigma_mps, kMps, kNonNegative,
               "v_B white sigma per axis");
      a.Number("gyro_sigma_radps", o.noise.gyro_sigma_radps, kRadps, kNonNegative,
               "w_B white sigma per axis");
      a.Number("nhc_sigma_mps", o.noise.nhc_sigma_mps, kMps, kNonNegative,
               "NHC violation sigma at Vo, each of y and z");
    });
    a.Table("prior", "Gaussian priors centred on the nominal (inf: none)", [&] {
      Prior& p = o.prior;
      a.Number("roll_sigma_deg", p.roll_sigma_rad, kDeg, kPositiveOrInf,
               "roll prior (roll is unobservable)");
      a.Number("pitch_sigma_deg", p.pitch_sigma_rad, kDeg, kPositiveOrInf, "pitch prior");
      a.Number("yaw_sigma_deg", p.yaw_sigma_rad, kDeg, kPositiveOrInf, "yaw prior");
      a.Number("lever_arm_x_sigma_m", p.lever_arm_sigma_m.x(), kMeters, kPositiveOrInf,
               "lever-arm x prior");
      a.Number("lever_arm_y_sigma_m", p.lever_arm_sigma_m.y(), kMeters, kPositiveOrInf,
               "lever-arm y prior");
      a.Number("lever_arm_z_sigma_m", p.lever_arm_sigma_m.z(), kMeters, kPositiveOrInf,
               "lever-arm z prior");
    });
  });
}

// Top-level keys read by ParseExperiment itself, not part of a sweep point.
const std::set<std::string> kTopLevelKeys = {"name", "description", "trials", "seed", "sweep"};
// The drive plan, read by ReadDriveSegments (experiments/sweep/drive_segments_toml.h).
const std::string kSegmentsKey = "drive.segments";

std::string FormatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

std::string Location(const toml::node& node) {
  const toml::source_region& s = node.source();
  std::string where = s.path ? *s.path : std::string("<input>");
  if (s.begin.line > 0)
    where += ":" + std::to_string(s.begin.line) + ":" + std::to_string(s.begin.column);
  return where;
}

// A value that replaces the file's at a dotted key: a sweep value or a --set.
struct Override {
  const toml::node* node = nullptr;
  // "--set key=value", or empty for sweep values (their node has a file location)
  std::string origin;
  bool used = false;
};
using Overrides = std::map<std::string, Override>;

std::string TextOf(const toml::node& node) {
  if (const auto* s = node.as_string()) return s->get();
  std::ostringstream out;
  if (const auto* t = node.as_table()) {
    out << toml::json_formatter{*t, toml::format_flags::none};
  } else {
    node.visit([&](const auto& n) { out << n; });
  }
  std::string text = out.str();
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

// Reads a PointConfig from the TOML tree plus overrides, recording which keys it consumed.
class TomlReader {
 public:
  // `vfe simulate`'s option of the next field (drive_fields.h): not part of the file.
  void Flag(const char*, bool = false) {}
  TomlReader(const toml::table& root, Overrides* overrides) : root_(root), overrides_(overrides) {}

  template <typename Body>
  void Table(const char* name, const char*, Body&& body) {
    const std::string key = Key(name);
    if (const Found f = Lookup(key); f.node != nullptr && !f.node->is_table())
      Fail(f, key, "must be a table");
    tables_.insert(key);
    prefix_.push_back(name);
    body();
    prefix_.pop_back();
  }

  void Number(const char* name, double& value, Unit unit, Range range, const char*) {
    const std::string key = Key(name);
    const Found f = Lookup(key);
    if (f.node == nullptr) return;
    value = ReadNumber(f, key, range) * unit.scale;
  }

  void Integer(const char* name, int& value, int lo, int hi, const char*) {
    const std::string key = Key(name);
    const Found f = Lookup(key);
    if (f.node == nullptr) return;
    const auto* v = f.node->as_integer();
    if (v == nullptr) Fail(f, key, "must be an integer");
    if (v->get() < lo || v->get() > hi) {
      Fail(f, key,
           "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
               std::to_string(v->get()) + ")");
    }
    value = static_cast<int>(v->get());
  }

  void Boolean(const char* name, bool& value, const char*) {
    const std::string key = Key(name);
    const Found f = Lookup(key);
    if (f.node == nullptr) return;
    const auto* v = f.node->as_boolean();
    if (v == nullptr) Fail(f, key, "must be true or false");
    value = v->get();
  }

  void Choice(const char* name, std::string& value, const std::vector<const char*>& choices,
              const char*) {
    const std::string key = Key(name);
    const Found f = Lookup(key);
    if (f.node == nullptr) return;
    const auto* v = f.node->as_string();
    std::string list;
    for (const char* c : choices) list += std::string(list.empty() ? "" : ", ") + "\"" + c + "\"";
    if (v == nullptr) Fail(f, key, "must be a string, one of " + list);
    if (std::none_of(choices.begin(), choices.end(),
                     [&](const char* c) { return v->get() == c; })) {
      Fail(f, key, "unknown value \"" + v->get() + "\"; expected one of " + list);
    }
    value = v->get();
  }

  void Dist(const char* name, Distribution& d, Unit unit, Range range, const char*) {
    const std::string key = Key(name);
    const Found base = Lookup(key);
    std::map<std::string, Found> parts;
    if (base.node != nullptr) {
      if (base.node->is_number()) {
        parts["value"] = base;
      } else if (const auto* table = base.node->as_table()) {
        for (const auto& [k, v] : *table) parts[std::string(k.str())] = Found{&v, base.origin};
      } else {
        Fail(base, key,
             "must be a number or a table like { distribution = \"normal\", mean = 0, std = 1 }");
      }
    }
    static const char* const kParts[] = {"distribution", "value", "mean", "std", "min", "max"};
    for (const char* p : kParts) {
      const std::string sub = key + "." + p;
      if (auto it = overrides_->find(sub); it != overrides_->end()) {
        it->second.used = true;
        parts[p] = Found{it->second.node, it->second.origin};
      }
    }
    consumed_.insert(key);
    if (parts.empty()) return;
    for (const auto& [k, f] : parts) {
      if (std::none_of(std::begin(kParts), std::end(kParts),
                       [&](const char* p) { return k == p; })) {
        Fail(f, key + "." + k,
             "unknown key; a distribution has distribution, value, mean, std, min, max");
      }
    }
    auto number = [&](const char* p, Range r) { return ReadNumber(parts.at(p), key + "." + p, r); };
    std::string kind;
    if (auto it = parts.find("distribution"); it != parts.end()) {
      const auto* s = it->second.node->as_string();
      if (s == nullptr || (s->get() != "fixed" && s->get() != "normal" && s->get() != "uniform")) {
        Fail(it->second, key + ".distribution", "must be \"fixed\", \"normal\" or \"uniform\"");
      }
      kind = s->get();
    } else if (parts.count("value")) {
      kind = "fixed";
    } else if (parts.count("mean") || parts.count("std")) {
      kind = "normal";
    } else {
      kind = "uniform";
    }
    const std::map<std::string, std::vector<std::string>> allowed = {
        {"fixed", {"value"}}, {"normal", {"mean", "std"}}, {"uniform", {"min", "max"}}};
    for (const auto& [k, f] : parts) {
      const auto& ok = allowed.at(kind);
      if (k != "distribution" && std::find(ok.begin(), ok.end(), k) == ok.end()) {
        Fail(f, key + "." + k,
             "not a parameter of a " + kind + " distribution (give distribution = ...)");
      }
    }
    auto require = [&](const char* p) {
      if (!parts.count(p)) {
        const Found& any = parts.begin()->second;
        Fail(any, key, std::string("a ") + kind + " distribution needs `" + p + "`");
      }
    };
    if (kind == "fixed") {
      require("value");
      d = Distribution::Fixed(number("value", range) * unit.scale);
    } else if (kind == "normal") {
      require("std");
      const double mean = parts.count("mean") ? number("mean", range) * unit.scale : d.Mean();
      d = Distribution::Normal(mean, number("std", kNonNegative) * unit.scale);
    } else {
      require("min");
      require("max");
      const double lo = number("min", range), hi = number("max", range);
      if (hi < lo) Fail(parts.at("max"), key + ".max", "must be >= min");
      d = Distribution::Uniform(lo * unit.scale, hi * unit.scale);
    }
  }

  // Every key in the file below the point's tables that no field consumed is an error.
  void CheckUnknownKeys() const { CheckTable(root_, ""); }

 private:
  struct Found {
    const toml::node* node = nullptr;
    std::string origin;
  };

  std::string Key(const char* name) const {
    std::string key;
    for (const std::string& p : prefix_) key += p + ".";
    return key + name;
  }

  Found Lookup(const std::string& key) {
    if (auto it = overrides_->find(key); it != overrides_->end()) {
      it->second.used = true;
      consumed_.insert(key);
      return Found{it->second.node, it->second.origin};
    }
    const toml::node* node = &root_;
    std::size_t start = 0;
    while (node != nullptr) {
      const std::size_t dot = key.find('.', start);
      const std::string part =
          key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      const toml::table* table = node->as_table();
      if (table == nullptr) return {};
      node = table->get(part);
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    if (node != nullptr) consumed_.insert(key);
    return Found{node, ""};
  }

  double ReadNumber(const Found& f, const std::string& key, Range range) const {
    if (!f.node->is_number()) Fail(f, key, "must be a number");
    const double x = f.node->value<double>().value();
    if (!range.Contains(x)) Fail(f, key, range.Describe() + " (got " + FormatNumber(x) + ")");
    return x;
  }

  [[noreturn]] static void Fail(const Found& f, const std::string& key, const std::string& what) {
    const std::string where = f.origin.empty() ? Location(*f.node) : f.origin;
    throw ConfigError(where + ": " + key + ": " + what);
  }

  void CheckTable(const toml::table& table, const std::string& prefix) const {
    for (const auto& [k, v] : table) {
      const std::string key = prefix + std::string(k.str());
      if (prefix.empty() && kTopLevelKeys.count(key)) continue;
      if (key == kSegmentsKey) continue;  // read by ReadDriveSegments
      if (v.is_table() && tables_.count(key)) {
        CheckTable(*v.as_table(), key + ".");
      } else if (!consumed_.count(key)) {
        throw ConfigError(Location(v) + ": " + key + ": unknown key");
      }
    }
  }

  const toml::table& root_;
  Overrides* overrides_;
  std::vector<std::string> prefix_;
  std::set<std::string> tables_, consumed_;
};

// Writes a PointConfig as JSON with the file's keys and units (angles in deg; inf as the string
// "inf").
class JsonWriter {
 public:
  // `vfe simulate`'s option of the next field (drive_fields.h): not part of the file.
  void Flag(const char*, bool = false) {}
  JsonWriter() : root_(nlohmann::json::object()) { stack_.push_back(&root_); }
  nlohmann::json Take() { return std::move(root_); }

  template <typename Body>
  void Table(const char* name, const char*, Body&& body) {
    nlohmann::json& j = (*stack_.back())[name] = nlohmann::json::object();
    stack_.push_back(&j);
    body();
    stack_.pop_back();
  }
  void Number(const char* name, double& value, Unit unit, Range, const char*) {
    (*stack_.back())[name] = Json(value / unit.scale);
  }
  void Integer(const char* name, int& value, int, int, const char*) {
    (*stack_.back())[name] = value;
  }
  void Boolean(const char* name, bool& value, const char*) { (*stack_.back())[name] = value; }
  void Choice(const char* name, std::string& value, const std::vector<const char*>&, const char*) {
    (*stack_.back())[name] = value;
  }
  void Dist(const char* name, Distribution& d, Unit unit, Range, const char*) {
    nlohmann::json j = {{"distribution", DistributionKindName(d.kind)}};
    switch (d.kind) {
      case Distribution::Kind::kFixed:
        j["value"] = Json(d.value / unit.scale);
        break;
      case Distribution::Kind::kNormal:
        j["mean"] = Json(d.mean / unit.scale);
        j["std"] = Json(d.std / unit.scale);
        break;
      case Distribution::Kind::kUniform:
        j["min"] = Json(d.min / unit.scale);
        j["max"] = Json(d.max / unit.scale);
        break;
    }
    (*stack_.back())[name] = j;
  }

 private:
  static nlohmann::json Json(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return v;
  }
  nlohmann::json root_;
  std::vector<nlohmann::json*> stack_;
};

// Writes the markdown reference: one row per key.
class DocWriter {
 public:
  // `vfe simulate`'s option of the next field (drive_fields.h): not part of the file.
  void Flag(const char*, bool = false) {}
  std::string Take() { return std::move(out_); }

  template <typename Body>
  void Table(const char* name, const char* doc, Body&& body) {
    Row(std::string("[") + Key(name) + "]", "table", "", "", doc);
    prefix_.push_back(name);
    body();
    prefix_.pop_back();
  }
  void Number(const char* name, double& value, Unit unit, Range range, const char* doc) {
    Row(Key(name), "number", unit.name, FormatNumber(value / unit.scale),
        std::string(doc) + "; " + range.Describe());
  }
  void Integer(const char* name, int& value, int lo, int hi, const char* doc) {
    Row(Key(name), "integer", "1", std::to_string(value),
        std::string(doc) + "; in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  void Boolean(const char* name, bool& value, const char* doc) {
    Row(Key(name), "boolean", "", value ? "true" : "false", doc);
  }
  void Choice(const char* name, std::string& value, const std::vector<const char*>& choices,
              const char* doc) {
    std::string list;
    for (const char* c : choices) list += std::string(list.empty() ? "" : ", ") + "`" + c + "`";
    Row(Key(name), "string", "", "`" + value + "`", std::string(doc) + "; one of " + list);
  }
  void Dist(const char* name, Distribution& d, Unit unit, Range, const char* doc) {
    Row(Key(name), "distribution", unit.name, d.Describe(1.0 / unit.scale), doc);
  }

 private:
  std::string Key(const char* name) const {
    std::string key;
    for (const std::string& p : prefix_) key += p + ".";
    return key + name;
  }
  void Row(const std::string& key, const char* type, const std::string& unit,
           const std::string& def, const std::string& doc) {
    out_ += "| `" + key + "` | " + type + " | " + unit + " | " + def + " | " + doc + " |\n";
  }
  std::vector<std::string> prefix_;
  std::string out_;
};

// Finds the unit of one dotted key.
class UnitFinder {
 public:
  // `vfe simulate`'s option of the next field (drive_fields.h): not part of the file.
  void Flag(const char*, bool = false) {}
  explicit UnitFinder(std::string key) : key_(std::move(key)) {}
  const std::string& unit() const { return unit_; }

  template <typename Body>
  void Table(const char* name, const char*, Body&& body) {
    prefix_.push_back(name);
    body();
    prefix_.pop_back();
  }
  void Number(const char* name, double&, Unit unit, Range, const char*) {
    Match(name, unit.name, false);
  }
  void Integer(const char* name, int&, int, int, const char*) { Match(name, "1", false); }
  void Boolean(const char* name, bool&, const char*) { Match(name, "", false); }
  void Choice(const char* name, std::string&, const std::vector<const char*>&, const char*) {
    Match(name, "", false);
  }
  void Dist(const char* name, Distribution&, Unit unit, Range, const char*) {
    Match(name, unit.name, true);
  }

 private:
  void Match(const char* name, const char* unit, bool distribution) {
    std::string key;
    for (const std::string& p : prefix_) key += p + ".";
    key += name;
    if (key == key_) unit_ = unit;
    if (distribution && key_.rfind(key + ".", 0) == 0)
      unit_ = key_ == key + ".distribution" ? "" : unit;
  }
  std::string key_, unit_;
  std::vector<std::string> prefix_;
};

void ValidatePoint(const PointConfig& c, const std::string& source, const std::string& label) {
  auto fail = [&](const std::string& what) {
    throw ConfigError(source + ": " + what + (label.empty() ? "" : " (sweep point " + label + ")"));
  };
  if (c.drive.manoeuvre.direction == 0) fail("drive.manoeuvre.direction: must be +1 or -1 (got 0)");
  if (c.drive.sample_period_s < c.drive.timestep_s)
    fail("drive.sample_period_s: must be >= drive.timestep_s");
  if (c.drive.duration_s < 2.0 * c.drive.sample_period_s)
    fail("drive.duration_s: shorter than two samples");
  std::string error;
  if (!ResolvedEstimatorOptions(c).IsValid(&error)) fail("[estimator]: " + error);
  try {
    sim::ValidateImuErrorModel(c.imu);
  } catch (const std::exception& e) {
    fail(std::string("[imu]: ") + e.what());
  }
}

}  // namespace

EstimatorOptions ResolvedEstimatorOptions(const PointConfig& config) {
  EstimatorOptions options = config.estimator.options;
  // The simulated road's own slope (the terrain's plus [drive.road]): the estimator is not told the
  // heading, so the slope's magnitude is the car-frame cross slope's and grade's sigma, beside
  // what the config states (in quadrature: hypot(x, 0) is x, a level road changes nothing). Taken
  // as level, a straight across the banked terrain's 7 % put yaw 61 times its sigma off.
  if (config.drive.backend == "mujoco") {
    const sim::RoadSlope terrain = sim::TerrainSlope(config.drive.terrain);
    const double slope = std::hypot(terrain.DzDx() + config.drive.road.DzDx(),
                                    terrain.DzDy() + config.drive.road.DzDy());
    options.vehicle.road_crossfall_sigma = std::hypot(options.vehicle.road_crossfall_sigma, slope);
    options.vehicle.road_grade_sigma = std::hypot(options.vehicle.road_grade_sigma, slope);
  }
  if (config.estimator.noise_from_imu && config.imu.enabled) {
    const sim::ImuErrorModel& imu = config.imu;
    options.noise.velocity_sigma_mps =
        std::hypot(imu.velocity_white_sigma_mps, imu.velocity_markov_sigma_mps);
    options.noise.gyro_sigma_radps = imu.gyro_white_sigma_radps;
  }
  return options;
}

std::string Experiment::ResolvedConfigJson() const {
  nlohmann::json all = nlohmann::json::array();
  for (const SweepPoint& p : points) all.push_back(p.resolved);
  return all.dump();
}

Experiment ParseExperiment(const std::string& text, const std::string& source,
                           const std::vector<std::string>& overrides) {
  Experiment experiment;
  experiment.source = source;
  experiment.text = text;
  experiment.overrides = overrides;
  {
    std::string stem = source.substr(source.find_last_of('/') + 1);
    if (const std::size_t dot = stem.rfind('.'); dot != std::string::npos && dot > 0)
      stem.resize(dot);
    experiment.name = stem;
  }
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw ConfigError(source + ":" + std::to_string(e.source().begin.line) + ":" +
                      std::to_string(e.source().begin.column) + ": " +
                      std::string(e.description()));
  }

  // --set values: each parsed as the TOML value of `v = <text>`, else taken as a string.
  std::vector<std::unique_ptr<toml::table>> set_tables;
  Overrides base_overrides;
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--set " + o + ": expected key=value");
    const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
    auto table = std::make_unique<toml::table>();
    try {
      *table = toml::parse(std::string_view("v = " + value), std::string_view("--set"));
    } catch (const toml::parse_error&) {
      table->insert_or_assign("v", value);
    }
    base_overrides[key] = Override{table->get("v"), "--set " + o, false};
    set_tables.push_back(std::move(table));
  }

  // Top-level keys.
  auto top = [&](const char* key) -> std::pair<const toml::node*, std::string> {
    if (auto it = base_overrides.find(key); it != base_overrides.end()) {
      it->second.used = true;
      return {it->second.node, it->second.origin};
    }
    return {root.get(key), ""};
  };
  auto fail = [&](const std::pair<const toml::node*, std::string>& f, const std::string& key,
                  const std::string& what) {
    throw ConfigError((f.second.empty() ? Location(*f.first) : f.second) + ": " + key + ": " +
                      what);
  };
  if (auto f = top("name"); f.first) {
    if (!f.first->is_string()) fail(f, "name", "must be a string");
    experiment.name = f.first->as_string()->get();
  }
  if (auto f = top("description"); f.first) {
    if (!f.first->is_string()) fail(f, "description", "must be a string");
    experiment.description = f.first->as_string()->get();
  }
  if (auto f = top("trials"); f.first) {
    const auto* v = f.first->as_integer();
    if (v == nullptr || v->get() < 1) fail(f, "trials", "must be an integer >= 1");
    experiment.trials = v->get();
  }
  if (auto f = top("seed"); f.first) {
    const auto* v = f.first->as_integer();
    if (v == nullptr || v->get() < 0) fail(f, "seed", "must be an integer >= 0");
    experiment.seed = static_cast<std::uint64_t>(v->get());
  }

  // [sweep]: dotted keys (quoted, or nested tables) to non-empty lists, in file order.
  struct AxisNodes {
    std::string key;
    const toml::array* values;
  };
  std::vector<AxisNodes> axis_nodes;
  if (const toml::node* sweep = root.get("sweep")) {
    if (!sweep->is_table())
      throw ConfigError(Location(*sweep) + ": sweep: must be a table of key = [values]");
    std::function<void(const toml::table&, const std::string&)> flatten =
        [&](const toml::table& t, const std::string& prefix) {
          for (const auto& [k, v] : t) {
            const std::string key = prefix + std::string(k.str());
            if (const auto* a = v.as_array()) {
              if (a->empty()) throw ConfigError(Location(v) + ": sweep." + key + ": empty list");
              if (kTopLevelKeys.count(key))
                throw ConfigError(Location(v) + ": sweep." + key + ": cannot be swept");
              if (base_overrides.count(key)) {
                throw ConfigError(Location(v) + ": sweep." + key +
                                  ": also given by --set; remove one");
              }
              axis_nodes.push_back({key, a});
            } else if (const auto* sub = v.as_table()) {
              flatten(*sub, key + ".");
            } else {
              throw ConfigError(Location(v) + ": sweep." + key + ": must be a list of values");
            }
          }
        };
    flatten(*sweep->as_table(), "");
    std::sort(axis_nodes.begin(), axis_nodes.end(), [](const AxisNodes& a, const AxisNodes& b) {
      const auto& sa = a.values->source().begin;
      const auto& sb = b.values->source().begin;
      return sa.line != sb.line ? sa.line < sb.line : sa.column < sb.column;
    });
  }
  for (const AxisNodes& an : axis_nodes) {
    SweepAxis axis;
    axis.key = an.key;
    for (const toml::node& v : *an.values) {
      axis.numeric = axis.numeric && v.is_number();
      axis.texts.push_back(TextOf(v));
      axis.numbers.push_back(v.is_number() ? v.value<double>().value() : std::nan(""));
    }
    if (!axis.numeric) axis.numbers.clear();
    experiment.axes.push_back(std::move(axis));
  }

  // The drive plan: the same for every point; it sets the duration and replaces the manoeuvre.
  std::vector<sim::DriveSegment> segments;
  if (const toml::node* node = root.at_path(kSegmentsKey).node()) {
    segments = ReadDriveSegments(*node);
    for (const char* key : {"drive.duration_s", "drive.manoeuvre"}) {
      const std::string why = std::string(": not used with [[drive.segments]] (") +
                              (key == std::string("drive.duration_s")
                                   ? "the plan lasts the sum of its segments' durations)"
                                   : "the segments are the manoeuvres)");
      if (const toml::node* conflict = root.at_path(key).node())
        throw ConfigError(Location(*conflict) + ": " + key + why);
      for (const auto& [k, o] : base_overrides) {
        if (k.rfind(key, 0) == 0) throw ConfigError(o.origin + ": " + k + why);
      }
      for (const AxisNodes& an : axis_nodes) {
        if (an.key.rfind(key, 0) == 0)
          throw ConfigError(Location(*an.values) + ": sweep." + an.key + why);
      }
    }
  }

  // The Cartesian product, first axis slowest.
  std::size_t n_points = 1;
  for (const AxisNodes& an : axis_nodes) n_points *= an.values->size();
  if (n_points > 100000)
    throw ConfigError(source + ": sweep: " + std::to_string(n_points) + " points is too many");
  for (std::size_t p = 0; p < n_points; ++p) {
    Overrides point_overrides = base_overrides;
    std::string label;
    std::size_t rest = p;
    std::vector<std::size_t> index(axis_nodes.size());
    for (std::size_t k = axis_nodes.size(); k-- > 0;) {
      index[k] = rest % axis_nodes[k].values->size();
      rest /= axis_nodes[k].values->size();
    }
    for (std::size_t k = 0; k < axis_nodes.size(); ++k) {
      point_overrides[axis_nodes[k].key] = Override{axis_nodes[k].values->get(index[k]), "", false};
      label += (k ? ", " : "") + axis_nodes[k].key + "=" + experiment.axes[k].texts[index[k]];
    }
    SweepPoint point;
    point.label = axis_nodes.empty() ? "base" : label;
    point.axis_index = index;
    TomlReader reader(root, &point_overrides);
    VisitFields(reader, point.config);
    if (!segments.empty()) {
      point.config.drive.segments = segments;
      point.config.drive.duration_s = sim::DrivePlanDuration(segments);
    }
    if (p == 0) {
      reader.CheckUnknownKeys();
      for (const auto& [key, o] : point_overrides) {
        if (o.used || kTopLevelKeys.count(key)) continue;
        throw ConfigError((o.origin.empty() ? Location(*o.node) : o.origin) + ": " + key +
                          ": unknown key" + (o.origin.empty() ? " in [sweep]" : ""));
      }
    }
    ValidatePoint(point.config, source, axis_nodes.empty() ? "" : point.label);
    JsonWriter writer;
    PointConfig copy = point.config;
    VisitFields(writer, copy);
    point.resolved = writer.Take();
    if (!segments.empty()) point.resolved["drive"]["segments"] = DriveSegmentsJson(segments);
    experiment.points.push_back(std::move(point));
  }
  const std::int64_t point_count = static_cast<std::int64_t>(experiment.points.size());
  if (experiment.trials > kMaxTrialsPerRun / std::max<std::int64_t>(1, point_count)) {
    throw ConfigError(source + ": trials = " + std::to_string(experiment.trials) + " x " +
                      std::to_string(point_count) + " sweep point(s) is more than " +
                      std::to_string(kMaxTrialsPerRun) +
                      " trials per run (kMaxTrialsPerRun: at about 10 trials/s per core that is "
                      "months of CPU time and about 100 GB of results); run fewer trials");
  }
  return experiment;
}

Experiment LoadExperiment(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the experiment file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseExperiment(text.str(), path, overrides);
}

std::string ExperimentKeyUnit(const std::string& key) {
  UnitFinder finder(key);
  PointConfig defaults;
  VisitFields(finder, defaults);
  return finder.unit();
}

std::string DescribeExperimentKeys() {
  std::string out =
      "| key | type | unit | default | meaning |\n|---|---|---|---|---|\n"
      "| `name` | string | | file stem | experiment name |\n"
      "| `description` | string | | | free text |\n"
      "| `trials` | integer | 1 | 100 | trials per sweep point (--trials) |\n"
      "| `seed` | integer | 1 | 1 | master seed of every random stream (--seed) |\n"
      "| `[sweep]` | table | | | dotted key = [values]: the experiment is the Cartesian product "
      "(first key "
      "slowest); any key below can be swept, distribution parts too (`\"mounting.roll_deg.std\" = "
      "[1, 2]`) |\n";
  DocWriter doc;
  PointConfig defaults;
  VisitFields(doc, defaults);
  return out + doc.Take() + DescribeDriveSegmentKeys();
}

}  // namespace vfe::experiments
