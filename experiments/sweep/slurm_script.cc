#include "experiments/sweep/slurm_script.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace vfe::experiments {
namespace {

std::string Digits(int value, int width) {
  std::string text = std::to_string(value);
  if (static_cast<int>(text.size()) < width) text.insert(0, width - text.size(), '0');
  return text;
}

int PaddedWidth(int n) { return std::max<int>(4, static_cast<int>(std::to_string(n).size())); }

// sbatch's --time forms: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS.
bool LooksLikeSlurmTime(const std::string& text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (!(c >= '0' && c <= '9') && c != ':' && c != '-') return false;
  }
  return text.front() != ':' && text.front() != '-' && text.back() != ':' && text.back() != '-';
}

bool IsSimpleName(const std::string& text) {
  for (char c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.' &&
        c != ',')
      return false;
  }
  return !text.empty();
}

void MakeDirectory(const std::string& path) {
  if (mkdir(path.c_str(), 0755) != 0 && errno != EEXIST)
    throw std::runtime_error(path + ": cannot create the directory: " + std::strerror(errno));
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the file");
  if (chmod(path.c_str(), 0755) != 0)
    throw std::runtime_error(path + ": cannot make it executable: " + std::strerror(errno));
}

// Job names: Slurm accepts most characters, but squeue columns read best with a plain name.
std::string JobName(const std::string& experiment_name) {
  std::string name = "vfe-";
  for (char c : experiment_name) {
    name += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  }
  return name;
}

}  // namespace

std::string SlurmDirectory(const std::string& output_path) {
  const std::size_t slash = output_path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : output_path.substr(0, slash + 1);
  std::string stem = slash == std::string::npos ? output_path : output_path.substr(slash + 1);
  for (const char* extension : {".h5", ".hdf5"}) {
    const std::size_t n = std::strlen(extension);
    if (stem.size() > n && stem.compare(stem.size() - n, n, extension) == 0) {
      stem.resize(stem.size() - n);
      break;
    }
  }
  return dir + stem + "_slurm";
}

std::string ShardFileName(int k, int n) {
  const int width = PaddedWidth(n);
  return "shard_" + Digits(k, width) + "_of_" + Digits(n, width) + ".h5";
}

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

SlurmScripts MakeSlurmScripts(const SlurmJobOptions& o) {
  if (o.shards < 1) throw std::invalid_argument("--shards must be at least 1");
  if (o.cpus_per_task < 1) throw std::invalid_argument("--cpus-per-task must be at least 1");
  if (o.max_running < 0) throw std::invalid_argument("--max-running must be at least 0");
  if (!o.time_limit.empty() && !LooksLikeSlurmTime(o.time_limit))
    throw std::invalid_argument("--time " + o.time_limit +
                                ": expected a Slurm time such as 04:00:00 or 1-00:00:00");
  if (!o.partition.empty() && !IsSimpleName(o.partition))
    throw std::invalid_argument("--partition " + o.partition +
                                ": expected a partition name (letters, digits, _ - . ,)");
  for (const std::string* path : {&o.vfe_executable, &o.experiment_path, &o.output_path}) {
    if (path->empty() || path->front() != '/')
      throw std::invalid_argument("slurm scripts need absolute paths, got '" + *path + "'");
  }

  SlurmScripts s;
  s.directory = SlurmDirectory(o.output_path);
  s.shard_directory = s.directory + "/shards";
  s.log_directory = s.directory + "/logs";
  s.array_path = s.directory + "/array.sbatch";
  s.merge_path = s.directory + "/merge.sbatch";
  s.submit_path = s.directory + "/submit.sh";
  const std::string n = std::to_string(o.shards);
  const int width = PaddedWidth(o.shards);
  const std::string name = JobName(o.experiment_name);

  std::string common;
  if (!o.partition.empty()) common += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time_limit.empty()) common += "#SBATCH --time=" + o.time_limit + "\n";

  std::string sweep_arguments;
  for (const std::string& a : o.sweep_arguments) sweep_arguments += " " + ShellQuote(a);

  // The array: task i (SLURM_ARRAY_TASK_ID, 0-based) runs shard i+1 of N.
  std::string& a = s.array_script;
  a += "#!/bin/bash\n";
  a += "# vfe: the shard array of experiment " + o.experiment_name + " (" + n +
       " shards). Written by `vfe slurm`; edit freely.\n";
  a += "# Array task i runs shard i+1 of " + n + " into " + s.shard_directory + "/.\n";
  a += "# Rerun failed tasks with: sbatch --array=I[,J...] " + s.array_path + "\n";
  a += "#SBATCH --job-name=" + name + "\n";
  a += "#SBATCH --array=0-" + std::to_string(o.shards - 1) +
       (o.max_running > 0 ? "%" + std::to_string(o.max_running) : "") + "\n";
  a += "#SBATCH --ntasks=1\n";
  a += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  a += common;
  a += "#SBATCH --output=" + s.log_directory + "/shard_%a.out\n";
  a += "#SBATCH --open-mode=append\n";
  a += "#SBATCH --requeue\n";
  a += "set -euo pipefail\n";
  a += "k=$((SLURM_ARRAY_TASK_ID + 1))\n";
  a += "threads=${SLURM_CPUS_PER_TASK:-" + std::to_string(o.cpus_per_task) + "}\n";
  a += "export OMP_NUM_THREADS=$threads\n";
  a += "shard=" + ShellQuote(s.shard_directory) + "/$(printf 'shard_%0" + std::to_string(width) +
       "d_of_%0" + std::to_string(width) + "d.h5' \"$k\" " + n + ")\n";
  a += "echo \"vfe slurm: $(date -u +%FT%TZ) job ${SLURM_JOB_ID:-?} task $SLURM_ARRAY_TASK_ID"
       " (restart ${SLURM_RESTART_COUNT:-0}) on $(hostname): shard $k/" +
       n + " -> $shard\"\n";
  a += "# --resume: a requeued or rerun task keeps the trials already in its shard file.\n";
  a += "exec " + ShellQuote(o.vfe_executable) + " sweep " + ShellQuote(o.experiment_path) +
       sweep_arguments + " --shard \"$k/" + n +
       "\" --threads \"$threads\" -o \"$shard\" --resume\n";

  // The merge: refuses (exit status 2) unless every shard is there and complete.
  std::string& m = s.merge_script;
  m += "#!/bin/bash\n";
  m += "# vfe: merges the " + n + " shards of experiment " + o.experiment_name +
       " into one results file. Written by `vfe slurm`; edit freely.\n";
  m += "# Submitted with --dependency=afterok:<array job> (submit.sh). `vfe merge` refuses\n";
  m += "# incomplete shards and names the missing ones.\n";
  m += "#SBATCH --job-name=" + name + "-merge\n";
  m += "#SBATCH --ntasks=1\n";
  m += "#SBATCH --cpus-per-task=1\n";
  m += common;
  m += "#SBATCH --output=" + s.log_directory + "/merge.out\n";
  m += "#SBATCH --open-mode=append\n";
  m += "set -euo pipefail\n";
  m += "exec " + ShellQuote(o.vfe_executable) + " merge " + ShellQuote(o.output_path) + " " +
       ShellQuote(s.shard_directory) + "/shard_*_of_" + Digits(o.shards, width) + ".h5\n";

  // Submission: the array, then the merge depending on it; prints both job ids.
  std::string& u = s.submit_script;
  u += "#!/bin/bash\n";
  u += "# Submits the shard array and the merge job that runs when every array task succeeded.\n";
  u += "set -euo pipefail\n";
  u += "array=$(sbatch --parsable " + ShellQuote(s.array_path) + ")\n";
  u += "array=${array%%;*}  # --parsable prints id[;cluster]\n";
  u += "merge=$(sbatch --parsable --dependency=afterok:$array " + ShellQuote(s.merge_path) + ")\n";
  u += "merge=${merge%%;*}\n";
  u += "echo \"array job $array (" + n + " shards, logs in " + s.log_directory + ")\"\n";
  u += "echo \"merge job $merge (runs after every task of job $array succeeded) -> " +
       o.output_path + "\"\n";
  return s;
}

void WriteSlurmScripts(const SlurmScripts& s) {
  MakeDirectory(s.directory);
  MakeDirectory(s.shard_directory);
  MakeDirectory(s.log_directory);
  WriteFile(s.array_path, s.array_script);
  WriteFile(s.merge_path, s.merge_script);
  WriteFile(s.submit_path, s.submit_script);
}

}  // namespace vfe::experiments
