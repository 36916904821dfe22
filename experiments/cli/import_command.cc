// `vfe import SOURCE INPUT -o OUTPUT`: converts a real log recorded by others into vfe's ImuLog
// (CSV or HDF5, experiments/io/imu_log_io.h). Sources: kitti-oxts, comma2k19, novatel-enu
// (experiments/import/log_import_*.h).
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "experiments/cli/commands.h"
#include "experiments/import/log_import.h"
#include "experiments/import/log_import_comma2k19.h"
#include "experiments/import/log_import_kitti.h"
#include "experiments/import/log_import_novatel.h"
#include "experiments/io/imu_log_io.h"

namespace vfe::cli {
namespace {

struct ImportArgs {
  std::string input;
  std::string output;
  int digits = 12;
  bool quiet = false;
  std::string comma_gyro = "gyro";
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void WriteAndReport(const ImuLog& log, const ImportReport& report, const ImportArgs& args) {
  if (EndsWith(args.output, ".h5") || EndsWith(args.output, ".hdf5")) {
    WriteImuLogHdf5(args.output, log, report.source);
  } else {
    WriteImuLogCsv(args.output, log, args.digits);
  }
  if (args.quiet) return;
  std::printf("%s: %zu records read, %zu samples written to %s (%.1f s)\n", report.source.c_str(),
              report.records_read, report.samples_written, args.output.c_str(),
              log.empty() ? 0.0 : log.back().t - log.front().t);
  for (const std::string& note : report.notes) std::printf("  %s\n", note.c_str());
}

// Runs an importer, turning its errors (malformed source files) into UsageError (exit status 2).
void Run(const std::function<ImuLog(ImportReport*)>& import, const ImportArgs& args) {
  CheckOutput(args.output, "-o");
  ImportReport report;
  ImuLog log;
  try {
    log = import(&report);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  WriteAndReport(log, report, args);
}

CLI::App* AddSource(CLI::App& import, const std::string& name, const std::string& description,
                    const std::string& input_help, const std::shared_ptr<ImportArgs>& args) {
  CLI::App* sub = import.add_subcommand(name, description);
  sub->add_option("INPUT", args->input, input_help)->required();
  sub->add_option("-o,--output", args->output,
                  "output log: CSV (t,vx,vy,vz,wx,wy,wz), or HDF5 if it ends in .h5/.hdf5")
      ->required();
  sub->add_option("--digits", args->digits,
                  "significant digits in the CSV (0: shortest text that reads back exactly)")
      ->capture_default_str()
      ->check(CLI::Range(0, 17));
  sub->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  return sub;
}

}  // namespace

void AddImportCommand(CLI::App& app) {
  CLI::App* import = app.add_subcommand(
      "import", "convert a real log (KITTI OXTS, comma2k19, NovAtel ENU CSV) to vfe's IMU log");
  import->require_subcommand(1);
  auto args = std::make_shared<ImportArgs>();

  AddSource(*import, "kitti-oxts",
            "KITTI raw OXTS drive: DIR/oxts.txt + DIR/timestamps.txt; B = OXTS unit frame (x fwd, "
            "y left, z up)",
            "drive folder, e.g. data/kitti_raw_oxts/2011_09_30_drive_0018", args)
      ->callback([args] {
        Run([&](ImportReport* r) { return ImportKittiOxts(args->input, {}, r); }, *args);
      });

  CLI::App* comma = AddSource(*import, "comma2k19",
                              "comma2k19 segment (global_pose + processed_log/IMU .npy arrays); B "
                              "= device frame (x fwd, y right, z down); "
                              "gyro interpolated to the 20 Hz pose times",
                              "segment folder, e.g. data/comma2k19_example1", args);
  comma->add_option("--gyro", args->comma_gyro, "processed_log/IMU/<name> to use as w_B")
      ->capture_default_str()
      ->check(CLI::IsMember({"gyro", "gyro_uncalibrated"}));
  comma->callback([args] {
    Comma2k19ImportOptions options;
    options.gyro = args->comma_gyro;
    Run([&](ImportReport* r) { return ImportComma2k19(args->input, options, r); }, *args);
  });

  AddSource(*import, "novatel-enu",
            "NovAtel ENU CSV (gps_time, x, y, z, ve, vn, vu, roll, pitch, yaw); B = FLU; w_B "
            "differenced from the "
            "attitude",
            "CSV file, e.g. data/pjlab_novatel_straight/novatel-enu.csv", args)
      ->callback([args] {
        Run([&](ImportReport* r) { return ImportNovatelEnu(args->input, r); }, *args);
      });
}

}  // namespace vfe::cli
