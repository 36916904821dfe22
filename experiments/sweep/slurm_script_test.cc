// The Slurm scripts of `vfe slurm` (experiments/sweep/slurm_script.h): what sbatch reads from them,
// and that bash runs them as Slurm would. The whole pipeline on a real Slurm is
// experiments/sweep/slurm_test.sh.
#include "experiments/sweep/slurm_script.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace vfe::experiments {
namespace {

SlurmJobOptions Options() {
  SlurmJobOptions o;
  o.vfe_executable = "/opt/vfe/bin/vfe";
  o.experiment_path = "/home/me/it's here/big.toml";  // a space and a quote: quoting matters
  o.experiment_name = "big study";
  o.sweep_arguments = {"--set", "drive.manoeuvre.name=circle", "--trials", "1000"};
  o.output_path = "/scratch/me/big.h5";
  o.shards = 64;
  o.partition = "compute";
  o.time_limit = "04:00:00";
  o.cpus_per_task = 4;
  o.max_running = 8;
  return o;
}

bool Has(const std::string& text, const std::string& line) {
  return text.find(line) != std::string::npos;
}

// Runs `bash -c SCRIPT` and returns its stdout.
std::string Bash(const std::string& script) {
  const std::string path =
      ::testing::TempDir() + "/vfe_slurm_script_" + std::to_string(getpid()) + ".sh";
  std::ofstream(path) << script;
  FILE* pipe = popen(("bash " + path).c_str(), "r");
  std::string out;
  std::array<char, 256> buffer{};
  while (pipe != nullptr && fgets(buffer.data(), buffer.size(), pipe) != nullptr)
    out += buffer.data();
  if (pipe != nullptr) pclose(pipe);
  std::remove(path.c_str());
  return out;
}

TEST(SlurmScriptTest, LayoutBesideTheOutput) {
  EXPECT_EQ(SlurmDirectory("/scratch/me/big.h5"), "/scratch/me/big_slurm");
  EXPECT_EQ(SlurmDirectory("/scratch/me/big.hdf5"), "/scratch/me/big_slurm");
  EXPECT_EQ(SlurmDirectory("/scratch/me/big"), "/scratch/me/big_slurm");
  EXPECT_EQ(ShardFileName(3, 64), "shard_0003_of_0064.h5");
  EXPECT_EQ(ShardFileName(12345, 20000), "shard_12345_of_20000.h5");
  const SlurmScripts s = MakeSlurmScripts(Options());
  EXPECT_EQ(s.directory, "/scratch/me/big_slurm");
  EXPECT_EQ(s.shard_directory, "/scratch/me/big_slurm/shards");
  EXPECT_EQ(s.array_path, "/scratch/me/big_slurm/array.sbatch");
}

TEST(SlurmScriptTest, ArrayScriptRequestsWhatTheOptionsSay) {
  const std::string a = MakeSlurmScripts(Options()).array_script;
  EXPECT_EQ(a.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_TRUE(Has(a, "\n#SBATCH --array=0-63%8\n"));
  EXPECT_TRUE(Has(a, "\n#SBATCH --cpus-per-task=4\n"));
  EXPECT_TRUE(Has(a, "\n#SBATCH --partition=compute\n"));
  EXPECT_TRUE(Has(a, "\n#SBATCH --time=04:00:00\n"));
  EXPECT_TRUE(Has(a, "\n#SBATCH --requeue\n"));
  EXPECT_TRUE(Has(a, "\n#SBATCH --job-name=vfe-big_study\n"));
  EXPECT_TRUE(Has(a, "\n#SBATCH --output=/scratch/me/big_slurm/logs/shard_%a.out\n"));
  EXPECT_TRUE(Has(a, "export OMP_NUM_THREADS=$threads\n"));
  // sbatch stops reading #SBATCH lines at the first command.
  EXPECT_LT(a.rfind("#SBATCH"), a.find("\nset -euo pipefail"));

  SlurmJobOptions plain = Options();
  plain.max_running = 0;
  plain.partition.clear();
  plain.time_limit.clear();
  const std::string p = MakeSlurmScripts(plain).array_script;
  EXPECT_TRUE(Has(p, "\n#SBATCH --array=0-63\n"));
  EXPECT_FALSE(Has(p, "--partition"));
  EXPECT_FALSE(Has(p, "--time"));
}

// The script's command, run by bash with the environment Slurm gives array task 2 (shard 3).
TEST(SlurmScriptTest, ArrayTaskRunsItsShardWithResumeAndItsCpus) {
  std::string a = MakeSlurmScripts(Options()).array_script;
  const std::size_t exec = a.find("\nexec ");
  ASSERT_NE(exec, std::string::npos);
  a.replace(exec + 1, 5, "printf '<%s>' ");  // print the arguments instead of running vfe
  const std::string out = Bash("SLURM_ARRAY_TASK_ID=2 SLURM_CPUS_PER_TASK=4 SLURM_JOB_ID=7\n" + a);
  EXPECT_TRUE(Has(out,
                  "<sweep></home/me/it's here/big.toml><--set><drive.manoeuvre.name=circle>"
                  "<--trials><1000><--shard><3/64><--threads><4><-o>"
                  "</scratch/me/big_slurm/shards/shard_0003_of_0064.h5><--resume>"))
      << out;
}

TEST(SlurmScriptTest, MergeAndSubmitScripts) {
  const SlurmScripts s = MakeSlurmScripts(Options());
  EXPECT_TRUE(Has(s.merge_script,
                  "\nexec '/opt/vfe/bin/vfe' merge '/scratch/me/big.h5' "
                  "'/scratch/me/big_slurm/shards'/shard_*_of_0064.h5\n"));
  EXPECT_TRUE(Has(s.merge_script, "\n#SBATCH --partition=compute\n"));
  EXPECT_TRUE(Has(s.merge_script, "\n#SBATCH --time=04:00:00\n"));
  EXPECT_TRUE(
      Has(s.submit_script, "array=$(sbatch --parsable '/scratch/me/big_slurm/array.sbatch')"));
  EXPECT_TRUE(Has(s.submit_script,
                  "sbatch --parsable --dependency=afterok:$array "
                  "'/scratch/me/big_slurm/merge.sbatch'"));
  for (const std::string* script : {&s.array_script, &s.merge_script, &s.submit_script}) {
    EXPECT_EQ(Bash("bash -n <<'VFE_EOF'\n" + *script + "VFE_EOF\necho ok\n"), "ok\n");
  }
}

TEST(SlurmScriptTest, ShellQuoteRoundTrips) {
  for (const std::string text : {"plain", "it's", "a b", "$HOME `x` \"q\" \\", "''"}) {
    EXPECT_EQ(Bash("printf %s " + ShellQuote(text)), text);
  }
}

TEST(SlurmScriptTest, RejectsBadOptionsNamingThem) {
  auto message = [](SlurmJobOptions o) {
    try {
      MakeSlurmScripts(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  SlurmJobOptions o = Options();
  o.shards = 0;
  EXPECT_TRUE(Has(message(o), "--shards"));
  o = Options();
  o.time_limit = "4 hours";
  EXPECT_TRUE(Has(message(o), "--time 4 hours"));
  o = Options();
  o.partition = "a b";
  EXPECT_TRUE(Has(message(o), "--partition"));
  o = Options();
  o.cpus_per_task = 0;
  EXPECT_TRUE(Has(message(o), "--cpus-per-task"));
  o = Options();
  o.output_path = "big.h5";
  EXPECT_TRUE(Has(message(o), "absolute"));
}

}  // namespace
}  // namespace vfe::experiments
