// Excitation: analytic derivatives vs finite differences, the optimiser improves
// the condition number and stays in the workspace.
#include <gtest/gtest.h>

#include "ident_fixtures.hpp"
#include "pkm/ident/excitation.hpp"

namespace pkm::ident {
namespace {

TEST(Excitation, DerivativesMatchFiniteDifferences) {
  const prs3::Parameters<double> robot = test::truth_robot("huang2025");
  const FourierTrajectory t = test::excitation(robot, 4, 0);
  for (double time : {0.3, 2.7, 8.1}) {
    Vec3<double> q, qd, qdd, qp, qdp, qddp, qm, qdm, qddm;
    const double e = 1e-5;
    t.evaluate(time, q, qd, qdd);
    t.evaluate(time + e, qp, qdp, qddp);
    t.evaluate(time - e, qm, qdm, qddm);
    EXPECT_LT(((qp - qm) / (2 * e) - qd).norm(), 1e-7 * (1 + qd.norm()));
    EXPECT_LT(((qdp - qdm) / (2 * e) - qdd).norm(), 1e-6 * (1 + qdd.norm()));
  }
}

TEST(Excitation, OptimisationLowersConditionAndStaysInWorkspace) {
  const prs3::Parameters<double> robot = test::truth_robot("chen2021");
  const prs3::Model<double> model(robot);
  const BaseParameters b = compute_base_parameters(model);
  ExcitationOptions o;
  o.iterations = 0;
  const ExcitationResult start = optimise_excitation(model, b, o);
  o.iterations = 60;
  const ExcitationResult opt = optimise_excitation(model, b, o);
  EXPECT_TRUE(opt.in_workspace);
  EXPECT_LT(opt.condition_number, start.condition_number);
  EXPECT_NO_THROW(sample_trajectory(model, opt.trajectory, 10.0, 100.0));
}

}  // namespace
}  // namespace pkm::ident
