// Dense dual active-set QP solver against independent answers: brute-force enumeration of
// active sets (each one an equality-constrained KKT system solved with LU), KKT residuals, and
// hand-made infeasible / degenerate problems.
#include "src/mpc/qp_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <random>

#include "src/yaml/yaml_reader.h"

namespace tacsim::mpc {
namespace {

struct Problem {
  Eigen::MatrixXd h, a;
  Eigen::VectorXd g, b;
  int num_eq = 0;
};

// Brute force: every subset S of the inequalities (plus all equalities) with |S| <= n, solved as
// [H A_S'; A_S 0] [x; l] = [-g; b_S]; keep the primal- and dual-feasible one of least objective.
std::optional<Eigen::VectorXd> BruteForce(const Problem& p) {
  const int n = static_cast<int>(p.h.rows());
  const int m = static_cast<int>(p.a.rows());
  const int mi = m - p.num_eq;
  std::optional<Eigen::VectorXd> best;
  double best_f = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << mi); ++mask) {
    std::vector<int> rows;
    for (int i = 0; i < p.num_eq; ++i) rows.push_back(i);
    for (int i = 0; i < mi; ++i) {
      if (mask & (1 << i)) rows.push_back(p.num_eq + i);
    }
    const int k = static_cast<int>(rows.size());
    if (k > n) continue;
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    kkt.topLeftCorner(n, n) = p.h;
    rhs.head(n) = -p.g;
    for (int j = 0; j < k; ++j) {
      kkt.block(0, n + j, n, 1) = p.a.row(rows[j]).transpose();
      kkt.block(n + j, 0, 1, n) = p.a.row(rows[j]);
      rhs(n + j) = p.b(rows[j]);
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    lu.setThreshold(1e-10);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    bool ok = true;
    for (int j = 0; j < k; ++j) {
      if (rows[j] >= p.num_eq && sol(n + j) < -1e-10) ok = false;
    }
    for (int i = p.num_eq; i < m; ++i) {
      if (p.a.row(i).dot(x) > p.b(i) + 1e-10) ok = false;
    }
    if (!ok) continue;
    const double f = 0.5 * x.dot(p.h * x) + p.g.dot(x);
    if (f < best_f) {
      best_f = f;
      best = x;
    }
  }
  return best;
}

// Worst KKT residual of (x, lambda): stationarity, primal feasibility, dual sign, complementarity.
double KktResidual(const Problem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) {
  double r = (p.h * x + p.g + p.a.transpose() * lambda).cwiseAbs().maxCoeff();
  for (int i = 0; i < p.a.rows(); ++i) {
    const double slack = p.a.row(i).dot(x) - p.b(i);
    if (i < p.num_eq) {
      r = std::max(r, std::fabs(slack));
    } else {
      r = std::max({r, slack, -lambda(i), std::fabs(lambda(i) * slack)});
    }
  }
  return r;
}

Problem RandomFeasible(std::mt19937_64& rng, int n, int m, int num_eq) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Problem p;
  const Eigen::MatrixXd mm = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
  p.h = mm * mm.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  p.g = Eigen::VectorXd::NullaryExpr(n, [&] { return 3.0 * u(rng); });
  p.a = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return u(rng); });
  const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  p.b = p.a * x0;
  for (int i = num_eq; i < m; ++i) p.b(i) += 0.5 * (u(rng) + 1.0) * (u(rng) > 0.0 ? 1.0 : 0.0);
  p.num_eq = num_eq;
  return p;
}

TEST(QpSolverTest, UnconstrainedIsNewtonStep) {
  Eigen::Matrix2d h;
  h << 4, 1, 1, 3;
  const Eigen::Vector2d g(1, -2);
  QpSolver qp(h, 0);
  ASSERT_EQ(qp.Solve(g, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), 0), QpStatus::kOptimal);
  // Independent: solve H x = -g with Cramer's rule.
  const double det = 4 * 3 - 1 * 1;
  EXPECT_NEAR(qp.x()(0), (-1 * 3 - (-2) * 1 * -1) / det, 1e-14);
  EXPECT_NEAR(qp.x()(1), (4 * 2 - 1 * -1) / det, 1e-14);
  EXPECT_EQ(qp.iterations(), 0);
}

TEST(QpSolverTest, MatchesBruteForceOnThousandsOfRandomProblems) {
  std::mt19937_64 rng(20261214);
  std::uniform_int_distribution<int> nd(1, 5), md(1, 9);
  int checked = 0;
  int with_active = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = nd(rng);
    const int m = md(rng);
    const int num_eq = (trial % 5 == 0) ? std::min(1, n - 1) : 0;
    const Problem p = RandomFeasible(rng, n, m, std::max(num_eq, 0));
    QpSolver qp(p.h, m);
    const QpStatus s = qp.Solve(p.g, p.a, p.b, p.num_eq);
    ASSERT_EQ(s, QpStatus::kOptimal) << "trial " << trial;
    const auto ref = BruteForce(p);
    ASSERT_TRUE(ref.has_value()) << "trial " << trial;
    EXPECT_LT((qp.x() - *ref).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    EXPECT_LT(KktResidual(p, qp.x(), qp.multipliers()), 1e-9) << "trial " << trial;
    EXPECT_TRUE(qp.x().allFinite());
    ++checked;
    if (static_cast<int>(qp.active_set().size()) > p.num_eq) ++with_active;
  }
  EXPECT_EQ(checked, 3000);
  EXPECT_GT(with_active, 1000);  // the constraints really bite in most problems
}

TEST(QpSolverTest, WarmStartFromAnyGuessGivesTheSameAnswer) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, 8);
  for (int trial = 0; trial < 500; ++trial) {
    const Problem p = RandomFeasible(rng, 4, 9, 0);
    QpSolver qp(p.h, 9);
    std::vector<int> guess = {pick(rng), pick(rng), pick(rng), 42, -1};
    ASSERT_EQ(qp.Solve(p.g, p.a, p.b, 0, guess), QpStatus::kOptimal);
    const auto ref = BruteForce(p);
    ASSERT_TRUE(ref.has_value());
    EXPECT_LT((qp.x() - *ref).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    EXPECT_LT(KktResidual(p, qp.x(), qp.multipliers()), 1e-9);
    // Restarting from its own active set needs no iterations at all.
    const std::vector<int> active(qp.active_set().begin(), qp.active_set().end());
    ASSERT_EQ(qp.Solve(p.g, p.a, p.b, 0, active), QpStatus::kOptimal);
    EXPECT_EQ(qp.iterations(), 0);
    EXPECT_LT((qp.x() - *ref).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(QpSolverTest, InfeasibleProblemsAreReported) {
  // 1-D: x <= -1 and -x <= -1 (x >= 1).
  QpSolver qp1(Eigen::MatrixXd::Identity(1, 1), 2);
  Eigen::MatrixXd a1(2, 1);
  a1 << 1, -1;
  EXPECT_EQ(qp1.Solve(Eigen::VectorXd::Zero(1), a1, Eigen::Vector2d(-1, -1), 0),
            QpStatus::kInfeasible);
  EXPECT_TRUE(qp1.x().allFinite());
  // Random: a box plus a half-space that misses it, in 3-D.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nrm;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::MatrixXd a(7, 3);
    Eigen::VectorXd b(7);
    a.topRows(3) = Eigen::Matrix3d::Identity();
    a.middleRows(3, 3) = -Eigen::Matrix3d::Identity();
    b.head(6).setOnes();  // |x_i| <= 1
    Eigen::Vector3d c(nrm(rng), nrm(rng), nrm(rng));
    c.normalize();
    a.row(6) = c.transpose();
    b(6) = -c.lpNorm<1>() - 0.01;  // c'x <= min over the box minus a margin
    Eigen::Matrix3d h = Eigen::Matrix3d::Identity() * (1.0 + trial % 3);
    QpSolver qp(h, 7);
    EXPECT_EQ(qp.Solve(Eigen::Vector3d(nrm(rng), nrm(rng), nrm(rng)), a, b, 0),
              QpStatus::kInfeasible)
        << trial;
    EXPECT_TRUE(qp.x().allFinite());
  }
  // Contradictory equalities.
  QpSolver qp2(Eigen::MatrixXd::Identity(2, 2), 2);
  Eigen::MatrixXd a2(2, 2);
  a2 << 1, 1, 2, 2;
  EXPECT_EQ(qp2.Solve(Eigen::VectorXd::Zero(2), a2, Eigen::Vector2d(1, 3), 2),
            QpStatus::kInfeasible);
  // A zero row that cannot hold: 0 <= -1.
  Eigen::MatrixXd a3 = Eigen::MatrixXd::Zero(1, 2);
  EXPECT_EQ(qp2.Solve(Eigen::VectorXd::Zero(2), a3, Eigen::VectorXd::Constant(1, -1.0), 0),
            QpStatus::kInfeasible);
}

TEST(QpSolverTest, DuplicatedAndDegenerateConstraints) {
  // min 1/2|x - (2, 2)|^2 s.t. x1 + x2 <= 1 (three copies), x1 <= 0.5, x2 <= 0.5 (degenerate
  // vertex (0.5, 0.5): three independent-looking rows through one point in 2-D).
  Problem p;
  p.h = Eigen::Matrix2d::Identity();
  p.g = Eigen::Vector2d(-2, -2);
  p.a.resize(6, 2);
  p.a << 1, 1, 1, 1, 1, 0, 0, 1, 1, 1, 2, 2;
  p.b.resize(6);
  p.b << 1, 1, 0.5, 0.5, 1, 2;
  QpSolver qp(p.h, 6);
  ASSERT_EQ(qp.Solve(p.g, p.a, p.b, 0), QpStatus::kOptimal);
  EXPECT_NEAR(qp.x()(0), 0.5, 1e-12);
  EXPECT_NEAR(qp.x()(1), 0.5, 1e-12);
  EXPECT_LT(KktResidual(p, qp.x(), qp.multipliers()), 1e-9);
  // Duplicated equality rows are consistent and skipped.
  Problem e;
  e.h = Eigen::Matrix2d::Identity();
  e.g = Eigen::Vector2d(0, 0);
  e.a.resize(3, 2);
  e.a << 1, 1, 1, 1, 2, 2;
  e.b = Eigen::Vector3d(1, 1, 2);
  e.num_eq = 3;
  QpSolver qe(e.h, 3);
  ASSERT_EQ(qe.Solve(e.g, e.a, e.b, 3), QpStatus::kOptimal);
  EXPECT_NEAR(qe.x()(0), 0.5, 1e-12);
  EXPECT_NEAR(qe.x()(1), 0.5, 1e-12);
  EXPECT_LT(KktResidual(e, qe.x(), qe.multipliers()), 1e-9);
  // Random problems with every row duplicated, and random degenerate vertices.
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    Problem r = RandomFeasible(rng, 3, 4, 0);
    Problem d = r;
    d.a.resize(8, 3);
    d.a << r.a, r.a;
    d.b.resize(8);
    d.b << r.b, r.b;
    // Make rows 0..3 pass through one point (4 rows through a vertex in 3-D).
    const Eigen::Vector3d v(0.2, -0.1, 0.3);
    for (int i = 0; i < 4; ++i) d.b(i) = d.b(i + 4) = d.a.row(i).dot(v);
    QpSolver qp(d.h, 8);
    ASSERT_EQ(qp.Solve(d.g, d.a, d.b, 0), QpStatus::kOptimal) << trial;
    Problem unique = d;  // the brute force on the de-duplicated problem
    unique.a = d.a.topRows(4);
    unique.b = d.b.head(4);
    const auto ref = BruteForce(unique);
    ASSERT_TRUE(ref.has_value());
    EXPECT_LT((qp.x() - *ref).cwiseAbs().maxCoeff(), 1e-8) << trial;
    EXPECT_LT(KktResidual(d, qp.x(), qp.multipliers()), 1e-9) << trial;
  }
}

TEST(QpSolverTest, IterationLimitGivesFiniteFallback) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(3, 3);
  Eigen::MatrixXd a = -Eigen::MatrixXd::Identity(3, 3);  // x >= 1 componentwise
  QpSolver qp(h, 3, QpOptions{1});
  EXPECT_EQ(qp.Solve(Eigen::VectorXd::Zero(3), a, -Eigen::VectorXd::Ones(3), 0),
            QpStatus::kMaxIterations);
  EXPECT_TRUE(qp.x().allFinite());
}

TEST(QpSolverTest, BadInputNeverThrowsNorReturnsNan) {
  QpSolver qp(Eigen::MatrixXd::Identity(2, 2), 1);
  Eigen::VectorXd g(2);
  g << std::nan(""), 0;
  EXPECT_EQ(qp.Solve(g, Eigen::MatrixXd::Zero(0, 2), Eigen::VectorXd(0), 0),
            QpStatus::kNumericalFailure);
  EXPECT_TRUE(qp.x().allFinite());
  EXPECT_EQ(qp.Solve(Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Zero(0, 2), Eigen::VectorXd(0), 0),
            QpStatus::kNumericalFailure);
  EXPECT_TRUE(qp.x().allFinite());
}

TEST(QpSolverTest, RejectsNonPositiveDefiniteHessian) {
  Eigen::Matrix2d h;
  h << 1, 2, 2, 1;  // eigenvalues 3, -1
  EXPECT_THROW(QpSolver(h, 0), InputError);
  EXPECT_THROW(QpSolver(Eigen::MatrixXd::Zero(2, 2), 0), InputError);
  EXPECT_THROW(QpSolver(Eigen::MatrixXd::Zero(2, 3), 0), InputError);
}


// Ill-conditioned problems with a degenerate optimal vertex (more active rows than variables),
// built backwards from their KKT conditions: H = Q diag(cond^-1/2 .. cond^1/2) Q' (Q random
// orthogonal, log-spaced eigenvalues), multipliers of size cond^e (e = 1/2, 1),
// a random optimum x*, n + extra rows through x*, positive multipliers on n of them (the others
// are active with zero multipliers), the gradient g = -H x* - A_active' lambda, and inactive
// rows with a margin. x* is then the unique optimum, and the solver's answer is checked by its
// own KKT residuals (relative to the problem's scale), not against x*.
Problem DegenerateIllConditioned(std::mt19937_64& rng, int n, int extra, int inactive,
                                 double cond, double multiplier_exponent) {
  std::normal_distribution<double> nrm;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return nrm(rng); });
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(m).householderQ();
  Eigen::VectorXd eig(n);
  for (int i = 0; i < n; ++i) eig(i) = std::pow(cond, (n > 1 ? double(i) / (n - 1) : 0.0) - 0.5);
  Problem p;
  p.h = q * eig.asDiagonal() * q.transpose();
  p.h = 0.5 * (p.h + p.h.transpose()).eval();
  const Eigen::VectorXd xs = Eigen::VectorXd::NullaryExpr(n, [&] { return nrm(rng); });
  const int na = n + extra;
  p.a = Eigen::MatrixXd::NullaryExpr(na + inactive, n, [&] { return nrm(rng); });
  p.b = p.a * xs;
  for (int i = na; i < na + inactive; ++i) p.b(i) += 0.1 + u01(rng);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(na + inactive);
  for (int i = 0; i < n; ++i) {
    lambda(i) = std::pow(cond, multiplier_exponent) * (0.1 + u01(rng));
  }
  p.g = -p.h * xs - p.a.transpose() * lambda;
  return p;
}

// KKT residuals scaled to the problem: stationarity relative to |H| |x| + |g| + |A'| |lambda|,
// feasibility relative to the row norms, complementarity relative to both.
double ScaledKktResidual(const Problem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& l) {
  const Eigen::VectorXd stat = p.h * x + p.g + p.a.transpose() * l;
  const Eigen::VectorXd scale = (p.h.cwiseAbs() * x.cwiseAbs()) + p.g.cwiseAbs() +
                                p.a.transpose().cwiseAbs() * l.cwiseAbs();
  double r = 0.0;
  for (int i = 0; i < stat.size(); ++i) r = std::max(r, std::fabs(stat(i)) / (scale(i) + 1e-300));
  for (int i = 0; i < p.a.rows(); ++i) {
    const double norm = p.a.row(i).norm();
    const double slack = (p.a.row(i).dot(x) - p.b(i)) / norm;
    r = std::max({r, slack, -l(i) / (l.cwiseAbs().maxCoeff() + 1e-300),
                  std::fabs(l(i) * slack) / (l.cwiseAbs().maxCoeff() + 1e-300)});
  }
  return r;
}

TEST(QpSolverTest, IllConditionedDegenerateVerticesSolveToKkt) {
  // cond(H) 1e6 .. 1e12: the conditions under which the solver used to report false
  // "infeasible" (full working set, dependent entering row, x off its own vertex) or "optimal"
  // with active rows violated by up to 1e-3.
  // Before the fixes: 1-26 false "infeasible" per 60 problems and "optimal" with active rows
  // violated by up to 1e-3 (1e2 at e = 1, cond 1e12) in this generator.
  std::mt19937_64 rng(20261216);
  int solved = 0;
  for (const double e : {0.5, 1.0})
  for (const double cond : {1e6, 1e9, 1e12}) {
    for (int trial = 0; trial < 60; ++trial) {
      const int n = 2 + trial % 5;
      const Problem p = DegenerateIllConditioned(rng, n, 1 + trial % 4, 2 * n, cond, e);
      QpSolver qp(p.h, static_cast<int>(p.a.rows()));
      const QpStatus s = qp.Solve(p.g, p.a, p.b, 0);
      ASSERT_EQ(s, QpStatus::kOptimal) << "cond " << cond << " trial " << trial;
      // Every row, active ones included, within the feasibility tolerance.
      for (int i = 0; i < p.a.rows(); ++i) {
        EXPECT_LE((p.a.row(i).dot(qp.x()) - p.b(i)) / p.a.row(i).norm(), 1e-9)
            << "cond " << cond << " trial " << trial << " row " << i;
      }
      {
        const Eigen::VectorXd l = qp.multipliers();
        const Eigen::VectorXd stat = p.h * qp.x() + p.g + p.a.transpose() * l;
        const Eigen::VectorXd sc = (p.h.cwiseAbs() * qp.x().cwiseAbs()) + p.g.cwiseAbs() +
                                   p.a.transpose().cwiseAbs() * l.cwiseAbs();
        double comp = 0, neg = 0;
        for (int i = 0; i < p.a.rows(); ++i) {
          const double sl = (p.a.row(i).dot(qp.x()) - p.b(i)) / p.a.row(i).norm();
          comp = std::max(comp, std::fabs(l(i) * sl) / l.cwiseAbs().maxCoeff());
          neg = std::max(neg, -l(i) / l.cwiseAbs().maxCoeff());
        }
        EXPECT_LT(ScaledKktResidual(p, qp.x(), qp.multipliers()), 1e-8)
            << "cond " << cond << " trial " << trial << " stat " << (stat.cwiseAbs().cwiseQuotient(sc)).maxCoeff()
            << " comp " << comp << " neg " << neg << " refinements " << qp.refinements() << " iters " << qp.iterations();
      }
      ++solved;
    }
  }
  EXPECT_EQ(solved, 360);
}

TEST(QpSolverTest, LargeColdSolvesFinishWithinTheDefaultIterationCap) {
  // n = 100, m = 400: cold solves need a few hundred working-set changes, more than a fixed cap
  // of 200; the default cap scales with n + m.
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 3; ++trial) {
    const Problem p = RandomFeasible(rng, 100, 400, 0);
    QpSolver qp(p.h, 400);
    ASSERT_EQ(qp.Solve(p.g, p.a, p.b, 0), QpStatus::kOptimal) << trial;
    EXPECT_GT(qp.iterations(), 100) << trial;  // a real, long solve
    EXPECT_LT(KktResidual(p, qp.x(), qp.multipliers()), 1e-8) << trial;
  }
}

}  // namespace
}  // namespace tacsim::mpc
