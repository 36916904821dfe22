// `vfe design DESIGN.toml -o DIR [--verify-trials N]`: the shortest drive plan reaching accuracy
// targets, or the best within a time budget (experiments/design/plan_search.h, docs/design.md).
// Writes DIR/plan.toml (a runnable experiment), DIR/design.json and DIR/index.html (the page:
// analysis/vfe_report/design_page.py); with --verify-trials, DIR/verify.h5 (its Monte Carlo) and
// predicted-versus-achieved in both. Exit status 3 when a target cannot be reached (everything is
// written, the plan the closest one).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include "experiments/cli/commands.h"
#include "experiments/cli/python_tool.h"
#include "experiments/design/design_output.h"
#include "experiments/design/plan_search.h"
#include "experiments/estimate/estimate_output.h"
#include "experiments/io/output_file.h"
#include "experiments/sweep/monte_carlo.h"

namespace vfe::cli {
namespace {

namespace fs = std::filesystem;
constexpr double kDegPerRad = 180.0 / M_PI;
constexpr const char* kNames[6] = {"roll",          "pitch",         "yaw",
                                   "lever arm x_V", "lever arm y_V", "lever arm z_V"};

struct DesignArgs {
  std::string design, output_dir;
  std::int64_t verify_trials = 0;
  int max_evaluations = 0;  // 0: the design file's search.max_evaluations
  int threads = 0;
};

std::string Cell(int k, double x) {
  if (!std::isfinite(x)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, k < 3 ? "%.4f" : "%.1f", k < 3 ? x * kDegPerRad : x * 1000.0);
  return text;
}

void Run(const DesignArgs& a) {
  std::error_code ec;
  if (fs::exists(a.output_dir, ec) && !fs::is_directory(a.output_dir, ec))
    throw UsageError("-o " + a.output_dir + ": exists and is not a directory");
  fs::create_directories(a.output_dir, ec);
  if (ec) throw UsageError("-o " + a.output_dir + ": cannot create it: " + ec.message());
  const std::string plan_path = (fs::path(a.output_dir) / "plan.toml").string();
  const std::string json_path = (fs::path(a.output_dir) / "design.json").string();
  CheckOutput(plan_path, "-o");
  experiments::DesignSpec spec;
  try {
    spec = experiments::LoadDesignSpec(a.design);
  } catch (const experiments::ConfigError& e) {
    throw UsageError(e.what());
  }
  if (a.max_evaluations > 0) spec.max_evaluations = a.max_evaluations;
  if (a.threads > 0) omp_set_num_threads(a.threads);
  const auto start = std::chrono::steady_clock::now();
  const std::size_t templates = experiments::DesignTemplates(spec).size();
  if (templates == 0)
    throw UsageError(
        a.design +
        ": no plan template fits: the allowed manoeuvres (search.manoeuvres) and the "
        "area leave nothing to drive (a lot too small for a turn at limits.min_speed_mps "
        "within max_lateral_accel_mps2, or a road without straight, brake and "
        "accelerate, slalom or lane-change)");
  std::fprintf(stderr, "vfe design: %s: %zu templates, up to %d predictions each (%s)\n",
               a.design.c_str(), templates, spec.max_evaluations,
               spec.time_budget_s > 0.0 ? "best plan within the budget" : "shortest plan");
  experiments::DesignResult result = experiments::RunDesign(spec, [&](int done, int total) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "vfe design: %d/%d templates searched (%.0f s)\n", done, total, s);
  });
  const int index = result.chosen >= 0 ? result.chosen : experiments::ClosestTemplate(result);
  if (index < 0)
    throw UsageError(a.design + ": no template gave a plan the estimator could solve: " +
                     result.templates.front().best.error);
  experiments::Candidate chosen = result.templates[static_cast<std::size_t>(index)].best;
  const experiments::Candidate rounded =
      experiments::EvaluatePlan(spec, experiments::RoundedForDriver(chosen.segments));
  if (rounded.Feasible(spec) || !chosen.Feasible(spec)) chosen = rounded;
  // The plan rounded for the driver may reach every target where the search's best did not.
  if (chosen.Feasible(spec)) result.unreachable.clear();
  const experiments::PointPrediction with_curve =
      experiments::PredictPoint(experiments::PlanExperiment(spec, chosen.segments), 0, 0.0, true);
  const std::vector<Vector6d> shares = experiments::SegmentInformationShares(spec, chosen.segments);
  const std::int64_t trials = a.verify_trials > 0 ? a.verify_trials : spec.experiment.trials;
  WriteTextFileAtomically(plan_path,
                          experiments::PlanExperimentToml(spec, chosen.segments, trials));
  std::optional<experiments::Verification> verification;
  {
    // The written plan is what is verified (and must load as an experiment).
    const experiments::Experiment planned = experiments::LoadExperiment(plan_path);
    if (a.verify_trials > 0) {
      experiments::RunOptions options;
      options.output_path = (fs::path(a.output_dir) / "verify.h5").string();
      options.threads = a.threads;
      std::fprintf(stderr, "vfe design: verifying: %lld-trial Monte Carlo of %s -> %s\n",
                   static_cast<long long>(a.verify_trials), plan_path.c_str(),
                   options.output_path.c_str());
      experiments::RunExperiment(planned, options);
      verification = experiments::VerifyFromResults(options.output_path);
    }
  }
  WriteJsonFile(json_path,
                experiments::DesignJson(spec, result, chosen, with_curve, shares, verification));

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "vfe design: %s in %.0f s: %s plan of %.0f s (%s), template %s\n", a.design.c_str(), seconds,
      result.unreachable.empty() ? "the" : "no plan reaches every target; the closest",
      chosen.duration_s, DesignCriterionName(spec.criterion),
      [&] {
        std::string blocks;
        for (experiments::BlockKind b : result.templates[static_cast<std::size_t>(index)].blocks)
          blocks += (blocks.empty() ? "" : " + ") + std::string(experiments::BlockName(b));
        return blocks;
      }()
          .c_str());
  for (const std::string& line : experiments::InstructionCard(chosen.segments, spec.limits))
    std::printf("  %s\n", line.c_str());
  std::printf("\n  %-16s %10s %10s %10s %10s%s\n", "(deg, mm)", "target", "sigma", "bias", "RMSE",
              verification ? "   achieved RMSE (Monte Carlo)" : "");
  for (int k = 1; k < 6; ++k) {
    std::printf("  %-16s %10s %10s %10s %10s", kNames[k], Cell(k, spec.target[k]).c_str(),
                Cell(k, chosen.prediction.sigma[k]).c_str(),
                Cell(k, chosen.prediction.bias[k]).c_str(),
                Cell(k, chosen.prediction.rmse[k]).c_str());
    if (verification) std::printf("   %10s", Cell(k, verification->rmse[k]).c_str());
    std::printf("\n");
  }
  for (const std::string& why : result.unreachable)
    std::printf("  cannot reach: %s\n", why.c_str());

  const fs::path analysis_dir = FindAnalysisDir();
  const std::string python = PythonInterpreter();
  const int status =
      RunPython({python, "-m", "vfe_report.design_page", json_path, "-o", a.output_dir},
                analysis_dir.string());
  if (status != 0)
    throw std::runtime_error("the design page generator (" + python +
                             " -m vfe_report.design_page) exited with status " +
                             std::to_string(status));
  std::printf("  %s, %s, %s\n", plan_path.c_str(), json_path.c_str(),
              (fs::path(a.output_dir) / "index.html").string().c_str());
  if (!result.unreachable.empty()) throw ExitStatus{3};
}

}  // namespace

void AddDesignCommand(CLI::App& app) {
  auto args = std::make_shared<DesignArgs>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "find the shortest drive plan reaching accuracy targets (or the best within a time "
      "budget) under the vehicle's limits and the area; writes plan.toml, design.json, "
      "index.html");
  cmd->add_option("DESIGN", args->design, "design TOML file (docs/design.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output_dir, "output directory (created if missing)")
      ->required();
  cmd->add_option("--verify-trials", args->verify_trials,
                  "run a Monte Carlo of the chosen plan with N trials (DIR/verify.h5) and add "
                  "predicted-versus-achieved")
      ->check(CLI::Range(static_cast<std::int64_t>(2), experiments::kMaxTrialsPerRun));
  cmd->add_option("--max-evaluations", args->max_evaluations,
                  "predictions per template (overrides search.max_evaluations; few: a quick, "
                  "coarse design)")
      ->check(CLI::PositiveNumber)
      ->default_str("the design file's");
  cmd->add_option("--threads", args->threads, "OpenMP threads (templates in parallel)")
      ->check(CLI::PositiveNumber)
      ->default_str("all cores");
  cmd->callback([args] { Run(*args); });
}

}  // namespace vfe::cli
