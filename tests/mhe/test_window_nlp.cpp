/// @file test_window_nlp.cpp
/// The MHE window NLP on the motorcycle model: gradient, Gauss-Newton and exact Hessian
/// against finite differences (the solver path itself uses none), sparsity, Jet2 arithmetic.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "default_model.hpp"
#include "derivative_check.hpp"
#include "motomu/core/config.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/mhe/motorcycle_model.hpp"
#include "motomu/mhe/window_nlp.hpp"

namespace motomu::mhe {
namespace {

using test_support::perWheelModel;

/// Three intervals of ten 1 kHz samples with a braking and a driving torque and noisy
/// measurements around a trajectory at about 20 m/s.
template <bool RW>
std::vector<MheInterval> makeIntervals(const MotorcycleMheModel<RW>& model, int missing_every) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  std::vector<MheInterval> out;
  int j = 0;
  for (int k = 0; k < 3; ++k) {
    std::vector<MheSample> s(10);
    for (MheSample& m : s) {
      m.h = 1e-3;
      m.t1 = -150.0 - 40.0 * k;
      m.t2 = 60.0 + 30.0 * k;
      m.ax = -2.0 + 0.3 * n01(rng);
      m.omega1 = 20.0 / 0.294 * (1.0 - 0.03) + 0.3 * n01(rng);
      m.omega2 = 20.0 / 0.299 * (1.0 + 0.01) + 0.3 * n01(rng);
      if (missing_every > 0 && (++j % missing_every) == 0) m.omega1 = std::nan("");
    }
    out.push_back(model.makeInterval(s, 20.0, 0.0));
  }
  return out;
}

template <bool RW>
Eigen::VectorXd startPoint(int n_nodes) {
  constexpr int NX = MotorcycleMheModel<RW>::kStates;
  Eigen::VectorXd z(n_nodes * NX + (RW ? 0 : 1));
  for (int k = 0; k < n_nodes; ++k) {
    z(k * NX + 0) = 20.0 - 0.02 * k;
    z(k * NX + 1) = 20.0 / 0.294 * (1.0 - 0.025 - 0.003 * k);
    z(k * NX + 2) = 20.0 / 0.299 * (1.0 + 0.012);
    if (RW) z(k * NX + 3) = 0.9 + 0.01 * k;
  }
  if (!RW) z(z.size() - 1) = 0.9;
  return z;
}

template <bool RW>
struct Fixture {
  using Model = MotorcycleMheModel<RW>;
  using Nlp = WindowNlp<Model>;
  static constexpr int NA = Nlp::NA;
  Model model{perWheelModel(), MotorcycleModelSettings{}};
  std::vector<MheInterval> intervals;
  std::vector<const MheInterval*> ptrs;
  typename Nlp::VecA mean;
  typename Nlp::MatA weight;

  explicit Fixture(int missing_every = 0) {
    intervals = makeIntervals(model, missing_every);
    for (const MheInterval& d : intervals) ptrs.push_back(&d);
    mean.setZero();
    mean(0) = 20.1, mean(1) = 66.0, mean(2) = 67.5, mean(3) = 1.0;
    weight = Nlp::MatA::Identity();
    weight(0, 0) = 2.0, weight(3, 3) = 1.0 / 0.3, weight(1, 0) = 0.3;
  }
  Nlp make(HessianMode mode, double huber = 0.0) {
    return Nlp(model, ptrs, mean, weight, RobustLoss{huber}, mode);
  }
};

Eigen::VectorXd fdGradient(Nlp& nlp, const Eigen::VectorXd& z) {
  const auto objective = [&](const Eigen::VectorXd& v) {
    double f = 0.0;
    nlp.objective(v.data(), true, &f);
    return Eigen::VectorXd::Constant(1, f);
  };
  return test::centralDifferences(objective, z).row(0).transpose();
}

template <class N>
Eigen::MatrixXd fdHessian(N& nlp, const Eigen::VectorXd& z) {
  const auto gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g(v.size());
    nlp.gradient(v.data(), true, g.data());
    return g;
  };
  const Eigen::MatrixXd h = test::centralDifferences(gradient, z, 1e-5);
  return 0.5 * (h + h.transpose());
}

template <class N>
Eigen::MatrixXd fdResidualJacobian(N& nlp, const Eigen::VectorXd& z) {
  return test::centralDifferences([&](const Eigen::VectorXd& v) { return nlp.residualVector(v); },
                                  z);
}

double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

template <bool RW>
void checkDerivatives(int missing_every) {
  Fixture<RW> fx(missing_every);
  auto nlp = fx.make(HessianMode::kExact);
  const Eigen::VectorXd z = startPoint<RW>(4);
  ASSERT_EQ(nlp.numVariables(), z.size());
  Eigen::VectorXd g(z.size());
  ASSERT_TRUE(nlp.gradient(z.data(), true, g.data()));
  const Eigen::VectorXd g_fd = fdGradient(nlp, z);
  EXPECT_LT(relErr(g, g_fd), 1e-6) << "gradient\n" << g.transpose() << "\n" << g_fd.transpose();

  // Exact Hessian vs finite differences of the (AD) gradient.
  const Eigen::MatrixXd h_exact = nlp.denseHessian(z);
  const Eigen::MatrixXd h_fd = fdHessian(nlp, z);
  EXPECT_LT(relErr(h_exact, h_fd), 1e-5);

  // Gauss-Newton Hessian = J^T J with J the finite-difference Jacobian of all residuals.
  auto gn = fx.make(HessianMode::kGaussNewton);
  const Eigen::MatrixXd j = fdResidualJacobian(gn, z);
  EXPECT_LT(relErr(gn.denseHessian(z), j.transpose() * j), 1e-6);
  // ... and 1/2 |r|^2 is the objective, J^T r its gradient.
  double f;
  ASSERT_TRUE(gn.objective(z.data(), true, &f));
  EXPECT_NEAR(f, 0.5 * gn.residualVector(z).squaredNorm(), 1e-9 * f);
  EXPECT_LT(relErr(g, j.transpose() * gn.residualVector(z)), 1e-6);
  // The second-order part alone (exact - GN) against its finite-difference counterpart, so
  // that an error in it cannot hide behind the much larger Gauss-Newton part.
  const Eigen::MatrixXd second = h_exact - gn.denseHessian(z);
  const Eigen::MatrixXd second_fd = h_fd - j.transpose() * j;
  std::cout << "second max " << second.cwiseAbs().maxCoeff() << " err "
            << (second - second_fd).cwiseAbs().maxCoeff() << " hmax "
            << h_exact.cwiseAbs().maxCoeff() << "\n";
  EXPECT_GT(second.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT(relErr(second, second_fd), 1e-3);
}

TEST(WindowNlp, RandomWalkDerivativesMatchFiniteDifferences) { checkDerivatives<true>(0); }
TEST(WindowNlp, ConstantMuDerivativesMatchFiniteDifferences) { checkDerivatives<false>(0); }
TEST(WindowNlp, DerivativesWithMissingMeasurements) { checkDerivatives<true>(7); }

TEST(WindowNlp, HuberGradientAndHessians) {
  Fixture<true> fx;
  const double delta = 0.5;
  auto exact = fx.make(HessianMode::kExact, delta);
  auto gn = fx.make(HessianMode::kGaussNewton, delta);
  const Eigen::VectorXd z = startPoint<true>(4);
  const Eigen::VectorXd r = gn.residualVector(z);
  // Residuals on both sides of delta, none at the kink (FD would straddle it).
  int outside = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    ASSERT_GT(std::abs(std::abs(r(i)) - delta), 1e-3) << i;
    outside += std::abs(r(i)) > delta;
  }
  ASSERT_GT(outside, 0);
  Eigen::VectorXd g(z.size());
  ASSERT_TRUE(exact.gradient(z.data(), true, g.data()));
  EXPECT_LT(relErr(g, fdGradient(exact, z)), 1e-6);
  EXPECT_LT(relErr(exact.denseHessian(z), fdHessian(exact, z)), 1e-5);
  // GN with IRLS weights w_i = min(1, delta/|e_i|): J^T W J. The measurement residuals are the
  // only robust ones; arrival and process-noise weights stay 1.
  const Eigen::MatrixXd j = fdResidualJacobian(gn, z);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(r.size());
  int pos = Fixture<true>::NA;
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < fx.intervals[k].residual_count; ++i, ++pos)
      w(pos) = std::min(1.0, delta / std::abs(r(pos)));
    pos += 4;
  }
  ASSERT_EQ(pos, r.size());
  EXPECT_LT(relErr(gn.denseHessian(z), j.transpose() * w.asDiagonal() * j), 1e-6);
}

/// The window's LeastSquaresView stacked into one residual vector r(z) and its Jacobian.
template <class N>
void stackLeastSquares(N& nlp, const Eigen::VectorXd& z, Eigen::VectorXd* r, Eigen::MatrixXd* j) {
  LeastSquaresView& v = *nlp.leastSquares();
  int rows = 0;
  for (int b = 0; b < v.numResidualBlocks(); ++b) rows += v.residualBlockSize(b);
  r->resize(rows);
  if (j) j->setZero(rows, z.size());
  int row = 0;
  for (int b = 0; b < v.numResidualBlocks(); ++b) {
    const std::vector<int> blocks = v.residualBlockParameters(b);
    const int m = v.residualBlockSize(b);
    std::vector<const double*> par;
    std::vector<std::vector<double>> jac;
    std::vector<double*> jac_ptr;
    for (int i : blocks) {
      par.push_back(z.data() + v.parameterBlockStart(i));
      jac.emplace_back(static_cast<std::size_t>(m * v.parameterBlockSize(i)));
      jac_ptr.push_back(jac.back().data());
    }
    ASSERT_TRUE(
        v.evaluateResidualBlock(b, par.data(), r->data() + row, j ? jac_ptr.data() : nullptr));
    if (j) {
      for (std::size_t q = 0; q < blocks.size(); ++q) {
        const int start = v.parameterBlockStart(blocks[q]), size = v.parameterBlockSize(blocks[q]);
        for (int a = 0; a < m; ++a)
          for (int c = 0; c < size; ++c)
            (*j)(row + a, start + c) = jac[q][static_cast<std::size_t>(a * size + c)];
      }
    }
    row += m;
  }
}

template <bool RW>
void checkLeastSquaresView(double huber) {
  Fixture<RW> fx;
  auto nlp = fx.make(HessianMode::kGaussNewton, huber);
  typename Fixture<RW>::Nlp::VecX process_delta = Fixture<RW>::Nlp::VecX::Zero();
  if constexpr (RW) process_delta(3) = 0.05;  // the mu_max increments
  nlp.setProcessLoss(process_delta);
  const Eigen::VectorXd z = startPoint<RW>(4);
  ASSERT_NE(nlp.leastSquares(), nullptr);
  // The parameter blocks cover x once, in order.
  LeastSquaresView& v = *nlp.leastSquares();
  int next = 0;
  for (int i = 0; i < v.numParameterBlocks(); ++i) {
    EXPECT_EQ(v.parameterBlockStart(i), next);
    next += v.parameterBlockSize(i);
  }
  EXPECT_EQ(next, nlp.numVariables());
  Eigen::VectorXd r, r_jac;
  Eigen::MatrixXd j;
  stackLeastSquares(nlp, z, &r, nullptr);
  stackLeastSquares(nlp, z, &r_jac, &j);
  EXPECT_LT((r - r_jac).cwiseAbs().maxCoeff(), 1e-12);  // value path = AD path
  // 1/2 |r|^2 is the objective (Huber included), J^T r its gradient.
  double f;
  ASSERT_TRUE(nlp.objective(z.data(), true, &f));
  EXPECT_NEAR(f, 0.5 * r.squaredNorm(), 1e-9 * f);
  Eigen::VectorXd g(z.size());
  ASSERT_TRUE(nlp.gradient(z.data(), true, g.data()));
  EXPECT_LT(relErr(j.transpose() * r, g), 1e-9);
  // The Jacobian against central differences of the residuals.
  const auto residuals = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd out;
    stackLeastSquares(nlp, x, &out, nullptr);
    return out;
  };
  test::expectJacobianMatchesDifferences(j, residuals, z, "least-squares view");
}

TEST(WindowNlp, LeastSquaresViewIsTheCostWithItsJacobian) {
  checkLeastSquaresView<true>(0.0);
  checkLeastSquaresView<false>(0.0);
}

TEST(WindowNlp, LeastSquaresViewWithHuberIsTheRobustCost) {
  // delta = 0.5 puts measurement residuals on both sides (HuberGradientAndHessians), and the
  // mu_max increments' own Huber (0.05) is active too.
  checkLeastSquaresView<true>(0.5);
}

TEST(WindowNlp, SparsityIsFixedPerLengthAndCoversTheHessian) {
  for (int n_int : {1, 2, 5}) {
    const HessianPattern p = HessianPattern::window(4, 0, n_int);
    EXPECT_EQ(p.n, (n_int + 1) * 4);
    // Block tridiagonal: per interval the (x_k,x_k) lower triangle and a full (x_{k+1}, x_k).
    EXPECT_EQ(static_cast<int>(p.rows.size()), n_int * (10 + 16) + 4);
    for (std::size_t e = 0; e < p.rows.size(); ++e) EXPECT_GE(p.rows[e], p.cols[e]);
  }
  // The pattern against a finite-difference Hessian (not against denseHessian, which only
  // writes pattern entries): every entry the objective's curvature has is in the pattern, for
  // both mu models, and a write outside the pattern throws.
  auto check = [](auto& nlp, const Eigen::VectorXd& z, const HessianPattern& p) {
    const Eigen::MatrixXd h_fd = fdHessian(nlp, z);
    const double scale = h_fd.cwiseAbs().maxCoeff();
    int covered = 0;
    for (Eigen::Index r = 0; r < h_fd.rows(); ++r) {
      for (Eigen::Index c = 0; c <= r; ++c) {
        if (std::abs(h_fd(r, c)) > 1e-6 * scale) {
          EXPECT_GE(p.at(static_cast<int>(r), static_cast<int>(c)), 0) << r << ", " << c;
          ++covered;
        }
      }
    }
    EXPECT_GT(covered, 0);
  };
  Fixture<false> constant;
  auto nlp_c = constant.make(HessianMode::kExact);
  check(nlp_c, startPoint<false>(4), HessianPattern::window(3, 1, 3));
  Fixture<true> walk;
  auto nlp_w = walk.make(HessianMode::kExact);
  check(nlp_w, startPoint<true>(4), HessianPattern::window(4, 0, 3));
  const HessianPattern p = HessianPattern::window(4, 0, 3);
  EXPECT_THROW(p.slot(12, 0), std::logic_error);  // x_3 and x_0 are not coupled
  EXPECT_GE(p.slot(4, 0), 0);
}

TEST(Jet2, SecondDerivativesOfElementaryFunctions) {
  // f(x, y) = atan(x y) + sin(x) / y + sqrt(x) exp(y) - |y|, at (0.7, -1.3)
  const double x = 0.7, y = -1.3;
  using J = Jet2<2>;
  const auto jet = [](double a, double b) {
    const J ja = J::variable(a, 0), jb = J::variable(b, 1);
    return atan(ja * jb) + sin(ja) / jb + sqrt(ja) * exp(jb) - abs(jb);
  };
  auto fv = [](double a, double b) {
    return std::atan(a * b) + std::sin(a) / b + std::sqrt(a) * std::exp(b) - std::abs(b);
  };
  const J f = jet(x, y);
  EXPECT_NEAR(f.v, fv(x, y), 1e-14);
  const Eigen::Vector2d at(x, y);
  // The gradient against differences of f, the Hessian against differences of the gradient.
  test::expectJacobianMatchesDifferences(
      Eigen::RowVector2d(f.g(0), f.g(1)),
      [&](const Eigen::VectorXd& v) { return Eigen::VectorXd::Constant(1, fv(v(0), v(1))); }, at,
      "gradient", 1e-7, 1e-5);
  test::expectJacobianMatchesDifferences(
      Eigen::MatrixXd(f.H),
      [&](const Eigen::VectorXd& v) { return Eigen::VectorXd(jet(v(0), v(1)).g); }, at, "Hessian",
      1e-7, 1e-5);
  EXPECT_EQ(f.H(0, 1), f.H(1, 0));
}

}  // namespace
}  // namespace motomu::mhe
