/// @file cmd_submit.cpp
/// `motomu submit SUITE --shards N --out DIR [--partition P] [--time T] [--cpus C] [--dry-run]`:
/// writes a Slurm array job (task K runs `motomu run SUITE --shard K/N`) and a merge job that
/// depends on it (afterok) into DIR, submits both with sbatch and records the job ids in
/// DIR/submission.json for `motomu status DIR` (docs/cli.md, "Slurm: submit, status").
/// Exit codes: 0 submitted (or printed with --dry-run), 2 bad input or sbatch/scontrol missing
/// or refusing (nothing left submitted, DIR left as it was found).

#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "command.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/core/path_checks.hpp"
#include "motomu/harness/results.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/harness/suite.hpp"
#include "slurm_jobs.hpp"

namespace motomu::cli {
namespace {

namespace fs = std::filesystem;

/// The largest --shards: Slurm's default MaxArraySize (1001) allows array indices up to 1000.
constexpr int kMaxShards = 1000;

struct SubmitArgs {
  std::string suite;
  std::string out;
  int shards = 0;
  std::string partition;
  std::string time;
  int cpus = 1;
  bool dry_run = false;
  bool quick = false;
  int seeds = 0;
  std::string part = "all";
  bool no_figures = false;
  std::string figure_format = "png";
};

/// `text` as one word of a POSIX shell ('...' with every ' written as '\'').
std::string shellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

bool allDigits(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return false;
  }
  return true;
}

/// Slurm's time formats: MINUTES, MINUTES:SECONDS, HOURS:MINUTES:SECONDS, DAYS-HOURS,
/// DAYS-HOURS:MINUTES, DAYS-HOURS:MINUTES:SECONDS (all numbers; not all zero).
/// @throws InputError("command line", 0, "--time", ...) for anything else.
void checkTime(const std::string& text) {
  // At most 9 digits per number: std::stol below cannot overflow.
  const auto number = [](const std::string& p) { return allDigits(p) && p.size() <= 9; };
  const std::size_t dash = text.find('-');
  const bool days = dash != std::string::npos;
  // A bad day count leaves nothing to parse: refused below.
  const std::string rest =
      !days ? text : (number(text.substr(0, dash)) ? text.substr(dash + 1) : std::string());
  std::vector<std::string> parts;
  std::stringstream ss(rest);
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (!rest.empty() && rest.back() == ':') parts.push_back("");
  bool ok = !rest.empty() && !parts.empty() && parts.size() <= 3;
  for (const std::string& p : parts) ok = ok && number(p);
  if (ok) {
    bool zero = days ? std::stol(text.substr(0, dash)) == 0 : true;
    for (const std::string& p : parts) zero = zero && std::stol(p) == 0;
    if (zero) ok = false;
  }
  if (!ok) {
    throw InputError("command line", 0, "--time",
                     "expected a Slurm time limit MINUTES, MINUTES:SECONDS, HOURS:MINUTES:SECONDS, "
                     "DAYS-HOURS, DAYS-HOURS:MINUTES or DAYS-HOURS:MINUTES:SECONDS (not zero), "
                     "got '" +
                         text + "'");
  }
}

/// Partition names (several separated by commas): letters, digits, '_', '-', '.'.
void checkPartition(const std::string& text) {
  bool ok = !text.empty() && text.front() != ',' && text.back() != ',';
  for (const char c : text) {
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' ||
                c == '.' || c == ',');
  }
  if (!ok) {
    throw InputError("command line", 0, "--partition",
                     "expected a partition name (letters, digits, '_', '-', '.'; several "
                     "separated by ','), got '" +
                         text + "'");
  }
}

/// DIR goes into #SBATCH lines, which Slurm splits at white space and where '%' starts a file
/// name pattern: refused with those characters (and quotes, backslashes, control characters).
void checkOutDirectory(const std::string& dir) {
  for (const char c : dir) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isspace(u) != 0 || std::iscntrl(u) != 0 || c == '%' || c == '"' || c == '\'' ||
        c == '\\') {
      throw InputError("command line", 0, "--out",
                       "'" + dir +
                           "' holds a character Slurm's #SBATCH lines cannot take (white space, "
                           "'%', a quote or a backslash): choose another directory");
    }
  }
  if (isRegularFile(dir) || (pathExists(dir) && !isDirectory(dir))) {
    throw InputError("command line", 0, "--out", "'" + dir + "' exists and is not a directory");
  }
  if (isDirectory(dir)) {
    std::error_code ec;
    if (!fs::is_empty(dir, ec) || ec) {
      const bool earlier = pathExists(fs::path(dir) / "submission.json");
      throw InputError(
          "command line", 0, "--out",
          "'" + dir + "' is not empty" +
              (earlier ? " (it holds an earlier submission: see `motomu status " + dir + "`)"
                       : "") +
              ": expected a new or empty directory");
    }
  }
}

/// This executable's absolute path (the jobs run the same motomu).
std::string selfPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the motomu executable (/proc/self/exe)");
  return self.string();
}

/// A Slurm client program that is missing, fails or answers something unexpected.
struct SlurmError {
  std::string program;  ///< e.g. "sbatch"
  std::string message;  ///< what it was asked and what it said
};

/// sbatch's --parsable answer "JOBID" or "JOBID;CLUSTER" -> JOBID.
/// @throws SlurmError when it is not a job id.
std::string parseJobId(const ProgramResult& r, const std::string& what) {
  std::string id = r.out.substr(0, r.out.find_first_of(";\r\n"));
  if (!allDigits(id)) {
    throw SlurmError{"sbatch", "answered the " + what + " with '" + lastLine(r.out) +
                                   "', expected a job id (sbatch --parsable)"};
  }
  return id;
}

/// Runs a Slurm client program. @throws SlurmError naming the program, what it was asked and
/// its own last line when it cannot be run or exits with a status other than 0.
ProgramResult runSlurm(const std::vector<std::string>& argv, const std::string& what) {
  ProgramResult r = runProgram(argv);
  if (!r.started) {
    throw SlurmError{argv[0], "cannot run it (" + r.start_error + ") for the " + what +
                                  ": is Slurm's client installed and on PATH (a login node)?"};
  }
  if (r.exit_code != 0) {
    std::string message = lastLine(r.err);
    if (message.empty()) message = lastLine(r.out);
    throw SlurmError{argv[0], "refused the " + what + " (exit " + std::to_string(r.exit_code) +
                                  "): " + (message.empty() ? "no message" : message)};
  }
  return r;
}

/// What submit writes into DIR; remove() takes away what was created (DIR itself only when
/// submit created it), so that a refused submission leaves DIR as it was found.
class CreatedFiles {
 public:
  explicit CreatedFiles(const fs::path& dir) : dir_(dir), dir_existed_(isDirectory(dir)) {}
  void createDirectories(const SubmissionLayout& layout) {
    fs::create_directories(layout.logs());
    fs::create_directories(layout.dir / "shards");
  }
  void remove() noexcept {
    std::error_code ec;
    if (dir_existed_) {
      for (const auto& e : fs::directory_iterator(dir_, ec)) fs::remove_all(e.path(), ec);
    } else {
      fs::remove_all(dir_, ec);
    }
  }

 private:
  fs::path dir_;
  bool dir_existed_;
};

std::string sbatchHeader(const SubmitArgs& a, const std::string& job_name,
                         const std::string& output) {
  std::ostringstream s;
  s << "#SBATCH --job-name=" << job_name << "\n";
  s << "#SBATCH --output=" << output << "\n";
  if (!a.partition.empty()) s << "#SBATCH --partition=" << a.partition << "\n";
  if (!a.time.empty()) s << "#SBATCH --time=" << a.time << "\n";
  return s.str();
}

std::string arrayScript(const SubmitArgs& a, const SubmissionLayout& layout,
                        const std::string& motomu, const std::string& suite,
                        const std::string& suite_name) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by `motomu submit`: array task K runs shard K of " << a.shards
    << " of the suite (docs/cli.md).\n"
    << sbatchHeader(a, "motomu-" + suite_name, (layout.logs() / "shard-%a.out").string())
    << "#SBATCH --array=1-" << a.shards << "\n"
    << "#SBATCH --cpus-per-task=" << a.cpus << "\n"
    << "set -eu\n"
    << "exec " << shellQuote(motomu) << " run " << shellQuote(suite)
    << " --shard \"$SLURM_ARRAY_TASK_ID/" << a.shards << "\" --jobs " << a.cpus << " \\\n  --out "
    << shellQuote((layout.dir / "shards").string() + "/")
    << "\"$SLURM_ARRAY_TASK_ID\" --no-figures";
  if (a.quick) s << " --quick";
  if (a.seeds > 0) s << " --seeds " << a.seeds;
  if (a.part != "all") s << " --part " << a.part;
  s << "\n";
  return s.str();
}

std::string mergeScript(const SubmitArgs& a, const SubmissionLayout& layout,
                        const std::string& motomu, const std::string& suite_name) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by `motomu submit`: merges the " << a.shards
    << " shards into one report once every array task succeeded\n"
    << "# (submitted with --dependency=afterok:ARRAY_JOB; docs/cli.md).\n"
    << sbatchHeader(a, "motomu-" + suite_name + "-merge", layout.mergeLog().string())
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --kill-on-invalid-dep=yes\n"
    << "set -eu\n"
    << "shards=()\n"
    << "for k in $(seq 1 " << a.shards << "); do shards+=("
    << shellQuote((layout.dir / "shards").string() + "/") << "\"$k\"); done\n"
    << "exec " << shellQuote(motomu) << " merge \"${shards[@]}\" --out "
    << shellQuote(layout.report().string());
  if (a.no_figures) s << " --no-figures";
  if (a.figure_format != "png") s << " --figure-format " << a.figure_format;
  s << "\n";
  return s.str();
}

int submit(SubmitArgs a) {
  if (!a.time.empty()) checkTime(a.time);
  if (!a.partition.empty()) checkPartition(a.partition);
  checkOutDirectory(a.out);
  fs::path dir = fs::absolute(a.out).lexically_normal();
  if (!dir.has_filename()) dir = dir.parent_path();  // "out/" -> "out"
  const SubmissionLayout layout{dir};
  checkOutDirectory(layout.dir.string());
  if (!isRegularFile(a.suite)) {
    throw InputError(a.suite, 0, "SUITE",
                     pathExists(a.suite) ? "not a regular file" : "no such file");
  }
  const std::string suite_path = fs::canonical(a.suite).string();
  // The suite as the array tasks will load it: every estimator built once (bad options here).
  harness::Suite suite = harness::Suite::fromFile(suite_path);
  if (a.part != "all") {
    suite = suite.part(a.part == "train" ? harness::SuitePart::kTrain : harness::SuitePart::kTest);
  }
  if (a.quick) suite.applyQuick();
  if (a.seeds > 0) suite.setSeeds(a.seeds);
  suite.validateEstimators();
  int groups = 0;
  {
    const harness::SuiteRunner runner(suite);
    for (const harness::CaseSpec& c : harness::enumerateCases(runner.info())) {
      groups = std::max(groups, c.group + 1);
    }
  }
  if (a.shards > groups) {
    throw InputError("command line", 0, "--shards",
                     std::to_string(a.shards) + " shards for " + std::to_string(groups) +
                         " simulation groups (scenario x excitation x seed): expected at most " +
                         std::to_string(groups) + " (a shard runs whole groups)");
  }
  const std::string motomu = selfPath();
  std::vector<NamedPath> inputs = {{suite_path, "SUITE"}, {motomu, "the motomu executable"}};
  for (const auto& e : suite.estimators) inputs.push_back({e.file, "SUITE's estimator " + e.name});
  for (const auto& sc : suite.scenarios) inputs.push_back({sc, "SUITE's scenario"});
  std::vector<NamedPath> outputs = {{layout.manifest().string(), "--out submission.json"},
                                    {layout.arrayScript().string(), "--out array.sbatch"},
                                    {layout.mergeScript().string(), "--out merge.sbatch"},
                                    {layout.mergeLog().string(), "--out logs/merge.out"}};
  for (int k = 1; k <= a.shards; ++k) {
    outputs.push_back(
        {layout.shardLog(k).string(), "--out " + layout.shardLog(k).filename().string()});
    outputs.push_back({layout.shardFile(k, a.shards).string(), "--out shard file"});
  }
  for (const char* name : {"summary.json", "comparison.csv", "comparison.md", "comparison.tex"}) {
    outputs.push_back({(layout.report() / name).string(), std::string("--out report/") + name});
  }
  checkOutputPaths(inputs, outputs);

  const std::string array = arrayScript(a, layout, motomu, suite_path, suite.name);
  const std::string merge = mergeScript(a, layout, motomu, suite.name);
  const std::vector<std::string> submit_array = {"sbatch", "--parsable", "--hold",
                                                 layout.arrayScript().string()};
  if (a.dry_run) {
    std::cout << "# " << layout.arrayScript().string() << "\n"
              << array << "\n# " << layout.mergeScript().string() << "\n"
              << merge << "\n# Would run:\n"
              << "sbatch --parsable --hold " << layout.arrayScript().string() << "\n"
              << "sbatch --parsable --dependency=afterok:ARRAY_JOB "
              << layout.mergeScript().string() << "\nscontrol release ARRAY_JOB\n"
              << "# Dry run: nothing written, nothing submitted.\n";
    return 0;
  }

  CreatedFiles created(layout.dir);
  std::string array_id, merge_id;
  try {
    created.createDirectories(layout);
    writeFileAtomically(layout.arrayScript().string(), array, "--out array.sbatch");
    writeFileAtomically(layout.mergeScript().string(), merge, "--out merge.sbatch");
    // The array is held until the merge job that waits for it is accepted: a refused merge job
    // leaves nothing running (the held array is cancelled).
    array_id = parseJobId(runSlurm(submit_array, "array job " + layout.arrayScript().string()),
                          "array job");
    try {
      merge_id = parseJobId(runSlurm({"sbatch", "--parsable", "--dependency=afterok:" + array_id,
                                      layout.mergeScript().string()},
                                     "merge job " + layout.mergeScript().string()),
                            "merge job");
      runSlurm({"scontrol", "release", array_id}, "release of the held array job " + array_id);
    } catch (...) {
      (void)runProgram({"scancel", array_id});
      if (!merge_id.empty()) (void)runProgram({"scancel", merge_id});
      throw;
    }
  } catch (const SlurmError& e) {
    created.remove();
    throw InputError(
        e.program, 0, "",
        e.message + " (nothing submitted; " + layout.dir.string() + " left as it was)");
  } catch (...) {
    created.remove();
    throw;
  }
  nlohmann::ordered_json manifest = {{"written_by", "motomu submit"},
                                     {"suite", suite_path},
                                     {"suite_name", suite.name},
                                     {"shards", a.shards},
                                     {"cpus_per_task", a.cpus},
                                     {"partition", a.partition},
                                     {"time", a.time},
                                     {"array_job", array_id},
                                     {"merge_job", merge_id},
                                     {"motomu", motomu},
                                     {"report", layout.report().string()}};
  writeFileAtomically(layout.manifest().string(), manifest.dump(2) + "\n", "--out submission.json");
  std::cout << "Submitted " << a.shards << " shard(s) of " << suite.name << " as array job "
            << array_id << " and the merge as job " << merge_id
            << " (runs once every shard succeeded).\n"
            << "Scripts, logs and shards in " << layout.dir.string() << "; the report will be in "
            << layout.report().string() << ".\nFollow it with: motomu status "
            << layout.dir.string() << "\n";
  return 0;
}

const CommandRegistrar kRegistrar(55, [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<SubmitArgs>();
  CLI::App* sub = app.add_subcommand(
      "submit", "Run a suite on Slurm: an array job of N shards and a merge job after it (sbatch)");
  sub->add_option("suite", args->suite, "Suite YAML file")->required();
  sub->add_option("--shards,-n", args->shards,
                  "Array tasks, 1..1000 (at most the suite's simulation groups)")
      ->required()
      ->check(CLI::Range(1, kMaxShards));
  sub->add_option("--out,-o", args->out,
                  "Submission directory, new or empty: scripts, logs/, shards/, report/")
      ->required();
  sub->add_option("--partition,-p", args->partition, "Slurm partition (default: the cluster's)");
  sub->add_option("--time,-t", args->time,
                  "Time limit per job, Slurm's format (MINUTES, HH:MM:SS, D-HH:MM, ...)");
  sub->add_option("--cpus,-c", args->cpus,
                  "CPUs per array task = its `run --jobs`, 1..1024 (default 1)")
      ->check(CLI::Range(1, 1024));
  sub->add_flag("--dry-run", args->dry_run,
                "Print the two job scripts and the sbatch commands; write and submit nothing");
  sub->add_flag("--quick", args->quick, "Smoke profile: 2 seeds, sweep {0.4, 0.6, 0.8}");
  sub->add_option("--seeds", args->seeds, "Override the number of Monte-Carlo seeds (1..100000)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--part", args->part, "all (default) | train | test: the suite's part")
      ->check(CLI::IsMember({"all", "train", "test"}));
  sub->add_flag("--no-figures", args->no_figures, "The merge job draws no figures");
  sub->add_option("--figure-format", args->figure_format,
                  "png (default) | svg | pdf: the merged report's figures")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  return [args]() { return submit(*args); };
});

}  // namespace
}  // namespace motomu::cli
