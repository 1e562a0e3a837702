/// \file float_run_test.cpp
/// Closed-loop runs with the controller step in float (controller.scalar:
/// float) against the same runs in double, on the same simulated plant: the
/// README's main job (huang2025-smc: feedback linearisation + sliding mode,
/// Huang 2025 §4, encoder noise on) and the delta's computed torque
/// (minh2020-pd). Bound (docs/firmware.md): the plant's trajectory in the
/// float run within 5 µm (positions) and 5e-5 rad (angles) RMS of the
/// double run's, and the same safe outcome.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pkm/runs/run_assembly.hpp"
#include "test_data.hpp"

namespace pkm::runs {
namespace {

const std::vector<std::string> kRobots{test::source_path("config/robots")};


std::vector<rt::CycleRecord> run(const std::string& name, ControllerScalar scalar) {
  RunConfig c = load_run_config(test::source_path("config/runs/" + name + ".yaml"), kRobots);
  c.controller_scalar = scalar;
  const auto assembled = assemble_run(c, {});
  std::vector<rt::CycleRecord> records;
  const RunOutcome out = execute_run(*assembled, [&](const rt::CycleRecord& r) { records.push_back(r); });
  EXPECT_EQ(out.session.stop_reason, rt::kStopNone) << name;
  return records;
}

/// RMS over the run of the difference of the plant's true task coordinates.
Vec3<double> rms_difference(const std::vector<rt::CycleRecord>& a, const std::vector<rt::CycleRecord>& b) {
  Vec3<double> sum = Vec3<double>::Zero();
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t k = 0; k < n; ++k) sum += (a[k].q_true - b[k].q_true).cwiseAbs2();
  return (sum / static_cast<double>(n)).cwiseSqrt();
}

/// The RMS difference between a run in double and the same run perturbed by `perturb`.
template <class Perturb>
Vec3<double> sensitivity(const std::string& name, const Perturb& perturb) {
  RunConfig c = load_run_config(test::source_path("config/runs/" + name + ".yaml"), kRobots);
  std::vector<rt::CycleRecord> a, b;
  execute_run(*assemble_run(c, {}), [&](const rt::CycleRecord& r) { a.push_back(r); });
  perturb(c);
  execute_run(*assemble_run(c, {}), [&](const rt::CycleRecord& r) { b.push_back(r); });
  return rms_difference(a, b);
}

TEST(FloatRun, Huang2025SlidingModeWithTheSignFunctionLeavesItsBranchForAnyPerturbationOfFloatsSize) {
  // The README's main job, the paper's sign function (boundary_layer 0). Where
  // s chatters about 0, a perturbation flips a switching decision (ε = 1 m/s²
  // for one period) and the run continues on another branch. The double run
  // itself shows the threshold: a 1 nm offset in the controller's reading of
  // slider 1 keeps it on its branch, 10 nm (a quarter of an encoder count)
  // does not. Float holds a 0.5 m height to 30 nm (half an ulp), so no float
  // controller can stay on the double run's branch in z: the 5 µm z
  // bound is not met by this law, the angles' 5e-5 rad are
  // (docs/firmware.md, "Closed loop in float"). With a boundary layer every
  // bound holds (the next test).
  const std::vector<rt::CycleRecord> d = run("huang2025-smc", ControllerScalar::kDouble);
  const std::vector<rt::CycleRecord> f = run("huang2025-smc", ControllerScalar::kFloat);
  ASSERT_EQ(d.size(), f.size());
  ASSERT_GT(d.size(), 1000u);
  const Vec3<double> rms = rms_difference(d, f);
  const Vec3<double> one_nm = sensitivity("huang2025-smc", [](RunConfig& c) { c.loop.encoder_offset_m[0] = 1e-9; });
  const Vec3<double> ten_nm = sensitivity("huang2025-smc", [](RunConfig& c) { c.loop.encoder_offset_m[0] = 1e-8; });
  std::printf("[ float    ] huang2025-smc %zu cycles: RMS float − double z %.3g µm, α %.3g rad, β %.3g rad; "
              "double with slider 1 read 1 nm high: z %.3g µm, α %.3g rad, β %.3g rad; 10 nm high: z %.3g µm, "
              "α %.3g rad, β %.3g rad\n",
              d.size(), rms[0] * 1e6, rms[1], rms[2], one_nm[0] * 1e6, one_nm[1], one_nm[2], ten_nm[0] * 1e6,
              ten_nm[1], ten_nm[2]);
  EXPECT_LT(one_nm[0], 0.1e-6) << "1 nm should keep the double run on its branch";
  EXPECT_GT(ten_nm[0], 5e-6) << "10 nm should move the double run to another branch";
  EXPECT_GT(rms[0], 1e-6) << "float is expected on another branch (update docs/firmware.md if it is not)";
  EXPECT_LE(rms[1], 5e-5);
  EXPECT_LE(rms[2], 5e-5);
}

TEST(FloatRun, Huang2025SlidingModeWithABoundaryLayerInFloatTracksLikeDouble) {
  // The same run with a boundary layer φ = 1e-3 (sat(s/φ), a continuous law):
  // float within 5 µm and 5e-5 rad RMS of double.
  std::vector<rt::CycleRecord> d, f;
  RunConfig c = load_run_config(test::source_path("config/runs/huang2025-smc.yaml"), kRobots);
  c.loop.sliding_mode.boundary_layer.setConstant(1e-3);
  execute_run(*assemble_run(c, {}), [&](const rt::CycleRecord& r) { d.push_back(r); });
  c.controller_scalar = ControllerScalar::kFloat;
  const RunOutcome out = execute_run(*assemble_run(c, {}), [&](const rt::CycleRecord& r) { f.push_back(r); });
  EXPECT_EQ(out.session.stop_reason, rt::kStopNone);
  ASSERT_EQ(d.size(), f.size());
  const Vec3<double> rms = rms_difference(d, f);
  std::printf("[ float    ] huang2025-smc, boundary layer 1e-3: RMS float − double z %.3g µm, α %.3g rad, β %.3g rad\n",
              rms[0] * 1e6, rms[1], rms[2]);
  EXPECT_LE(rms[0], 5e-6);
  EXPECT_LE(rms[1], 5e-5);
  EXPECT_LE(rms[2], 5e-5);
}

TEST(FloatRun, Minh2020ComputedTorqueInFloatTracksLikeDouble) {
  const std::vector<rt::CycleRecord> d = run("minh2020-pd", ControllerScalar::kDouble);
  const std::vector<rt::CycleRecord> f = run("minh2020-pd", ControllerScalar::kFloat);
  ASSERT_EQ(d.size(), f.size());
  const Vec3<double> rms = rms_difference(d, f);
  std::printf("[ float    ] minh2020-pd %zu cycles: RMS float − double x %.3g µm, y %.3g µm, z %.3g µm\n", d.size(),
              rms[0] * 1e6, rms[1] * 1e6, rms[2] * 1e6);
  EXPECT_LE(rms.maxCoeff(), 5e-6);
}

TEST(FloatRun, ControllerScalarIsARunFileKey) {
  const std::string head = "robot: huang2025\nduration: 0.1\ntrajectory: {type: hold}\n";
  EXPECT_EQ(load_run_config_from_string(head + "controller: {type: sliding_mode}\n", "t.yaml", ".", kRobots)
                .controller_scalar,
            ControllerScalar::kDouble);
  EXPECT_EQ(load_run_config_from_string(head + "controller: {type: sliding_mode, scalar: float}\n", "t.yaml", ".",
                                        kRobots)
                .controller_scalar,
            ControllerScalar::kFloat);
  try {
    (void)load_run_config_from_string(head + "controller: {type: sliding_mode, scalar: half}\n", "t.yaml", ".", kRobots);
    ADD_FAILURE() << "accepted scalar: half";
  } catch (const RunConfigError& e) {
    EXPECT_EQ(e.key(), "controller.scalar") << e.what();
    EXPECT_NE(std::string(e.what()).find("double or float"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pkm::runs
