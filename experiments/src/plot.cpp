// Figures with gnuplot (plot.hpp): the data and commands of each kind, the script, running gnuplot.
#include "pickopt/experiments/plot.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string_view>

#include "pickopt/core/file_output.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/move_study.hpp"
#include "pickopt/experiments/report.hpp"

extern char** environ;

namespace pickopt::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Okabe-Ito: distinguishable with the common colour-vision deficiencies and in greyscale print.
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};
const char* colour(std::size_t k) { return kColours[k % std::size(kColours)]; }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A gnuplot single-quoted string: no escapes are processed inside except '' for '; control characters are shown
// as \xNN by printable(), so a label cannot end the string or the line.
std::string quote(const std::string& text) {
  std::string out = "'";
  for (char c : printable(text, 200)) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// A number in the data: the shortest text that reads back as the same double; NaN for a missing value (gnuplot skips it).
std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string("NaN"); }

std::string comment(const std::string& text) { return "# " + printable(text, 400) + "\n"; }

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

std::string cell_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string short_name(const std::string& column) {
  const auto dot = column.rfind('.');
  return dot == std::string::npos ? column : column.substr(dot + 1);
}

bool is_ok(const json& row) { return row.value("status", "") == "ok"; }

// The unit of the rows' cost: the row's cost_unit when it has one (the sequence task writes its objective's unit);
// none (a TSPLIB instance) otherwise.
std::string cost_unit(const std::vector<json>& rows) {
  for (const auto& r : rows) {
    if (r.contains("cost_unit") && r["cost_unit"].is_string()) return r["cost_unit"].get<std::string>();
    if (r.contains("problem.instance") && !cell_text(r["problem.instance"]).empty()) return "";
  }
  return "";
}

std::string with_unit(const std::string& what, const std::string& unit) { return unit.empty() ? what : what + " (" + unit + ")"; }

// Axis text for a row column, in gnuplot enhanced text (T_s: subscript).
std::string column_label(const std::string& column, const std::string& unit) {
  static const std::map<std::string, std::string> temperature{{"options.Ts", "initial temperature T_s"}, {"options.Tf", "final temperature T_f"}};
  static const std::map<std::string, std::string> plain{
      {"options.M", "moves per temperature M"},
      {"options.alpha", "cooling coefficient α"},
      {"options.stagnation", "stagnation stop K (temperatures)"},
      {"problem.generate.fruits", "fruits"},
      {"problem.generate.radius_m", "picking-disc radius (m)"},
      {"problem.generate.height_m", "picking height (m)"},
      {"runtime_s", "run time (s)"},
      {"evaluations", "cost evaluations"},
      {"metrics.temperature_steps", "temperature steps"},
      {"metrics.best_step", "step of the best"}};
  if (const auto it = temperature.find(column); it != temperature.end()) return with_unit(it->second, unit);
  if (const auto it = plain.find(column); it != plain.end()) return it->second;
  if (column == "cost") return unit == "m" ? "route length (m)" : with_unit("cost", unit);
  std::string escaped;  // a column name shown as it is: _ ^ { } @ & are enhanced-text markup
  for (char c : column) {
    if (std::string_view("_^{}@&~").find(c) != std::string_view::npos) escaped += '\\';
    escaped += c;
  }
  return escaped;
}

std::vector<std::string> all_columns(const std::vector<json>& rows) {
  std::set<std::string> s;
  for (const auto& r : rows)
    for (auto it = r.begin(); it != r.end(); ++it) s.insert(it.key());
  return {s.begin(), s.end()};
}

// `key` as one of `candidates`: exactly, or the one candidate ending in ".key". InputError at `option` listing the
// candidates (with the nearest) otherwise.
std::string resolve_column(const std::string& key, const std::vector<std::string>& candidates, const std::vector<std::string>& all,
                           const std::string& option, const std::string& what) {
  if (std::find(candidates.begin(), candidates.end(), key) != candidates.end()) return key;
  std::vector<std::string> matches;
  for (const auto& c : candidates)
    if (c.size() > key.size() && c.compare(c.size() - key.size(), key.size(), key) == 0 && c[c.size() - key.size() - 1] == '.')
      matches.push_back(c);
  if (matches.size() == 1) return matches.front();
  std::string problem;
  if (matches.size() > 1) problem = fmt::format("ambiguous: {} columns end in '.{}'", matches.size(), key);
  else if (std::find(all.begin(), all.end(), key) != all.end()) problem = "not a " + what + " column of the rows (not numeric)";
  else {
    std::string hint = did_you_mean(key, candidates);
    for (std::size_t i = 0; i < candidates.size() && hint.empty(); ++i)  // a typo of a short name (Tss): the full column
      if (!did_you_mean(key, {short_name(candidates[i])}).empty()) hint = "; did you mean '" + candidates[i] + "'?";
    problem = "no such " + what + " column in the rows" + hint;
  }
  throw InputError({"command line", 0, option}, key, problem, candidates.empty() ? "(none in these rows)" : join(candidates, ", "));
}

// Numeric configuration columns (options.*, problem.*), the swept ones (varying) first.
std::vector<std::string> parameter_columns(const std::vector<json>& rows) {
  std::map<std::string, std::set<std::string>> values;
  for (const auto& r : rows)
    for (auto it = r.begin(); it != r.end(); ++it) {
      const std::string& k = it.key();
      if ((k.rfind("options.", 0) == 0 || k.rfind("problem.", 0) == 0) && it.value().is_number()) values[k].insert(it.value().dump());
    }
  std::vector<std::string> swept, fixed;
  for (const auto& [k, v] : values) (v.size() > 1 ? swept : fixed).push_back(k);
  swept.insert(swept.end(), fixed.begin(), fixed.end());
  return swept;
}

std::string axis_commands(const PlotLabels& given, const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  // Derived titles hold row text (labels, names) shown as it is; derived axis labels use enhanced text (T_s).
  std::string s = given.title.empty() ? "set title " + quote(title) + " noenhanced\n" : "set title " + quote(given.title) + "\n";
  s += "set xlabel " + quote(given.xlabel.empty() ? xlabel : given.xlabel) + "\n";
  s += "set ylabel " + quote(given.ylabel.empty() ? ylabel : given.ylabel) + "\n";
  return s;
}

// Common look: left and bottom axes only, ticks outward, a light grid; constant functions (rms lines) need 2 samples.
constexpr const char* kBaseStyle =
    "set border 3 lw 0.6\nset xtics out nomirror scale 0.6\nset ytics out nomirror scale 0.6\nset grid lc rgb '#d9d9d9' lw 0.4 dt 1\nset key noautotitle\n"
    "set samples 2\n";

// 1, 2 or 5 times a power of ten, at least `raw` (a tick step; 1 for nothing to show).
double nice_step(double raw) {
  if (!(raw > 0) || !std::isfinite(raw)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw * (1 - 1e-9)) return m * p;
  return 10 * p;
}

std::string run_id(const json& row) { return row.value("run_id", std::string("?")); }

// A value axis with ticks we choose, so the width of its labels (and the margin both panels of a figure share) is
// known before gnuplot draws: [lo, hi] widened a little and rounded out to about `ticks` steps of 1, 2 or 5 x 10^k.
struct ValueAxis {
  double lo = 0, hi = 1, step = 1;
  int decimals = 0;
  std::size_t label_chars = 1;
  std::string commands(const std::string& axis) const {
    return fmt::format("set {}range [{}:{}]\nset {}tics {}\nset format {} '%.{}f'\n", axis, num(lo), num(hi), axis, num(step), axis, decimals);
  }
};

ValueAxis value_axis(double lo, double hi, double ticks, bool from_zero) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = std::max(0.05 * std::abs(hi), 0.5);
    lo -= from_zero ? 0 : pad;
    hi += pad;
  }
  const double widen = 0.04 * (hi - lo);
  if (!from_zero) lo -= widen;
  hi += widen;
  ValueAxis a;
  a.step = nice_step((hi - lo) / ticks);
  a.lo = from_zero ? 0.0 : std::floor(lo / a.step) * a.step;
  a.hi = std::ceil(hi / a.step) * a.step;
  a.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(a.step) + 1e-9)));
  for (double v = a.lo; v <= a.hi + 0.5 * a.step; v += a.step)
    a.label_chars = std::max(a.label_chars, fmt::format("{:.{}f}", std::abs(v) < 0.5 * a.step ? 0.0 : v, a.decimals).size());
  return a;
}

}  // namespace

// ---- formats, script, rendering --------------------------------------------------------------------------------

ImageFormat image_format_of(const std::string& path, const InputError::Where& where) {
  const std::string ext = to_lower(fs::path(path).extension().string());
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".svg") return ImageFormat::Svg;
  if (ext == ".pdf") return ImageFormat::Pdf;
  throw InputError(where, path, ext.empty() ? "the output file has no extension" : "unknown image format '" + ext + "'", ".png, .svg, .pdf");
}

std::string gnuplot_script(const Plot& plot, ImageFormat format, const FigureStyle& style) {
  const double w = style.width_in, h = style.height_in;
  std::string s = "# pickopt plot: gnuplot -d script.gp > figure (the image is printed on standard output)\nset encoding utf8\n";
  switch (format) {
    case ImageFormat::Png: {
      // pngcairo draws a font point as 96/72 pixels and a unit line as one pixel: scale both to the print resolution.
      const std::string opts = fmt::format("size {},{} enhanced font 'sans,{:.3g}' linewidth {:.3g}", std::lround(w * style.dpi),
                                           std::lround(h * style.dpi), style.font_pt * style.dpi / 96.0, style.line_pt * style.dpi / 72.0);
      s += "if (strstrt(GPVAL_TERMINALS, ' pngcairo ') > 0) {\n  set terminal pngcairo " + opts +
           " rounded\n} else {\n  set terminal png " + opts + "\n}\n";
      break;
    }
    case ImageFormat::Svg: {  // SVG pixels are 1/96 in
      const double k = 96.0 / 72.0;
      s += fmt::format("set terminal svg size {},{} fixed enhanced font 'sans,{:.3g}' linewidth {:.3g} background '#ffffff'\n",
                       std::lround(w * 96), std::lround(h * 96), style.font_pt * k, style.line_pt * k);
      break;
    }
    case ImageFormat::Pdf:  // pdfcairo's linewidth 1 is 0.5 pt
      s += "if (strstrt(GPVAL_TERMINALS, ' pdfcairo ') == 0) { print 'pickopt: this gnuplot has no pdfcairo terminal'; exit status 9 }\n";
      s += fmt::format("set terminal pdfcairo size {:.4g}in,{:.4g}in enhanced font 'sans,{:.3g}' linewidth {:.3g} rounded\n", w, h,
                       style.font_pt, 2 * style.line_pt);
      break;
  }
  // Font sizes in `font ',N'` are terminal units: N = points x PICKOPT_FONT_UNIT.
  const double font_unit = format == ImageFormat::Png ? style.dpi / 96.0 : format == ImageFormat::Svg ? 96.0 / 72.0 : 1.0;
  s += fmt::format("PICKOPT_WIDTH_IN = {:.6g}\nPICKOPT_HEIGHT_IN = {:.6g}\nPICKOPT_FONT_PT = {:.6g}\nPICKOPT_FONT_UNIT = {:.6g}\n", w, h,
                   style.font_pt, font_unit);
  s += "$data << PICKOPT_EOD\n" + plot.data + "PICKOPT_EOD\n";
  s += plot.commands;
  return s;
}

std::string find_gnuplot() {
  auto executable = [](const std::string& p) {
    struct stat st{};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if (const char* env = std::getenv("PICKOPT_GNUPLOT"); env && *env) return executable(env) ? std::string(env) : std::string();
  const char* path = std::getenv("PATH");
  for (const auto& dir : split_trimmed(path ? path : "/usr/local/bin:/usr/bin:/bin", ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/gnuplot";
    if (executable(candidate)) return candidate;
  }
  return "";
}

namespace {

struct ProcessOutput {
  int status = -1;
  std::string out, err;
};

// Run `exe -d` with `input` on standard input (an in-memory file: no pipe to write, so no SIGPIPE and no deadlock),
// collecting standard output and error; killed after `timeout` (or when poll fails).
ProcessOutput run_gnuplot(const std::string& exe, const std::string& input, std::chrono::seconds timeout) {
  const int in = ::memfd_create("pickopt-plot-script", MFD_CLOEXEC);
  if (in < 0) throw InfeasibleError(std::string("cannot create the gnuplot script in memory: ") + std::strerror(errno));
  struct Fds {
    int fd[5] = {-1, -1, -1, -1, -1};
    ~Fds() {
      for (int f : fd)
        if (f >= 0) ::close(f);
    }
  } fds;
  fds.fd[0] = in;
  for (std::size_t done = 0; done < input.size();) {
    const ssize_t n = ::write(in, input.data() + done, input.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InfeasibleError(std::string("cannot write the gnuplot script: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  ::lseek(in, 0, SEEK_SET);
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw InfeasibleError(std::string("cannot create a pipe: ") + std::strerror(errno));
  fds.fd[1] = out_pipe[0];
  fds.fd[2] = out_pipe[1];
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) throw InfeasibleError(std::string("cannot create a pipe: ") + std::strerror(errno));
  fds.fd[3] = err_pipe[0];
  fds.fd[4] = err_pipe[1];
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  std::string arg0 = exe, arg1 = "-d";
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw InfeasibleError("cannot run gnuplot (" + printable(exe) + "): " + std::strerror(rc));
  ::close(fds.fd[2]);
  ::close(fds.fd[4]);
  fds.fd[2] = fds.fd[4] = -1;
  ProcessOutput res;
  constexpr std::size_t kMaxOutput = std::size_t{256} << 20;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool timed_out = false, too_big = false, poll_failed = false;
  pollfd p[2] = {{fds.fd[1], POLLIN, 0}, {fds.fd[3], POLLIN, 0}};
  std::string* sink[2] = {&res.out, &res.err};
  char buf[65536];
  while (p[0].fd >= 0 || p[1].fd >= 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    const int n = ::poll(p, 2, static_cast<int>(std::min<long long>(left, 1000)));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      poll_failed = true;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (p[k].fd < 0 || !(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t got = ::read(p[k].fd, buf, sizeof buf);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        p[k].fd = -1;
        continue;
      }
      sink[k]->append(buf, static_cast<std::size_t>(got));
      if (sink[k]->size() > kMaxOutput) too_big = true;
    }
    if (too_big) break;
  }
  if (timed_out || too_big || poll_failed) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) throw InfeasibleError(fmt::format("gnuplot did not finish within {} s and was stopped", timeout.count()));
  if (too_big) throw InfeasibleError("gnuplot printed more than 256 MiB and was stopped");
  if (poll_failed) throw InfeasibleError(std::string("cannot read gnuplot's output: ") + std::strerror(errno));
  res.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return res;
}

bool looks_like(ImageFormat f, const std::string& bytes) {
  switch (f) {
    case ImageFormat::Png: return bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0;
    case ImageFormat::Svg: return bytes.find("<svg") != std::string::npos && bytes.find("</svg>") != std::string::npos;
    case ImageFormat::Pdf: return bytes.rfind("%PDF-", 0) == 0 && bytes.find("%%EOF") != std::string::npos;
  }
  return false;
}

}  // namespace

std::vector<std::string> render_plot(const Plot& plot, const std::string& path, const InputError::Where& where, const FigureStyle& style) {
  const ImageFormat format = image_format_of(path, where);
  check_output_path(path, where);
  const std::string exe = find_gnuplot();
  if (exe.empty()) {
    const char* env = std::getenv("PICKOPT_GNUPLOT");
    throw InfeasibleError(env && *env ? "PICKOPT_GNUPLOT names no executable file ('" + printable(env) + "')"
                                      : "gnuplot is not installed (not found on PATH): install the Debian package gnuplot-nox "
                                        "(apt-get install gnuplot-nox), or point PICKOPT_GNUPLOT at a gnuplot executable");
  }
  const ProcessOutput r = run_gnuplot(exe, gnuplot_script(plot, format, style), std::chrono::seconds(120));
  std::vector<std::string> warnings, errors;
  for (const auto& line : split_lines(r.err)) {
    const std::string t = trim(line);
    if (t.empty()) continue;
    (to_lower(t).find("warning") != std::string::npos ? warnings : errors).push_back("gnuplot: " + t);
  }
  const char* name = format == ImageFormat::Png ? "PNG" : format == ImageFormat::Svg ? "SVG" : "PDF";
  if (r.status != 0 || !looks_like(format, r.out)) {
    std::string why = r.status == 9 && format == ImageFormat::Pdf ? "this gnuplot has no pdfcairo terminal (write .png or .svg)"
                      : r.status != 0                               ? fmt::format("gnuplot failed (exit status {})", r.status)
                                                                    : fmt::format("gnuplot printed no {} image", name);
    std::vector<std::string> said;
    for (const auto& e : errors)
      if (e.find("pdfcairo") == std::string::npos) said.push_back(e);
    if (!said.empty()) why += ": " + join(std::vector<std::string>(said.begin(), said.begin() + std::min<std::size_t>(said.size(), 4)), " | ");
    throw InfeasibleError("cannot draw " + printable(path) + ": " + why);
  }
  write_file_atomically(path, r.out, where);
  return warnings;
}

// ---- trend (Zhang et al. 2024 Figs. 16-18) ---------------------------------------------------------------------

Plot trend_plot(const std::vector<json>& rows, const TrendRequest& req) {
  const std::vector<std::string> all = all_columns(rows);
  const std::string param = resolve_column(req.param, parameter_columns(rows), all, "--param", "numeric parameter");
  const std::string metric = resolve_column(req.metric, metric_columns(rows), all, "--metric", "metric");
  std::vector<json> used;
  std::set<std::string> without;
  for (const auto& r : rows) {
    if (!r.contains(param)) {
      without.insert(r.value("entry", std::string("?")));
      continue;
    }
    if (!r[param].is_number())
      throw InputError({"command line", 0, "--param"}, param, "not numeric in run " + run_id(r) + " (" + cell_text(r[param]) + ")",
                       join(parameter_columns(rows), ", "));
    if (req.logx && r[param].get<double>() <= 0)
      throw InputError({"command line", 0, "--logx"}, r[param].dump(), param + " has a value <= 0: no logarithmic axis",
                       "--param with positive values, or no --logx");
    used.push_back(r);
  }
  std::set<double> xs;
  for (const auto& r : used) xs.insert(r[param].get<double>());
  if (xs.size() < 2) {
    std::vector<std::string> swept;
    for (const auto& c : default_group_columns(rows))
      if (c != "entry") swept.push_back(c);
    throw InputError({"command line", 0, "--param"}, req.param,
                     param + " does not vary in these rows (" + (xs.empty() ? std::string("no value") : "always " + num(*xs.begin())) + "): no trend to draw",
                     swept.empty() ? std::string("a directory whose descriptor sweeps a parameter") : "a swept column: " + join(swept, ", "));
  }
  std::vector<std::string> line_columns;
  for (const auto& c : default_group_columns(used))
    if (c != param) line_columns.push_back(c);
  std::vector<std::string> group_columns = line_columns;
  group_columns.push_back(param);
  const auto groups = summarize(used, group_columns);

  struct Line {
    std::string label;
    std::vector<std::pair<double, MetricSummary>> points;
    std::size_t failed = 0;
  };
  std::vector<Line> lines;
  std::map<std::string, std::size_t> line_of;
  std::size_t empty_points = 0;
  for (const auto& g : groups) {
    json key = g.key;
    key.erase(param);
    auto [it, fresh] = line_of.emplace(key.dump(), lines.size());
    if (fresh) {
      std::string label = key.contains("entry") ? cell_text(key["entry"]) : std::string("runs");
      std::vector<std::string> rest;
      for (const auto& c : line_columns)
        if (c != "entry" && key.contains(c)) rest.push_back(short_name(c) + " = " + cell_text(key[c]));
      if (!rest.empty()) label += " (" + join(rest, ", ") + ")";
      lines.push_back({label, {}, 0});
    }
    Line& l = lines[it->second];
    l.failed += g.failed;
    const auto m = g.metrics.find(metric);
    if (m == g.metrics.end() || m->second.count == 0) {
      ++empty_points;
      continue;
    }
    l.points.emplace_back(g.key[param].get<double>(), m->second);
  }
  lines.erase(std::remove_if(lines.begin(), lines.end(), [](const Line& l) { return l.points.empty(); }), lines.end());
  if (lines.empty())
    throw InputError({"command line", 0, "--metric"}, metric, "no ok run has both " + param + " and " + metric, "a run directory with ok rows");

  const std::string unit = cost_unit(used);
  const std::string metric_unit = metric == "cost" ? unit : "";
  Plot plot;
  plot.data = comment(fmt::format("pickopt plot trend: {} against {}; one block per line: {} runs mean min std median", metric, param, param));
  if (!without.empty()) plot.notes.push_back(fmt::format("rows without {} left out (entries: {})", param, join({without.begin(), without.end()}, ", ")));
  if (empty_points > 0) plot.notes.push_back(fmt::format("{} sweep point(s) without an ok {} left out", empty_points, metric));
  std::size_t failed = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto& l = lines[i];
    failed += l.failed;
    std::stable_sort(l.points.begin(), l.points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    plot.data += (i ? "\n\n" : "") + comment(fmt::format("line {}: {}", i + 1, l.label));
    for (const auto& [x, s] : l.points) plot.data += fmt::format("{} {} {} {} {} {}\n", num(x), s.count, num(s.mean), num(s.min), num(s.std), num(s.median));
  }
  if (failed > 0) plot.notes.push_back(fmt::format("{} failed run(s) are not in the statistics", failed));

  std::size_t most = 0, fewest = std::numeric_limits<std::size_t>::max();
  for (const auto& l : lines)
    for (const auto& p : l.points) most = std::max(most, p.second.count), fewest = std::min(fewest, p.second.count);
  const std::string experiment = used.empty() ? std::string() : used.front().value("experiment", std::string());
  const std::string title = (experiment.empty() ? "" : experiment + ": ") +
                            (most == fewest ? fmt::format("{} runs per point", most) : fmt::format("{}-{} runs per point", fewest, most));
  // Two panels on one x axis: mean and min above, the standard deviation below (its own scale); under both the key:
  // the lines' colours in its first column, the statistics' patterns (solid mean, dashed min) in the second.
  // Margins in characters keep the panels aligned; the panel split is computed from the print size.
  const std::size_t key_rows = std::max<std::size_t>(lines.size(), 2);
  double max_std = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& l : lines)
    for (const auto& p : l.points) {
      max_std = std::max(max_std, p.second.std);
      lo = std::min({lo, p.second.min, p.second.mean});
      hi = std::max({hi, p.second.min, p.second.mean});
    }
  const ValueAxis upper = value_axis(lo, hi, 5, false), lower = value_axis(0, max_std, 2.5, true);
  std::string c = kBaseStyle;
  c += fmt::format("key_rows = {}\n", key_rows);
  c += "ch = 1.25 * PICKOPT_FONT_PT / 72.0 / PICKOPT_HEIGHT_IN\nkey_h = (key_rows + 0.5) * ch\nsplit = key_h + 0.35 * (1 - key_h)\n";
  c += fmt::format("set autoscale xfix\nset offsets graph 0.03, graph 0.03, 0, 0\nset lmargin {:.1f}\nset rmargin 2.5\n",
                   static_cast<double>(std::max(upper.label_chars, lower.label_chars)) + 4.0);
  if (req.logx) c += "set logscale x 10\n";
  c += "set multiplot\n";
  c += axis_commands(req.labels, title, column_label(param, unit), column_label(metric, metric_unit));
  c += "set origin 0, split\nset size 1, 1 - split\nset tmargin 2\nset bmargin 0.7\nset format x ''\nunset xlabel\n" + upper.commands("y");
  c += "set key at screen 0.5, 0.004 center bottom vertical maxrows key_rows reverse Left samplen 3.5 spacing 1.0 width -2\n";
  std::vector<std::string> plots;
  for (std::size_t i = 0; i < lines.size(); ++i)
    plots.push_back(fmt::format("keyentry with lines lw 1.4 lc rgb '{}' title {} noenhanced", colour(i), quote(lines[i].label)));
  if (lines.size() == 1) plots.push_back("keyentry with lines lc rgb '#ffffff' title ' '");  // the statistics in a column of their own
  plots.push_back("keyentry with linespoints lw 1.4 dt 1 pt 7 ps 0.6 lc rgb '#000000' title 'mean'");
  plots.push_back("keyentry with linespoints lw 1.4 dt 2 pt 6 ps 0.7 lc rgb '#000000' title 'min'");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    plots.push_back(fmt::format("$data index {} using 1:3 with linespoints lw 1.4 dt 1 pt 7 ps 0.6 lc rgb '{}' notitle", i, colour(i)));
    plots.push_back(fmt::format("$data index {} using 1:4 with linespoints lw 1.4 dt 2 pt 6 ps 0.7 lc rgb '{}' notitle", i, colour(i)));
  }
  c += "plot " + join(plots, ", \\\n     ") + "\n";
  c += "unset title\nunset key\nset origin 0, key_h\nset size 1, split - key_h\nset tmargin 0.7\nset bmargin 3.3\nset format x '% h'\n";
  c += "set xlabel " + quote(req.labels.xlabel.empty() ? column_label(param, unit) : req.labels.xlabel) + "\n";
  c += "set ylabel " + quote(with_unit("std", metric_unit)) + "\n" + lower.commands("y");
  plots.clear();
  for (std::size_t i = 0; i < lines.size(); ++i)
    plots.push_back(fmt::format("$data index {} using 1:5 with linespoints lw 1.4 pt 5 ps 0.4 lc rgb '{}' notitle", i, colour(i)));
  c += "plot " + join(plots, ", \\\n     ") + "\nunset multiplot\n";
  plot.commands = c;
  plot.width_in = 3.5;
  plot.height_in = 3.0 + 1.25 * 8 / 72 * static_cast<double>(key_rows - 2);  // more lines: a taller key, same panels
  return plot;
}

// ---- picking runs ------------------------------------------------------------------------------------------------

std::vector<json> pick_runs(const std::vector<json>& rows, const RunPick& pick) {
  std::vector<json> out;
  if (!pick.run_ids.empty()) {
    std::vector<std::string> ids;
    for (const auto& r : rows) ids.push_back(run_id(r));
    for (const auto& id : pick.run_ids) {
      std::vector<const json*> matches;
      for (const auto& r : rows) {
        const std::string rid = run_id(r);
        if (rid == id) {
          matches = {&r};
          break;
        }
        if (id.size() >= 4 && rid.rfind(id, 0) == 0) matches.push_back(&r);  // a unique prefix, as git
      }
      if (matches.size() != 1)
        throw InputError({"command line", 0, "--run-id"}, id,
                         matches.empty() ? "no run with this id in the rows" + did_you_mean(id, ids)
                                         : fmt::format("ambiguous: {} run ids start with it", matches.size()),
                         "a run id of the directory (column run_id of its runs.csv), or --entry LABEL for an entry's best run");
      if (!is_ok(*matches.front()))
        throw InputError({"command line", 0, "--run-id"}, id, "the run failed (" + matches.front()->value("message", std::string()) + ")", "an ok run");
      out.push_back(*matches.front());
    }
    return out;
  }
  std::vector<std::string> labels;
  std::map<std::string, const json*> best;
  for (const auto& r : rows) {
    const std::string label = r.value("entry", std::string());
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
    if (!is_ok(r) || !r.contains("cost") || !r["cost"].is_number()) continue;
    const auto it = best.find(label);
    if (it == best.end() || r["cost"].get<double>() < (*it->second)["cost"].get<double>()) best[label] = &r;
  }
  for (const auto& label : pick.entries.empty() ? labels : pick.entries) {
    if (std::find(labels.begin(), labels.end(), label) == labels.end())
      throw InputError({"command line", 0, "--entry"}, label, "no such entry in the rows" + did_you_mean(label, labels), join(labels, ", "));
    const auto it = best.find(label);
    if (it != best.end()) out.push_back(*it->second);
    else if (!pick.entries.empty()) throw InputError({"command line", 0, "--entry"}, label, "the entry has no ok run", join(labels, ", "));
  }
  return out;
}

namespace {

// The picked rows that carry `key`; a picked row without it is an error when the runs were chosen, else left out
// with a note (unless none has it).
std::vector<json> rows_with(const std::vector<json>& picked, const RunPick& pick, const std::string& key, const std::string& source,
                            const std::string& how, std::vector<std::string>& notes) {
  std::vector<json> with;
  std::vector<std::string> lacking;
  for (const auto& r : picked) {
    if (r.contains(key)) with.push_back(r);
    else lacking.push_back(r.value("entry", std::string("?")));
  }
  const bool chosen = !pick.run_ids.empty() || !pick.entries.empty();
  if (!lacking.empty() && (chosen || with.empty())) {
    const json* first = nullptr;
    for (const auto& r : picked)
      if (!r.contains(key) && !first) first = &r;
    throw InputError({source, 0, key}, run_id(*first), "the row of this run (entry " + first->value("entry", std::string("?")) + ") has no " + key,
                     "rows of a descriptor run with " + how);
  }
  if (!lacking.empty()) notes.push_back("entries without " + key + " left out: " + join(lacking, ", "));
  return with;
}

// "SA (T < Tf), Ts = 3000": the entry and the row's values of the columns swept in `rows`.
std::string run_label(const json& row, const std::vector<std::string>& swept) {
  std::string s = row.value("entry", std::string("run"));
  std::vector<std::string> parts;
  for (const auto& c : swept)
    if (c != "entry" && row.contains(c)) parts.push_back(short_name(c) + " = " + cell_text(row[c]));
  if (!parts.empty()) s += ", " + join(parts, ", ");
  return s;
}

double finite_number(const json& v, const InputError::Where& where, const std::string& value, const std::string& what) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw InputError(where, value, what + " is not a finite number (" + printable(v.dump(), 60) + ")", "finite numbers");
  return v.get<double>();
}

}  // namespace

// ---- convergence (Zhang et al. 2024 Fig. 20) ---------------------------------------------------------------------

Plot convergence_plot(const std::vector<json>& rows, const ConvergenceRequest& req, const std::string& source) {
  Plot plot;
  const auto picked = rows_with(pick_runs(rows, req.runs), req.runs, "trace", source, "outputs: {trace: true}", plot.notes);
  bool every_m = true;
  for (const auto& r : picked) every_m = every_m && r.contains("options.M") && r["options.M"].is_number() && r["options.M"].get<double>() > 0;
  ConvergenceAxis axis = req.x;
  if (axis == ConvergenceAxis::Step && !every_m)
    throw InputError({"command line", 0, "--x"}, "step", "a picked run has no options.M (moves per temperature)", "evaluations, time, or runs of SA");
  if (axis == ConvergenceAxis::Auto) axis = every_m ? ConvergenceAxis::Step : ConvergenceAxis::Evaluations;
  const std::vector<std::string> swept = default_group_columns(rows);
  plot.data = comment("pickopt plot convergence: best cost so far; one block per run: x evaluations time_s cost");
  std::vector<std::string> titles;
  for (std::size_t i = 0; i < picked.size(); ++i) {
    const json& r = picked[i];
    const std::string id = run_id(r);
    const InputError::Where where{source, 0, "trace"};
    const json& trace = r["trace"];
    if (!trace.is_array() || trace.empty()) throw InputError(where, id, "the run's trace is not a non-empty array", "[[evaluations, time_s, cost], ...]");
    const double m = every_m ? r["options.M"].get<double>() : 1.0;
    std::vector<std::array<double, 3>> points;
    for (std::size_t k = 0; k < trace.size(); ++k) {
      const json& p = trace[k];
      if (!p.is_array() || p.size() < 3) throw InputError(where, id, fmt::format("trace element {} is not [evaluations, time_s, cost]", k), "[[evaluations, time_s, cost], ...]");
      const std::string what = fmt::format("trace element {}", k);
      std::array<double, 3> v{finite_number(p[0], where, id, what), finite_number(p[1], where, id, what), finite_number(p[2], where, id, what)};
      if (v[0] < 0 || v[1] < 0 || (!points.empty() && (v[0] < points.back()[0] || v[1] < points.back()[1])))
        throw InputError(where, id, what + ": evaluations and time must be >= 0 and non-decreasing", "the solver's trace, in order");
      points.push_back(v);
    }
    const double final_evals = r.value("evaluations", 0.0), final_time = r.value("runtime_s", 0.0);
    if (final_evals > points.back()[0]) points.push_back({final_evals, std::max(final_time, points.back()[1]), points.back()[2]});
    plot.data += (i ? "\n\n" : "") + comment(fmt::format("run {}: {}; cost {}", id, run_label(r, swept), num(points.back()[2])));
    for (const auto& p : points) {
      const double x = axis == ConvergenceAxis::Step ? p[0] / m : axis == ConvergenceAxis::Evaluations ? p[0] : p[1];
      if (req.logx && x <= 0) continue;  // the first evaluation at 0: not on a logarithmic axis
      plot.data += fmt::format("{} {} {} {}\n", num(x), num(p[0]), num(p[1]), num(p[2]));
    }
    const std::string cu = cost_unit({r});
    titles.push_back(fmt::format("{}: {:.4f}{}", run_label(r, swept), points.back()[2], cu.empty() ? "" : " " + cu));
  }
  const std::string unit = cost_unit(picked);
  const std::string xlabel = axis == ConvergenceAxis::Step          ? "temperature step (cost evaluations / M)"
                             : axis == ConvergenceAxis::Evaluations ? "cost evaluations"
                                                                    : "run time (s)";
  const std::string experiment = picked.front().value("experiment", std::string());
  std::string c = kBaseStyle;
  c += axis_commands(req.labels, (experiment.empty() ? "" : experiment + ": ") + "convergence of the best",
                     xlabel, unit == "m" ? "best route length so far (m)" : with_unit("best cost so far", unit));
  if (req.logx) c += "set logscale x 10\n";
  if (req.logx) c += "set autoscale xfixmax\n";
  if (req.logx && axis == ConvergenceAxis::Step) c += "set xrange [1:*]\n";  // from the end of the first temperature
  c += "set key top right opaque samplen 2 spacing 1.0 width -2\n";
  std::vector<std::string> plots;
  for (std::size_t i = 0; i < picked.size(); ++i)
    plots.push_back(fmt::format("$data index {} using 1:4 with steps lw 1.3 lc rgb '{}' dt {} title {} noenhanced", i, colour(i), 1 + i % 5, quote(titles[i])));
  c += "plot " + join(plots, ", \\\n     ") + "\n";
  plot.commands = c;
  return plot;
}

// ---- routes (Zhang et al. 2024 Figs. 19 and 24) ------------------------------------------------------------------

Plot route_plot(const std::vector<json>& rows, const RouteRequest& req, const std::string& source) {
  Plot plot;
  const auto picked = rows_with(pick_runs(rows, req.runs), req.runs, "route_xyz", source, "outputs: {route: true}", plot.notes);
  if (picked.size() > kMaxRoutePanels) {
    const std::string option = !req.runs.run_ids.empty() ? "--run-id" : !req.runs.entries.empty() ? "--entry" : "DIR";
    throw InputError({"command line", 0, option}, std::to_string(picked.size()) + " routes",
                     fmt::format("at most {} routes fit in one figure", kMaxRoutePanels), "choose them with --entry LABEL or --run-id ID");
  }
  const std::vector<std::string> swept = default_group_columns(rows);
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  plot.data = comment("pickopt plot route: one block per run, in visiting order (a closed tour repeats its start): order x_m y_m z_m label");
  std::vector<std::string> titles;
  std::vector<bool> closed;
  for (std::size_t i = 0; i < picked.size(); ++i) {
    const json& r = picked[i];
    const std::string id = run_id(r);
    const InputError::Where where{source, 0, "route_xyz"};
    const json& xyz = r["route_xyz"];
    if (!xyz.is_array() || xyz.empty()) throw InputError(where, id, "the run's route_xyz is not a non-empty array", "[[x, y, z], ...] in metres");
    const json labels = r.contains("route") && r["route"].is_array() && r["route"].size() == xyz.size() ? r["route"] : json::array();
    const bool loop = r.contains("problem.end") && cell_text(r["problem.end"]) == "closed";
    closed.push_back(loop);
    plot.data += (i ? "\n\n" : "") + comment(fmt::format("run {}: {}; cost {}; {}", id, run_label(r, swept), num(r.value("cost", kNaN)),
                                                          loop ? "closed tour" : "open path"));
    auto line = [&](std::size_t order, std::size_t k) {
      const json& p = xyz[k];
      const std::string what = fmt::format("route_xyz element {}", k);
      if (!p.is_array() || p.size() != 3) throw InputError(where, id, what + " is not [x, y, z]", "[[x, y, z], ...] in metres");
      const double x = finite_number(p[0], where, id, what), y = finite_number(p[1], where, id, what), z = finite_number(p[2], where, id, what);
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
      std::string label = k < labels.size() ? cell_text(labels[k]) : std::to_string(k + 1);
      label.erase(std::remove(label.begin(), label.end(), '"'), label.end());
      plot.data += fmt::format("{} {} {} {} \"{}\"\n", order, num(x), num(y), num(z), printable(label, 40));
    };
    for (std::size_t k = 0; k < xyz.size(); ++k) line(k, k);
    if (loop && xyz.size() > 1) line(xyz.size(), 0);
    const std::string unit = cost_unit({r});
    titles.push_back(fmt::format("{}: {:.4f}{}", run_label(r, swept), r.value("cost", kNaN), unit.empty() ? "" : " " + unit));
  }
  // One scale for every panel, a margin of 6 % around the points, square if degenerate.
  const double span = std::max({hi_x - lo_x, hi_y - lo_y, 1e-3});
  const double pad = 0.06 * span;
  const std::size_t n = picked.size();
  const std::size_t cols = n <= 3 ? n : n == 4 ? 2 : 3, rows_n = (n + cols - 1) / cols;
  if (n > 1) {
    plot.width_in = 7.0;  // across both columns of the page
    plot.height_in = std::min(9.0, rows_n * (7.0 / static_cast<double>(cols)) * 0.95 + 0.3);
  } else {
    plot.width_in = 3.5;
    plot.height_in = 3.4;
  }
  const std::string experiment = picked.front().value("experiment", std::string());
  const std::string title = req.labels.title.empty() ? (experiment.empty() ? std::string("routes") : experiment + ": routes") : req.labels.title;
  std::string c = kBaseStyle;
  c += "set border 15 lw 0.6\nset xtics mirror\nset ytics mirror\nset size ratio -1\n";
  // Panel boxes in screen fractions from the print size: the same in every panel, room for the titles and the key.
  c += "chh = 1.25 * PICKOPT_FONT_PT / 72.0 / PICKOPT_HEIGHT_IN\nchw = 0.6 * PICKOPT_FONT_PT / 72.0 / PICKOPT_WIDTH_IN\n";
  c += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", num(lo_x - pad), num(hi_x + pad), num(lo_y - pad), num(hi_y + pad));
  const double tick = nice_step((hi_x - lo_x + 2 * pad) / (cols <= 2 ? 6.0 : 3.5));
  c += fmt::format("set xtics {}\nset ytics {}\n", num(tick), num(tick));
  c += "set xlabel " + quote(req.labels.xlabel.empty() ? "x (m)" : req.labels.xlabel) + "\n";
  c += "set ylabel " + quote(req.labels.ylabel.empty() ? "y (m)" : req.labels.ylabel) + "\n";
  // Panels placed by hand in screen fractions (from the print size), the same size each, and one key for all of them
  // in a strip of its own under the panels (a key inside a panel is limited to that panel's width).
  c += fmt::format("cols = {}\nrows = {}\nx0 = 9 * chw\nsx = 9 * chw\npw = (1 - 1.5 * chw - x0 - (cols - 1) * sx) / cols\n", cols, rows_n);
  c += "y0 = 4.8 * chh\nsy = 6.5 * chh\nph = (1 - 4.3 * chh - y0 - (rows - 1) * sy) / rows\n";
  c += fmt::format("set multiplot title {}{}\n", quote(title), req.labels.title.empty() ? " noenhanced" : "");
  c += "unset key\n";
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t row = i / cols, col = i % cols;
    c += fmt::format("set lmargin at screen x0 + {0} * (pw + sx)\nset rmargin at screen x0 + {0} * (pw + sx) + pw\n", col);
    c += fmt::format("set bmargin at screen y0 + {0} * (ph + sy)\nset tmargin at screen y0 + {0} * (ph + sy) + ph\n", rows_n - 1 - row);
    c += "set title " + quote(titles[i]) + " noenhanced\n";
    std::vector<std::string> plots{
        fmt::format("$data index {} using 2:3 with lines lw 1.2 lc rgb '{}' notitle", i, colour(0)),
        fmt::format("$data index {} using 2:3 with points pt 7 ps 0.9 lc rgb '#404040' notitle", i),
        fmt::format("$data index {} every ::0::0 using 2:3 with points pt 5 ps 2.2 lc rgb '#D55E00' notitle", i)};
    if (!closed[i]) plots.push_back(fmt::format("$data index {} every ::{}::{} using 2:3 with points pt 9 ps 2.4 lc rgb '#009E73' notitle", i,
                                                picked[i]["route_xyz"].size() - 1, picked[i]["route_xyz"].size() - 1));
    if (req.labels_on_points) plots.push_back(fmt::format("$data index {} using 2:3:5 with labels offset 0.5,0.45 font sprintf(',%g', 0.75 * PICKOPT_FONT_PT * PICKOPT_FONT_UNIT) notitle noenhanced", i));
    c += "plot " + join(plots, ", \\\n     ") + "\n";
  }
  // The key strip: no axes, the entries in one row.
  c += "unset title\nunset border\nunset xtics\nunset ytics\nunset xlabel\nunset ylabel\nunset grid\nset size noratio\n";
  c += "set lmargin at screen 0\nset rmargin at screen 1\nset bmargin at screen 0\nset tmargin at screen 1.6 * chh\nset xrange [0:1]\nset yrange [0:1]\n";
  c += "set key center center horizontal maxrows 1 reverse Left samplen 1.5 spacing 1.0 width 1\n";
  std::vector<std::string> keys{fmt::format("keyentry with lines lw 1.2 lc rgb '{}' title 'route'", colour(0)),
                                "keyentry with points pt 7 ps 0.9 lc rgb '#404040' title 'fruit'",
                                "keyentry with points pt 5 ps 2.2 lc rgb '#D55E00' title 'start'"};
  if (std::find(closed.begin(), closed.end(), false) != closed.end())
    keys.push_back("keyentry with points pt 9 ps 2.4 lc rgb '#009E73' title 'end'");
  c += "plot NaN notitle, " + join(keys, ", \\\n     ") + "\n";  // (a key of keyentry items alone trips an assertion in gnuplot 5.4)
  c += "unset multiplot\n";
  plot.commands = c;
  return plot;
}

// ---- moves: energy predictors against the dynamics model (issue 11) ----------------------------------------------

Plot moves_plot(const std::vector<json>& rows, const MovesRequest& req, const std::string& source) {
  std::vector<std::string> methods;
  std::vector<json> picked;
  for (const auto& r : rows) {
    if (!is_ok(r) || !r.contains("method") || !r["method"].is_string()) continue;
    const std::string m = r["method"].get<std::string>();
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
    if (m == req.method) picked.push_back(r);
  }
  if (picked.empty())
    throw InputError({"command line", 0, "--method"}, req.method,
                     methods.empty() ? "the rows have no ok run of the moves task" : "no ok row of this predictor" + did_you_mean(req.method, methods),
                     methods.empty() ? "a run directory of a moves descriptor" : join(methods, ", "));
  std::vector<json> with;
  for (const auto& r : picked)
    if (r.contains("move_values")) with.push_back(r);
  if (with.empty())
    throw InputError({source, 0, "move_values"}, run_id(picked.front()), "the rows of " + req.method + " have no per-move values",
                     "rows of a descriptor run with outputs: {moves: true}");
  Plot plot;
  if (with.size() < picked.size()) plot.notes.push_back(fmt::format("{} row(s) of {} without move_values left out", picked.size() - with.size(), req.method));
  // Scenario groups: problem.source, then the problem columns that vary among the rows of that source.
  auto source_of = [](const json& r) { return r.contains("problem.source") ? cell_text(r["problem.source"]) : std::string("moves"); };
  std::map<std::string, std::map<std::string, std::set<std::string>>> values;  // source -> column -> values
  for (const auto& r : with)
    for (auto it = r.begin(); it != r.end(); ++it)
      if (it.key().rfind("problem.", 0) == 0 && it.key() != "problem.source") values[source_of(r)][it.key()].insert(cell_text(it.value()));
  std::vector<std::string> labels;
  std::vector<std::vector<const json*>> groups;
  for (const auto& r : with) {
    std::string label = source_of(r);
    std::vector<std::string> parts;
    for (const auto& [col, vals] : values[source_of(r)])
      if (vals.size() > 1 && r.contains(col)) parts.push_back(short_name(col) + " = " + cell_text(r[col]));
    if (!parts.empty()) label += ", " + join(parts, ", ");
    const auto at = std::find(labels.begin(), labels.end(), label);
    if (at == labels.end()) {
      labels.push_back(label);
      groups.push_back({&r});
    } else {
      groups[static_cast<std::size_t>(at - labels.begin())].push_back(&r);
    }
  }
  const std::string unit = with.front().value("value_unit", std::string());
  plot.data = comment(fmt::format("pickopt plot moves: predictor {} ({}); one block per scenario: value energy_j energy_reverse_j time_s",
                                  req.method, unit));
  double max_value = 0, max_energy = 0;
  std::vector<std::string> left_titles, right_titles;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<double> v, e, er;
    std::string block;
    for (const json* r : groups[g]) {
      const json& mv = (*r)["move_values"];
      const InputError::Where where{source, 0, "move_values"};
      const std::string id = run_id(*r);
      if (!mv.is_object()) throw InputError(where, id, "the run's move_values is not an object", "{value: [...], energy_j: [...], ...}");
      const char* keys[] = {"value", "energy_j", "energy_reverse_j", "time_s"};
      for (const char* k : keys)
        if (!mv.contains(k) || !mv[k].is_array() || mv[k].size() != mv["value"].size())
          throw InputError(where, id, std::string("move_values.") + k + " is missing or not one number per move", "the rows pickopt run writes");
      for (std::size_t i = 0; i < mv["value"].size(); ++i) {
        double x[4];
        for (int k = 0; k < 4; ++k) x[k] = finite_number(mv[keys[k]][i], where, id, fmt::format("move_values.{}[{}]", keys[k], i));
        v.push_back(x[0]);
        e.push_back(x[1]);
        er.push_back(x[2]);
        max_value = std::max(max_value, x[0]);
        max_energy = std::max({max_energy, x[1], x[2]});
        block += fmt::format("{} {} {} {}\n", num(x[0]), num(x[1]), num(x[2]), num(x[3]));
      }
    }
    auto r_text = [](double r) { return std::isfinite(r) ? fmt::format("{:.2f}", r) : std::string("undefined"); };
    const double r_value = pearson_r(v, e), r_reverse = pearson_r(e, er);
    plot.data += (g ? "\n\n" : "") +
                 comment(fmt::format("scenario {}: {}; {} runs, {} moves; pooled r(value, E) = {}, r(E(A->B), E(B->A)) = {}", g + 1, labels[g],
                                     groups[g].size(), v.size(), num(r_value), num(r_reverse))) +
                 block;
    left_titles.push_back(fmt::format("{} ({} moves): r = {}", labels[g], v.size(), r_text(r_value)));
    right_titles.push_back(fmt::format("{} ({} moves): r = {}", labels[g], v.size(), r_text(r_reverse)));
  }
  const std::string xlabel = req.method == "ma-proxy" ? "Ma proxy Σ w_i |Δθ_i| (weight × deg)"
                             : req.method == "time"   ? "motion time (s)"
                             : req.method == "rotation" ? "joint rotation Σ |Δθ_i| (deg)"
                                                        : with_unit(req.method, unit);
  const std::string experiment = with.front().value("experiment", std::string());
  const std::size_t key_rows = groups.size();
  plot.width_in = 7.0;
  plot.height_in = 3.1 + 1.25 * 8 / 72 * static_cast<double>(key_rows + 1);
  const ValueAxis xa = value_axis(0, max_value, 5, true), ea = value_axis(0, max_energy, 5, true);
  std::string c = kBaseStyle;
  c += "set border 3 lw 0.6\nch = 1.25 * PICKOPT_FONT_PT / 72.0 / PICKOPT_HEIGHT_IN\n";
  c += fmt::format("key_h = ({} + 1.2) * ch\n", key_rows + 1);
  c += fmt::format("set multiplot title {}{}\n",
                   quote(req.labels.title.empty() ? (experiment.empty() ? std::string("energy predictors") : experiment) : req.labels.title),
                   req.labels.title.empty() ? " noenhanced" : "");
  // Two panels of the same size, each with its key in a strip under it (screen fractions from the print size).
  c += "set lmargin at screen 0.08\nset rmargin at screen 0.47\nset bmargin at screen key_h + 3.2 * ch\nset tmargin at screen 1 - 3.8 * ch\n";
  c += "set key at screen 0.275, 0.004 center bottom vertical maxrows " + std::to_string(key_rows) + " reverse Left samplen 1 spacing 1.0 width -2\n";
  c += "set title 'predictor against the dynamics energy' noenhanced\n";
  c += "set xlabel " + quote(req.labels.xlabel.empty() ? xlabel : req.labels.xlabel) + "\n";
  c += "set ylabel " + quote(req.labels.ylabel.empty() ? "dynamics energy E(A→B) (J)" : req.labels.ylabel) + "\n";
  c += xa.commands("x") + ea.commands("y");
  std::vector<std::string> plots;
  for (std::size_t g = 0; g < groups.size(); ++g)  // key marks larger than the data's
    plots.push_back(fmt::format("keyentry with points pt 7 ps 0.8 lc rgb '{}' title {} noenhanced", colour(g), quote(left_titles[g])));
  for (std::size_t g = 0; g < groups.size(); ++g)
    plots.push_back(fmt::format("$data index {} using 1:2 with points pt 7 ps 0.28 lc rgb '{}' notitle", g, colour(g)));
  c += "plot " + join(plots, ", \\\n     ") + "\n";
  c += "set lmargin at screen 0.58\nset rmargin at screen 0.97\n";
  c += "set key at screen 0.775, 0.004 center bottom vertical maxrows " + std::to_string(key_rows + 1) + " reverse Left samplen 1 spacing 1.0 width -2\n";
  c += "set title 'the same pair both ways (gravity)' noenhanced\nset xlabel 'E(A→B) (J)'\nset ylabel 'E(B→A) (J)'\n";
  c += ea.commands("x") + ea.commands("y");
  plots.clear();
  for (std::size_t g = 0; g < groups.size(); ++g)
    plots.push_back(fmt::format("keyentry with points pt 7 ps 0.8 lc rgb '{}' title {} noenhanced", colour(g), quote(right_titles[g])));
  for (std::size_t g = 0; g < groups.size(); ++g)
    plots.push_back(fmt::format("$data index {} using 2:3 with points pt 7 ps 0.28 lc rgb '{}' notitle", g, colour(g)));
  plots.push_back("x with lines lw 0.8 dt 2 lc rgb '#404040' title 'E(A→B) = E(B→A)'");
  c += "plot " + join(plots, ", \\\n     ") + "\nunset multiplot\n";
  plot.commands = c;
  return plot;
}

// ---- calibration residuals --------------------------------------------------------------------------------------

PlanAngles read_plan_json(const std::string& path) {
  const std::string text = read_text_file(path, "picking plan", "the output of pickopt plan --format json");
  check_nesting_depth(text, path);
  const json j = json::parse(text, nullptr, false);
  const std::string allowed = "the output of pickopt plan --format json";
  if (j.is_discarded() || !j.is_object()) throw InputError({path, 0, ""}, "", "not a JSON object", allowed);
  if (!j.contains("fruits") || !j["fruits"].is_array() || j["fruits"].empty())
    throw InputError({path, 0, "fruits"}, "", "missing or empty", allowed);
  PlanAngles p;
  p.source = path;
  auto text_of = [&](const char* key) { return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string(); };
  p.solver = text_of("solver");
  p.objective = text_of("objective");
  std::size_t dof = 0;
  for (std::size_t i = 0; i < j["fruits"].size(); ++i) {
    const json& f = j["fruits"][i];
    const std::string key = fmt::format("fruits[{}].waypoints_deg", i);
    if (!f.is_object() || !f.contains("waypoints_deg") || !f["waypoints_deg"].is_object()) throw InputError({path, 0, key}, "", "missing", allowed);
    p.fruit_ids.push_back(f.contains("id") && f["id"].is_string() ? f["id"].get<std::string>() : std::to_string(i + 1));
    std::vector<std::vector<double>> wps;
    for (const char* w : {"pre_pick", "pick", "drop_off"}) {
      const json& a = f["waypoints_deg"].contains(w) ? f["waypoints_deg"][w] : json::array();
      if (!a.is_array()) throw InputError({path, 0, key + "." + w}, "", "not an array", allowed);
      if (a.empty()) continue;  // continuous picking: no drop-off
      std::vector<double> q;
      for (const auto& x : a) {
        if (!x.is_number() || !std::isfinite(x.get<double>())) throw InputError({path, 0, key + "." + w}, printable(x.dump(), 40), "not a finite angle", allowed);
        q.push_back(x.get<double>());
      }
      if (dof == 0) dof = q.size();
      if (q.size() != dof || dof > 12)
        throw InputError({path, 0, key + "." + w}, std::to_string(q.size()) + " angles", "every waypoint needs the same joints", std::to_string(dof) + " angles");
      wps.push_back(q);
    }
    if (wps.empty()) throw InputError({path, 0, key}, "", "no waypoint angles", allowed);
    p.waypoints_deg.push_back(wps);
    if (f.contains("segments")) {  // optional: the dynamics model's energy of each move
      const std::string sk = fmt::format("fruits[{}].segments", i);
      const json& a = f["segments"];
      if (!a.is_array() || a.size() > 8) throw InputError({path, 0, sk}, printable(a.dump(), 40), "not a list of at most 8 segments", allowed);
      std::vector<std::pair<std::string, double>> segs;
      for (std::size_t k = 0; k < a.size(); ++k) {
        const std::string at = fmt::format("{}[{}]", sk, k);
        if (!a[k].is_object() || !a[k].contains("kind") || !a[k]["kind"].is_string()) throw InputError({path, 0, at + ".kind"}, "", "missing", allowed);
        const std::string kind = a[k]["kind"].get<std::string>();
        if (kind != "approach" && kind != "pick" && kind != "dwell" && kind != "drop_off")
          throw InputError({path, 0, at + ".kind"}, printable(kind, 40), "unknown segment", "approach, pick, dwell, drop_off");
        if (!a[k].contains("energy_j") || !a[k]["energy_j"].is_number() || !std::isfinite(a[k]["energy_j"].get<double>()))
          throw InputError({path, 0, at + ".energy_j"}, "", "missing or not a finite number", allowed);
        segs.emplace_back(kind, a[k]["energy_j"].get<double>());
      }
      p.segment_energy_j.resize(i);  // fruits before without segments keep none
      p.segment_energy_j.push_back(std::move(segs));
    }
  }
  if (!p.segment_energy_j.empty()) p.segment_energy_j.resize(p.waypoints_deg.size());
  return p;
}

Plot energy_plot(const PlanAngles& plan, const PlotLabels& labels) {
  const bool missing = plan.segment_energy_j.size() != plan.waypoints_deg.size() ||
                       std::any_of(plan.segment_energy_j.begin(), plan.segment_energy_j.end(), [](const auto& s) { return s.empty(); });
  if (missing)
    throw InputError({plan.source, 0, "fruits[0].segments"}, "", "the plan has no energy per move",
                     "a plan of a robot with link inertials (pickopt plan --format json writes fruits[].segments then)");
  const char* kinds[] = {"approach", "pick", "dwell", "drop_off"};
  const char* titles[] = {"approach", "pick (V1 / k)", "dwell", "drop-off"};
  Plot plot;
  plot.data = comment("pickopt plot energy: one row per fruit in picking order: order id approach_j pick_j dwell_j drop_off_j");
  double total = 0, kind_total[4] = {0, 0, 0, 0};
  for (std::size_t f = 0; f < plan.waypoints_deg.size(); ++f) {
    double e[4] = {0, 0, 0, 0};
    for (const auto& [kind, j] : plan.segment_energy_j[f])
      for (int k = 0; k < 4; ++k)
        if (kind == kinds[k]) e[k] += j, kind_total[k] += std::abs(j);
    total += e[0] + e[1] + e[2] + e[3];
    std::string id = plan.fruit_ids[f];  // gnuplot reads a double-quoted column as one string
    std::replace(id.begin(), id.end(), '"', '\'');
    plot.data += fmt::format("{} \"{}\" {} {} {} {}\n", f + 1, id, num(e[0]), num(e[1]), num(e[2]), num(e[3]));
  }
  std::string c = kBaseStyle;
  c += axis_commands(labels,
                     fmt::format("{}{}: {:.0f} J, {} fruits", plan.solver.empty() ? "plan" : plan.solver,
                                 plan.objective.empty() ? "" : " on " + plan.objective, total, plan.waypoints_deg.size()),
                     "picking order (fruit id)", "electrical energy (J)");
  c += "set style data histograms\nset style histogram rowstacked\nset style fill solid 0.85 border lc rgb '#303030'\nset boxwidth 0.75\n";
  c += "set yrange [0:*]\nset key outside top center horizontal Left reverse samplen 1.2 spacing 1.0 width -1\n";
  c += plan.waypoints_deg.size() > 12 ? "set xtics out nomirror rotate by -60 font ',7'\n" : "set xtics out nomirror\n";
  std::vector<std::string> plots;
  for (int k = 0; k < 4; ++k)  // a kind the plan does not have (no dwell, no drop-off) takes no key entry
    if (kind_total[k] > 0 || (k == 3 && plots.empty()))
      plots.push_back(fmt::format("{} using {}{} lc rgb '{}' title '{}'", plots.empty() ? "$data" : "''", k + 3, plots.empty() ? ":xtic(2)" : "",
                                  colour(static_cast<std::size_t>(k)), titles[k]));
  c += "plot " + join(plots, ", \\\n     ") + "\n";
  plot.commands = c;
  return plot;
}

AllocationFigure read_allocation_json(const std::string& path) {
  const std::string text = read_text_file(path, "allocation", "the output of pickopt allocate --format json");
  check_nesting_depth(text, path);
  const json j = json::parse(text, nullptr, false);
  const std::string allowed = "the output of pickopt allocate --format json";
  if (j.is_discarded() || !j.is_object()) throw InputError({path, 0, ""}, "", "not a JSON object", allowed);
  auto need = [&](const json& o, const std::string& key, const std::string& at) -> const json& {
    if (!o.is_object() || !o.contains(key)) throw InputError({path, 0, at}, "", "missing", allowed);
    return o[key];
  };
  auto number = [&](const json& v, const std::string& at) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) throw InputError({path, 0, at}, printable(v.dump(), 40), "not a finite number", allowed);
    return v.get<double>();
  };
  auto xy = [&](const json& v, const std::string& at) {
    if (!v.is_array() || v.size() != 2) throw InputError({path, 0, at}, printable(v.dump(), 40), "not [x, y]", allowed);
    return Eigen::Vector2d(number(v[0], at), number(v[1], at));
  };
  AllocationFigure f;
  f.source = path;
  f.method = need(j, "method", "method").is_string() ? j["method"].get<std::string>() : "";
  f.makespan = number(need(j, "makespan", "makespan"), "makespan");
  f.makespan_unit = j.contains("makespan_unit") && j["makespan_unit"].is_string() ? j["makespan_unit"].get<std::string>() : "";
  f.makespan_unit = f.makespan_unit.substr(0, f.makespan_unit.find(' '));
  f.proven_optimal = j.contains("proven_optimal") && j["proven_optimal"].is_boolean() && j["proven_optimal"].get<bool>();
  f.reach = j.contains("reach") && j["reach"].is_string() ? j["reach"].get<std::string>() : "";
  const json& points = need(j, "fruit_xy_m", "fruit_xy_m");
  if (!points.is_array()) throw InputError({path, 0, "fruit_xy_m"}, "", "not an array", allowed);
  for (std::size_t i = 0; i < points.size(); ++i) f.fruit_xy.push_back(xy(points[i], fmt::format("fruit_xy_m[{}]", i)));
  auto row = [&](const json& v, const std::string& at) {
    if (!v.is_number_integer() || v.get<long long>() < 1 || static_cast<std::size_t>(v.get<long long>()) > f.fruit_xy.size())
      throw InputError({path, 0, at}, printable(v.dump(), 40), "not a fruit row", fmt::format("1 to {}", f.fruit_xy.size()));
    return static_cast<std::size_t>(v.get<long long>() - 1);
  };
  const json& arms = need(j, "arms", "arms");
  if (!arms.is_array() || arms.empty() || arms.size() > 32) throw InputError({path, 0, "arms"}, "", "not a list of 1 to 32 arms", allowed);
  double radius = j.contains("reach_radius_m") && j["reach_radius_m"].is_number() ? j["reach_radius_m"].get<double>() : 0;
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const std::string at = fmt::format("arms[{}]", a);
    AllocationFigure::Arm arm;
    arm.name = arms[a].contains("name") && arms[a]["name"].is_string() ? arms[a]["name"].get<std::string>() : fmt::format("arm {}", a + 1);
    arm.base = xy(need(arms[a], "base_xy_m", at + ".base_xy_m"), at + ".base_xy_m");
    arm.home = xy(need(arms[a], "home_xy_m", at + ".home_xy_m"), at + ".home_xy_m");
    arm.cost = number(need(arms[a], "cost", at + ".cost"), at + ".cost");
    const json& order = need(arms[a], "order", at + ".order");
    if (!order.is_array()) throw InputError({path, 0, at + ".order"}, "", "not an array", allowed);
    for (std::size_t k = 0; k < order.size(); ++k) arm.order.push_back(row(order[k], fmt::format("{}.order[{}]", at, k)));
    arm.reach_radius_m = radius;
    f.arms.push_back(std::move(arm));
  }
  if (j.contains("circle_fit") && j["circle_fit"].is_array())
    for (std::size_t a = 0; a < std::min(j["circle_fit"].size(), f.arms.size()); ++a)
      f.arms[a].reach_radius_m = number(need(j["circle_fit"][a], "outer_radius_m", fmt::format("circle_fit[{}].outer_radius_m", a)),
                                        fmt::format("circle_fit[{}].outer_radius_m", a));
  if (j.contains("unreachable") && j["unreachable"].is_array())
    for (std::size_t k = 0; k < j["unreachable"].size(); ++k) f.unreachable.push_back(row(j["unreachable"][k], fmt::format("unreachable[{}]", k)));
  return f;
}

Plot allocation_plot(const AllocationFigure& fig, const PlotLabels& labels) {
  Plot plot;
  plot.data = comment("pickopt plot allocation (" + fig.source + "): one block per arm: its closed tour x_m y_m fruit_row (home first and last, row 0); "
                      "then the bases x_m y_m reach_radius_m; then the unreachable fruits x_m y_m fruit_row");
  double lo_x = kInf, hi_x = -kInf, lo_y = kInf, hi_y = -kInf;
  auto extend = [&](const Eigen::Vector2d& p, double r) {
    lo_x = std::min(lo_x, p.x() - r), hi_x = std::max(hi_x, p.x() + r), lo_y = std::min(lo_y, p.y() - r), hi_y = std::max(hi_y, p.y() + r);
  };
  for (const auto& arm : fig.arms) {
    plot.data += fmt::format("{} {} 0\n", num(arm.home.x()), num(arm.home.y()));
    for (const auto f : arm.order) plot.data += fmt::format("{} {} {}\n", num(fig.fruit_xy[f].x()), num(fig.fruit_xy[f].y()), f + 1);
    plot.data += fmt::format("{} {} 0\n\n\n", num(arm.home.x()), num(arm.home.y()));
    extend(arm.base, arm.reach_radius_m);
    extend(arm.home, 0);
  }
  for (const auto& arm : fig.arms) plot.data += fmt::format("{} {} {}\n", num(arm.base.x()), num(arm.base.y()), num(arm.reach_radius_m));
  plot.data += "\n\n";
  for (const auto f : fig.unreachable) plot.data += fmt::format("{} {} {}\n", num(fig.fruit_xy[f].x()), num(fig.fruit_xy[f].y()), f + 1);
  if (fig.unreachable.empty()) plot.data += "NaN NaN 0\n";  // keeps the block (gnuplot skips it)
  for (const auto& p : fig.fruit_xy) extend(p, 0);
  const std::size_t m = fig.arms.size();
  const double pad = 0.08 * std::max(hi_x - lo_x, hi_y - lo_y);
  std::string c = kBaseStyle;
  c += axis_commands(labels,
                     fmt::format("allocation {}: makespan {:.3f} {}{}", fig.method, fig.makespan, fig.makespan_unit, fig.proven_optimal ? " (proven)" : ""),
                     "x (m)", "y (m)");
  c += fmt::format("set size ratio -1\nset xrange [{}:{}]\nset yrange [{}:{}]\n", num(lo_x - pad), num(hi_x + pad), num(lo_y - pad), num(hi_y + pad));
  const double tic = nice_step(std::max(hi_x - lo_x, hi_y - lo_y) / 6);
  c += fmt::format("set xtics {}\nset ytics {}\n", num(tic), num(tic));
  c += "set key outside right center vertical Left reverse samplen 1.2 spacing 1.1 width -2\n";
  std::vector<std::string> plots;
  for (std::size_t a = 0; a < m; ++a)  // reach discs, lightly filled, first so the tours lie on top
    if (fig.arms[a].reach_radius_m > 0)
      plots.push_back(fmt::format("$data index {} every ::{}::{} using 1:2:3 with circles lc rgb '{}' fs transparent solid 0.07 border lc rgb '{}' notitle", m,
                                  a, a, colour(a), colour(a)));
  for (std::size_t a = 0; a < m; ++a) {
    plots.push_back(fmt::format("$data index {} using 1:2 with lines lw 0.9 lc rgb '{}' title {}", a, colour(a),
                                quote(fmt::format("{}: {} fruits, {:.2f} {}", fig.arms[a].name, fig.arms[a].order.size(), fig.arms[a].cost, fig.makespan_unit))));
    plots.push_back(fmt::format("$data index {} every ::1 using 1:2 with points pt 7 ps 0.55 lc rgb '{}' notitle", a, colour(a)));
  }
  plots.push_back(fmt::format("$data index {} using 1:2 with points pt 5 ps 0.8 lc rgb '#202020' title 'base'", m));
  if (!fig.unreachable.empty())
    plots.push_back(fmt::format("$data index {} using 1:2 with points pt 2 ps 1.0 lw 1.5 lc rgb '#808080' title 'unreachable'", m + 1));
  c += "plot " + join(plots, ", \\\n     ") + "\n";
  plot.commands = c;
  plot.width_in = 7.0;  // the page width (as routes side by side): the plane at equal scale, the key to its right
  plot.height_in = 2.6;
  return plot;
}

Plot joints_plot(const PlanAngles& plan, const PlotLabels& labels) {
  const std::size_t dof = plan.waypoints_deg.front().front().size();
  Plot plot;
  plot.data = comment("pickopt plot joints: one block per joint: waypoint angle_deg (pre-pick, pick[, drop-off] per fruit)");
  std::vector<std::pair<std::size_t, std::string>> fruit_ticks;  // first waypoint index of each fruit
  for (std::size_t j = 0; j < dof; ++j) {
    plot.data += (j ? "\n\n" : "") + comment(fmt::format("joint {}", j + 1));
    std::size_t k = 0;
    for (std::size_t f = 0; f < plan.waypoints_deg.size(); ++f) {
      if (j == 0) fruit_ticks.push_back({k + 1, plan.fruit_ids[f]});
      for (const auto& q : plan.waypoints_deg[f]) plot.data += fmt::format("{} {}\n", ++k, num(q[j]));
    }
  }
  const std::size_t points = plan.waypoints_deg.size() * plan.waypoints_deg.front().size();
  std::string c = kBaseStyle;
  c += axis_commands(labels, fmt::format("joint angles of {} plan ({} fruits)", plan.solver.empty() ? "the" : plan.solver, plan.waypoints_deg.size()),
                     "picking order (fruit id at its pre-pick point)", "joint angle (deg)");
  std::string tics;
  const std::size_t step = fruit_ticks.size() > 12 ? (fruit_ticks.size() + 11) / 12 : 1;
  for (std::size_t i = 0; i < fruit_ticks.size(); i += step)
    tics += (tics.empty() ? "" : ", ") + quote(fruit_ticks[i].second) + " " + std::to_string(fruit_ticks[i].first);
  c += fmt::format("set xrange [0.5:{}]\nset xtics ({}) out nomirror\nset yrange [-180:180]\nset ytics -180,90,180\n", num(points + 0.5), tics);
  c += "set key outside right top vertical Left reverse samplen 1.5 spacing 1.0\n";
  std::vector<std::string> plots;
  for (std::size_t j = 0; j < dof; ++j)
    plots.push_back(fmt::format("$data index {} using 1:2 with linespoints lw 1.0 pt 7 ps 0.4 lc rgb '{}' title 'J{}'", j, colour(j), j + 1));
  c += "plot " + join(plots, ", \\\n     ") + "\n";
  plot.commands = c;
  return plot;
}

CalibrationRecord read_calibration_json(const std::string& path) {
  const std::string text = read_text_file(path, "calibration result", "the output of pickopt calibrate --format json");
  check_nesting_depth(text, path);
  const json j = json::parse(text, nullptr, false);
  const std::string allowed = "the output of pickopt calibrate --format json";
  if (j.is_discarded() || !j.is_object()) throw InputError({path, 0, ""}, "", "not a JSON object", allowed);
  auto array_of = [&](const char* key, bool required) -> const json* {
    if (!j.contains(key)) {
      if (required) throw InputError({path, 0, key}, "", "missing", allowed);
      return nullptr;
    }
    if (!j[key].is_array()) throw InputError({path, 0, key}, printable(j[key].dump(), 60), "not an array", allowed);
    return &j[key];
  };
  CalibrationRecord rec;
  rec.source = path;
  rec.name = j.contains("method") && j["method"].is_string() ? j["method"].get<std::string>() : fs::path(path).stem().string();
  const json& res = *array_of("residuals_m", true);
  if (res.empty()) throw InputError({path, 0, "residuals_m"}, "[]", "no residuals", allowed);
  for (std::size_t k = 0; k < res.size(); ++k) {
    const double v = finite_number(res[k], {path, 0, "residuals_m"}, std::to_string(k), "residual");
    if (v < 0) throw InputError({path, 0, "residuals_m"}, num(v), "a residual norm is negative", "norms >= 0");
    rec.residual_mm.push_back(1e3 * v);
  }
  const json* inl = array_of("inliers", false);
  for (std::size_t k = 0; k < res.size(); ++k) {
    if (!inl) {
      rec.inlier.push_back(true);
      continue;
    }
    const json* v = k < inl->size() ? &(*inl)[k] : nullptr;  // true/false, or 1/0 as pickopt calibrate writes them
    const bool is_flag = v && (v->is_boolean() || (v->is_number_integer() && (*v == 0 || *v == 1)));
    if (inl->size() != res.size() || !is_flag) throw InputError({path, 0, "inliers"}, "", "not one 1/0 (or true/false) per residual", allowed);
    rec.inlier.push_back(v->is_boolean() ? v->get<bool>() : *v == 1);
  }
  const json* loo = array_of("loo_errors_m", false);
  if (loo && loo->size() != res.size()) throw InputError({path, 0, "loo_errors_m"}, std::to_string(loo->size()), "not one error per residual", allowed);
  for (std::size_t k = 0; k < res.size(); ++k)
    rec.loo_mm.push_back(loo && !(*loo)[k].is_null() ? 1e3 * finite_number((*loo)[k], {path, 0, "loo_errors_m"}, std::to_string(k), "error") : kNaN);
  if (j.contains("rms_m")) rec.rms_mm = 1e3 * finite_number(j["rms_m"], {path, 0, "rms_m"}, "", "rms_m");
  else {
    double ss = 0;
    for (double v : rec.residual_mm) ss += v * v;
    rec.rms_mm = std::sqrt(ss / static_cast<double>(rec.residual_mm.size()));
  }
  return rec;
}

Plot residuals_plot(const std::vector<CalibrationRecord>& in, const ResidualsRequest& req) {
  if (in.empty()) throw InputError({"command line", 0, "FILE"}, "", "no calibration result", "one or more outputs of pickopt calibrate --format json");
  std::vector<CalibrationRecord> records = in;
  const std::size_t n = records.front().residual_mm.size();
  for (const auto& r : records)
    if (r.residual_mm.size() != n)
      throw InputError({r.source, 0, "residuals_m"}, std::to_string(r.residual_mm.size()),
                       fmt::format("{} pairs, but {} has {}", r.residual_mm.size(), records.front().source, n), "calibrations of the same point pairs");
  std::map<std::string, int> seen;
  for (const auto& r : records) ++seen[r.name];
  for (auto& r : records)
    if (seen[r.name] > 1) r.name = fs::path(r.source).stem().string();
  const std::size_t k = records.size();
  const double group = 0.8, width = group / static_cast<double>(k);
  Plot plot;
  plot.data = comment("pickopt plot residuals: one block per calibration: pair x residual_mm loo_mm inlier");
  bool any_outlier = false, any_loo = false;
  for (std::size_t i = 0; i < k; ++i) {
    const auto& r = records[i];
    plot.data += (i ? "\n\n" : "") + comment(fmt::format("calibration {}: {} ({}), rms {} mm", i + 1, r.name, r.source, num(r.rms_mm)));
    for (std::size_t p = 0; p < n; ++p) {
      const double x = static_cast<double>(p + 1) - group / 2 + width * (static_cast<double>(i) + 0.5);
      plot.data += fmt::format("{} {} {} {} {}\n", p + 1, num(x), num(r.residual_mm[p]), num(r.loo_mm[p]), r.inlier[p] ? 1 : 0);
      any_outlier = any_outlier || !r.inlier[p];
      any_loo = any_loo || std::isfinite(r.loo_mm[p]);
    }
  }
  const bool loo = req.leave_one_out && any_loo;
  std::string c = kBaseStyle;
  c += axis_commands(req.labels, fmt::format("residuals of {} point pairs", n), "point pair", "residual norm (mm)");
  c += fmt::format("set xrange [0.4:{}]\nset yrange [0:*]\nset xtics 1,{} out nomirror\nset boxwidth {} absolute\n", num(n + 0.6),
                   n > 30 ? 5 : n > 12 ? 2 : 1, num(width * 0.95));
  // The key under the axes, one column: the calibrations (colours), then what the marks mean; the figure grows with it.
  const std::size_t entries = k + 1 + (any_outlier ? 1 : 0) + (loo ? 1 : 0);
  c += "set style fill solid 0.85 border -1\n";
  c += "set key outside bottom center vertical reverse Left samplen 1.8 spacing 1.0 width -2 title ' '\n";
  std::vector<std::string> plots;
  for (std::size_t i = 0; i < k; ++i)
    plots.push_back(fmt::format("keyentry with boxes lw 0.5 lc rgb '{}' fs solid 0.85 title {} noenhanced", colour(i),
                                quote(fmt::format("{}: rms {:.2f} mm", records[i].name, records[i].rms_mm))));
  plots.push_back("keyentry with lines lw 0.9 dt 2 lc rgb '#000000' title 'rms of the inliers'");
  if (any_outlier) plots.push_back("keyentry with boxes lw 0.5 lc rgb '#000000' fs pattern 4 title 'outlier (hatched)'");
  if (loo) plots.push_back("keyentry with points pt 2 ps 0.9 lc rgb '#000000' title 'leave-one-out error'");
  for (std::size_t i = 0; i < k; ++i) {
    plots.push_back(fmt::format("$data index {} using 2:($5 > 0 ? $3 : NaN) with boxes lw 0.5 lc rgb '{}' fs solid 0.85 notitle", i, colour(i)));
    if (any_outlier)
      plots.push_back(fmt::format("$data index {} using 2:($5 > 0 ? NaN : $3) with boxes lw 0.5 lc rgb '{}' fs pattern 4 notitle", i, colour(i)));
    plots.push_back(fmt::format("{} with lines lw 0.9 dt 2 lc rgb '{}' notitle", num(records[i].rms_mm), colour(i)));
    if (loo) plots.push_back(fmt::format("$data index {} using 2:4 with points pt 2 ps 0.9 lc rgb '#000000' notitle", i));
  }
  plot.width_in = 3.5;
  plot.height_in = 2.25 + 1.25 * 8 / 72 * static_cast<double>(entries);
  c += "plot " + join(plots, ", \\\n     ") + "\n";
  plot.commands = c;
  return plot;
}

}  // namespace pickopt::experiments
