// `vfe predict EXPERIMENT.toml [--json OUT.json]`: every sweep point's predicted sigma, systematic
// bias and RMSE without Monte Carlo (experiments/sweep/predict.h, docs/experiments.md).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/cli/commands.h"
#include "experiments/estimate/estimate_output.h"
#include "experiments/io/output_file.h"
#include "experiments/sweep/experiment_config.h"
#include "experiments/sweep/predict.h"

namespace vfe::cli {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr const char* kNamesV[6] = {"roll",          "pitch",         "yaw",
                                    "lever_arm_x_V", "lever_arm_y_V", "lever_arm_z_V"};

struct PredictArgs {
  std::string experiment, json_path;
  std::vector<std::string> sets;
  int threads = 0;
  double curve_step_s = 0.0;
};

nlohmann::json PointJson(const experiments::PointPrediction& p) {
  nlohmann::json times = nlohmann::json::array(), sigmas = nlohmann::json::array();
  for (const ConvergencePoint& c : p.sigma_vs_time) {
    times.push_back(c.drive_time_s);
    sigmas.push_back(VectorJson(c.sigma_V));
  }
  return {{"label", p.label},
          {"values", p.values},
          {"drive_duration_s", p.drive_duration_s},
          {"status", StatusName(p.status)},
          {"sigma", VectorJson(p.sigma)},
          {"noise_sigma", VectorJson(p.noise_sigma)},
          {"roll_error_sigma", VectorJson(p.roll_error_sigma)},
          {"drive_sigma", VectorJson(p.drive_sigma)},
          {"drives", p.drives},
          {"reported_sigma", VectorJson(p.reported_sigma)},
          {"reported_sigma_budget", SigmaBudgetJson(p.reported_sigma_budget)},
          {"bias", VectorJson(p.bias)},
          {"rmse", VectorJson(p.rmse)},
          {"determined", p.determined},
          {"names", kNamesV},
          {"sigma_vs_time", {{"drive_time_s", times}, {"sigma", sigmas}}}};
}

std::string Cell(int k, double x) {
  char text[32];
  if (!std::isfinite(x)) return "-";
  if (k < 3)
    std::snprintf(text, sizeof text, "%.4f", x * kDegPerRad);
  else
    std::snprintf(text, sizeof text, "%.1f", x * 1000.0);
  return text;
}

void Print(const std::vector<experiments::PointPrediction>& points) {
  for (const experiments::PointPrediction& p : points) {
    std::printf(
        "\n%s: %.0f s drive%s, noise-free solve %s\n", p.label.c_str(), p.drive_duration_s,
        p.drives > 1 ? (" (" + std::to_string(p.drives) + " drives: a rough road)").c_str() : "",
        StatusName(p.status));
    std::printf("  %-15s %10s %10s %10s   %s\n", "", "sigma", "bias", "RMSE",
                "reported sigma set by (largest share of its variance)");
    for (int k = 0; k < 6; ++k) {
      const std::string name = std::string(kNamesV[k]) + (k < 3 ? " (deg)" : " (mm)");
      const SigmaShare largest = LargestSigmaSource(p.reported_sigma_budget, k);
      char set_by[64] = "";
      if (largest.source >= 0) {
        const bool held = IsHeldTermSource(largest.source);
        std::snprintf(set_by, sizeof set_by, "%s%s %.0f %%", SigmaSourceName(largest.source),
                      held ? " held" : "", 100.0 * largest.share);
      }
      std::printf("  %-19s %10s %10s %10s   %s\n", name.c_str(), Cell(k, p.sigma[k]).c_str(),
                  Cell(k, p.bias[k]).c_str(), Cell(k, p.rmse[k]).c_str(), set_by);
    }
  }
}

void Run(const PredictArgs& a) {
  if (!a.json_path.empty()) CheckOutput(a.json_path, "--json");
  experiments::Experiment experiment;
  try {
    experiment = experiments::LoadExperiment(a.experiment, a.sets);
  } catch (const experiments::ConfigError& e) {
    throw UsageError(e.what());
  }
  if (a.threads > 0) omp_set_num_threads(a.threads);
  const auto start = std::chrono::steady_clock::now();
  std::vector<experiments::PointPrediction> points;
  try {
    points = experiments::PredictExperiment(experiment, a.curve_step_s);
  } catch (const std::invalid_argument& e) {
    throw UsageError(experiment.source + ": " + e.what());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "vfe predict: %s, %zu sweep points in %.2f s (angles about V's axes, lever arm along V)\n",
      experiment.source.c_str(), points.size(), seconds);
  Print(points);
  if (!a.json_path.empty()) {
    nlohmann::json j = {{"experiment", experiment.source},
                        {"seed", experiment.seed},
                        {"run_time_s", seconds},
                        {"points", nlohmann::json::array()}};
    for (const experiments::PointPrediction& p : points) j["points"].push_back(PointJson(p));
    WriteJsonFile(a.json_path, j);
  }
}

}  // namespace

void AddPredictCommand(CLI::App& app) {
  auto args = std::make_shared<PredictArgs>();
  CLI::App* cmd = app.add_subcommand(
      "predict",
      "predict every sweep point's sigma, systematic bias and RMSE without Monte Carlo (one "
      "noise-free drive per point, up to 8 on a rough road; the estimator's own information)");
  cmd->add_option("EXPERIMENT", args->experiment, "experiment TOML file")->required();
  cmd->add_option("--json", args->json_path,
                  "write {points: [{label, values, drive_duration_s, sigma, bias, rmse, "
                  "determined, names, sigma_vs_time}]} here (rad, m; null where not determined)");
  cmd->add_option("--set", args->sets, "override a key, as vfe sweep --set (repeatable)");
  cmd->add_option("--threads", args->threads, "OpenMP threads (points in parallel)")
      ->check(CLI::PositiveNumber)
      ->default_str("all cores");
  cmd->add_option("--curve-step-s", args->curve_step_s,
                  "prefix step of the sigma-versus-drive-time curve, s; when not given: the "
                  "duration / 50 rounded up to 1, 2 or 5 x 10^k s");
  cmd->callback([args] { Run(*args); });
}

}  // namespace vfe::cli
