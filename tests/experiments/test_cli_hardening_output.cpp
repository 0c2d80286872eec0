// Issue 8, output: every output-file option refuses a directory, '' or a missing parent before any work (exit 2,
// nothing left behind), writes through an exclusive temporary file (a planted link is not followed, a link at the
// path itself is replaced, not written through), and a failed write to stdout is exit 3 with a message.
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>

#include "pickopt_test.hpp"

namespace pickopt {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test::run_pickopt;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// One command that writes a file through `option`; `args(path)` is its command line, `content` a piece of the file.
struct Writer {
  std::string option;
  std::function<std::vector<std::string>(const std::string&)> args;
  std::string content;
};

class CliOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / ("pickopt_output_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    fruits_ = write("fruits.csv", "id,x,y,z\nA,0.1,0.2,0.6\nB,0.3,0.1,0.6\nC,-0.2,0.25,0.65\nD,0,-0.3,0.6\n");
    pairs_ = write("pairs.csv",
                   "cx,cy,cz,bx,by,bz\n0.1,0.2,1,0.6,0.2,1\n-0.2,0.1,1.1,0.3,0.1,1.1\n0.3,-0.1,0.9,0.8,-0.1,0.9\n"
                   "0,0,1.2,0.5,0,1.2\n-0.1,-0.3,1.05,0.4,-0.3,1.05\n0.25,0.3,0.95,0.75,0.3,0.95\n");
    points_ = write("points.csv", "cx,cy,cz\n0.1,0.1,1\n");
    calibration_ = (dir_ / "camera.yaml").string();
    const auto c = run_pickopt({"calibrate", "--pairs", pairs_, "--out", calibration_});
    ASSERT_EQ(c.exit_code, 0) << c.err;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return (dir_ / name).string();
  }
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) names.insert(fs::relative(e.path(), dir_).string());
    return names;
  }
  std::vector<Writer> writers() const {
    const std::string f = fruits_, p = pairs_, cal = calibration_, pts = points_;
    return {
        {"--tour-out", [f](const std::string& o) {
           return std::vector<std::string>{"solve", "--fruits", f, "--solver", "nearest", "--tour-out", o};
         }, "TOUR_SECTION"},
        {"--rows", [](const std::string& o) { return std::vector<std::string>{"run", "--rows", o}; }, "\"solver\""},
        {"--out", [p](const std::string& o) { return std::vector<std::string>{"calibrate", "--pairs", p, "--out", o}; }, "base_link"},
        {"--out", [cal, pts](const std::string& o) {
           return std::vector<std::string>{"transform", "--calibration", cal, "--points", pts, "--out", o};
         }, "cx,cy,cz,bx,by,bz"},
    };
  }
  fs::path dir_;
  std::string fruits_, pairs_, points_, calibration_;
};

TEST_F(CliOutput, EveryOutputOptionWritesItsFileAndNothingElse) {
  for (const auto& w : writers()) {
    SCOPED_TRACE(w.args("OUT")[0] + " " + w.option);
    const auto before = listing();
    const auto out = dir_ / "result.out";
    const auto r = run_pickopt(w.args(out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(read(out), HasSubstr(w.content));
    auto expected = before;
    expected.insert("result.out");
    EXPECT_EQ(listing(), expected) << "a temporary file was left behind";
    fs::remove(out);
  }
}

TEST_F(CliOutput, BadOutputPathsAreRefusedUpFrontAndLeaveNothing) {
  fs::create_directories(dir_ / "sub");
  const std::vector<std::pair<std::string, std::string>> paths{
      {dir_.string(), "is a directory"},
      {(dir_ / "sub").string() + "/", "names a directory"},
      {"", "empty output path"},
      {(dir_ / "nope" / "x.out").string(), "does not exist"},
      {"no_such_relative_dir/x.out", "does not exist"},
      {(dir_ / "fruits.csv" / "x.out").string(), "not a directory"},
  };
  for (const auto& w : writers())
    for (const auto& [path, problem] : paths) {
      SCOPED_TRACE(w.args("OUT")[0] + " " + w.option + " '" + path + "'");
      const auto before = listing();
      const auto r = run_pickopt(w.args(path));
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_TRUE(test::is_one_error_line(r.err));
      EXPECT_THAT(r.err, HasSubstr("'" + w.option + "'"));
      EXPECT_THAT(r.err, HasSubstr(problem));
      EXPECT_TRUE(r.out.empty());
      EXPECT_EQ(listing(), before) << "something was left behind";
      EXPECT_FALSE(fs::exists("no_such_relative_dir"));
    }
}

TEST_F(CliOutput, APlantedLinkAtTheOldTemporaryNameIsNotFollowed) {
  const auto victim = write("victim.txt", "secret\n");
  for (const auto& w : writers()) {
    SCOPED_TRACE(w.args("OUT")[0] + " " + w.option);
    const auto out = dir_ / "planted.out";
    const auto planted = dir_ / "planted.out.tmp-pickopt";  // the predictable name older versions wrote through
    fs::create_symlink(victim, planted);
    const auto r = run_pickopt(w.args(out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read(victim), "secret\n");
    EXPECT_TRUE(fs::is_symlink(planted));
    EXPECT_THAT(read(out), HasSubstr(w.content));
    fs::remove(planted);
    fs::remove(out);
  }
}

TEST_F(CliOutput, ALinkAtTheOutputPathIsReplacedAndItsTargetKept) {
  const auto victim = write("victim.txt", "secret\n");
  for (const auto& w : writers()) {
    SCOPED_TRACE(w.args("OUT")[0] + " " + w.option);
    const auto out = dir_ / "link.out";
    fs::create_symlink(victim, out);
    const auto r = run_pickopt(w.args(out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read(victim), "secret\n");
    EXPECT_FALSE(fs::is_symlink(out));
    EXPECT_THAT(read(out), HasSubstr(w.content));
    fs::remove(out);
  }
}

TEST_F(CliOutput, AFailedWriteToStdoutIsExit3WithAMessage) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  struct Case {
    std::vector<std::string> args;
    std::string redirect;
    std::string reason;
  };
  const std::vector<Case> cases{
      {{"solvers"}, ">/dev/full", "No space left on device"},
      {{"solvers", "--format", "json"}, ">&-", "Bad file descriptor"},
      {{"solve", "--fruits", fruits_, "--solver", "nearest"}, ">/dev/full", "No space left on device"},
      {{"--help"}, ">/dev/full", "No space left on device"},
      {{"--version"}, ">&-", "Bad file descriptor"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.redirect);
    const auto r = run_pickopt(c.args, c.redirect);
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_TRUE(test::is_one_error_line(r.err));
    EXPECT_THAT(r.err, HasSubstr("pickopt: error: cannot write to standard output: " + c.reason));
  }
}

TEST_F(CliOutput, AClosedStdoutNeverSendsOutputIntoAFileWeWrite) {
  const auto tour = dir_ / "closed.tour";
  const auto r = run_pickopt({"solve", "--fruits", fruits_, "--solver", "nearest", "--tour-out", tour.string()}, ">&-");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot write to standard output"));
  const std::string text = read(tour);
  EXPECT_EQ(text.rfind("NAME", 0), 0u) << text;
  EXPECT_THAT(text, ::testing::Not(HasSubstr("best route")));
}

}  // namespace
}  // namespace pickopt
