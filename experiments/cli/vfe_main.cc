// `vfe`: the command line of the vehicle-frame extrinsics test bench.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "experiments/cli/commands.h"
#include "experiments/io/build_info.h"
#include "experiments/io/output_file.h"

namespace {

// CLI11 reports a word that names no subcommand as "A subcommand is required": name the word and
// the subcommands it could have been, at any level (`vfe foo`, `vfe import bogus`).
void CheckSubcommandNames(const CLI::App& app, int argc, char** argv) {
  const CLI::App* current = &app;
  std::string path = "vfe";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return;  // options: CLI11 parses them
    const std::vector<const CLI::App*> subcommands = current->get_subcommands({});
    if (subcommands.empty()) return;  // a positional argument of a leaf command
    const CLI::App* next = nullptr;
    std::string names;
    for (const CLI::App* sub : subcommands) {
      if (sub->check_name(word)) next = sub;
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (next == nullptr) {
      throw vfe::cli::UsageError("'" + word + "' is not a " + path + " " +
                                 (current == &app ? "subcommand" : "format") +
                                 " (expected one of " + names + "; see " + path + " --help)");
    }
    current = next;
    path += " " + word;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vfe: vehicle-frame extrinsics test bench (IMU mounting R_VB and lever arm l_B from NHC)"};
  app.set_version_flag("--version", "vfe " + vfe::experiments::VfeVersion() + " (git revision " +
                                        vfe::experiments::GitRevision() + ")");
  app.require_subcommand(1);
  vfe::cli::AddEstimateCommand(app);
  vfe::cli::AddImportCommand(app);
  vfe::cli::AddSimulateCommand(app);
  vfe::cli::AddSweepCommand(app);
  vfe::cli::AddReportCommand(app);
  vfe::cli::AddSlurmCommand(app);
  vfe::cli::AddDynamicsCoefficientsCommand(app);
  vfe::cli::AddPredictCommand(app);
  vfe::cli::AddDesignCommand(app);
  try {
    CheckSubcommandNames(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const vfe::cli::ExitStatus& e) {
    return e.code;
  } catch (const vfe::cli::UsageError& e) {
    std::fprintf(stderr, "vfe: error: %s\n", e.what());
    return 2;
  } catch (const vfe::OutputFileError& e) {
    std::fprintf(stderr,
                 "vfe: failed: %s\nvfe: the output was not written (no partial file is left); free "
                 "space or choose another path, then run the same command again\n",
                 e.what());
    // Without the exit handlers, as below: the failed write may have been an HDF5 file's (vfe
    // import -o X.h5), whose temporary file is already removed.
    std::fflush(nullptr);
    std::_Exit(1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfe: failed: %s\n", e.what());
    // Leave without the exit handlers: after a failed write HDF5's own (H5_term_library) crashes
    // closing the file whose flush failed (H5F__close_cb, HDF5 1.10.8; issue 13). What is on disk
    // is what the last successful write left there.
    std::fflush(nullptr);
    std::_Exit(1);
  }
  return 0;
}
