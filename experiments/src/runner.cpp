#include "pickopt/experiments/runner.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/file_output.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/descriptor.hpp"

namespace pickopt::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string file_in(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

std::string row_file_name(const RunnerOptions& o, unsigned worker) {
  std::string name = "runs" + o.row_file_tag;
  if (o.shards > 1) name += ".s" + std::to_string(o.shard);
  if (o.threads > 1) name += ".w" + std::to_string(worker);
  return name + ".jsonl";
}

// One worker's row file: opened on its first row with O_APPEND (never through a link), one write() per row so
// a kill leaves at most one torn last line, which the reader skips and the next writer terminates.
class RowWriter {
 public:
  explicit RowWriter(std::string path) : path_(std::move(path)) {}
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;
  ~RowWriter() {
    if (fd_ >= 0) {
      ::fsync(fd_);
      ::close(fd_);
    }
  }
  void append(const json& row) {
    if (fd_ < 0) open();
    write_all(dump(row) + "\n");
  }

 private:
  void open() {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0) fail();
    struct stat st{};
    if (::fstat(fd_, &st) == 0 && st.st_size > 0) {
      char last = '\n';
      if (::pread(fd_, &last, 1, st.st_size - 1) == 1 && last != '\n') write_all("\n");  // end a torn line
    }
  }
  void write_all(const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail();
      done += static_cast<std::size_t>(n);
    }
  }
  [[noreturn]] void fail() const { throw InfeasibleError("cannot write rows to '" + printable(path_) + "': " + std::strerror(errno)); }
  std::string path_;
  int fd_ = -1;
};

std::vector<std::string> row_files(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("runs", 0) == 0 && name.size() > 6 && name.substr(name.size() - 6) == ".jsonl" && e.is_regular_file(ec))
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<json> raw_rows(const std::string& dir, std::size_t* torn) {
  std::vector<json> rows;
  for (const auto& f : row_files(dir)) {
    std::ifstream in(f);
    for (std::string line; std::getline(in, line);) {
      if (line.empty()) continue;
      json row = json::parse(line, nullptr, false);
      if (row.is_discarded() || !row.is_object() || !row.contains("run_id") || !row["run_id"].is_string()) {
        if (torn) ++*torn;
        continue;
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

// One row per run id: the first ok row, else the last failed one; ordered by `order` (run id -> plan index), then
// by first appearance.
std::vector<json> dedup_rows(const std::vector<json>& rows, const std::unordered_map<std::string, std::size_t>& order) {
  std::unordered_map<std::string, std::size_t> chosen;  // run id -> index into rows
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string id = rows[i]["run_id"].get<std::string>();
    const auto it = chosen.find(id);
    if (it == chosen.end()) {
      chosen.emplace(id, i);
      ids.push_back(id);
    } else if (rows[it->second].value("status", "") != "ok") {
      it->second = i;  // a later row replaces a failed one (a retry)
    }
  }
  std::stable_sort(ids.begin(), ids.end(), [&](const std::string& a, const std::string& b) {
    const auto ia = order.find(a), ib = order.find(b);
    const std::size_t ka = ia == order.end() ? SIZE_MAX : ia->second, kb = ib == order.end() ? SIZE_MAX : ib->second;
    return ka < kb;
  });
  std::vector<json> out;
  out.reserve(ids.size());
  for (const auto& id : ids) out.push_back(rows[chosen.at(id)]);
  return out;
}

std::unordered_map<std::string, std::size_t> plan_order(const std::string& dir) {
  std::unordered_map<std::string, std::size_t> order;
  std::ifstream in(file_in(dir, "plan.jsonl"));
  std::size_t k = 0;
  for (std::string line; std::getline(in, line);) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("run_id") && j["run_id"].is_string()) order.emplace(j["run_id"].get<std::string>(), k++);
  }
  return order;
}

std::string plan_jsonl(const RunPlan& plan) {
  std::string text;
  for (const auto& r : plan.runs) text += dump(json{{"index", r.index}, {"run_id", r.id}, {"config", r.config}}) + "\n";
  return text;
}

std::optional<json> read_resolved(const std::string& dir) {
  const std::string path = file_in(dir, "resolved.yaml");
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  return yaml_to_json(read_text_file(path, "resolved experiment", "a resolved.yaml written by pickopt run"), path);
}

std::string csv_cell(const json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.is_null() ? std::string() : dump(v);
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

// ---- problems and single runs ----------------------------------------------------------------------------

ProblemSet::ProblemSet(const RunPlan& plan, const std::vector<std::size_t>& run_indices, std::vector<std::string>* warnings) {
  const Task& task = plan.descriptor.task_impl();
  ErrorCollector errors;
  std::set<std::string> failed;  // a scenario that cannot be built is reported once
  std::set<std::pair<std::string, std::string>> checked;
  for (std::size_t i : run_indices) {
    const PlannedRun& run = plan.runs.at(i);
    const std::string key = dump(run.config["problem"]);
    if (failed.count(key)) continue;
    auto it = prepared_.find(key);
    if (it == prepared_.end()) {
      std::shared_ptr<const Prepared> p;
      if (!errors.check([&] { p = task.prepare(run.scenario, warnings); })) {
        failed.insert(key);
        continue;
      }
      it = prepared_.emplace(key, std::move(p)).first;
    }
    const auto& entry = plan.descriptor.entries.at(run.entry);
    if (!checked.insert({key, entry.label}).second) continue;
    InputError::Where w = entry.where;
    w.key = "entries[" + std::to_string(run.entry) + "]." + task.method_key();
    errors.check([&] { task.check_run(*it->second, entry.run.solver, w); });
  }
  errors.throw_if_any();
}

const Prepared& ProblemSet::of(const PlannedRun& run) const { return *prepared_.at(dump(run.config["problem"])); }

std::optional<json> execute_run(const RunPlan& plan, const PlannedRun& run, const Prepared& prepared, const std::atomic<bool>* cancel) {
  const json& c = run.config;
  json row = config_columns(c);
  row["run_id"] = run.id;
  row["seed"] = c["master_seed"];
  const RunRequest request{c, run.settings, c["master_seed"].get<std::uint64_t>(), run.stream, cancel, plan.descriptor.trace, plan.descriptor.route,
                           plan.descriptor.moves};
  try {
    const auto fields = plan.descriptor.task_impl().execute(prepared, request);
    if (!fields) return std::nullopt;
    row.update(*fields);
    return row;
  } catch (const std::exception& e) {  // the run's own refusal (e.g. held-karp's size limit) or a bug: a failed row
    if (cancel && cancel->load()) return std::nullopt;
    row["status"] = "failed";
    row["message"] = e.what();
    return row;
  }
}

// ---- selection, execution ----------------------------------------------------------------------------------

std::string to_string(RunAction a) {
  switch (a) {
    case RunAction::Run: return "run";
    case RunAction::SkipDone: return "skip (done)";
    case RunAction::SkipFailed: return "skip (failed; --retry-failed reruns it)";
    case RunAction::Rerun: return "rerun (failed)";
    case RunAction::OtherShard: return "other shard";
  }
  return "?";
}

std::size_t RunSelection::count(RunAction a) const { return static_cast<std::size_t>(std::count(action.begin(), action.end(), a)); }

std::vector<std::size_t> RunSelection::to_execute() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < action.size(); ++i)
    if (action[i] == RunAction::Run || action[i] == RunAction::Rerun) out.push_back(i);
  return out;
}

RunSelection select_runs(const RunPlan& plan, const RunnerOptions& o) {
  RunSelection sel;
  sel.action.assign(plan.runs.size(), RunAction::Run);
  for (std::size_t i = 0; i < plan.runs.size(); ++i)
    if (i % o.shards != o.shard) sel.action[i] = RunAction::OtherShard;
  if (o.out_dir.empty()) return sel;
  const InputError::Where where{"command line", 0, o.resume ? "--resume" : "--out"};
  if (const auto old = read_resolved(o.out_dir); old && *old != plan.resolved) {
    const auto diff = json_differences(*old, plan.resolved);
    throw InputError(where, o.out_dir,
                     "the directory holds a different experiment (" + std::to_string(diff.size()) + " differences: " + join(diff, "; ") + ")",
                     "the descriptor that wrote it (see its resolved.yaml), or a new --out directory");
  }
  std::unordered_map<std::string, std::string> status;  // run id -> ok | failed
  for (const auto& row : dedup_rows(raw_rows(o.out_dir, nullptr), {})) status[row["run_id"].get<std::string>()] = row.value("status", "");
  std::size_t have = 0;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (sel.action[i] == RunAction::OtherShard) continue;
    const auto it = status.find(plan.runs[i].id);
    if (it == status.end()) continue;
    ++have;
    if (it->second == "ok") sel.action[i] = RunAction::SkipDone;
    else sel.action[i] = o.retry_failed ? RunAction::Rerun : RunAction::SkipFailed;
  }
  if (have > 0 && !o.resume)
    throw InputError(where, o.out_dir, "the directory already holds rows of " + std::to_string(have) + " runs of this plan",
                     "--resume to keep them and run the rest (--retry-failed also reruns failed runs), or a new --out directory");
  return sel;
}

void write_plan_files(const RunPlan& plan, const RunnerOptions& o, std::size_t to_run) {
  const std::string& dir = o.out_dir;
  const InputError::Where where{"command line", 0, "--out"};
  write_file_atomically(file_in(dir, "resolved.yaml"),
                        json_to_yaml(plan.resolved, "pickopt run: the resolved experiment '" + plan.descriptor.name +
                                                        "' (" + plan.descriptor.source + ").\n--resume refuses a descriptor that resolves differently."),
                        where);
  write_file_atomically(file_in(dir, "plan.jsonl"), plan_jsonl(plan), where);
  json session{{"start_time", utc_now()}, {"threads", o.threads}, {"shard", std::to_string(o.shard) + "/" + std::to_string(o.shards)},
               {"host", host_name()}, {"to_run", to_run}};
  json meta;
  const std::string meta_path = file_in(dir, "meta.json");
  if (o.resume && fs::exists(meta_path)) {
    meta = json::parse(read_text_file(meta_path, "run metadata", "a meta.json written by pickopt run"), nullptr, false);
    if (!meta.is_object()) meta = json::object();
    meta["resumed"].push_back(session);
  } else {
    meta = build_info();
    meta.update(session);
    meta["descriptor"] = o.descriptor.empty() ? plan.descriptor.source : o.descriptor;
    meta["experiment"] = plan.descriptor.name;
    meta["runs_in_plan"] = plan.runs.size();
  }
  write_file_atomically(meta_path, meta.dump(2) + "\n", where);
}

SweepOutcome run_sweep(const RunPlan& plan, const RunnerOptions& o) {
  if (o.threads == 0 || o.shards == 0 || o.shard >= o.shards) throw InputError({"command line", 0, "--threads/--shard"}, "", "bad runner options");
  const std::string& dir = o.out_dir;
  if (!dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir)) throw InputError({"command line", 0, "--out"}, dir, "cannot create the output directory", ec ? ec.message() : "a directory");
  }
  SweepOutcome out;
  out.selection = select_runs(plan, o);
  const std::vector<std::size_t> todo = out.selection.to_execute();
  const ProblemSet problems(plan, todo, &out.warnings);  // every scenario checked before any run
  if (!dir.empty() && o.write_plan) write_plan_files(plan, o, todo.size());  // the frozen plan, before anything runs
  std::vector<std::optional<json>> results(todo.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(o.threads, std::max<std::size_t>(todo.size(), 1)));
  std::vector<std::exception_ptr> errors(workers);
  auto work = [&](unsigned k) {
    try {
      std::optional<RowWriter> writer;
      if (!dir.empty()) writer.emplace(file_in(dir, row_file_name(o, k)));
      while (!stop.load() && !(o.cancel && o.cancel->load())) {
        const std::size_t slot = next.fetch_add(1);
        if (slot >= todo.size()) break;
        const PlannedRun& run = plan.runs[todo[slot]];
        auto row = execute_run(plan, run, problems.of(run), o.cancel);
        if (!row) break;  // cancelled midway: abandoned, no row
        if (writer) writer->append(*row);
        if (o.on_row) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          o.on_row(*row);
        }
        results[slot] = std::move(row);
      }
    } catch (...) {
      errors[k] = std::current_exception();
      stop = true;
    }
  };
  if (workers <= 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned k = 0; k < workers; ++k) pool.emplace_back(work, k);
    for (auto& t : pool) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  for (auto& r : results) {
    if (!r) {
      ++out.abandoned;
      continue;
    }
    ++out.finished;
    if ((*r)["status"] != "ok") ++out.failed;
    out.rows.push_back(std::move(*r));
  }
  out.cancelled = o.cancel && o.cancel->load();
  if (!dir.empty() && o.write_csv) write_file_atomically(file_in(dir, "runs.csv"), rows_csv(read_rows(dir)), {"command line", 0, "--out"});
  return out;
}

// ---- reading, merging, CSV ---------------------------------------------------------------------------------

std::vector<json> read_rows(const std::string& dir, std::size_t* torn) { return dedup_rows(raw_rows(dir, torn), plan_order(dir)); }

std::size_t merge_outputs(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError({"command line", 0, "DIR"}, "", "no directory to merge", "one or more output directories of pickopt run");
  std::optional<json> resolved;
  std::string plan_text, first;
  std::vector<json> rows;
  for (const auto& d : dirs) {
    const auto r = read_resolved(d);
    if (!r) throw InputError({"command line", 0, "DIR"}, d, "not an output directory of pickopt run (no resolved.yaml)", "directories written by pickopt run --out");
    if (resolved && *r != *resolved) {
      const auto diff = json_differences(*resolved, *r);
      throw InputError({"command line", 0, "DIR"}, d, "holds a different experiment than " + first + " (" + join(diff, "; ") + ")",
                       "outputs of one descriptor (shards, resumed runs)");
    }
    if (!resolved) {
      resolved = r;
      first = d;
      plan_text = read_text_file(file_in(d, "plan.jsonl"), "run plan", "a plan.jsonl written by pickopt run");
    }
    std::size_t torn = 0;
    const auto more = raw_rows(d, &torn);
    rows.insert(rows.end(), more.begin(), more.end());
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) throw InputError({"command line", 0, "--out"}, out_dir, "cannot create the output directory", "a directory");
  if (const auto existing = read_resolved(out_dir); existing && *existing != *resolved)
    throw InputError({"command line", 0, "--out"}, out_dir, "holds a different experiment (" + join(json_differences(*existing, *resolved), "; ") + ")",
                     "an empty directory or one of the same experiment");
  const InputError::Where where{"command line", 0, "--out"};
  if (fs::absolute(out_dir).lexically_normal() != fs::absolute(first).lexically_normal()) {
    write_file_atomically(file_in(out_dir, "resolved.yaml"), read_text_file(file_in(first, "resolved.yaml"), "resolved experiment", "resolved.yaml"), where);
    write_file_atomically(file_in(out_dir, "plan.jsonl"), plan_text, where);
  }
  json meta = json::parse(read_text_file(file_in(first, "meta.json"), "run metadata", "meta.json"), nullptr, false);
  if (!meta.is_object()) meta = json::object();
  meta["merged_from"] = dirs;
  meta["merged_at"] = utc_now();
  write_file_atomically(file_in(out_dir, "meta.json"), meta.dump(2) + "\n", where);
  std::unordered_map<std::string, std::size_t> order;
  {
    std::stringstream ss(plan_text);
    std::size_t k = 0;
    for (std::string line; std::getline(ss, line);) {
      const json j = json::parse(line, nullptr, false);
      if (j.is_object() && j.contains("run_id")) order.emplace(j["run_id"].get<std::string>(), k++);
    }
  }
  // Rows already in out_dir count too (it may be one of the inputs); the merged file replaces runs.jsonl.
  const auto here = raw_rows(out_dir, nullptr);
  rows.insert(rows.end(), here.begin(), here.end());
  const auto merged = dedup_rows(rows, order);
  std::string text;
  for (const auto& r : merged) text += dump(r) + "\n";
  write_file_atomically(file_in(out_dir, "runs.jsonl"), text, where);
  write_file_atomically(file_in(out_dir, "runs.csv"), rows_csv(read_rows(out_dir)), where);
  return merged.size();
}

std::string rows_csv(const std::vector<json>& rows) {
  const std::vector<std::string> lead{"run_id", "status", "message", "seed", "task", "experiment", "entry", "solver", "method", "repetition"};
  std::set<std::string> rest;
  std::set<std::string> present;
  for (const auto& r : rows)
    for (auto it = r.begin(); it != r.end(); ++it) present.insert(it.key());
  std::vector<std::string> columns;
  for (const auto& k : lead)
    if (present.count(k)) columns.push_back(k);
  for (const auto& k : present)
    if (std::find(lead.begin(), lead.end(), k) == lead.end()) columns.push_back(k);
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) { if (i) out += ","; out += csv_cell(columns[i]); }
  out += "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i) out += ",";
      if (r.contains(columns[i])) out += csv_cell(r[columns[i]]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace pickopt::experiments
