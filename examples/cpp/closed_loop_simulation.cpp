/// \file closed_loop_simulation.cpp
/// A closed loop against the simulated plant, put together by hand: the
/// 1 kHz controller a firmware runs (rt::Prs3ControlLoop: state estimate from
/// the encoder counts, computed-torque PD on the robot's model, Minh 2020
/// eq. (20)–(37)) against the simulated huang2025 3-PRS (sim::Plant: RK4 on
/// the minimal-coordinate dynamics, docs/forward-dynamics.md), which the
/// loop sees through quantised encoders (runs::SimPlantAdapter).
/// `pkm run` assembles the same pieces from a run file (runs::assemble_run).
///
///   closed_loop_simulation [ROBOT_FILE]   (default: the installed huang2025.yaml)
///
/// Prints the tracking error every 0.25 s; exit 0 when the platform ends within
/// 0.05 mm and 0.01° of the goal, else 1.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <exception>
#include <string>

#include <pkm/control/trajectory.hpp>
#include <pkm/io/robot_file.hpp>
#include <pkm/prs3.hpp>
#include <pkm/prs3/holding_forces.hpp>
#include <pkm/rt/prs3_loop.hpp>
#include <pkm/runs/sim_plant_adapter.hpp>
#include <pkm/sim/plant.hpp>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(PKMCORE_ROBOTS_DIR) + "/huang2025.yaml";
  pkm::io::RobotDescription robot;
  try {
    robot = pkm::io::load_robot(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "closed_loop_simulation: %s\n", e.what());
    return 2;
  }
  if (robot.mechanism != pkm::io::Mechanism::kPrs3) {
    std::fprintf(stderr, "closed_loop_simulation: %s is not a 3-PRS\n", path.c_str());
    return 2;
  }

  // The reference: a rest-to-rest quintic from the zero pose (z = α = β = 0), 20 mm up, α = 5°, β = −5°, in 1 s.
  const double deg = std::numbers::pi / 180.0;
  const pkm::Vec3<double> start = pkm::Vec3<double>::Zero();
  pkm::control::QuinticMove move;
  move.start = start;
  move.goal = pkm::Vec3<double>(0.020, 5.0 * deg, -5.0 * deg);
  move.duration_s = 1.0;

  // The controller: computed-torque PD, K_P = 2500 /s², K_D = 100 /s (critically damped
  // at 50 rad/s), the α–β filter on the encoder heights (the loop's default estimator).
  pkm::rt::LoopConfig config;
  config.period_ns = 1'000'000;  // 1 kHz
  config.controller = pkm::control::ControllerKind::kComputedTorque;
  config.computed_torque.kp = pkm::Vec3<double>::Constant(2500);
  config.computed_torque.kd = pkm::Vec3<double>::Constant(100);
  config.trajectory.kind = move;
  // Setup may throw (std::invalid_argument naming the key, e.g. non-Hurwitz gains); step() never does.
  pkm::rt::Prs3ControlLoop loop(pkm::prs3::Model<double>(robot.prs3), config);

  // The plant: the same robot, RK4, starting at rest at the start pose holding its weight.
  pkm::sim::PlantOptions plant_options;
  plant_options.method = pkm::sim::Method::kOde;
  pkm::sim::Plant plant(robot.prs3, plant_options);
  pkm::prs3::DynamicsData<double> data;
  pkm::Vec3<double> F_hold_N;
  if (pkm::prs3::compute_holding_forces_at_pose(plant.model(), start, data, F_hold_N) !=
      pkm::KinematicsStatus::kOk) {
    std::fprintf(stderr, "closed_loop_simulation: the start pose is not reachable\n");
    return 1;
  }
  if (plant.reset(start, pkm::Vec3<double>::Zero(), F_hold_N) != pkm::sim::SimStatus::kOk) {
    std::fprintf(stderr, "closed_loop_simulation: the plant cannot start at the start pose\n");
    return 1;
  }
  pkm::runs::SimPlantAdapter sensors_and_drives(plant);  // encoder counts in, forces out
  sensors_and_drives.prime();

  // The loop: what a 1 kHz timer interrupt would do, here as fast as it runs.
  const double dt_s = 1e-3;
  const int cycles = 1500;
  pkm::rt::SensorFrame frame;
  sensors_and_drives.read(frame);
  loop.start(frame, 0);
  double peak_force_N = 0;
  std::printf("%6s %14s %14s %14s\n", "t [s]", "e_z [mm]", "e_alpha [deg]", "e_beta [deg]");
  pkm::Vec3<double> error = pkm::Vec3<double>::Zero();
  for (int k = 0; k < cycles; ++k) {
    sensors_and_drives.read(frame);
    const pkm::Vec3<double>& F_N = loop.step(frame, static_cast<pkm::rt::Nanoseconds>(k) * config.period_ns);
    peak_force_N = std::max(peak_force_N, F_N.cwiseAbs().maxCoeff());
    sensors_and_drives.write(F_N);
    if (sensors_and_drives.advance(dt_s) != pkm::rt::PlantStatus::kOk || loop.stopped()) {
      std::fprintf(stderr, "closed_loop_simulation: stopped at t = %.3f s\n", (k + 1) * dt_s);
      return 1;
    }
    const double t_s = (k + 1) * dt_s;
    error = plant.state().q - move.sample(t_s).q;
    if ((k + 1) % 250 == 0) {
      std::printf("%6.3f %14.6f %14.6f %14.6f\n", t_s, error[0] * 1e3, error[1] / deg, error[2] / deg);
    }
  }
  std::printf("peak |F| %.2f N\n", peak_force_N);
  const bool ok = std::abs(error[0]) <= 0.05e-3 && std::abs(error[1]) <= 0.01 * deg &&
                  std::abs(error[2]) <= 0.01 * deg;
  std::puts(ok ? "closed_loop_simulation: OK" : "closed_loop_simulation: FAILED");
  return ok ? 0 : 1;
}
