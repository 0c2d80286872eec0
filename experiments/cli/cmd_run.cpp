// pickopt run [DESCRIPTOR] (and the no-argument default), pickopt merge, pickopt report: option parsing and
// printing only; the run model, runner and reports are library code (run_model.hpp, runner.hpp, report.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

#include "mpi_support.hpp"
#include "run_command.hpp"

#include "pickopt/core/file_output.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/descriptor.hpp"
#include "pickopt/experiments/report.hpp"
#include "pickopt/experiments/run_model.hpp"
#include "pickopt/experiments/runner.hpp"
#include "pickopt/experiments/task.hpp"
#include "pickopt/experiments/text_table.hpp"

namespace pickopt::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::atomic<bool> g_cancel{false};

extern "C" void on_interrupt(int) { g_cancel.store(true); }  // SA_RESETHAND: a second Ctrl-C ends the process

// SIGINT sets the cancel flag while a sweep runs; the previous handler comes back afterwards.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_cancel = false;
    struct sigaction sa{};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, &previous_);
  }
  ~InterruptGuard() { sigaction(SIGINT, &previous_, nullptr); }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction previous_{};
};

}  // namespace

// An output directory: '' refused, an existing path must be a directory, a new one needs an existing parent.
CLI::Option* add_directory_option(CLI::App* sub, const std::string& name, std::string& field, const std::string& doc) {
  auto parse = [&field, name](const std::string& path) {
    const InputError::Where where = option_where(name);
    if (path.empty()) throw InputError(where, path, "empty directory name", "a directory (created when missing)");
    std::error_code ec;
    if (fs::exists(path, ec) && !fs::is_directory(path, ec)) throw InputError(where, path, "exists and is not a directory", "a directory");
    if (!fs::exists(path, ec)) {
      fs::path parent = fs::path(path).parent_path();
      if (parent.empty()) parent = ".";
      if (!fs::is_directory(parent, ec)) throw InputError(where, path, "its parent folder does not exist", "a directory in an existing folder");
    }
    field = path;
  };
  return add_parsed_option(sub, name, parse, doc, "DIR", "");
}

namespace {
struct Shard {
  std::size_t index = 0, count = 1;
};

Shard parse_shard(const std::string& text, const InputError::Where& where) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw InputError(where, text, "expected i/N", "i/N with 0 <= i < N, e.g. 0/4");
  Shard s;
  try {
    s.count = parse_unsigned(text.substr(slash + 1), where, 1, 1'000'000);
    s.index = parse_unsigned(text.substr(0, slash), where, 0, s.count - 1);
  } catch (const InputError&) {
    throw InputError(where, text, "not a shard i/N", "i/N with 0 <= i < N <= 1000000, e.g. 0/4");
  }
  return s;
}

// SLURM job arrays: SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN) of SLURM_ARRAY_TASK_COUNT.
std::optional<Shard> slurm_shard() {
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!count || !id) return std::nullopt;
  Shard s;
  s.count = parse_unsigned(count, {"environment", 0, "SLURM_ARRAY_TASK_COUNT"}, 1, 1'000'000);
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const std::uint64_t lo = min ? parse_unsigned(min, {"environment", 0, "SLURM_ARRAY_TASK_MIN"}, 0) : 0;
  const std::uint64_t task = parse_unsigned(id, {"environment", 0, "SLURM_ARRAY_TASK_ID"}, lo, lo + s.count - 1);
  s.index = static_cast<std::size_t>(task - lo);
  return s;
}

std::string swept_text(const experiments::RunPlan& plan, const experiments::PlannedRun& run) {
  std::string s;
  for (const auto& v : plan.descriptor.entries[run.entry].points[run.point]) { if (!s.empty()) s += ", "; s += v.key + "=" + v.value; }
  return s;
}

// `pickopt run key=value ...` without a file: the first positional is an override of the embedded default.
void split_positionals(RunArgs& a) {
  std::error_code ec;
  if (!a.file.empty() && a.file.find('=') != std::string::npos && !fs::exists(a.file, ec)) {
    a.overrides.insert(a.overrides.begin(), a.file);
    a.file.clear();
  }
}

experiments::ExperimentDescriptor descriptor_of(const RunArgs& a) {
  if (a.file.empty() && a.overrides.empty()) return experiments::default_descriptor();
  return experiments::load_descriptor(a.file.empty() ? "embedded:default" : a.file, a.overrides);
}

// Progress on stderr: a bar with rate and ETA redrawn in place on a terminal, else a plain line every 10 s.
class ProgressDisplay {
 public:
  ProgressDisplay(std::size_t total, bool enabled, std::string prefix)
      : total_(total), enabled_(enabled && total > 0), tty_(::isatty(2) == 1), prefix_(std::move(prefix)),
        t0_(std::chrono::steady_clock::now()), last_(t0_) {}
  void row(const json& r) {
    ++done_;
    if (r.value("status", "") != "ok") ++failed_;
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (tty_ ? (since < 0.1 && done_ < total_) : (since < 10.0)) return;
    last_ = now;
    draw(now);
  }
  void finish() {
    if (enabled_ && tty_ && done_ > 0) {
      draw(std::chrono::steady_clock::now());
      std::fputs("\n", stderr);
    }
  }

 private:
  void draw(std::chrono::steady_clock::time_point now) {
    const double elapsed = std::chrono::duration<double>(now - t0_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0;
    const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done_, total_)) / rate : 0;
    const std::string counts = fmt::format("{}/{} runs, {} failed, {:.1f} runs/s, ETA {:.0f} s", done_, total_, failed_, rate, eta);
    if (tty_) {
      constexpr int width = 30;
      const int filled = static_cast<int>(width * static_cast<double>(done_) / static_cast<double>(total_));
      std::fprintf(stderr, "\r%s[%s%s] %s\033[K", prefix_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), counts.c_str());
    } else {
      std::fprintf(stderr, "pickopt: progress: %s%s\n", prefix_.c_str(), counts.c_str());
    }
    std::fflush(stderr);
  }
  std::size_t total_, done_ = 0, failed_ = 0;
  bool enabled_, tty_;
  std::string prefix_;
  std::chrono::steady_clock::time_point t0_, last_;
};

}  // namespace

void run_descriptor(const experiments::ExperimentDescriptor& d, const RunArgs& a, Output& out, const SweepTableFn& table) {
  const auto plan = experiments::make_plan(d);
  const Mpi& mpi = Mpi::instance();
  experiments::RunnerOptions o;
  o.out_dir = a.out_dir;
  o.threads = a.threads;
  o.resume = a.resume || a.retry_failed;
  o.retry_failed = a.retry_failed;
  o.descriptor = d.source;
  if (!a.shard_text.empty()) {
    const Shard s = parse_shard(a.shard_text, option_where("--shard"));
    o.shard = s.index;
    o.shards = s.count;
  } else if (const auto s = slurm_shard()) {
    o.shard = s->index;
    o.shards = s->count;
  }
  if (mpi.size() > 1) {  // one sharding rule: rank r of K takes the runs whose index % K == r (of this shard's share)
    if (o.shards > 1)
      throw InputError(option_where("--shard"), a.shard_text.empty() ? "SLURM_ARRAY_TASK_*" : a.shard_text,
                       "cannot shard an MPI run again", "either mpirun -np K or --shard i/N (or a SLURM array), not both");
    if (a.out_dir.empty() && !a.dry_run)
      throw InputError(option_where("--out"), "", "an MPI run needs --out DIR", "--out DIR on a file system every rank sees");
    o.shard = static_cast<std::size_t>(mpi.rank());
    o.shards = static_cast<std::size_t>(mpi.size());
  }
  if ((a.resume || a.retry_failed) && a.out_dir.empty())
    throw InputError(option_where(a.resume ? "--resume" : "--retry-failed"), "", "needs --out DIR", "--out DIR of the sweep to resume");
  if (a.dry_run) {
    const auto sel = experiments::select_runs(plan, o);
    std::vector<std::string> warnings;
    const experiments::ProblemSet problems(plan, sel.to_execute(), &warnings);  // scenarios checked as a real run would
    for (const auto& w : warnings) out.warn(w);
    using experiments::RunAction;
    if (a.format == Format::Json) {
      json j{{"experiment", d.name}, {"planned", plan.runs.size()}};
      const std::pair<RunAction, const char*> kinds[] = {{RunAction::Run, "run"}, {RunAction::Rerun, "rerun"}, {RunAction::SkipDone, "skip"},
                                                         {RunAction::SkipFailed, "skip_failed"}, {RunAction::OtherShard, "other_shard"}};
      for (const auto& [act, key] : kinds) {
        json ids = json::array();
        for (std::size_t i = 0; i < plan.runs.size(); ++i)
          if (sel.action[i] == act) ids.push_back(plan.runs[i].id);
        j[key] = ids;
      }
      out.json(j);
      return;
    }
    out.line(fmt::format("dry run of experiment {}: {} runs in the plan; {} to run, {} to rerun (failed), {} to skip (done), "
                         "{} to skip (failed), {} in other shards",
                         d.name, plan.runs.size(), sel.count(RunAction::Run), sel.count(RunAction::Rerun), sel.count(RunAction::SkipDone),
                         sel.count(RunAction::SkipFailed), sel.count(RunAction::OtherShard)));
    experiments::TextTable t({"index", "run id", "entry", "swept", "repetition", "action"});
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      if (sel.action[i] == RunAction::OtherShard) continue;
      const auto& r = plan.runs[i];
      t.row({std::to_string(i), r.id, d.entries[r.entry].label, swept_text(plan, r), std::to_string(r.repetition), to_string(sel.action[i])});
    }
    out.text += t.str();
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  experiments::SweepOutcome res;
  {
    InterruptGuard guard;
    o.cancel = &g_cancel;
    const auto todo = experiments::select_runs(plan, o).to_execute().size();
    ProgressDisplay progress(todo, !a.quiet, mpi.size() > 1 ? fmt::format("rank {}/{}: ", mpi.rank(), mpi.size()) : std::string());
    o.on_row = [&progress](const json& row) { progress.row(row); };
    if (mpi.size() > 1) {
      // rank 0 freezes the plan before the others look at DIR; rows go to runs.s<rank>.jsonl; rank 0 writes runs.csv
      // once every rank is done.
      if (mpi.rank() == 0) {
        std::error_code ec;
        fs::create_directories(a.out_dir, ec);
        experiments::write_plan_files(plan, o, todo);
      }
      mpi.barrier();
      o.write_plan = false;
      o.write_csv = false;
    }
    try {
      res = experiments::run_sweep(plan, o);
    } catch (const std::exception& e) {
      if (mpi.size() <= 1) throw;
      // the other ranks would wait at the barrier for this one: end them all
      std::fprintf(stderr, "pickopt: error: rank %d of %d: %s\n", mpi.rank(), mpi.size(), printable(e.what(), 4096).c_str());
      mpi.abort(dynamic_cast<const InputError*>(&e) ? 2 : 3);
    }
    progress.finish();
    if (mpi.size() > 1) {
      mpi.barrier();
      if (mpi.rank() != 0) {
        out.text.clear();
        return;  // rank 0 prints the table of all ranks' rows
      }
      write_file_atomically((fs::path(a.out_dir) / "runs.csv").string(), experiments::rows_csv(experiments::read_rows(a.out_dir)),
                            option_where("--out"));
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& w : res.warnings) out.warn(w);
  if (res.cancelled) {
    std::string resume = a.resume_command;
    if (resume.empty()) {
      resume = "pickopt run " + (a.file.empty() ? std::string() : a.file + " ") + "--out " + (a.out_dir.empty() ? "DIR" : a.out_dir);
      if (o.shards > 1) resume += fmt::format(" --shard {}/{}", o.shard, o.shards);
      resume += " --resume";
    }
    throw Interrupted(fmt::format("{} runs finished and kept ({} failed), {} abandoned or not started; {}", res.finished, res.failed,
                                  res.selection.to_execute().size() - res.finished,
                                  a.out_dir.empty() ? "rows were in memory only: run with --out DIR to keep them and resume"
                                                    : "resume with: " + resume));
  }
  // Rows for the table: everything in DIR (earlier sessions and shards too), else this session's.
  const std::vector<json> rows = a.out_dir.empty() ? res.rows : experiments::read_rows(a.out_dir);
  // nothing in the table was measured: an error (exit 3), the failed rows kept
  if (!rows.empty() && std::none_of(rows.begin(), rows.end(), [](const json& r) { return r.value("status", "") == "ok"; }))
    throw InfeasibleError(fmt::format("every one of the {} runs failed (first: {}){}", rows.size(), rows.front().value("message", ""),
                                      a.out_dir.empty() ? std::string() : "; the failed rows are in " + a.out_dir));
  double reference = std::numeric_limits<double>::infinity();
  for (const auto& r : rows)
    if (!d.reference.empty() && r.value("entry", "") == d.reference && r.value("status", "") == "ok") reference = std::min(reference, r["cost"].get<double>());
  std::vector<json> shown = rows;
  for (auto& r : shown)
    if (std::isfinite(reference) && r.value("status", "") == "ok") r["gap_to_reference"] = gap(r["cost"].get<double>(), reference);
  if (!a.rows_out.empty()) {
    std::string lines;
    for (const auto& r : shown) lines += r.dump() + "\n";
    write_file_atomically(a.rows_out, lines, option_where("--rows"));
  }
  using experiments::RunAction;
  if (a.format == Format::Json) {
    json j{{"experiment", d.name}, {"rows", shown}};
    if (!shown.empty()) {
      j["instance"] = shown.front().value("instance", "");
      j["n"] = shown.front().value("n", 0);
    }
    if (!a.out_dir.empty()) {
      j["out"] = a.out_dir;
      j["planned"] = plan.runs.size();
      j["finished"] = res.finished;
      j["failed"] = res.failed;
      j["skipped"] = res.selection.count(RunAction::SkipDone) + res.selection.count(RunAction::SkipFailed);
    }
    out.json(j);
    return;
  }
  out.text += table ? table(plan, rows) : experiments::sweep_table(plan, rows);
  if (!a.out_dir.empty())
    out.line(fmt::format("{} runs in the plan; {} finished now ({} failed) in {:.2f} s on {} thread(s), {} skipped; rows in {}/runs*.jsonl, "
                         "{}/runs.csv; summary: pickopt report {}",
                         plan.runs.size(), res.finished, res.failed, wall_s, o.threads,
                         res.selection.count(RunAction::SkipDone) + res.selection.count(RunAction::SkipFailed), a.out_dir, a.out_dir, a.out_dir));
  else if (res.failed > 0)
    out.line(fmt::format("{} of {} runs failed (see --format json for their messages)", res.failed, res.finished));
}

namespace {
void run_command(RunArgs a, Output& out) {
  split_positionals(a);
  for (const auto& o : a.overrides)
    if (o.find('=') == std::string::npos)
      throw InputError(option_where("overrides"), o, "unexpected argument for 'pickopt run' (one descriptor; further arguments are overrides)",
                       "KEY=VALUE overrides, e.g. sweep.grid.alpha=[0.9,0.99]");
  run_descriptor(descriptor_of(a), a, out);
}
}  // namespace

void add_run_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("run", "run an experiment descriptor (YAML); without a file, the embedded default");
  static RunArgs a;
  sub->add_option("descriptor", a.file,
                  "experiment descriptor file, or a shipped one by name (embedded:zhang2024_table2); default: the embedded default");
  sub->add_option("overrides", a.overrides,
                  "KEY=VALUE overrides in the descriptor's own key paths, e.g. sweep.grid.alpha=[0.9,0.99] entries.SA.set.M=100 "
                  "problem.generate.fruits=30 seed=2 (entries by label, index or solver; methods.LABEL.OPTION = entries.LABEL.set.OPTION)");
  sub->add_flag("--quiet", a.quiet, "no progress display on stderr");
  add_directory_option(sub, "--out", a.out_dir,
                       "write resolved.yaml, plan.jsonl, meta.json, rows as they finish (runs*.jsonl) and runs.csv to this directory");
  add_integer_option(sub, "--threads", a.threads, 1u, 1024u, "worker threads");
  add_parsed_option(sub, "--shard", [](const std::string& t) { parse_shard(t, option_where("--shard")); a.shard_text = t; },
                    "take the runs whose plan index % N == i (default: SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT, else all)",
                    "i/N", "");
  sub->add_flag("--resume", a.resume, "skip the runs that have an ok row in --out DIR (the descriptor must resolve as before)");
  sub->add_flag("--retry-failed", a.retry_failed, "with --resume: also rerun the runs whose rows are failed");
  sub->add_flag("--dry-run", a.dry_run, "print the runs to do, rerun and skip, and why, and run nothing");
  add_output_option(sub, "--rows", a.rows_out, "also write one JSON row per run to this file (JSON Lines)");
  add_format_option(sub, a.format);
  sub->callback([&out] { run_command(a, out); });
}

void add_merge_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("merge", "join the output directories of shards or sessions of one experiment (duplicates removed by run id)");
  static std::vector<std::string> dirs;
  static std::string out_dir;
  sub->add_option("dirs", dirs, "output directories of pickopt run --out")->required();
  add_directory_option(sub, "--out", out_dir, "the merged directory (created when missing; may be one of the inputs)")->required();
  sub->callback([&out] {
    const std::size_t n = experiments::merge_outputs(dirs, out_dir);
    out.line(fmt::format("merged {} rows from {} directories into {}", n, dirs.size(), out_dir));
  });
}

void add_report_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("report", "summary tables of a run directory: min, mean, std, median, count, failed per group");
  static std::string dir, group_by, metrics_text, format = "table", layout = "plain";
  sub->add_option("dir", dir, "output directory of pickopt run --out")->required();
  add_parsed_option(sub, "--group-by", [](const std::string& t) { group_by = t; },
                    "comma-separated row columns (Ts = options.Ts); default: entry and every swept column", "KEYS", "");
  const std::vector<std::string> formats{"table", "json", "csv", "markdown", "latex"};
  add_parsed_option(sub, "--format", [formats](const std::string& t) {
    if (std::find(formats.begin(), formats.end(), t) == formats.end())
      throw InputError(option_where("--format"), t, "unknown output format" + suggest(t, formats), "table, json, csv, markdown, latex");
    format = t;
  }, "output format: table, json (contract), csv, markdown, latex", "table|json|csv|markdown|latex", "table");
  add_parsed_option(sub, "--layout", [](const std::string& t) {
    if (t != "plain" && t != "zhang" && t != "bench" && t != "rounds")
      throw InputError(option_where("--layout"), t, "unknown layout" + suggest(t, {"plain", "zhang", "bench", "rounds"}), "plain, zhang, bench, rounds");
    layout = t;
  }, "zhang: Zhang et al. 2024 Tables 2-4 (min / mean / std of the cost, mean temperature steps executed); bench: the solver "
     "benchmark (per instance and entry: best, mean, optimum, gap to the optimum and to the bound, time); rounds: Ma et al. 2023 "
     "Tables 4-6 (per plan run with multiple weighting: round, fruit, weight, running total)", "plain|zhang|bench|rounds", "plain");
  add_parsed_option(sub, "--metrics", [](const std::string& t) { metrics_text = t; },
                    "comma-separated metric columns shown as mean ± std (default: the task's headline metrics; the sequence "
                    "task's default is the cost table)", "COLUMNS", "");
  sub->callback([&out] {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(option_where("DIR"), dir, "not a directory", "an output directory of pickopt run --out");
    std::size_t torn = 0;
    const auto rows = experiments::read_rows(dir, &torn);
    if (torn > 0) out.warn(fmt::format("{}: {} row line(s) that do not parse were skipped (a write cut by a kill)", dir, torn));
    if (rows.empty()) throw InputError(option_where("DIR"), dir, "holds no rows (runs*.jsonl)", "an output directory of pickopt run --out");
    std::vector<std::string> columns;
    if (group_by.empty()) {
      columns = experiments::default_group_columns(rows);
    } else {
      std::vector<std::string> keys;
      for (const auto& k : split_trimmed(group_by, ','))
        if (!k.empty()) keys.push_back(k);
      columns = experiments::resolve_group_columns(rows, keys);
    }
    if (layout == "bench" && format != "json" && format != "csv") {
      const auto t = experiments::bench_table(rows);
      out.text += format == "markdown" ? t.markdown() : format == "latex" ? t.latex() : t.str();
      return;
    }
    if (layout == "rounds" && format != "json" && format != "csv") {
      const auto t = experiments::rounds_table(rows, columns);
      out.text += format == "markdown" ? t.markdown() : format == "latex" ? t.latex() : t.str();
      return;
    }
    const auto groups = experiments::summarize(rows, columns);
    const bool zhang = layout == "zhang";
    std::vector<std::string> metrics;
    for (const auto& m : split_trimmed(metrics_text, ','))
      if (!m.empty()) metrics.push_back(m);
    const std::string task = rows.front().value("task", "sequence");
    if (metrics.empty() && task != "sequence" && !zhang) metrics = experiments::tasks().create(task)->headline_metrics();
    if (!metrics.empty() && format != "json" && format != "csv") {
      const auto available = experiments::metric_columns(rows);
      for (const auto& m : metrics)
        if (!metrics_text.empty() && std::find(available.begin(), available.end(), m) == available.end())
          throw InputError(option_where("--metrics"), m, "no such metric column in the rows" + suggest(m, available), fmt::format("{}", fmt::join(available, ", ")));
      const auto t = experiments::metrics_table(groups, columns, metrics);
      out.text += format == "markdown" ? t.markdown() : format == "latex" ? t.latex() : t.str();
      return;
    }
    if (format == "json") out.json(experiments::groups_json(groups));
    else if (format == "csv") out.text += experiments::groups_csv(groups, columns);
    else if (format == "markdown") out.text += experiments::groups_table(groups, columns, zhang).markdown();
    else if (format == "latex") out.text += experiments::groups_table(groups, columns, zhang).latex();
    else out.text += experiments::groups_table(groups, columns, zhang).str();
  });
}

void add_validate_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("validate", "check a descriptor (every problem at once, with file:line, key, value and what is allowed); run nothing");
  static std::string file;
  static std::vector<std::string> overrides;
  static bool keys = false;
  sub->add_option("descriptor", file, "experiment descriptor file or shipped name")->required();
  sub->add_option("overrides", overrides, "KEY=VALUE overrides, as for pickopt run");
  sub->add_flag("--keys", keys, "also list the task's scenario parameters and each entry's options (the keys sweeps may use)");
  sub->callback([&out] {
    const auto d = experiments::load_descriptor(file, overrides);
    const auto plan = experiments::make_plan(d);
    std::vector<std::size_t> all(plan.runs.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    std::vector<std::string> warnings;
    const experiments::ProblemSet problems(plan, all, &warnings);  // files read, scenarios built, as a run would
    for (const auto& w : warnings) out.warn(w);
    out.line(fmt::format("{}: valid; experiment {}, task {}, {} entries, {} runs", d.source, d.name, d.task, d.entries.size(), plan.runs.size()));
    if (!keys) return;
    const auto& task = d.task_impl();
    experiments::TextTable t({"key", "type / allowed", "default", "doc"});
    for (const auto& p : task.scenario().params()) t.row({"problem." + p.key, p.allowed(), p.default_value, p.doc});
    out.text += t.str();
    for (const auto& e : d.entries) {
      for (const auto& m : task.methods()) {
        if (m.name != e.run.solver) continue;
        out.line(fmt::format("entry {} ({} {}):", e.label, task.method_kind(), m.name));
        experiments::TextTable o({"option", "allowed", "default", "doc"});
        for (const auto& op : m.options) o.row({op.name, op.allowed, op.default_value, op.doc});
        out.text += o.str();
      }
    }
  });
}

void add_tasks_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("tasks", "list the experiment tasks a descriptor's `task:` may name");
  sub->callback([&out] {
    experiments::TextTable t({"task", "summary"});
    for (const auto& info : experiments::tasks().list()) t.row({info.name, info.summary});
    out.text += t.str();
  });
}

void run_default(Output& out) { run_command(RunArgs{}, out); }

}  // namespace pickopt::cli
