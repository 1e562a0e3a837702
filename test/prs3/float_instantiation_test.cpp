// The kinematics of both mechanisms instantiated for Scalar = float, compiled
// with -Wdouble-promotion -Wfloat-conversion -Werror (test/prs3/CMakeLists.txt):
// a double literal, a double tolerance or a value_of() comparison in a float
// instantiation promotes the arithmetic to double (software double on a
// Cortex-M4F, __aeabi_d*) and fails this build. docs/firmware.md.
//
// No floating-point gtest macros here: EXPECT_NEAR promotes its float
// arguments to double itself. Accuracy is float_accuracy_test.cpp's job.
#include <gtest/gtest.h>

#include "pkm/core/scalar.hpp"

// value_of() converts to double; in a float instantiation of the kinematics it
// would be software double arithmetic. Deleting its float specialisation makes
// any such call a compile error in this TU (real_value() keeps the precision).
template <>
double pkm::value_of<float>(const float&) = delete;

// Two shared headers give their float parameters defaults written as double
// literals (`Scalar lead_m{0.005}`, `Scalar stribeck_velocity{0.01}`): constant
// conversions done by the compiler, no double arithmetic at run time, but
// -Wfloat-conversion flags them. They are outside the kinematics; docs/firmware.md.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wfloat-conversion"
#include "pkm/core/actuator.hpp"
#include "pkm/core/friction.hpp"
#pragma GCC diagnostic pop

#include "pkm/delta/acceleration_kinematics.hpp"
#include "pkm/delta/forward_kinematics.hpp"
#include "pkm/delta/inverse_kinematics.hpp"
#include "pkm/delta/velocity_kinematics.hpp"
#include "pkm/prs3/acceleration_kinematics.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/parasitic_motion.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"

namespace pkm {

// Every kinematics entry point, for float.
namespace prs3 {
template KinematicsStatus compute_inverse_kinematics<float>(const Model<float>&, const Vec3<float>&,
                                                            Configuration<float>&);
template Vec3<float> compute_rod_angles<float>(const Model<float>&, const Configuration<float>&);
template ParasiticMotion<float> compute_parasitic_motion_closed_form<float>(const Model<float>&, const float&,
                                                                            const float&);
template KinematicsStatus solve_parasitic_motion_numerically<float>(const Model<float>&, const float&,
                                                                    const float&, ParasiticMotion<float>&, int);
template KinematicsStatus compute_parasitic_motion<float>(const Model<float>&, const float&, const float&,
                                                          ParasiticMotion<float>&);
template Vec3<float> forward_kinematics_cold_start<float>(const Model<float>&, const Vec3<float>&);
template BasicForwardKinematicsReport<float> compute_forward_kinematics<float>(
    const Model<float>&, const Vec3<float>&, const Vec3<float>&, Configuration<float>&, Mat3<float>&,
    const BasicForwardKinematicsOptions<float>&);
template KinematicsStatus compute_velocity_kinematics<float>(const Model<float>&, const Configuration<float>&,
                                                             VelocityKinematics<float>&);
template KinematicsStatus compute_slider_jacobian<float>(const Model<float>&, const Configuration<float>&,
                                                         Mat3<float>&);
template void compute_motion_rates<float>(const Model<float>&, const Configuration<float>&,
                                          const VelocityKinematics<float>&, const Vec3<float>&,
                                          MotionRates<float>&);
}  // namespace prs3

namespace delta {
template KinematicsStatus compute_inverse_kinematics<float>(const Model<float>&, const Vec3<float>&,
                                                            Configuration<float>&);
template BasicForwardKinematicsReport<float> compute_forward_kinematics<float>(const Model<float>&,
                                                                               const Vec3<float>&,
                                                                               Configuration<float>&);
template KinematicsStatus compute_velocity_kinematics<float>(const Model<float>&, const Configuration<float>&,
                                                             VelocityKinematics<float>&);
template void compute_motion_rates<float>(const Model<float>&, const Configuration<float>&,
                                          const VelocityKinematics<float>&, const Vec3<float>&,
                                          MotionRates<float>&);
}  // namespace delta

namespace {

prs3::Parameters<float> huang2025_float() {
  prs3::Parameters<float> p;  // Huang 2025 Table 1 geometry
  p.base_radius_m = 0.31f;
  p.platform_radius_m = 0.15f;
  p.rod_length_m = 0.30f;
  return p;
}

TEST(FloatInstantiation, Prs3KinematicsRunInFloat) {
  const prs3::Model<float> model(huang2025_float());
  EXPECT_TRUE(model.equally_spaced());  // float azimuths still take the closed form
  prs3::Configuration<float> c, fk;
  ASSERT_EQ(prs3::compute_inverse_kinematics(model, Vec3<float>(0.01f, 0.2f, -0.1f), c), KinematicsStatus::kOk);
  prs3::VelocityKinematics<float> v;
  ASSERT_EQ(prs3::compute_velocity_kinematics(model, c, v), KinematicsStatus::kOk);
  prs3::MotionRates<float> r;
  prs3::compute_motion_rates(model, c, v, Vec3<float>(0.1f, 0.5f, -0.5f), r);
  EXPECT_TRUE(r.hdd_bias.allFinite());
  Mat3<float> J;
  const prs3::BasicForwardKinematicsReport<float> cold =
      prs3::compute_forward_kinematics(model, c.h_m, prs3::forward_kinematics_cold_start(model, c.h_m), fk, J);
  EXPECT_EQ(cold.status, KinematicsStatus::kOk);
  // A float report converts to the double report other code keeps.
  const prs3::ForwardKinematicsReport kept = cold;
  EXPECT_EQ(kept.status, KinematicsStatus::kOk);
  EXPECT_EQ(kept.iterations, cold.iterations);
}

TEST(FloatInstantiation, DeltaKinematicsRunInFloat) {
  delta::Parameters<float> p;  // Minh 2020 §5 geometry
  p.base_radius_m = 0.16f;
  p.platform_radius_m = 0.029f;
  p.rod_length_m = 0.242f;
  const delta::Model<float> model(p);
  delta::Configuration<float> c, fk;
  ASSERT_EQ(delta::compute_inverse_kinematics(model, Vec3<float>(0.02f, -0.03f, -0.2f), c), KinematicsStatus::kOk);
  delta::VelocityKinematics<float> v;
  ASSERT_EQ(delta::compute_velocity_kinematics(model, c, v), KinematicsStatus::kOk);
  delta::MotionRates<float> r;
  delta::compute_motion_rates(model, c, v, Vec3<float>(0.1f, 0.2f, -0.1f), r);
  EXPECT_TRUE(r.s12dd_bias.allFinite());
  const delta::BasicForwardKinematicsReport<float> rep = delta::compute_forward_kinematics(model, c.h_m, fk);
  EXPECT_EQ(rep.status, KinematicsStatus::kOk);
}

}  // namespace
}  // namespace pkm
