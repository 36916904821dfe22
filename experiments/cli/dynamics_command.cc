// `vfe dynamics-coefficients LOG...`: the systematic NHC violations of logged drives as
// coefficients (sim/nhc_coefficients.h): K (lateral, on v a_y), the roll lever (lateral, on the
// roll rate) and K_z (vertical, on v a_x), one line per log. Reads any ImuLog (CSV or HDF5,
// experiments/io/imu_log_io.h): a real log in the sensor's axes (KITTI's OXTS is mounted close to
// the car's axes; the mounting terms absorb the rest), or a simulated one (`vfe simulate
// --no-noise`, identity mounting, zero lever arm: the true motion of V at Vo).
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/cli/commands.h"
#include "experiments/io/imu_log_io.h"
#include "sim/nhc_coefficients.h"

namespace vfe::cli {
namespace {

struct DynamicsArgs {
  std::vector<std::string> logs;
  sim::NhcCoefficientOptions options;
  bool truth = false;
  std::string json_path;
};

void Run(const DynamicsArgs& a) {
  sim::NhcCoefficientOptions options = a.options;
  options.mounting_terms = !a.truth;
  nlohmann::json out = nlohmann::json::array();
  std::printf("%-40s %8s %10s %9s %10s %9s %10s %9s\n", "log", "samples", "K_s2pm", "+-", "roll_m",
              "+-", "Kz_s2pm", "+-");
  for (const std::string& path : a.logs) {
    sim::NhcCoefficients c;
    try {
      c = sim::FitNhcCoefficients(ReadImuLog(path), options);
    } catch (const std::invalid_argument& e) {
      throw UsageError(path + ": " + e.what());
    } catch (const ImuLogError& e) {
      throw UsageError(e.what());
    }
    std::printf("%-40s %8zu %10.5f %9.5f %10.4f %9.4f %10.5f %9.5f\n", path.c_str(), c.samples,
                c.k_lateral_s2pm, c.k_lateral_sigma, c.roll_lever_m, c.roll_lever_sigma,
                c.k_vertical_s2pm, c.k_vertical_sigma);
    out.push_back({{"log", path},
                   {"samples", c.samples},
                   {"k_lateral_s2pm", c.k_lateral_s2pm},
                   {"k_lateral_sigma_s2pm", c.k_lateral_sigma},
                   {"roll_lever_m", c.roll_lever_m},
                   {"roll_lever_sigma_m", c.roll_lever_sigma},
                   {"k_vertical_s2pm", c.k_vertical_s2pm},
                   {"k_vertical_sigma_s2pm", c.k_vertical_sigma},
                   {"mounting_terms", options.mounting_terms}});
  }
  if (!a.json_path.empty()) {
    std::ofstream file(a.json_path);
    if (!file) throw UsageError("cannot write '" + a.json_path + "'");
    file << out.dump(2) << "\n";
  }
}

}  // namespace

void AddDynamicsCoefficientsCommand(CLI::App& app) {
  auto args = std::make_shared<DynamicsArgs>();
  CLI::App* command = app.add_subcommand(
      "dynamics-coefficients",
      "NHC-violation coefficients of logged drives: K (v_y on v a_y), roll lever (v_y on roll "
      "rate), K_z (v_z on v a_x)");
  command->add_option("LOG", args->logs, "ImuLog files (CSV or HDF5)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--min-speed-mps", args->options.min_speed_mps,
                      "Use samples at or above this forward speed, m/s");
  command->add_option("--accel-window-s", args->options.accel_window_s,
                      "Half-width of the straight-line fit that gives a_x, s");
  command->add_flag("--truth", args->truth,
                    "The log is the true motion of V at Vo (no mounting terms in the fit)");
  command->add_option("--json", args->json_path, "Also write the coefficients as JSON");
  command->callback([args] { Run(*args); });
}

}  // namespace vfe::cli
