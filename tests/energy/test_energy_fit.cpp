// Issue 11, fitting energy-model coefficients (energy/energy_fit.hpp): recovery of known coefficients from noisy
// synthetic runs with standard errors that cover the truth, Huber against an outlier, refusals of under-determined
// fits naming what the runs do determine (Ma et al. 2023's rows: P0 only), and bad runs files.
#include <gmock/gmock.h>

#include <cmath>
#include <functional>
#include <optional>

#include "pickopt/core/rng.hpp"
#include "pickopt/energy/energy_fit.hpp"
#include "pickopt_test.hpp"

namespace pickopt::energy {
namespace {

using ::testing::HasSubstr;

using test::input_error;

const InputError::Where kAt{"command line", 0, "--terms"};
constexpr double kP0 = 50, kMech = 1.3, kCopper = 2.0, kRotation = 3.0;  // W, J/J, ohm, J/rad

std::vector<MeasuredRun> synthetic(std::size_t n, double noise_wh, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<MeasuredRun> runs;
  for (std::size_t i = 0; i < n; ++i) {
    MeasuredRun r;
    r.id = std::to_string(i);
    r.time_s = rng.uniform(30, 300);
    r.mech_positive_j = rng.uniform(100, 3000);
    r.copper_a2s = rng.uniform(50, 800);
    r.rotation_rad = rng.uniform(5, 60);
    const double e = kP0 * r.time_s + kMech * r.mech_positive_j + kCopper * r.copper_a2s + kRotation * r.rotation_rad;
    // uniform noise of standard deviation noise_wh (sqrt(12) width)
    r.measured_wh = e / 3600 + noise_wh * std::sqrt(12.0) * (rng.uniform() - 0.5);
    runs.push_back(r);
  }
  return runs;
}

TEST(EnergyFit, RecoversKnownCoefficientsFromNoisyRunsWithinTheirStandardErrors) {
  const auto runs = synthetic(40, 0.002, 7);
  const EnergyFit f = fit_energy(runs, {}, kAt);
  ASSERT_EQ(f.coefficients.size(), 4u);
  const double truth[] = {kP0, kMech, kCopper, kRotation};
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& c = f.coefficients[k];
    ASSERT_TRUE(c.std_error.has_value()) << c.term;
    EXPECT_GT(*c.std_error, 0) << c.term;
    EXPECT_LT(std::abs(c.value - truth[k]), 4 * *c.std_error) << c.term << " " << c.value << " +- " << *c.std_error;
    EXPECT_LT(*c.std_error, 0.05 * truth[k]) << c.term;  // 40 runs pin every coefficient to a few percent
  }
  EXPECT_NEAR(f.rms_residual_wh, 0.002, 0.001);
  // noise-free: exact to the solver's tolerance
  const EnergyFit exact = fit_energy(synthetic(8, 0, 3), {}, kAt);
  EXPECT_NEAR(exact.coefficients[0].value, kP0, 1e-6);
  EXPECT_NEAR(exact.coefficients[3].value, kRotation, 1e-4);
}

TEST(EnergyFit, HuberResistsAnOutlierThatPullsLeastSquares) {
  auto runs = synthetic(30, 0.001, 11);
  runs[4].measured_wh += 2.0;  // a meter glitch
  EnergyFitOptions ls, huber;
  huber.huber_wh = 0.01;
  const double e_ls = std::abs(fit_energy(runs, ls, kAt).coefficients[0].value - kP0);
  const double e_huber = std::abs(fit_energy(runs, huber, kAt).coefficients[0].value - kP0);
  EXPECT_LT(e_huber, 0.2 * e_ls) << e_huber << " vs " << e_ls;
}

TEST(EnergyFit, UnderDeterminedFitsAreRefusedNamingWhatTheRunsDetermine) {
  // two runs for four coefficients
  const auto few = input_error([&] { fit_energy(synthetic(2, 0, 1), {}, kAt); });
  ASSERT_TRUE(few.has_value());
  EXPECT_THAT(few->what(), HasSubstr("2 run(s) for 4 coefficients"));
  // rotation proportional to time in every run: p0 and rotation cannot be told apart; mech and copper can
  auto runs = synthetic(10, 0, 2);
  for (auto& r : runs) r.rotation_rad = 0.25 * r.time_s;
  const auto prop = input_error([&] { fit_energy(runs, {}, kAt); });
  ASSERT_TRUE(prop.has_value());
  EXPECT_THAT(prop->what(), HasSubstr("p0, rotation are proportional"));
  EXPECT_THAT(prop->allowed(), HasSubstr("terms mech, copper"));
  // Ma et al. 2023's rows (time and energy only) determine P0 (and an offset), nothing else
  const auto ma = read_measured_runs(std::string(PICKOPT_SOURCE_DIR) + "/energy/data/ma2023_table7_8.csv");
  ASSERT_EQ(ma.size(), 6u);
  const auto missing = input_error([&] { fit_energy(ma, {}, kAt); });
  ASSERT_TRUE(missing.has_value());
  EXPECT_THAT(missing->allowed(), HasSubstr("determine P0 and a fixed offset, nothing else"));
  EnergyFitOptions p0;
  p0.terms = {"p0", "offset"};
  const EnergyFit f = fit_energy(ma, p0, kAt);
  EXPECT_GT(f.coefficients[0].value, 40);  // about 46-49 W
  EXPECT_LT(f.coefficients[0].value, 55);
  ASSERT_TRUE(f.coefficients[0].std_error.has_value());
  const auto unknown = input_error([&] { fit_energy(ma, {{"p0", "ofset"}}, kAt); });
  ASSERT_TRUE(unknown.has_value());
  EXPECT_THAT(unknown->what(), HasSubstr("did you mean 'offset'"));
}

TEST(EnergyFit, BadRunsFilesNameTheLineAndColumn) {
  struct Case {
    std::string text;
    int line;
    std::string key, piece;
  };
  const std::vector<Case> cases{
      {"id,measured_wh,time\n1,1,1\n", 1, "time", "did you mean 'time_s'"},
      {"id,measured_wh\n1,1\n", 1, "time_s", "missing column"},
      {"id,measured_wh,time_s\n1,-1,10\n", 2, "measured_wh", "out of range"},
      {"id,measured_wh,time_s\n1,1,0\n", 2, "time_s", "takes some time"},
      {"id,measured_wh,time_s\n1,1\n", 2, "", "2 cells, the header has 3"},
      {"id,measured_wh,time_s,rotation_rad\n1,1,10,abc\n", 2, "rotation_rad", ""},
      {"id,measured_wh,time_s\n", 0, "", "no runs"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const auto e = input_error([&] { parse_measured_runs(c.text, "runs.csv"); });
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->where().file, "runs.csv");
    EXPECT_EQ(e->where().line, c.line);
    EXPECT_EQ(e->where().key, c.key);
    EXPECT_THAT(e->what(), HasSubstr(c.piece));
  }
}

TEST(EnergyFit, ACurrentLogIsIntegratedByTheTrapezoidRuleAndBadLogsNameTheLine) {
  // sum i^2: 1, 5, 0 at t = 0, 1, 2: (1 + 5) / 2 + (5 + 0) / 2 = 5.5 A^2 s
  EXPECT_NEAR(current_log_a2s("# amps\nt_s,i1,i2\n0,1,0\n1,1,2\n2,0,0\n", "log.csv"), 5.5, 1e-12);
  EXPECT_NEAR(current_log_a2s("t_s,i1\n0.5,-2\n1.0,-2\n", "log.csv"), 2.0, 1e-12);  // the sign of a current does not matter
  const auto back = input_error([] { current_log_a2s("t_s,i1\n0,1\n1,1\n0.5,1\n", "log.csv"); });
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->where().line, 4);
  EXPECT_EQ(back->where().key, "t_s");
  EXPECT_TRUE(input_error([] { current_log_a2s("t_s,i1\n0,1\n", "log.csv"); }).has_value());      // one sample
  EXPECT_TRUE(input_error([] { current_log_a2s("time,i1\n0,1\n1,2\n", "log.csv"); }).has_value());  // not t_s
  const auto cell = input_error([] { current_log_a2s("t_s,i1,i2\n0,1,x\n1,1,2\n", "log.csv"); });
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ(cell->where().key, "i2");
}

class EnergyFitFiles : public test::TempDirTest {
 protected:
  EnergyFitFiles() : TempDirTest("pickopt_energy_fit") {}
};

TEST_F(EnergyFitFiles, ARunsCurrentLogGivesItsCopperQuantityAndCannotBeGivenWithIt) {
  write("run1.csv", "t_s,i1\n0,2\n3,2\n");  // 4 A^2 for 3 s: 12 A^2 s
  const auto runs = read_measured_runs(write("runs.csv", "id,measured_wh,time_s,currents\na,0.5,3,run1.csv\nb,0.4,2,\n"));
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_NEAR(runs[0].copper_a2s, 12, 1e-12);
  EXPECT_TRUE(std::isnan(runs[1].copper_a2s));  // no log: unknown
  const auto both = input_error([&] { read_measured_runs(write("both.csv", "id,measured_wh,time_s,copper_a2s,currents\na,0.5,3,7,run1.csv\n")); });
  ASSERT_TRUE(both.has_value());
  EXPECT_EQ(both->where().key, "copper_a2s");
  const auto missing = input_error([&] { read_measured_runs(write("missing.csv", "id,measured_wh,time_s,currents\na,0.5,3,none.csv\n")); });
  ASSERT_TRUE(missing.has_value());
  EXPECT_EQ(missing->where().key, "currents");
  EXPECT_EQ(missing->where().line, 2);
}

}  // namespace
}  // namespace pickopt::energy
