// Issue 8 classes at the core level: one numeric parser (overflow, sign, NaN), echoed input made printable,
// BOM stripped by the one text reader, bounded nesting, guarded YAML, safe output files, size refusals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/file_output.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/tsplib.hpp"
#include "pickopt/core/yaml_input.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const InputError::Where kAt{"test", 3, "k"};

template <class F>
InputError input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError({}, "", "");
}

struct NumberCase {
  const char* text;
  const char* problem;  // substring of the message; "" = accepted
};

TEST(NumericParsing, IntegersAreRangeCheckedNeverWrapped) {
  const NumberCase cases[] = {{"42", ""},           {" 7 ", ""},           {"+3", ""},
                              {"-5", "negative"},   {"1e3", "not an integer"}, {"3.0", "not an integer"},
                              {"", "not an integer"}, {"12abc", "not an integer"},
                              {"99999999999999999999999", "out of range"}, {"18446744073709551616", "out of range"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    if (*c.problem == 0) {
      EXPECT_NO_THROW(parse_unsigned(c.text, kAt, 0));
    } else {
      const InputError e = input_error([&] { parse_unsigned(c.text, kAt, 0); });
      EXPECT_THAT(e.what(), HasSubstr(c.problem));
      EXPECT_EQ(e.where().key, "k");
    }
  }
  EXPECT_EQ(parse_unsigned("18446744073709551615", kAt, 0), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(parse_integer("-5", kAt, -10, 10), -5);
  const InputError e = input_error([] { parse_integer("0", kAt, 1, std::numeric_limits<long long>::max()); });
  EXPECT_EQ(e.allowed(), "an integer >= 1");  // readable, never 9223372036854775807 or 1.797e308
  EXPECT_EQ(input_error([] { parse_unsigned("10001", kAt, 1, 10000); }).allowed(), "an integer [1, 10000]");
}

TEST(NumericParsing, RealsRefuseNanAndInfUnlessAllowed) {
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-Infinity", "1e400", "0x10", "1,5", "two"}) {
    SCOPED_TRACE(bad);
    const InputError e = input_error([&] { parse_real(bad, kAt, 0, 100); });
    EXPECT_THAT(e.allowed(), HasSubstr("finite"));
  }
  EXPECT_EQ(parse_real("inf", kAt, 0, std::numeric_limits<double>::infinity(), true), std::numeric_limits<double>::infinity());
  EXPECT_THROW(parse_real("nan", kAt, -1e9, 1e9, true), InputError);  // NaN is never a value
  EXPECT_DOUBLE_EQ(parse_real(" 2.5e-1 ", kAt, 0, 1), 0.25);
  const InputError e = input_error([] { parse_real("-3", kAt, 0, std::numeric_limits<double>::infinity()); });
  EXPECT_THAT(e.what(), HasSubstr("out of range"));
  EXPECT_EQ(e.allowed(), "a finite number >= 0");
  EXPECT_THROW(parse_bool("maybe", kAt), InputError);
  EXPECT_TRUE(parse_bool("true", kAt));
  EXPECT_FALSE(parse_bool("false", kAt));
}

struct Opts {
  double x = 1;
  int k = 2;
};

TEST(NumericParsing, OptionTablesUseTheSamePath) {
  OptionTable<Opts> t;
  t.real("x", &Opts::x, t.open(0), t.closed(1), "a fraction").integer("k", &Opts::k, 1, 100, "a count");
  Opts o;
  for (const char* bad : {"x=nan", "x=inf", "k=99999999999999999999", "k=-1", "k=2.5"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(t.apply(o, {parse_setting(bad, {"command line", 0, "--set"})}), InputError);
  }
  const InputError e = input_error([&] { t.apply(o, {parse_setting("kk=3", {"command line", 0, "--set"})}); });
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'k'?"));
}

TEST(EchoedInput, ControlCharactersAreEscapedAndLongValuesCut) {
  EXPECT_EQ(printable("a\x1b]0;pwned\x07z"), "a\\x1B]0;pwned\\x07z");
  EXPECT_EQ(printable("tab\there\nnext"), "tab\\there\\nnext");
  EXPECT_EQ(printable("caf\xC3\xA9"), "caf\xC3\xA9");            // valid UTF-8 stays readable
  EXPECT_EQ(printable("\xEF\xBB\xBFid"), "\\xEF\\xBB\\xBFid");   // an invisible BOM is shown
  EXPECT_EQ(printable("\xC2\x9B" "31m"), "\\xC2\\x9B31m");        // C1 CSI drives terminals too
  EXPECT_EQ(printable("\xff\xfe"), "\\xFF\\xFE");
  const std::string huge(10'000'000, 'x');
  const std::string cut = printable(huge, kMaxEchoedBytes);
  EXPECT_LT(cut.size(), 200u);
  EXPECT_THAT(cut, HasSubstr("(10000000 bytes)"));
  const InputError e({"f.tsp\x1b", 2, "KEY\x1b[2J"}, std::string("v\x1b") + huge, "bad", "ok");
  const std::string msg = e.what();
  EXPECT_EQ(msg.find('\x1b'), std::string::npos);
  EXPECT_LT(msg.size(), 400u);
}

class FileIo : public test::TempDirTest {
 protected:
  FileIo() : TempDirTest("pickopt_fileio") {}
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

TEST_F(FileIo, TheOneTextReaderStripsTheBom) {
  const std::string p = write("bom.csv", "\xEF\xBB\xBFid,x,y,z\n1,0.1,0.2,0.3\n");
  EXPECT_EQ(read_text_file(p, "CSV", "a CSV"), "id,x,y,z\n1,0.1,0.2,0.3\n");
  const std::string t = write("bom.tsp", "\xEF\xBB\xBFNAME : t\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n"
                                         "NODE_COORD_SECTION\n1 0 0\n2 3 0\n3 0 4\nEOF\n");
  EXPECT_EQ(read_tsplib(t).dimension, 3u);
  const InputError e = input_error([&] { read_text_file(dir_.string(), "CSV", "a CSV"); });
  EXPECT_THAT(e.what(), HasSubstr("is a directory"));
}

TEST_F(FileIo, OutputPathsAreCheckedUpFront) {
  const InputError::Where w{"command line", 0, "--out"};
  EXPECT_THAT(input_error([&] { check_output_path("", w); }).what(), HasSubstr("empty output path"));
  EXPECT_THAT(input_error([&] { check_output_path(dir_.string(), w); }).what(), HasSubstr("is a directory"));
  EXPECT_THAT(input_error([&] { check_output_path(path("sub/"), w); }).what(), HasSubstr("directory"));
  EXPECT_THAT(input_error([&] { check_output_path(path("missing/out.csv"), w); }).what(), HasSubstr("does not exist"));
  write("file", "x");
  EXPECT_THAT(input_error([&] { check_output_path(path("file/out.csv"), w); }).what(), HasSubstr("not a directory"));
  EXPECT_THROW(write_file_atomically(dir_.string(), "x", w), InputError);
  EXPECT_EQ(entries(), std::vector<std::string>{"file"});  // nothing left behind
}

TEST_F(FileIo, AtomicWriteNeverFollowsPlantedLinks) {
  const std::string victim = write("victim", "precious");
  const std::string out = path("out.txt");
  // the old predictable temporary name, planted as a link to the victim
  std::filesystem::create_symlink(victim, out + ".tmp-pickopt");
  write_file_atomically(out, "result\n", {"command line", 0, "--out"});
  std::ifstream v(victim);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(v), {}), "precious");
  std::ifstream o(out);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(o), {}), "result\n");
  // a link at the output path itself is replaced, not written through
  const std::string linked = path("linked.txt");
  std::filesystem::create_symlink(victim, linked);
  write_file_atomically(linked, "new\n", {"command line", 0, "--out"});
  EXPECT_FALSE(std::filesystem::is_symlink(linked));
  std::ifstream v2(victim);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(v2), {}), "precious");
  EXPECT_EQ(entries(), (std::vector<std::string>{"linked.txt", "out.txt", "out.txt.tmp-pickopt", "victim"}));
}

TEST_F(FileIo, AFailedWriteLeavesNoTemporaryFile) {
  // a file-size limit makes write() fail with EFBIG half-way, as a full disk would
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    write_file_atomically(path("big.txt"), std::string(1 << 20, 'x'), {"command line", 0, "--out"});
  } catch (const InfeasibleError& e) {
    threw = true;
    EXPECT_THAT(e.what(), HasSubstr("big.txt"));
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_TRUE(threw);
  EXPECT_TRUE(entries().empty());
}

TEST(NestingDepth, DeepBracketsAreRefusedBeforeAnyParser) {
  const std::string deep = std::string(53'000, '[') + std::string(53'000, ']');
  const InputError e = input_error([&] { check_nesting_depth(deep, "poses.json"); });
  EXPECT_THAT(e.what(), HasSubstr("nested too deeply"));
  EXPECT_NO_THROW(check_nesting_depth(R"({"a": [[1, 2], {"b": "[[[[[[[[[[[["}]})", "ok.json", 4));
}

TEST(YamlGuards, HostileDocumentsAreInputErrors) {
  struct Case {
    std::string text;
    const char* problem;
  };
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  char prev = 'a';
  for (char c = 'b'; c <= 'k'; ++c, ++prev)
    bomb += std::string(1, c) + ": &" + c + " [*" + prev + ", *" + prev + ", *" + prev + ", *" + prev + ", *" + prev +
            ", *" + prev + ", *" + prev + ", *" + prev + ", *" + prev + ", *" + prev + "]\n";
  std::string block;
  for (int i = 0; i < 300; ++i) block += "- ";  // block nesting has no brackets: the tree walk refuses it
  block += "x\n";
  std::string deeper;
  for (int i = 0; i < 5000; ++i) deeper += "- ";  // beyond yaml-cpp's own depth guard
  deeper += "x\n";
  const Case cases[] = {
      {"name: a\nseed: 1\nname: b\n", "key given twice"},
      {"? [a, b]\n: 1\n", "mapping key must be a plain value"},
      {std::string(100'000, '[') + std::string(100'000, ']'), "nested too deeply"},
      {block, "nested too deeply"},
      {deeper, "nested too deeply"},
      {bomb, "too many nodes"},
      {"a: [1, 2\n", "YAML syntax error"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.problem);
    try {
      load_yaml(c.text, "d.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(to_lower(e.what()), HasSubstr(to_lower(c.problem)));
      EXPECT_THAT(e.what(), HasSubstr("d.yaml"));
    }
  }
  const YamlReader r{"d.yaml"};
  const YAML::Node doc = load_yaml("a: {b: 1}\nc: [1]\nd: maybe\ne: -3\n", "d.yaml");
  EXPECT_THAT(input_error([&] { r.text(doc["a"], "a"); }).what(), HasSubstr("got a mapping"));
  EXPECT_THAT(input_error([&] { r.text(doc["c"], "c"); }).what(), HasSubstr("got a list"));
  EXPECT_THAT(input_error([&] { r.boolean(doc["d"], "d"); }).what(), HasSubstr("d.yaml:3: key 'd'"));
  EXPECT_THAT(input_error([&] { r.real(doc["e"], "e", 0); }).what(), HasSubstr("out of range"));
  EXPECT_THAT(input_error([&] { r.only(load_yaml("alpah: 1\n", "d.yaml"), {"alpha", "beta"}, ""); }).what(),
              HasSubstr("did you mean 'alpha'?"));
}

TEST(SizeRefusals, CountsAreCheckedBeforeAllocating) {
  // 160 bytes announcing a 20000-node explicit matrix with 3 weights: refused without allocating 3 GB
  const std::string tiny = "NAME : big\nTYPE : TSP\nDIMENSION : 20000\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
                           "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 1 2\nEOF\n";
  const InputError e = input_error([&] { parse_tsplib(tiny, "big.tsp"); });
  EXPECT_THAT(e.what(), HasSubstr("big.tsp"));
  EXPECT_THAT(e.what(), HasSubstr("too"));
  const std::string huge = "NAME : huge\nTYPE : TSP\nDIMENSION : 9000000\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\nEOF\n";
  const InputError h = input_error([&] { parse_tsplib(huge, "huge.tsp"); });
  EXPECT_EQ(h.where().line, 3);
  EXPECT_THAT(h.what(), HasSubstr("too many nodes"));
  // found by the TSPLIB fuzzer: coordinates so large that distances are infinite (EUC) or NaN (GEO)
  for (const char* type : {"EUC_2D", "GEO"}) {
    SCOPED_TRACE(type);
    const std::string far = std::string("NAME : far\nTYPE : TSP\nDIMENSION : 2\nEDGE_WEIGHT_TYPE : ") + type +
                            "\nNODE_COORD_SECTION\n1 -1e200 0\n2 4 1e308\nEOF\n";
    const InputError f = input_error([&] { parse_tsplib(far, "far.tsp"); });
    EXPECT_EQ(f.where().line, 6);
    EXPECT_THAT(f.what(), HasSubstr("too large"));
  }
  EXPECT_THROW(check_problem_size(max_problem_nodes() + 1, kAt), InputError);
  EXPECT_NO_THROW(check_problem_size(1000, kAt));
  EXPECT_THROW(generate_fruits_disc(100'000'000'000ull, 0.8, 0.6, 1), InputError);
}

TEST_F(FileIo, AUrdfWithAKinematicLoopIsRefusedNotAHang) {
  // found by the URDF fuzzer: the walk from the tip to the base went round the loop forever
  const std::string urdf = write("cycle.urdf", R"(<robot name="cycle">
  <link name="base_link"/><link name="tool0"/><link name="x"/>
  <joint name="a" type="revolute"><parent link="x"/><child link="tool0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="b" type="revolute"><parent link="tool0"/><child link="x"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)");
  try {
    load_urdf_chain(urdf, "base_link", "tool0");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::AnyOf(HasSubstr("kinematic loop"), HasSubstr("URDF parse error"), HasSubstr("not a descendant")));
  }
}

TEST_F(FileIo, AUrdfWithMalformedUtf8IsRefusedBeforeTheXmlParser) {
  // found by the URDF fuzzer: TinyXML 2.6 read past its buffer on lone UTF-8 lead bytes (ASan heap-buffer-overflow)
  const std::string urdf = write("bad.urdf", "<robot name=\"r\">\n<link name=\"base_link\"/>\n<!-- \xCE\xCE\xCE -->\n</robot>\n");
  const InputError e = input_error([&] { load_urdf_chain(urdf, "base_link", "tool0"); });
  EXPECT_EQ(e.where().line, 3);
  EXPECT_THAT(e.what(), HasSubstr("not valid UTF-8"));
  EXPECT_EQ(invalid_utf8_offset("caf\xC3\xA9 ok"), std::string_view::npos);
  EXPECT_EQ(invalid_utf8_offset("ab\xCE\n"), 2u);
  EXPECT_EQ(invalid_utf8_offset(std::string_view("a\0b", 3)), 1u);
}

TEST(Plausibility, FruitFilesInMillimetresAreWarned) {
  const auto mm = parse_fruits_csv("id,x,y,z\n1,450,100,350\n2,400,-150,300\n3,500,50,450\n", "mm.csv");
  const auto w = fruit_plausibility_warnings(mm, "mm.csv");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("millimetres"));
  const auto mixed = parse_fruits_csv("id,x,y,z\n1,0.45,0.1,0.35\n2,400,-150,300\n3,0.5,0.05,0.45\n", "mixed.csv");
  const auto w2 = fruit_plausibility_warnings(mixed, "mixed.csv");
  ASSERT_EQ(w2.size(), 1u);
  EXPECT_THAT(w2[0], HasSubstr("id 2"));
  const auto metres = parse_fruits_csv("id,x,y,z\n1,0.45,0.1,0.35\n2,0.4,-0.15,0.3\n3,0.5,0.05,0.45\n", "m.csv");
  EXPECT_TRUE(fruit_plausibility_warnings(metres, "m.csv").empty());
}

}  // namespace
}  // namespace pickopt
