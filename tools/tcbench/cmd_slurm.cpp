// tcbench slurm SUITE --shards N: the suite as a Slurm job array of N shards (`tcbench run --shard
// K/N`) and a merge job that starts once every shard has succeeded (--dependency=afterok), written as
// two batch scripts and submitted with sbatch; docs/distributed.md.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "cli_common.hpp"
#include "io/process.hpp"
#include "one_line.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/sweep/shard_plan.hpp"

namespace tcbench::cli {
namespace {
namespace fs = std::filesystem;

struct SlurmArgs {
  std::string suite;
  std::string out;
  int shards = 0;
  int cpus_per_task = 1;
  std::string partition;
  std::string time;
  std::vector<std::string> sbatch_options;
  std::string backend;
  bool no_trajectories = false;
  bool dry_run = false;
  bool parsable = false;
};

// The absolute paths the batch scripts use: a job starts in the submit directory, but a script
// resubmitted by hand or from elsewhere must still find everything.
struct Paths {
  std::string executable;  // this program (a user's TCBENCH_MAIN program submits itself)
  std::string suite;
  fs::path out;
  fs::path slurm;  // OUT/slurm: the scripts and the logs
  [[nodiscard]] std::string shard(const std::string& k) const {
    return (out / "shards" / ("shard-" + k)).string();
  }
};

Paths paths_of(const SlurmArgs& a, const std::string& default_out) {
  std::error_code ec;
  Paths p;
  p.executable = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw Error(fmt::format("cannot find this program's path (/proc/self/exe: {})", ec.message()));
  p.suite = fs::absolute(a.suite).lexically_normal().string();
  p.out = fs::absolute(a.out.empty() ? default_out : a.out).lexically_normal();
  p.slurm = p.out / "slurm";
  return p;
}

// The #SBATCH lines both scripts share.
std::string common_directives(const SlurmArgs& a) {
  std::string s;
  if (!a.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", a.partition);
  if (!a.time.empty()) s += fmt::format("#SBATCH --time={}\n", a.time);
  for (const auto& o : a.sbatch_options) s += fmt::format("#SBATCH {}\n", o);
  return s;
}

std::string shard_script(const SlurmArgs& a, const Paths& p, const std::string& name) {
  std::string run_flags = " --resume";
  if (!a.backend.empty()) run_flags += " --backend " + shell_quote(a.backend);
  if (a.no_trajectories) run_flags += " --no-trajectories";
  return fmt::format(
      "#!/bin/bash\n"
      "#SBATCH --job-name={name}\n"
      "#SBATCH --array=1-{n}\n"
      "#SBATCH --cpus-per-task={cpus}\n"
      "#SBATCH --output={log}\n"
      "{common}"
      "# Written by `{prog} slurm`: array task K runs shard K of {n} of the suite. Each task solves on the\n"
      "# CPUs Slurm grants it (SLURM_CPUS_PER_TASK and its affinity mask set the job count). --resume:\n"
      "# a requeued or resubmitted task goes on from the rows its shard has finished.\n"
      "set -eu\n"
      "exec {exe} run {suite} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --out "
      "{out}\"$SLURM_ARRAY_TASK_ID\"{flags}\n",
      fmt::arg("prog", program_name()), fmt::arg("name", name), fmt::arg("n", a.shards),
      fmt::arg("cpus", a.cpus_per_task), fmt::arg("log", (p.slurm / "shard-%a.log").string()),
      fmt::arg("common", common_directives(a)), fmt::arg("exe", shell_quote(p.executable)),
      fmt::arg("suite", shell_quote(p.suite)), fmt::arg("out", shell_quote(p.shard(""))),
      fmt::arg("flags", run_flags));
}

std::string merge_script(const SlurmArgs& a, const Paths& p, const std::string& name) {
  // Every shard by name, not a glob: merge then says which one is missing.
  std::string inputs;
  for (int k = 1; k <= a.shards; ++k) inputs += " " + shell_quote(p.shard(std::to_string(k)));
  return fmt::format(
      "#!/bin/bash\n"
      "#SBATCH --job-name={name}-merge\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --output={log}\n"
      "{common}"
      "# Written by `{prog} slurm`: submitted with --dependency=afterok on the shards' array job, so it\n"
      "# starts only when every shard succeeded; joins them into one output directory and its report.\n"
      "set -eu\n"
      "exec {exe} merge{inputs} --out {out}\n",
      fmt::arg("prog", program_name()), fmt::arg("name", name),
      fmt::arg("log", (p.slurm / "merge.log").string()), fmt::arg("common", common_directives(a)),
      fmt::arg("exe", shell_quote(p.executable)), fmt::arg("inputs", inputs),
      fmt::arg("out", shell_quote(p.out.string())));
}

// sbatch missing or refusing: the cluster's answer, not a mistake in the input (exit status 1).
class SubmitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `sbatch --parsable ARGS`: the job id it prints ("ID" or "ID;CLUSTER").
std::string submit(const std::string& args) {
  const CommandResult r = run_command("sbatch --parsable " + args, CapturedOutput::kStdoutAndStderr);
  std::string out = r.output;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (r.exit_status == 127)
    throw SubmitError("sbatch not found: is Slurm installed here? (--dry-run only writes the scripts)");
  if (!r.succeeded())
    throw SubmitError(fmt::format("sbatch {} failed (exit {}): {}", args, r.exit_status, out));
  const std::string id = out.substr(0, out.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw SubmitError(fmt::format("sbatch {} printed '{}', not a job id", args, out));
  return id;
}

// How the suite divides (sweep/shard_plan.hpp): more shards than units leave some empty, which even
// --parsable says.
void print_division(const SlurmArgs& a, std::size_t scenarios, std::size_t units) {
  const auto shards = static_cast<std::size_t>(a.shards);
  if (!a.parsable || units < shards) {
    fmt::print(stderr, "{}: {} scenario{} in {} unit{} of work over {} shard{}{}\n", a.suite, scenarios,
               scenarios == 1 ? "" : "s", units, units == 1 ? "" : "s", a.shards, a.shards == 1 ? "" : "s",
               units < shards
                   ? fmt::format(" ({} will be empty: a search group stays with its grid loops and "
                                 "the groups its horizon matches link)",
                                 shards - units)
                   : std::string());
  }
}

int run_slurm(const SlurmArgs& a) {
  if (a.shards < 1) throw UsageError(fmt::format("--shards must be >= 1, got {}", a.shards));
  if (a.cpus_per_task < 1)
    throw UsageError(fmt::format("--cpus-per-task must be >= 1, got {}", a.cpus_per_task));
  // The whole suite is checked here, before anything is submitted: a bad suite fails at once, not
  // in N tasks after they waited in the queue.
  SuiteSpec spec = parse_suite_file(a.suite);
  if (!a.backend.empty()) override_backend(spec, a.backend);
  const std::vector<Scenario> all = expand(spec);
  const std::vector<SearchGroup> searches = plan_searches(spec, all);
  const ShardPlan plan(all, searches, a.shards);
  const Paths p = paths_of(a, "reports/" + spec.name);
  const std::string name = "tcbench-" + spec.name;
  std::error_code ec;
  fs::create_directories(p.slurm, ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", p.slurm.string(), ec.message()));
  const std::string shards_file = (p.slurm / "shards.sbatch").string();
  const std::string merge_file = (p.slurm / "merge.sbatch").string();
  write_file_text(shards_file, shard_script(a, p, name));
  write_file_text(merge_file, merge_script(a, p, name));
  print_division(a, all.size(), plan.units());
  if (a.dry_run) {
    fmt::print(
        "wrote {} and {}; to submit:\n  id=$(sbatch --parsable {}) && sbatch --dependency=afterok:$id {}\n",
        shards_file, merge_file, shell_quote(shards_file), shell_quote(merge_file));
    return kExitOk;
  }
  std::string shards_id, merge_id;
  try {
    shards_id = submit(shell_quote(shards_file));
    merge_id = submit("--dependency=afterok:" + shards_id + " " + shell_quote(merge_file));
  } catch (const SubmitError& e) {
    fmt::print(stderr, "{}: {}{}\n", program_name(), one_line(e.what()),
               shards_id.empty()
                   ? std::string()
                   : fmt::format("; the shards were submitted as job {} (scancel {} to withdraw them)",
                                 shards_id, shards_id));
    return kExitFailure;
  }
  if (a.parsable) {
    fmt::print("{} {}\n", shards_id, merge_id);
    return kExitOk;
  }
  fmt::print(
      "submitted {}: shards as Slurm job {} (array 1-{}, {} CPU{} each), the merge as job {} (starts when "
      "every shard has succeeded)\nlogs: {}/; report: {}/report.md; follow with: squeue -j {},{}\n",
      a.suite, shards_id, a.shards, a.cpus_per_task, a.cpus_per_task == 1 ? "" : "s", merge_id,
      p.slurm.string(), p.out.string(), shards_id, merge_id);
  return kExitOk;
}

}  // namespace

Runner add_slurm_command(CLI::App& app) {
  auto a = std::make_shared<SlurmArgs>();
  auto* cmd = app.add_subcommand(
      "slurm", "Submit a suite as a Slurm job array of shards plus a merge job (docs/distributed.md)");
  cmd->add_option("suite", a->suite, "Suite file (TOML, see docs/suite-format.md)")->required();
  cmd->add_option("--shards", a->shards, "Number of shards, one array task each")->required();
  cmd->add_option("--cpus-per-task,-c", a->cpus_per_task, "CPUs of each task (its job count)")
      ->capture_default_str();
  cmd->add_option("--partition,-p", a->partition, "Slurm partition (default: the cluster's default)");
  cmd->add_option("--time,-t", a->time, "Time limit of each task, in Slurm's format (e.g. 30:00)");
  cmd->add_option(
      "--out", a->out,
      "Merged output directory (default reports/<suite name>/); shards in OUT/shards/, scripts and "
      "logs in OUT/slurm/");
  cmd->add_option("--sbatch-option", a->sbatch_options,
                  "Another #SBATCH line for both scripts, e.g. --sbatch-option=--account=proj (repeatable)");
  cmd->add_option("--backend", a->backend, "Run every solver profile on this OCP back end: ipopt or riccati");
  cmd->add_flag("--no-trajectories", a->no_trajectories, "Do not write trajectories/<id>.csv");
  cmd->add_flag("--dry-run", a->dry_run, "Write the two batch scripts and print how to submit them");
  cmd->add_flag("--parsable", a->parsable, "Print only the two job ids (shards, merge)");
  return [a] { return run_slurm(*a); };
}

}  // namespace tcbench::cli
