#include "experiments/design/design_spec.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace vfe::experiments {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

std::string Where(const toml::node& node, const std::string& file) {
  const toml::source_region& s = node.source();
  std::string where = file;
  if (s.begin.line > 0)
    where += ":" + std::to_string(s.begin.line) + ":" + std::to_string(s.begin.column);
  return where;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const toml::node& node, const std::string& key,
                         const std::string& what) const {
    throw ConfigError(Where(node, file_) + ": " + key + ": " + what);
  }

  // The table's keys must be among `known`.
  void Known(const toml::table& table, const std::string& prefix,
             const std::set<std::string>& known) const {
    for (const auto& [k, v] : table) {
      if (known.count(std::string(k.str())) != 0) continue;
      std::string list;
      for (const std::string& key : known) list += (list.empty() ? "" : ", ") + key;
      Fail(v, prefix + std::string(k.str()), "unknown key; known here: " + list);
    }
  }

  // A positive finite number, or unchanged when absent.
  void Positive(const toml::table& table, const std::string& prefix, const std::string& key,
                double scale, double* out) const {
    const toml::node* node = table.get(key);
    if (node == nullptr) return;
    if (!node->is_number()) Fail(*node, prefix + key, "must be a number");
    const double value = node->value<double>().value();
    if (!(value > 0.0) || !std::isfinite(value))
      Fail(*node, prefix + key, "must be > 0 and finite");
    *out = value * scale;
  }

  const toml::table* Table(const toml::table& root, const std::string& key) const {
    const toml::node* node = root.get(key);
    if (node == nullptr) return nullptr;
    if (!node->is_table()) Fail(*node, key, "must be a table ([" + key + "])");
    return node->as_table();
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace

const char* DesignCriterionName(DesignCriterion criterion) {
  switch (criterion) {
    case DesignCriterion::kMinimax:
      return "minimax";
    case DesignCriterion::kA:
      return "A";
    case DesignCriterion::kD:
      return "D";
    case DesignCriterion::kE:
      return "E";
  }
  return "minimax";
}

DesignSpec LoadDesignSpec(const std::string& path) {
  DesignSpec spec;
  spec.source = path;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ifstream probe(path);
    if (!probe) throw ConfigError(path + ": cannot open the design file");
    throw ConfigError(path + ":" + std::to_string(e.source().begin.line) + ":" +
                      std::to_string(e.source().begin.column) + ": " +
                      std::string(e.description()));
  }
  const Reader r(path);
  r.Known(root, "",
          {"experiment", "criterion", "time_budget_s", "max_duration_s", "prediction_margin",
           "targets", "limits", "area", "search"});

  const toml::node* experiment = root.get("experiment");
  if (experiment == nullptr || !experiment->is_string())
    throw ConfigError(path +
                      ": experiment: missing; the experiment file (string) that gives the "
                      "car, IMU, mountings, nominal and estimator");
  std::filesystem::path experiment_path(experiment->value<std::string>().value());
  if (experiment_path.is_relative())
    experiment_path = std::filesystem::path(path).parent_path() / experiment_path;
  spec.experiment_path = experiment_path.lexically_normal().string();
  spec.experiment = LoadExperiment(spec.experiment_path);
  if (spec.experiment.points.size() != 1)
    r.Fail(*experiment, "experiment",
           spec.experiment_path + " has a [sweep] (" +
               std::to_string(spec.experiment.points.size()) +
               " points): a design needs one car, IMU and estimator");

  if (const toml::node* c = root.get("criterion")) {
    const std::string name = c->value<std::string>().value_or("");
    const std::pair<const char*, DesignCriterion> kinds[] = {{"minimax", DesignCriterion::kMinimax},
                                                             {"A", DesignCriterion::kA},
                                                             {"D", DesignCriterion::kD},
                                                             {"E", DesignCriterion::kE}};
    const auto* found = std::find_if(std::begin(kinds), std::end(kinds),
                                     [&](const auto& k) { return name == k.first; });
    if (found == std::end(kinds)) r.Fail(*c, "criterion", "must be one of minimax, A, D, E");
    spec.criterion = found->second;
  }
  r.Positive(root, "", "time_budget_s", 1.0, &spec.time_budget_s);
  r.Positive(root, "", "max_duration_s", 1.0, &spec.max_duration_s);
  r.Positive(root, "", "prediction_margin", 1.0, &spec.prediction_margin);
  if (spec.prediction_margin > 1.0)
    r.Fail(*root.get("prediction_margin"), "prediction_margin",
           "must be in (0, 1]: the share of each target the predicted RMSE may use");

  if (const toml::table* t = r.Table(root, "targets")) {
    r.Known(*t, "targets.",
            {"pitch_deg", "yaw_deg", "lever_arm_m", "lever_arm_x_m", "lever_arm_y_m",
             "lever_arm_z_m", "roll_deg"});
    if (const toml::node* roll = t->get("roll_deg"))
      r.Fail(*roll, "targets.roll_deg",
             "roll cannot be targeted: the NHC do not see it (CONVENTIONS fact 1), it stays at "
             "the nominal's within the roll prior");
    r.Positive(*t, "targets.", "pitch_deg", kRadPerDeg, &spec.target[1]);
    r.Positive(*t, "targets.", "yaw_deg", kRadPerDeg, &spec.target[2]);
    double lever = std::numeric_limits<double>::infinity();
    r.Positive(*t, "targets.", "lever_arm_m", 1.0, &lever);
    for (int k = 0; k < 3; ++k) spec.target[3 + k] = lever;
    const char* axis[3] = {"lever_arm_x_m", "lever_arm_y_m", "lever_arm_z_m"};
    for (int k = 0; k < 3; ++k) r.Positive(*t, "targets.", axis[k], 1.0, &spec.target[3 + k]);
  }
  if (!spec.target.tail<5>().array().isFinite().any())
    throw ConfigError(path +
                      ": targets: none given; give [targets] pitch_deg, yaw_deg, "
                      "lever_arm_m (or lever_arm_x_m, _y_m, _z_m), RMSE in V");

  if (const toml::table* t = r.Table(root, "limits")) {
    r.Known(*t, "limits.",
            {"max_speed_mps", "min_speed_mps", "max_lateral_accel_mps2",
             "max_longitudinal_accel_mps2"});
    r.Positive(*t, "limits.", "max_speed_mps", 1.0, &spec.limits.max_speed_mps);
    r.Positive(*t, "limits.", "min_speed_mps", 1.0, &spec.min_speed_mps);
    r.Positive(*t, "limits.", "max_lateral_accel_mps2", 1.0, &spec.limits.max_lateral_accel_mps2);
    r.Positive(*t, "limits.", "max_longitudinal_accel_mps2", 1.0,
               &spec.limits.max_longitudinal_accel_mps2);
    if (spec.limits.max_speed_mps < spec.min_speed_mps)
      r.Fail(*t, "limits.max_speed_mps",
             std::to_string(spec.limits.max_speed_mps) + " m/s is below limits.min_speed_mps = " +
                 std::to_string(spec.min_speed_mps) + " m/s");
  } else {
    spec.limits.max_speed_mps = 20.0;
    spec.limits.max_lateral_accel_mps2 = 4.0;
    spec.limits.max_longitudinal_accel_mps2 = 2.0;
  }
  const double min_speed_floor = spec.experiment.points[0].config.estimator.options.min_speed_mps;
  if (spec.min_speed_mps <= min_speed_floor)
    throw ConfigError(path + ": limits.min_speed_mps = " + std::to_string(spec.min_speed_mps) +
                      " m/s: must exceed the estimator's min_speed_mps (" +
                      std::to_string(min_speed_floor) + " m/s), below which samples are dropped");

  if (const toml::table* t = r.Table(root, "area")) {
    r.Known(*t, "area.", {"kind", "length_m", "width_m", "straight_length_m", "lane_width_m"});
    if (const toml::node* kind = t->get("kind")) {
      const std::string k = kind->value<std::string>().value_or("");
      if (k != "lot" && k != "road") r.Fail(*kind, "area.kind", "must be \"lot\" or \"road\"");
      spec.area.road = k == "road";
    }
    r.Positive(*t, "area.", "length_m", 1.0, &spec.area.length_m);
    r.Positive(*t, "area.", "width_m", 1.0, &spec.area.width_m);
    r.Positive(*t, "area.", "straight_length_m", 1.0, &spec.area.straight_length_m);
    r.Positive(*t, "area.", "lane_width_m", 1.0, &spec.area.lane_width_m);
    if (spec.area.road && !(spec.area.straight_length_m > 0.0))
      r.Fail(*t, "area.straight_length_m", "missing: a road needs its straight length");
  }

  const std::vector<sim::ManoeuvreKind> all = {
      sim::ManoeuvreKind::kFigureEight, sim::ManoeuvreKind::kCircle,
      sim::ManoeuvreKind::kSlalom,      sim::ManoeuvreKind::kLaneChange,
      sim::ManoeuvreKind::kStraight,    sim::ManoeuvreKind::kAccelerate,
      sim::ManoeuvreKind::kBrake,       sim::ManoeuvreKind::kUTurn};
  spec.manoeuvres = all;
  if (const toml::table* t = r.Table(root, "search")) {
    r.Known(*t, "search.", {"manoeuvres", "max_evaluations"});
    if (const toml::node* m = t->get("manoeuvres")) {
      const toml::array* list = m->as_array();
      if (list == nullptr || list->empty())
        r.Fail(*m, "search.manoeuvres", "must be a non-empty list of manoeuvre names");
      spec.manoeuvres.clear();
      for (const toml::node& item : *list) {
        const auto kind = sim::ParseManoeuvreKind(item.value<std::string>().value_or(""));
        if (!kind || std::find(all.begin(), all.end(), *kind) == all.end())
          r.Fail(item, "search.manoeuvres",
                 "unknown or not designable; one of figure-eight, circle, slalom, lane-change, "
                 "straight, accelerate, brake, u-turn");
        spec.manoeuvres.push_back(*kind);
      }
    }
    if (const toml::node* e = t->get("max_evaluations")) {
      const auto n = e->value<std::int64_t>();
      if (!n || *n < 5 || *n > 100000)
        r.Fail(*e, "search.max_evaluations", "must be an integer in [5, 100000]");
      spec.max_evaluations = static_cast<int>(*n);
    }
  }
  return spec;
}

}  // namespace vfe::experiments
