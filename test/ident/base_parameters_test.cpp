// Base parameters: rank, the expected unidentifiable set, and β = Kπ determines F.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "ident_fixtures.hpp"
#include "pkm/ident/base_parameters.hpp"

namespace pkm::ident {
namespace {

bool contains(const std::vector<int>& v, int k) { return std::find(v.begin(), v.end(), k) != v.end(); }

TEST(BaseParameters, ExpectedStructureAndNullSpaceInvariance) {
  const prs3::Parameters<double> truth = test::truth_robot("huang2025");
  const prs3::Model<double> model(truth);
  const BaseParameters b = compute_base_parameters(model);
  // The rod turns only about its hinge: its roll (Ixx), Izz and the products
  // with x or z never reach F; rod mass regroups with the slider mass.
  for (int k : {12, 14, 15, 16, 17}) EXPECT_TRUE(contains(b.no_effect, k)) << kStandardNames[k];
  EXPECT_TRUE(contains(b.regrouped, 10) || contains(b.regrouped, kSliderIndex));
  EXPECT_EQ(b.rank + static_cast<int>(b.no_effect.size() + b.regrouped.size()), kStandardCount);
  // Independent check of the rank: SVD of the same kind of stacked regressor.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3<double> q0 = central_pose(model);
  Eigen::MatrixXd Y(3 * 200, kStandardCount);
  int n = 0;
  std::vector<SampleRegressor> rs;
  while (n < 200) {
    SampleRegressor s;
    const Vec3<double> q = q0 + Vec3<double>(0.03 * u(rng), 0.2 * u(rng), 0.2 * u(rng));
    if (compute_sample_regressor(model, q, Vec3<double>(0.1 * u(rng), u(rng), u(rng)),
                                 Vec3<double>(u(rng), 10 * u(rng), 10 * u(rng)), s) != KinematicsStatus::kOk) {
      continue;
    }
    Y.middleRows<3>(3 * n) = s.rows.block<3, kStandardCount>(kRowF, 0);
    rs.push_back(s);
    ++n;
  }
  // Unit columns; round-off columns (the Jet derivatives of unused entries, ~1e-17) dropped.
  Eigen::MatrixXd Ys = Y;
  const double largest = Y.colwise().norm().maxCoeff();
  for (int k = 0; k < kStandardCount; ++k) {
    if (Ys.col(k).norm() > 1e-9 * largest) {
      Ys.col(k).normalize();
    } else {
      Ys.col(k).setZero();
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ys);
  int rank = 0;
  for (int k = 0; k < kStandardCount; ++k) rank += svd.singularValues()[k] > 1e-8 * svd.singularValues()[0] ? 1 : 0;
  EXPECT_EQ(rank, b.rank);
  // Two π with the same β give the same F: move along a null direction.
  const auto pi = standard_parameters(truth);
  auto pi2 = pi;
  pi2[12] += 0.3;   // rod roll inertia
  pi2[10] += 0.2;   // rod mass onto the slider ...
  pi2[kSliderIndex] -= 0.2;  // ... taken off the slider
  EXPECT_LT((b.project(pi) - b.project(pi2)).norm(), 1e-9);
  for (const SampleRegressor& s : rs) {
    const Vec3<double> F1 = s.rows.block<3, kStandardCount>(kRowF, 0) * pi;
    const Vec3<double> F2 = s.rows.block<3, kStandardCount>(kRowF, 0) * pi2;
    EXPECT_LT((F1 - F2).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace pkm::ident
