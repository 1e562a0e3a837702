/// \file float_controller_test.cpp
/// Every controller step in float against double (control/prs3_controller.hpp,
/// control/delta_controller.hpp), on the workspace grid of every shipped robot
/// (float_test_support.hpp): from encoder counts at the grid pose, the law
/// asked to move to a nearby reference, three cycles. Bound: slider forces
/// within 1e-3 of their range over the grid (docs/firmware.md), for joint
/// PID with gravity feed-forward, computed-torque PD and PID, FL + sliding
/// mode (Huang 2025 eq. (46)–(51)) with the sign function and as an integral
/// sliding mode with a boundary layer, and the decoupling law; with the α–β
/// filter and with the model observer. The float step allocates nothing.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "allocation_counter.hpp"
#include "float_test_support.hpp"
#include "pkm/control/delta_controller.hpp"
#include "pkm/control/prs3_controller.hpp"
#include "pkm/core/actuator.hpp"
#include "pkm/delta/inverse_kinematics.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"

namespace pkm::control {
namespace {

struct Law {
  std::string name;
  ControllerConfig config;
};

ControllerConfig base_config(EstimatorKind estimator) {
  ControllerConfig c;
  c.estimator.kind = estimator;
  if (estimator == EstimatorKind::kModelObserver) c.estimator.estimate_disturbance = true;
  return c;
}

std::vector<Law> laws(bool task_space, EstimatorKind estimator) {
  std::vector<Law> out;
  ControllerConfig pid = base_config(estimator);
  pid.controller = ControllerKind::kJointPid;
  for (auto& g : pid.pid) g = PidGains{20000, 2e5, 400, 0.002, INFINITY, INFINITY};
  pid.gravity_feedforward = true;
  out.push_back({"joint_pid+gravity", pid});
  ControllerConfig ct = base_config(estimator);
  ct.controller = ControllerKind::kComputedTorque;
  out.push_back({"computed_torque_pd", ct});
  ct.computed_torque.ki = Vec3<double>::Constant(250);
  out.push_back({"computed_torque_pid", ct});
  if (!task_space) return out;
  ControllerConfig smc = base_config(estimator);
  smc.controller = ControllerKind::kSlidingMode;
  out.push_back({"fl+smc(sgn)", smc});
  smc.sliding_mode.c_integral = Vec3<double>::Constant(20);
  smc.sliding_mode.boundary_layer = Vec3<double>::Constant(0.05);
  out.push_back({"fl+ismc(sat)", smc});
  ControllerConfig dec = base_config(estimator);
  dec.controller = ControllerKind::kDecoupling;
  dec.virtual_input << 0.1, 0.5, -0.5;
  out.push_back({"decoupling", dec});
  return out;
}

template <class Scalar>
ControllerInputTpl<Scalar> counts_input(const Vec3<double>& h, const ActuatorParameters<double>& a) {
  ControllerInputTpl<Scalar> in;
  for (int i = 0; i < 3; ++i) in.encoder_counts[i] = static_cast<std::int32_t>(encoder_counts_from_height(h[i], a));
  return in;
}

/// The force after three cycles toward `ref` from the counts at `h`, and the stop reasons.
template <class Controller, class Scalar>
Vec3<double> three_cycles(Controller& controller, const ControllerInputTpl<Scalar>& in, const TrajectorySample& ref,
                          std::uint16_t& stop, Scalar period) {
  stop = controller.start(in, period);
  Vec3<double> F = Vec3<double>::Zero();
  for (int k = 0; k < 3 && stop == kStopNone; ++k) {
    const ControllerOutputTpl<Scalar>& out = controller.step(in, ref.cast<Scalar>(), period);
    stop = out.stop_reason;
    F = out.force_N.template cast<double>();
  }
  return F;
}

TEST(FloatController, Prs3StepsAgreeWithDoubleOnEveryShippedRobot) {
  int robots = 0;
  for (const io::RobotDescription& robot : test::shipped_robots()) {
    if (robot.mechanism != io::Mechanism::kPrs3) continue;
    ++robots;
    const prs3::Model<double> model(robot.prs3);
    const prs3::Model<float> model_f(robot.prs3.cast<float>());
    const std::vector<Vec3<double>> grid = test::prs3_grid(model);
    for (const EstimatorKind est : {EstimatorKind::kAlphaBeta, EstimatorKind::kModelObserver}) {
      for (const Law& law : laws(true, est)) {
        test::MaxError cmp;
        int poses = 0;
        for (const Vec3<double>& q : grid) {
          prs3::Configuration<double> c;
          ASSERT_EQ(prs3::compute_inverse_kinematics(model, q, c), KinematicsStatus::kOk);
          TrajectorySample ref;
          ref.q = q + Vec3<double>(1e-3, 0.01, -0.01);
          ref.qd << 0.01, 0.05, -0.05;
          ref.qdd << 0.1, 0.2, 0.1;
          Prs3Controller d(model, law.config);
          Prs3ControllerTpl<float> f(model_f, law.config.cast<float>());
          std::uint16_t stop_d = 0, stop_f = 0;
          const Vec3<double> F_d =
              three_cycles(d, counts_input<double>(c.h_m, robot.prs3.actuator), ref, stop_d, 1e-3);
          const Vec3<double> F_f =
              three_cycles(f, counts_input<float>(c.h_m, robot.prs3.actuator), ref, stop_f, 1e-3f);
          ASSERT_EQ(stop_d, kStopNone) << robot.name << " " << law.name << " q = " << q.transpose();
          ASSERT_EQ(stop_f, kStopNone) << robot.name << " " << law.name << " (float) q = " << q.transpose();
          cmp.add(F_d, F_f);
          ++poses;
        }
        const double relative = cmp.relative();
        std::printf("[ float    ] %-20s %-14s %-20s %3d poses  |ΔF| %.2e N  %.1e of range %.1f N\n", robot.name.c_str(),
                    est == EstimatorKind::kAlphaBeta ? "alpha_beta" : "model_observer", law.name.c_str(), poses,
                    cmp.error, relative, cmp.range.width());
        EXPECT_LE(relative, 1e-3) << robot.name << " " << law.name;
      }
    }
  }
  EXPECT_GE(robots, 5);
}

TEST(FloatController, DeltaStepsAgreeWithDoubleOnEveryShippedRobot) {
  int robots = 0;
  for (const io::RobotDescription& robot : test::shipped_robots()) {
    if (robot.mechanism != io::Mechanism::kLinearDelta3) continue;
    ++robots;
    const delta::Model<double> model(robot.delta);
    const delta::Model<float> model_f(robot.delta.cast<float>());
    const std::vector<Vec3<double>> grid = test::delta_grid(model);
    for (const EstimatorKind est : {EstimatorKind::kAlphaBeta, EstimatorKind::kModelObserver}) {
      for (const Law& law : laws(false, est)) {
        test::MaxError cmp;
        int poses = 0;
        for (const Vec3<double>& p : grid) {
          delta::Configuration<double> c;
          ASSERT_EQ(delta::compute_inverse_kinematics(model, p, c), KinematicsStatus::kOk);
          TrajectorySample ref;
          ref.q = p + Vec3<double>(1e-3, -1e-3, 1e-3);
          ref.qd << 0.01, -0.02, 0.01;
          ref.qdd << 0.1, 0.2, -0.1;
          DeltaController d(model, law.config);
          DeltaControllerTpl<float> f(model_f, law.config.cast<float>());
          std::uint16_t stop_d = 0, stop_f = 0;
          auto run = [&](auto& controller, const auto& in, auto period, std::uint16_t& stop) {
            stop = controller.start(in);
            Vec3<double> F = Vec3<double>::Zero();
            using S = decltype(period);
            for (int k = 0; k < 3 && stop == kStopNone; ++k) {
              const auto& out = controller.step(in, ref.cast<S>(), period);
              stop = out.stop_reason;
              F = out.force_N.template cast<double>();
            }
            return F;
          };
          const Vec3<double> F_d = run(d, counts_input<double>(c.h_m, robot.delta.actuator), 1e-3, stop_d);
          const Vec3<double> F_f = run(f, counts_input<float>(c.h_m, robot.delta.actuator), 1e-3f, stop_f);
          ASSERT_EQ(stop_d, kStopNone) << robot.name << " " << law.name << " p = " << p.transpose();
          ASSERT_EQ(stop_f, kStopNone) << robot.name << " " << law.name << " (float) p = " << p.transpose();
          cmp.add(F_d, F_f);
          ++poses;
        }
        const double relative = cmp.relative();
        std::printf("[ float    ] %-20s %-14s %-20s %3d points |ΔF| %.2e N  %.1e of range %.1f N\n", robot.name.c_str(),
                    est == EstimatorKind::kAlphaBeta ? "alpha_beta" : "model_observer", law.name.c_str(), poses,
                    cmp.error, relative, cmp.range.width());
        EXPECT_LE(relative, 1e-3) << robot.name << " " << law.name;
      }
    }
  }
  EXPECT_GE(robots, 1);
}

TEST(FloatController, TheFloatStepsAreAllocationFree) {
  const io::RobotDescription huang = io::load_robot(test::source_path("config/robots/huang2025.yaml"));
  const io::RobotDescription minh = io::load_robot(test::source_path("config/robots/minh2020.yaml"));
  const prs3::Model<float> prs3_model(huang.prs3.cast<float>());
  const delta::Model<float> delta_model(minh.delta.cast<float>());
  ControllerConfigTpl<float> smc = base_config(EstimatorKind::kModelObserver).cast<float>();
  smc.controller = ControllerKind::kSlidingMode;
  ControllerConfigTpl<float> ct = base_config(EstimatorKind::kModelObserver).cast<float>();
  ct.controller = ControllerKind::kComputedTorque;
  Prs3ControllerTpl<float> prs3_controller(prs3_model, smc);
  DeltaControllerTpl<float> delta_controller(delta_model, ct);
  prs3::Configuration<double> c;
  ASSERT_EQ(prs3::compute_inverse_kinematics(prs3::Model<double>(huang.prs3), Vec3<double>(0.01, 0.05, 0.1), c),
            KinematicsStatus::kOk);
  delta::Configuration<double> dc;
  ASSERT_EQ(delta::compute_inverse_kinematics(delta::Model<double>(minh.delta), Vec3<double>(0.0, 0.0, -0.2), dc),
            KinematicsStatus::kOk);
  const ControllerInputTpl<float> in = counts_input<float>(c.h_m, huang.prs3.actuator);
  const ControllerInputTpl<float> din = counts_input<float>(dc.h_m, minh.delta.actuator);
  ASSERT_EQ(prs3_controller.start(in, 1e-3f), kStopNone);
  ASSERT_EQ(delta_controller.start(din), kStopNone);
  const Huang2025SlidingMode traj;
  const Minh2020Circle circle;
  test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    const float t = 1e-3f * static_cast<float>(k);
    EXPECT_EQ(prs3_controller.step(in, traj.sample(t), 1e-3f).stop_reason, kStopNone);
    EXPECT_EQ(delta_controller.step(din, circle.sample(t), 1e-3f).stop_reason, kStopNone);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace pkm::control
