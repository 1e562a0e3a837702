// After initialisation, stepping allocates nothing (IDA plant, ODE plant),
// and the counter does see SUNDIALS' own allocations (negative control).
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "allocation_counter.hpp"
#include "pkm/sim/plant.hpp"
#include "sim_fixtures.hpp"

namespace pkm::sim {
namespace {

void expect_no_allocation(Method method, bool with_disturbance_function, bool held_command = false,
                          IdaLinearSolver linear_solver = IdaLinearSolver::kFixedSizeLu) {
  const prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  PlantOptions o;
  o.method = method;
  if (held_command) o.ida = held_command_options();
  o.ida.linear_solver = linear_solver;
  o.imu = {true, 1e-4};
  prs3::Parameters<double> noisy = p;
  noisy.actuator.encoder_noise_counts = 2.0;
  Plant plant(noisy, o);
  if (with_disturbance_function) {
    plant.set_disturbance_function([](double t, AppliedLoads<double>& loads) {
      loads.wrench.couple_W_Nm[0] += 0.01 * std::sin(20 * t);
    });
  }
  ASSERT_EQ(plant.reset(Vec3<double>(0.0, 0.05, -0.02), Vec3<double>(0.001, 0.02, 0.01)), SimStatus::kOk);
  SensorReadings r;
  // Warm-up (first steps grow IDA's order); then count.
  for (int k = 0; k < 20; ++k) ASSERT_EQ(plant.step(test::force_eq33(p, 1e-3 * k), 1e-3, r), SimStatus::kOk);
  test::AllocationCounter counter;
  for (int k = 20; k < 1520; ++k) {
    ASSERT_EQ(plant.step(test::force_eq33(p, 1e-3 * k), 1e-3, r), SimStatus::kOk);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  // Re-initialising (IDAReInit + consistent state) allocates nothing either.
  counter.reset();
  ASSERT_EQ(plant.reset(Vec3<double>(0.0, 0.01, 0.02)), SimStatus::kOk);
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(SimAllocation, IdaPlantStepsWithoutAllocating) { expect_no_allocation(Method::kIda, false); }
TEST(SimAllocation, IdaPlantWithDisturbanceFunctionStepsWithoutAllocating) {
  expect_no_allocation(Method::kIda, true);
}
TEST(SimAllocation, IdaPlantRestartingAtEveryCommandStepsWithoutAllocating) {
  expect_no_allocation(Method::kIda, false, /*held_command=*/true);
}
TEST(SimAllocation, IdaPlantWithSundialsDenseSolverStepsWithoutAllocating) {
  expect_no_allocation(Method::kIda, false, false, IdaLinearSolver::kSundialsDense);
}
TEST(SimAllocation, OdePlantStepsWithoutAllocating) { expect_no_allocation(Method::kOde, false); }

TEST(SimAllocation, CounterSeesSundialsAllocations) {
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  test::AllocationCounter counter;
  N_Vector v = N_VNew_Serial(18, ctx);
  EXPECT_GT(counter.allocations(), 0u);
  N_VDestroy(v);
  SUNContext_Free(&ctx);
}

}  // namespace
}  // namespace pkm::sim
