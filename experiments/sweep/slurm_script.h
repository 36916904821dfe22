// The Slurm batch scripts of `vfe slurm` (docs/cluster.md): one job array that runs the shards of
// an experiment (`vfe sweep --shard K/N`, experiments/monte_carlo.h) and one merge job that runs
// after every array task has succeeded (`sbatch --dependency=afterok:ARRAY`). The scripts are plain
// bash with #SBATCH lines, meant to be read and edited before submission.
//
// Layout beside the results file OUT.h5 (say out/big.h5), all paths absolute inside the scripts:
//   out/big_slurm/array.sbatch             the shard array: task i runs shard i+1 of N
//   out/big_slurm/merge.sbatch             `vfe merge out/big.h5 <every shard file>`
//   out/big_slurm/submit.sh                sbatch of both, the merge depending on the array
//   out/big_slurm/shards/shard_0001_of_0064.h5 ...   one results file per shard
//   out/big_slurm/logs/                    stdout/stderr of every task and of the merge
//
// A task always runs `vfe sweep ... --resume`: a fresh task creates its shard file, a requeued one
// (pre-empted, node failure, `scontrol requeue`) or a rerun (`sbatch --array=I array.sbatch`) keeps
// the trials its file already holds and runs only the rest, so the merged file is the same.
#pragma once

#include <string>
#include <vector>

namespace vfe::experiments {

struct SlurmJobOptions {
  std::string vfe_executable;                // absolute path of the vfe binary the tasks run
  std::string experiment_path;               // absolute path of the experiment TOML
  std::string experiment_name;               // for job names
  std::vector<std::string> sweep_arguments;  // passed on to every `vfe sweep` (--set, --trials...)
  std::string output_path;                   // absolute path of the merged results file OUT.h5
  int shards = 1;                            // N >= 1: array tasks 0 .. N-1
  std::string partition;                     // empty: the cluster's default partition
  std::string time_limit;  // per task, "HH:MM:SS" (or any sbatch --time); empty: none
  int cpus_per_task = 1;   // also the OpenMP threads of each task
  int max_running = 0;     // array throttle %M; 0: no throttle
};

struct SlurmScripts {
  std::string directory;  // OUT's directory + "/<OUT stem>_slurm"
  std::string shard_directory, log_directory;
  std::string array_path, merge_path, submit_path;
  std::string array_script, merge_script, submit_script;  // the file contents
};

// The directory beside OUT.h5 that holds the scripts, shards and logs: "<dir>/<stem>_slurm".
std::string SlurmDirectory(const std::string& output_path);

// Shard K of N's file name, zero-padded so that a shell glob lists them in order:
// "shard_0003_of_0064.h5" (at least 4 digits).
std::string ShardFileName(int k, int n);

// Quotes `text` for bash: 'text' with every ' written as '\''.
std::string ShellQuote(const std::string& text);

// Checks the options (throws std::invalid_argument naming the option) and returns the scripts.
// Writes nothing.
SlurmScripts MakeSlurmScripts(const SlurmJobOptions& options);

// Creates the directories and writes the three scripts (executable). Throws std::runtime_error
// naming the path that could not be written.
void WriteSlurmScripts(const SlurmScripts& scripts);

}  // namespace vfe::experiments
