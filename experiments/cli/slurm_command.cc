// `vfe slurm EXPERIMENT.toml --shards N -o OUT.h5 [--submit]`: writes the job-array and merge
// scripts of experiments/sweep/slurm_script.h and, with --submit, submits them (docs/cluster.md).
#include <limits.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "experiments/cli/commands.h"
#include "experiments/sweep/experiment_config.h"
#include "experiments/sweep/slurm_script.h"

namespace vfe::cli {
namespace {

struct SlurmArgs {
  std::string experiment, output, partition, time_limit;
  std::vector<std::string> sets;
  long long trials = 0, seed = -1;
  int shards = 0, cpus_per_task = 1, max_running = 0;
  bool submit = false;
};

std::string ExecutablePath() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot find the vfe executable (/proc/self/exe)");
  return std::string(path, static_cast<std::size_t>(n));
}

std::string RealPath(const std::string& path, const char* what) {
  char resolved[PATH_MAX];
  if (realpath(path.c_str(), resolved) == nullptr)
    throw UsageError(std::string(what) + " " + path + ": " + std::strerror(errno));
  return resolved;
}

// OUT's directory must exist; OUT itself need not.
std::string AbsoluteOutput(const std::string& output) {
  const std::size_t slash = output.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : output.substr(0, slash);
  const std::string file = slash == std::string::npos ? output : output.substr(slash + 1);
  if (file.empty()) throw UsageError("-o " + output + ": expected a file name, e.g. out/big.h5");
  return RealPath(dir.empty() ? "/" : dir, "-o: the directory of") + "/" + file;
}

// Runs `bash submit.sh`, whose output (the job ids) goes to our stdout.
void Submit(const std::string& submit_path) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    execlp("bash", "bash", submit_path.c_str(), static_cast<char*>(nullptr));
    std::fprintf(stderr, "vfe slurm: cannot run bash: %s\n", std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("submission failed (" + submit_path +
                             "): is sbatch on PATH and the cluster reachable?");
}

void RunSlurm(const SlurmArgs& a) {
  std::vector<std::string> overrides = a.sets;
  std::vector<std::string> forwarded;
  if (a.trials > 0) {
    overrides.push_back("trials=" + std::to_string(a.trials));
    forwarded.insert(forwarded.end(), {"--trials", std::to_string(a.trials)});
  }
  if (a.seed >= 0) {
    overrides.push_back("seed=" + std::to_string(a.seed));
    forwarded.insert(forwarded.end(), {"--seed", std::to_string(a.seed)});
  }
  for (const std::string& set : a.sets) forwarded.insert(forwarded.end(), {"--set", set});
  experiments::Experiment experiment;
  try {
    experiment = experiments::LoadExperiment(a.experiment, overrides);  // fail here, not on a node
  } catch (const experiments::ConfigError& e) {
    throw UsageError(e.what());
  }
  experiments::SlurmJobOptions o;
  o.vfe_executable = ExecutablePath();
  o.experiment_path = RealPath(a.experiment, "experiment");
  o.experiment_name = experiment.name;
  o.sweep_arguments = forwarded;
  if (a.output.empty()) mkdir("out", 0755);  // the default, as vfe sweep's
  o.output_path = AbsoluteOutput(a.output.empty() ? "out/" + experiment.name + ".h5" : a.output);
  o.shards = a.shards;
  o.partition = a.partition;
  o.time_limit = a.time_limit;
  o.cpus_per_task = a.cpus_per_task;
  o.max_running = a.max_running;
  experiments::SlurmScripts scripts;
  try {
    scripts = experiments::MakeSlurmScripts(o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("slurm: ") + e.what());
  }
  experiments::WriteSlurmScripts(scripts);
  std::int64_t groups = 0;  // shards split drive groups (experiments/sweep/monte_carlo.h)
  for (const experiments::SweepPoint& p : experiment.points) {
    groups += (experiment.trials + p.config.trials_per_drive - 1) / p.config.trials_per_drive;
  }
  std::printf("vfe slurm: %s: %lld trials (%lld drive groups) in %d shards\n",
              experiment.name.c_str(), static_cast<long long>(experiment.TotalTrials()),
              static_cast<long long>(groups), a.shards);
  if (a.shards > groups) {
    std::printf("  note: shards %lld to %d get no drive group: their files stay empty\n",
                static_cast<long long>(groups) + 1, a.shards);
  }
  std::printf("  %s\n  %s\n  %s\n", scripts.array_path.c_str(), scripts.merge_path.c_str(),
              scripts.submit_path.c_str());
  if (a.submit) {
    Submit(scripts.submit_path);
  } else {
    std::printf("Submit with: bash %s\n", scripts.submit_path.c_str());
  }
}

}  // namespace

void AddSlurmCommand(CLI::App& app) {
  auto args = std::make_shared<SlurmArgs>();
  CLI::App* slurm = app.add_subcommand(
      "slurm",
      "Write (and with --submit, submit) a Slurm job array running the shards of an experiment "
      "and a merge job that runs after it (docs/cluster.md)");
  slurm->add_option("experiment", args->experiment, "experiment file (TOML)")->required();
  slurm->add_option("--shards", args->shards, "number of shards = array tasks")
      ->required()
      ->check(CLI::PositiveNumber);
  slurm
      ->add_option("-o,--output", args->output,
                   "merged results file; scripts, shards and logs go to <OUT stem>_slurm/ beside "
                   "it")
      ->default_str("out/<experiment name>.h5");
  slurm->add_option("--partition", args->partition, "Slurm partition")
      ->default_str("the cluster's");
  slurm->add_option("--time", args->time_limit, "time limit of each task, e.g. 04:00:00");
  slurm->add_option("--cpus-per-task", args->cpus_per_task, "CPUs (= OpenMP threads) per task")
      ->check(CLI::PositiveNumber);
  slurm
      ->add_option("--max-running", args->max_running,
                   "run at most M array tasks at once (the array's %M throttle; 0: no limit)")
      ->default_str("no limit")
      ->check(CLI::NonNegativeNumber);
  slurm->add_option("--trials", args->trials, "trials per sweep point (as vfe sweep --trials)")
      ->check(CLI::PositiveNumber);
  slurm->add_option("--seed", args->seed, "master seed (as vfe sweep --seed)")
      ->check(CLI::NonNegativeNumber);
  slurm->add_option("--set", args->sets, "override a key (as vfe sweep --set; repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  slurm->add_flag("--submit", args->submit, "submit both jobs with sbatch and print the job ids");
  slurm->callback([args] { RunSlurm(*args); });
}

}  // namespace vfe::cli
