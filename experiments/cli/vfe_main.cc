// `vfe`: the command line of the vehicle-frame extrinsics test bench.
#include <cstdio>
#include <exception>

#include "experiments/cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "vfe: vehicle-frame extrinsics test bench (IMU mounting R_VB and lever arm l_B from NHC)"};
  app.require_subcommand(1);
  vfe::cli::AddEstimateCommand(app);
  vfe::cli::AddImportCommand(app);
  vfe::cli::AddSimulateCommand(app);
  vfe::cli::AddSweepCommand(app);
  vfe::cli::AddReportCommand(app);
  vfe::cli::AddSlurmCommand(app);
  vfe::cli::AddDynamicsCoefficientsCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const vfe::cli::ExitStatus& e) {
    return e.code;
  } catch (const vfe::cli::UsageError& e) {
    std::fprintf(stderr, "vfe: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfe: failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
