// Guards, faults and messages of the `vfe` command line (issue 13), through the built executable:
// unknown subcommands and formats named, --version, plain range messages, outputs that refuse to
// overwrite, unwritable paths found before any work (exit 2 with the OS reason), and a full disk
// (a 200 kB tmpfs): no crash, the OS reason in the message, no truncated or temporary file left.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/testing/run_vfe.h"
#include "experiments/testing/source_tree.h"

namespace {

using vfe::testing::RunVfe;
using vfe::testing::SmallTmpfs;
using vfe::testing::VfeResult;
namespace fs = std::filesystem;

class VfeGuards : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::access(vfe::testing::VfeBinary().c_str(), X_OK), 0)
        << vfe::testing::VfeBinary() << " not built: build the vfe target first";
    dir_ = ::testing::TempDir() + "cli_guards_test_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(dir_);
  }
  void TearDown() override {
    tmpfs_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  VfeResult Vfe(const std::string& args) { return RunVfe(args, dir_); }
  std::string Q(const std::string& path) { return "'" + path + "'"; }
  std::string Data(const std::string& name) { return vfe::testing::SourceDir() + "/data/" + name; }
  std::string Config(const std::string& name) {
    return vfe::testing::SourceDir() + "/experiments/configs/" + name;
  }
  // A 200 kB tmpfs (skips the test where this process may not mount one).
  bool MountSmallDisk() {
    tmpfs_ = std::make_unique<SmallTmpfs>(dir_, "200k");
    return tmpfs_->ok();
  }
  std::vector<std::string> FilesIn(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
    return names;
  }

  std::string dir_;
  std::unique_ptr<SmallTmpfs> tmpfs_;
};

TEST_F(VfeGuards, UnknownSubcommandsAndFormatsAreNamed) {
  VfeResult r = Vfe("foo");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'foo' is not a vfe subcommand (expected one of estimate, import"),
            std::string::npos)
      << r.err;
  r = Vfe("import bogus x -o y.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'bogus' is not a vfe import format (expected one of kitti-oxts, "
                       "comma2k19, novatel-enu"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("A subcommand is required"), std::string::npos) << r.err;
}

TEST_F(VfeGuards, VersionPrintsVersionAndGitRevision) {
  const VfeResult r = Vfe("--version");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex(R"(^vfe \d+\.\d+\.\d+ \(git revision ([0-9a-f]{40}|unknown)\)\n$)")))
      << r.out;
}

TEST_F(VfeGuards, TrialsZeroSaysWhatIsExpected) {
  const VfeResult r = Vfe("sweep " + Q(Config("kinematic_control.toml")) + " --trials 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--trials: '0': expected an integer >= 1"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 200u) << r.err;  // no 300-digit range
}

TEST_F(VfeGuards, SweepRefusesADirectory) {
  const VfeResult r = Vfe("sweep " + Q(vfe::testing::SourceDir() + "/experiments/configs") +
                          " -o " + Q(dir_ + "/r.h5"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is a directory; give one experiment file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/r.h5"));
}

TEST_F(VfeGuards, SweepRefusesToOverwriteUnlessForced) {
  const std::string out = dir_ + "/r.h5";
  std::ofstream(out) << "precious, not HDF5\n";
  VfeResult r = Vfe("sweep " + Q(Config("kinematic_control.toml")) + " --trials 1 -o " + Q(out));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(out + " exists; pass --resume to finish the run it holds, --force to "
                             "overwrite it"),
            std::string::npos)
      << r.err;
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "precious, not HDF5");
  r = Vfe("sweep " + Q(Config("kinematic_control.toml")) + " --trials 1 --force -o " + Q(out));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Results: " + out), std::string::npos) << r.out;
}

TEST_F(VfeGuards, ReportOntoAnExistingFileIsAClearError) {
  const std::string file = dir_ + "/taken";
  std::ofstream(file) << "x";
  const VfeResult r = Vfe("report " + Q(file) + " -o " + Q(file));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("-o " + file + ": exists and is not a directory"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << r.err;
}

TEST_F(VfeGuards, UnwritableOutputIsFoundBeforeTheWork) {
  const std::string log = Q(Data("kitti_raw_oxts/2011_09_30_drive_0018.csv"));
  // a missing directory: the OS reason, exit 2, and nothing printed (the estimate did not run)
  VfeResult r = Vfe("estimate " + log + " --json " + Q(dir_ + "/missing/x.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--json " + dir_ +
                       "/missing/x.json: cannot write: No such file or "
                       "directory"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = Vfe("estimate " + log + " --json " + Q(dir_));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot write: is a directory"), std::string::npos) << r.err;
  // a read-only file system (root ignores permission bits, not a read-only mount)
  if (!MountSmallDisk()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  ASSERT_EQ(std::system(("mount -o remount,ro '" + tmpfs_->dir() + "'").c_str()), 0);
  r = Vfe("import kitti-oxts " + Q(Data("kitti_raw_oxts/2011_09_30_drive_0018")) + " -o " +
          Q(tmpfs_->dir() + "/out.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("-o " + tmpfs_->dir() + "/out.csv: cannot write: Read-only file system"),
            std::string::npos)
      << r.err;
  r = Vfe("sweep " + Q(Config("kinematic_control.toml")) + " -o " + Q(tmpfs_->dir() + "/r.h5"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("Read-only file system"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("vfe sweep: kinematic_control"), std::string::npos)
      << "the sweep started: " << r.err;
}

TEST_F(VfeGuards, SimulateDirectionTakesTheTomlValues) {
  const std::string base = "simulate --backend kinematic --duration-s 5 -o " + Q(dir_ + "/d");
  EXPECT_EQ(Vfe(base + " --direction -1").status, 0);
  EXPECT_EQ(Vfe(base + " --direction +1").status, 0);
  const VfeResult r = Vfe(base + " --direction sideways");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("expected +1 (left, counter-clockwise) or -1 (right), the values of the "
                       "experiment key drive.manoeuvre.direction"),
            std::string::npos)
      << r.err;
}

// A full disk while writing the single-file outputs: exit 1 (not a crash), the OS reason, and no
// truncated or temporary file left behind; the message says how to continue.
TEST_F(VfeGuards, FullDiskLeavesNoTruncatedSingleFileOutput) {
  if (!MountSmallDisk()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  // 60 s at 100 Hz: a CSV of about 0.6 MB, three times the disk
  VfeResult r =
      Vfe("simulate --backend kinematic --duration-s 60 -o " + Q(tmpfs_->dir() + "/drive"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run the same command again"), std::string::npos) << r.err;
  EXPECT_TRUE(FilesIn(tmpfs_->dir()).empty())
      << "left behind: " << ::testing::PrintToString(FilesIn(tmpfs_->dir()));

  // the importer's 300 kB CSV
  r = Vfe("import kitti-oxts " + Q(Data("kitti_raw_oxts/2011_09_30_drive_0018")) + " -o " +
          Q(tmpfs_->dir() + "/kitti.csv"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find(tmpfs_->dir() + "/kitti.csv: cannot write"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_TRUE(FilesIn(tmpfs_->dir()).empty())
      << "left behind: " << ::testing::PrintToString(FilesIn(tmpfs_->dir()));
}

// The HDF5 importer output on a full disk: the same, written through a temporary file.
TEST_F(VfeGuards, FullDiskLeavesNoTruncatedHdf5Log) {
  if (!MountSmallDisk()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const VfeResult r = Vfe("import kitti-oxts " + Q(Data("kitti_raw_oxts/2011_10_03_drive_0027")) +
                          " -o " + Q(tmpfs_->dir() + "/kitti.h5"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device (" + tmpfs_->dir() + "/kitti.h5 was not written)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("HDF5-DIAG"), std::string::npos) << r.err;
  EXPECT_TRUE(FilesIn(tmpfs_->dir()).empty())
      << "left behind: " << ::testing::PrintToString(FilesIn(tmpfs_->dir()));
}

// `vfe sweep` onto a full disk: never a crash (issue 13 saw rc 139 inside HDF5's shutdown), the OS
// reason and the --resume command in the message, no .tmp file; the results file stays valid, and
// the printed command finishes the run once there is space.
TEST_F(VfeGuards, SweepOnAFullDiskStopsResumably) {
  if (!MountSmallDisk()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const std::string out = tmpfs_->dir() + "/r.h5";
  const std::string sweep = "sweep " + Q(Config("kinematic_control.toml")) + " --trials 400";
  // 200 kB: not even the representative drive fits; three runs, as the crash came 1 in 3 times
  for (int run = 0; run < 3; ++run) {
    const VfeResult r = Vfe(sweep + " --force -o " + Q(out));
    ASSERT_EQ(r.status, 1) << "run " << run << ": " << r.err;
    EXPECT_NE(r.err.find(out + ": No space left on device"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("free space, then finish with: vfe sweep "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" --resume"), std::string::npos) << r.err;
    EXPECT_EQ(FilesIn(tmpfs_->dir()), std::vector<std::string>{"r.h5"});
  }
  // 1.2 MB: the disk fills in the middle of the run (128 of the 400 trials; the whole file is
  // 0.97 MB, and the sweep stops when the free space is less than its next write needs: at 1 MB,
  // since the sigma budget's 15 sources, before the first)
  ASSERT_EQ(std::system(("mount -o remount,size=1200k '" + tmpfs_->dir() + "'").c_str()), 0);
  VfeResult r = Vfe(sweep + " --force -o " + Q(out));
  ASSERT_EQ(r.status, 1) << r.err;
  const std::smatch m = [&] {
    std::smatch match;
    std::regex_search(r.err, match, std::regex(R"(vfe sweep: (\d+) of 400 trials are in )"));
    return match;
  }();
  ASSERT_FALSE(m.empty()) << r.err;
  const int written = std::stoi(m[1]);
  EXPECT_GT(written, 0) << r.err;
  EXPECT_LT(written, 400) << r.err;
  EXPECT_EQ(FilesIn(tmpfs_->dir()), std::vector<std::string>{"r.h5"});
  // with space, --resume keeps the written trials and runs the rest
  ASSERT_EQ(std::system(("mount -o remount,size=50m '" + tmpfs_->dir() + "'").c_str()), 0);
  r = Vfe(sweep + " --resume -o " + Q(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Results: " + out + " (400 trials)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("vfe sweep: " + std::to_string(400 - written) + " trials run"),
            std::string::npos)
      << r.err;
}

// --skip-bad-rows on a log with a clock reset: the rows after the reset run behind the last good
// time stamp and are all dropped (35%). The read stops (exit 2) naming the line range unless
// --max-skip-fraction lets it through; then the output names the range.
TEST_F(VfeGuards, SkipBadRowsNamesTheDroppedRangeAndRefusesTooMany) {
  std::ifstream in(Data("kitti_raw_oxts/2011_09_30_drive_0018.csv"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2763u);  // header + 2762 rows at 10 Hz
  const std::string log = dir_ + "/reset.csv";
  std::ofstream out(log);
  // data row k is on line k + 2; from row 1795 (line 1797) on, the time stamps restart 966 rows
  // back, so rows 1795..2760 (lines 1797-2762: 966 rows, 35.0%) stay behind the last good time
  // stamp (row 1794's); the last row, stamped as row 1795, passes it
  const std::size_t reset_row = 1795, back_rows = 1795 - 829;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i < reset_row + 1) {
      out << lines[i] << "\n";
      continue;
    }
    const std::string& moved = lines[i - back_rows];  // its time stamp, this row's values
    out << moved.substr(0, moved.find(',')) << lines[i].substr(lines[i].find(',')) << "\n";
  }
  out.close();
  VfeResult r = Vfe("estimate " + Q(log) + " --skip-bad-rows");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--skip-bad-rows would drop 966 rows (35.0% of 2762 data rows, more than "
                       "--max-skip-fraction 0.1): lines 1797-2762"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = Vfe("estimate " + Q(log) + " --skip-bad-rows --max-skip-fraction 1 --json " +
          Q(dir_ + "/r.json"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("skipped lines 1797-2762 (35.0% of the data rows)"), std::string::npos)
      << r.out;
  std::ifstream json(dir_ + "/r.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"skipped_ranges\": [\n      [\n        1797,\n        2762"),
            std::string::npos)
      << text.str().substr(0, 600);
}

// A binary file given as a log: the message quotes its first bytes escaped, never raw.
TEST_F(VfeGuards, MessagesQuotingABinaryFileEscapeItsBytes) {
  const std::string png = dir_ + "/image.csv";
  std::ofstream(png, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  const VfeResult r = Vfe("estimate " + Q(png));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("found '\\x89PNG'"), std::string::npos) << r.err;
  for (const char c : r.err) {
    const unsigned char byte = static_cast<unsigned char>(c);
    EXPECT_TRUE(c == '\n' || (byte >= 0x20 && byte < 0x7f))
        << "raw byte " << int(byte) << " in " << r.err;
  }
}

// Peak resident memory (kB) of `vfe ARGS`, interrupted with SIGINT after `seconds` (the sweep then
// finishes its trials in flight and closes the file). AddressSanitizer's quarantine of freed memory
// (up to 256 MB) would make the peak grow with the work done in those seconds, which CPU contention
// decides (CI measured 311 and 341 MB for equal runs); it is turned off for the measured run.
long PeakMemoryKbOfInterruptedRun(const std::vector<std::string>& args, double seconds) {
  const pid_t pid = fork();
  if (pid == 0) {
    const char* asan = std::getenv("ASAN_OPTIONS");
    const std::string options = std::string(asan ? std::string(asan) + ":" : "") +
                                "quarantine_size_mb=0:thread_local_quarantine_size_kb=0";
    setenv("ASAN_OPTIONS", options.c_str(), 1);
    std::vector<char*> argv;
    std::string binary = vfe::testing::VfeBinary();
    argv.push_back(binary.data());
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  usleep(static_cast<useconds_t>(seconds * 1e6));
  kill(pid, SIGINT);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  return usage.ru_maxrss;
}

// Memory is bounded by the batch, not by the trial count: 10^7 trials peak at about the memory of
// 1000 (about 25 MB here; listing the trials took 136 MB for 10^7 and 4.9 GB for 10^14 before the
// first trial ran). Above the limit of 10^8 per run the run is refused before any work.
TEST_F(VfeGuards, TrialCountDoesNotDecideMemoryAndAbsurdCountsAreRefused) {
  auto args = [&](const std::string& trials) {
    return std::vector<std::string>{"sweep", Config("kinematic_control.toml"), "--trials", trials,
                                    "-o",    dir_ + "/r" + trials + ".h5"};
  };
  const long small_kb = PeakMemoryKbOfInterruptedRun(args("1000"), 4.0);
  const long huge_kb = PeakMemoryKbOfInterruptedRun(args("10000000"), 4.0);
  // 20 MB: well below the 8 bytes per trial (80 MB) that even a bare list of the trials would take
  EXPECT_LT(huge_kb, small_kb + 20 * 1024)
      << "1000 trials: " << small_kb << " kB, 10^7: " << huge_kb << " kB";
  // a long run that is allowed gets a warning with its projected run time (10^8 trials at the
  // ~500 trials/s of this control experiment here: more than two days); SIGINT after 4 s stops it
  const std::string err = dir_ + "/long.err";
  (void)std::system(("timeout -s INT 4 '" + vfe::testing::VfeBinary() + "' sweep " +
                     Q(Config("kinematic_control.toml")) + " --trials 100000000 -o " +
                     Q(dir_ + "/long.h5") + " >/dev/null 2>" + Q(err))
                        .c_str());
  std::stringstream warning;
  warning << std::ifstream(err).rdbuf();
  EXPECT_TRUE(std::regex_search(
      warning.str(), std::regex(R"(vfe sweep: warning: at [0-9.]+ trials/s the remaining )"
                                R"(\d+ trials take about [0-9.]+ (h|days); Ctrl-C stops cleanly)")))
      << warning.str();
  const VfeResult r = Vfe("sweep " + Q(Config("kinematic_control.toml")) +
                          " --set trials=99999999999999 -o " + Q(dir_ + "/absurd.h5"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("trials = 99999999999999 x 1 sweep point(s) is more than 100000000 trials "
                       "per run"),
            std::string::npos)
      << r.err;
}

// Every --help shows defaults one way, CLI11's own ("--option TYPE=VALUE"), never in the text.
TEST_F(VfeGuards, EveryHelpShowsDefaultsTheCli11Way) {
  for (const char* command :
       {"estimate", "import kitti-oxts", "import comma2k19", "import novatel-enu", "simulate",
        "sweep", "merge", "report", "slurm", "dynamics-coefficients"}) {
    const VfeResult r = Vfe(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_EQ(r.out.find("(default"), std::string::npos) << command << ":\n" << r.out;
    EXPECT_EQ(r.out.find("default:"), std::string::npos) << command << ":\n" << r.out;
  }
  const VfeResult r = Vfe("estimate --help");
  for (const char* shown : {"--velocity-noise-mps FLOAT=0.05", "--gyro-noise-radps FLOAT=0.00073",
                            "--nhc-sigma-mps FLOAT=0.05", "--roll-prior-deg TEXT=1",
                            "--min-speed-mps FLOAT=1", "--nominal-rpy-deg TEXT=none"}) {
    EXPECT_NE(r.out.find(shown), std::string::npos) << shown << " in\n" << r.out;
  }
  EXPECT_NE(Vfe("simulate --help").out.find("--direction TEXT=1 "), std::string::npos);
}

}  // namespace
