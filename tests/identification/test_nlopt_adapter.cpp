/// The one NLopt adapter (nloptMinimise): options reach NLopt, the outcome names its result,
/// an objective's exception comes back as it was.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "motomu/identification/nlopt_adapter.hpp"

namespace motomu::identification {
namespace {

/// f(x) = (x0 - 0.3)^2 + 2 (x1 + 0.2)^2 and its gradient.
double bowl(const std::vector<double>& x, std::vector<double>& g) {
  if (!g.empty()) {
    g[0] = 2.0 * (x[0] - 0.3);
    g[1] = 4.0 * (x[1] + 0.2);
  }
  return (x[0] - 0.3) * (x[0] - 0.3) + 2.0 * (x[1] + 0.2) * (x[1] + 0.2);
}

NloptOptions boxOptions(NloptAlgorithm a) {
  NloptOptions o;
  o.algorithm = a;
  o.lower = {-1.0, -1.0};
  o.upper = {1.0, 1.0};
  o.x_tolerance_rel = 1e-10;
  o.max_evaluations = 2000;
  return o;
}

TEST(NloptAdapter, FindsTheMinimumWithAndWithoutGradient) {
  for (NloptAlgorithm a : {NloptAlgorithm::kLnBobyqa, NloptAlgorithm::kLnSbplx,
                           NloptAlgorithm::kLdLbfgs, NloptAlgorithm::kLdSlsqp}) {
    std::vector<double> x = {0.9, 0.9};
    const NloptOutcome o = nloptMinimise(boxOptions(a), bowl, x);
    EXPECT_TRUE(o.message.empty()) << o.message;
    EXPECT_NEAR(x[0], 0.3, 1e-5) << o.result;
    EXPECT_NEAR(x[1], -0.2, 1e-5) << o.result;
    EXPECT_NEAR(o.value, 0.0, 1e-9);
  }
}

TEST(NloptAdapter, KeepsToTheBoundsAndTheEvaluationBudget) {
  NloptOptions o = boxOptions(NloptAlgorithm::kLnSbplx);
  o.lower = {0.5, -1.0};  // the minimum x0 = 0.3 lies outside
  int calls = 0;
  std::vector<double> x = {0.9, 0.9};
  nloptMinimise(
      o,
      [&calls](const std::vector<double>& v, std::vector<double>& g) {
        ++calls;
        return bowl(v, g);
      },
      x);
  EXPECT_NEAR(x[0], 0.5, 1e-6);
  o.max_evaluations = 7;
  calls = 0;
  x = {0.9, 0.9};
  const NloptOutcome capped = nloptMinimise(
      o,
      [&calls](const std::vector<double>& v, std::vector<double>& g) {
        ++calls;
        return bowl(v, g);
      },
      x);
  EXPECT_EQ(capped.result, "MAXEVAL_REACHED");
  EXPECT_EQ(calls, 7);
}

TEST(NloptAdapter, TheSeedMakesARandomSearchRepeatable) {
  NloptOptions o = boxOptions(NloptAlgorithm::kGnCrs2Lm);
  o.max_evaluations = 150;
  o.seed = 5;
  std::vector<double> a = {0.0, 0.0}, b = {0.0, 0.0};
  const NloptOutcome first = nloptMinimise(o, bowl, a);
  const NloptOutcome second = nloptMinimise(o, bowl, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(first.value, second.value);
}

TEST(NloptAdapter, AMultiStartSearchRunsItsLocalOptimiser) {
  NloptOptions o = boxOptions(NloptAlgorithm::kGMlslLds);
  o.x_tolerance_rel = 0.0;
  o.max_evaluations = 300;
  o.seed = 1;
  o.local = NloptLocalOptions{NloptAlgorithm::kLdLbfgs, 1e-8, 100};
  std::vector<double> x = {0.5, 0.5};
  const NloptOutcome out = nloptMinimise(o, bowl, x);
  EXPECT_EQ(out.result, "MAXEVAL_REACHED");
  EXPECT_NEAR(out.value, 0.0, 1e-10);
}

TEST(NloptAdapter, AnObjectivesExceptionComesBackAsItWas) {
  std::vector<double> x = {0.9, 0.9};
  try {
    nloptMinimise(
        boxOptions(NloptAlgorithm::kLnBobyqa),
        [](const std::vector<double>&, std::vector<double>&) -> double {
          throw std::domain_error("the evaluation failed");
        },
        x);
    FAIL() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_STREQ(e.what(), "the evaluation failed");
  }
}

TEST(NloptAdapter, NloptsOwnErrorIsAnOutcomeNotAnException) {
  NloptOptions o = boxOptions(NloptAlgorithm::kLnBobyqa);
  o.lower = {2.0, -1.0};  // above the upper bound: NLopt refuses the arguments
  std::vector<double> x = {0.9, 0.9};
  const NloptOutcome out = nloptMinimise(o, bowl, x);
  EXPECT_EQ(out.result, "FAILURE");
  EXPECT_FALSE(out.message.empty());
  o.lower = {-1.0};
  EXPECT_THROW(nloptMinimise(o, bowl, x), std::invalid_argument);
}

}  // namespace
}  // namespace motomu::identification
