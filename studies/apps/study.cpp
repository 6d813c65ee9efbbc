// study: sweeps of ppo-train runs, with collapse metrics and seed statistics.
//   study run FILE [--dry-run] [--restart-changed]   run (or continue) every (config, seed)
//   study status FILE                                runs done/running/failed per config, ETA
//   study report FILE                                rebuild summary.md, CSVs and plots from disk
//   study tune FILE                                  NLopt (or random) search; trials.csv, best.yaml
//   study run FILE --backend slurm [--detach]        the same through a Slurm job array
//   study task TASKS [INDEX]                         one Slurm array task (what sbatch runs)
//   study evals A.json B.json ... [--against X.json]  eval scores with CIs, paired over the same tracks
// FILE is a path, or a bare name looked up in studies/ (study run adam_betas).
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "ppo/config.h"
#include "studies/evals.h"
#include "studies/report.h"
#include "studies/runner.h"
#include "studies/slurm_backend.h"
#include "studies/spec.h"
#include "studies/tune.h"

using namespace kerb::studies;

int main(int argc, char** argv) {
  CLI::App app{"study: sweeps of PPO and DQN runs with collapse metrics and honest seed statistics"};
  app.require_subcommand(1);
  std::string file, ppo_train, dqn_train, backend, tasks_file;
  std::vector<std::string> only;
  int task_index = -1;
  bool dry_run = false, restart_changed = false, no_report = false, detach = false;
  double progress_every = 30;
  auto* run = app.add_subcommand("run", "run or continue every (config, seed) of a study");
  run->add_option("file", file, "study YAML (a path, or a name in studies/)")->required();
  run->add_option("--only", only, "run only these configs (every seed) or runs (CONFIG-sSEED); the others stay as they are")
      ->delimiter(',');
  run->add_flag("--dry-run", dry_run, "validate and list the runs, train nothing");
  run->add_flag("--restart-changed", restart_changed, "discard and redo runs whose config the study file changed");
  run->add_option("--ppo-train", ppo_train, "the ppo-train binary (default: the one built beside study)");
  run->add_option("--dqn-train", dqn_train, "the dqn-train binary, for configs with learner: dqn (default: the one built beside study)");
  run->add_option("--progress-every", progress_every, "seconds between progress lines")->check(CLI::PositiveNumber);
  run->add_flag("--no-report", no_report, "do not rebuild the report at the end");
  run->add_option("--backend", backend, "local | slurm (default: the study file's backend, else local)")
      ->check(CLI::IsMember({"local", "slurm"}));
  run->add_flag("--detach", detach, "slurm: submit the job array and return");
  auto* status = app.add_subcommand("status", "show a study's progress");
  status->add_option("file", file, "study YAML")->required();
  status->add_option("--backend", backend, "local | slurm (default: the study file's)")->check(CLI::IsMember({"local", "slurm"}));
  auto* task = app.add_subcommand("task", "run one array task of a study submitted to Slurm (sbatch runs this)");
  task->add_option("tasks", tasks_file, "the submission's task list (OUT/slurm/*.tasks.json)")->required();
  task->add_option("index", task_index, "the task's index (default: $SLURM_ARRAY_TASK_ID)");
  auto* report = app.add_subcommand("report", "rebuild a study's report from its run directories");
  report->add_option("file", file, "study YAML")->required();
  auto* tune = app.add_subcommand("tune", "tune hyperparameters with NLopt (or random search) over training runs");
  tune->add_option("file", file, "tuning YAML (a path, or a name in studies/)")->required();
  tune->add_option("--ppo-train", ppo_train, "the ppo-train binary (default: the one built beside study)");
  tune->add_option("--backend", backend, "local | slurm (default: the tuning file's backend, else local)")
      ->check(CLI::IsMember({"local", "slurm"}));
  std::vector<std::string> eval_files, against;
  double low = 750;
  BootstrapOptions boot{20000, 0.95, 0};
  auto* evals = app.add_subcommand("evals", "compare ppo-eval / dqn-eval --out files: scores with bootstrap CIs, and "
                                            "paired differences over the same tracks");
  evals->add_option("files", eval_files, "eval JSON files")->required()->check(CLI::ExistingFile);
  evals->add_option("--against", against, "compare each file with these (default: with every earlier file)")
      ->check(CLI::ExistingFile);
  evals->add_option("--low", low, "a track scoring under this counts as lost")->capture_default_str();
  evals->add_option("--reps", boot.reps, "bootstrap resamples")->check(CLI::Range(100, 10'000'000))->capture_default_str();
  evals->add_option("--confidence", boot.confidence, "of the intervals")->check(CLI::Range(0.5, 0.9999))->capture_default_str();
  evals->add_option("--seed", boot.seed, "of the bootstrap's resampling")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::cout.setf(std::ios::unitbuf);  // progress reaches a log file as it happens
  try {
    if (task->parsed()) return run_task(tasks_file, task_index, std::cout);
    if (evals->parsed()) {
      std::vector<EvalFile> files, baselines;
      for (const auto& f : eval_files) files.push_back(load_eval(f));
      for (const auto& f : against) baselines.push_back(load_eval(f));
      std::cout << evals_report(files, baselines, low, boot);
      return 0;
    }
    const std::string self = self_path(argv[0]);
    if (tune->parsed()) {
      TuneSpec t = load_tune(file);
      if (!backend.empty()) t.study.backend = backend;
      return run_tune(t, ppo_train.empty() ? default_ppo_train(argv[0]) : ppo_train, std::cout, self);
    }
    StudySpec spec = load_study(file);
    if (!backend.empty()) spec.backend = backend;
    if (run->parsed()) {
      const StudySpec chosen = only.empty() ? spec : select_runs(spec, only);
      if (dry_run) {
        std::cout << fmt::format("study {} ({}): {} of {} agent steps -> {}\n", spec.name, spec.path,
                                 describe_runs(chosen), spec.budget, spec.out);
        for (const auto& c : spec.configs) {
          std::cout << "  " << c.name << ":";
          for (const auto& [k, v] : c.overrides) std::cout << " " << k << "=" << v;
          std::cout << "\n";
        }
        if (chosen.selection) {
          std::cout << "  chosen:";
          for (const auto& r : chosen.runs) std::cout << " " << r.id;
          std::cout << "\n";
        }
        return 0;
      }
      RunOptions opt;
      opt.ppo_train = ppo_train.empty() ? default_ppo_train(argv[0]) : ppo_train;
      opt.dqn_train = dqn_train.empty() ? default_dqn_train(argv[0]) : dqn_train;
      opt.restart_changed = restart_changed;
      opt.progress_every_s = progress_every;
      opt.report = !no_report;
      opt.study_bin = self;
      opt.detach = detach;
      if (detach && spec.backend != "slurm") throw std::invalid_argument("--detach is for the slurm backend");
      if (only.empty()) return run_study(spec, opt, std::cout);
      // The report covers the whole study, not only the runs chosen here.
      opt.report = false;
      const int rc = run_study(chosen, opt, std::cout);
      if (!no_report && !detach && rc != 130) write_report(spec, std::cout);
      return rc;
    }
    if (status->parsed()) {
      print_status(spec, std::cout);
      return 0;
    }
    write_report(spec, std::cout);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "study: " << e.what() << "\n";
    return 1;
  }
}
