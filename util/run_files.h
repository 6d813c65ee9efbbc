#pragma once
// What every learner's run directory shares: run.json (how the run began: command, commit,
// versions, model), resumes.jsonl (a line per continuation), CSV logs appended a line at a time and
// cut back to a checkpoint's update on resume, eval.csv's rows and curve.png (training episodes and
// held-out evaluations over agent steps), and the progress line of a long loop.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace kerb::util {

// Appends to a file; throws naming it when the write fails (disk full).
void append_line(const std::string& path, const std::string& line);
// Keeps the header (CSV) and the rows whose first number (the update; in JSONL the first value) is
// <= last_update. A log kept gzipped (PATH missing, PATH.gz there) is restored to PATH, cut, and its
// .gz removed, so a run compacted by scripts/compact-study.sh continues.
void truncate_rows(const std::string& path, long last_update, bool jsonl);

void write_run_json(const std::string& dir, const std::string& command, const std::string& model_description);
void append_resume(const std::string& dir, const std::string& command, long update, long step);

// eval.csv: update,step,mean,std,min,max,lap_rate,episodes
extern const char* const kEvalHeader;
// episodes.csv: update,step,env,return,length,lap_finished
extern const char* const kEpisodesHeader;
std::string eval_row(long update, long step, const std::vector<double>& returns, double lap_rate);
std::string episode_row(long update, long step, int env, double ret, int length, bool lap_finished);
// curve.png from eval.csv and episodes.csv (a moving mean of 20 training episodes).
void plot_learning_curve(const std::string& dir, const std::string& title);

// The command-line parts every training program shares. `--set key=value`: the key and the value
// (throws naming the argument when there is no '=').
std::pair<std::string, std::string> split_set_argument(const std::string& kv);
// A fresh run's directory: `out` when given, else runs/<prefix>-<YYYYmmdd-HHMMSS>. One that already
// holds a checkpoint is refused, pointing at --resume.
std::string new_run_dir(const std::string& out, const std::string& prefix);

// The periodic progress line: a bar on a terminal, a plain line every 10 s in a log.
class Progress {
 public:
  explicit Progress(long total_steps) : total_(total_steps), last_(std::chrono::steady_clock::now()) {}
  void print(long step, double steps_per_s, double recent_return, double last_eval, bool force);

 private:
  long total_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace kerb::util
