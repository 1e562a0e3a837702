/// \file reference.cpp
/// The C++ side of the Python tests (python/tests/test_pkmcore.py): the same
/// library calls the bindings make, results printed so that a double reads
/// back bit for bit (CSV: shortest round trip; run: %.17g).
///   pkmcore_python_reference ik|fk|id ROBOT_YAML IN_CSV OUT_CSV
///   pkmcore_python_reference run RUN_YAML
#include <cstdio>
#include <exception>
#include <string>

#include "pkm/io/csv.hpp"
#include "pkm/io/dynamics_table.hpp"
#include "pkm/io/kinematics_table.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/rt/tracking_summary.hpp"
#include "pkm/runs/run_assembly.hpp"
#include "pkm/runs/run_config.hpp"

int main(int argc, char** argv) {
  using namespace pkm;
  try {
    const std::string what = argc > 1 ? argv[1] : "";
    if ((what == "ik" || what == "fk" || what == "id") && argc == 5) {
      const io::RobotDescription robot = io::load_robot(argv[2]);
      const io::CsvTable in = io::read_csv(argv[3]);
      const io::TableResult r = what == "ik"   ? io::compute_ik_table(robot, in)
                                : what == "fk" ? io::compute_fk_table(robot, in)
                                               : io::compute_inverse_dynamics_table(robot, in);
      io::write_csv(r.table, std::string(argv[4]));
      return 0;
    }
    if (what == "run" && argc == 3) {
      const runs::RunConfig cfg = runs::load_run_config(argv[2], {PKM_SOURCE_ROBOT_DIR});
      const bool is_delta = cfg.robot.mechanism == io::Mechanism::kLinearDelta3;
      rt::TrackingSummary summary;
      if (is_delta) summary = rt::TrackingSummary(Vec3<double>::Constant(1e-5), 0.02);
      const auto run = runs::assemble_run(cfg, runs::RunOptions{});
      const runs::RunOutcome outcome = runs::execute_run(*run, [&](const rt::CycleRecord& r) { summary.add(r); });
      std::printf("cycles %llu\n", static_cast<unsigned long long>(outcome.session.cycles));
      std::printf("rms %.17g %.17g %.17g\n", summary.rms()[0], summary.rms()[1], summary.rms()[2]);
      std::printf("max_abs %.17g %.17g %.17g\n", summary.max_abs()[0], summary.max_abs()[1], summary.max_abs()[2]);
      std::printf("peak_force %.17g\n", summary.peak_force());
      return 0;
    }
    std::fprintf(stderr, "usage: %s ik|fk|id ROBOT IN OUT | run RUN_FILE\n", argv[0]);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
