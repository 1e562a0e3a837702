/// \file reference.cpp
/// The C++ side of the Python tests (python/tests/test_pkmcore.py): the same
/// library calls the bindings make, results printed so that a double reads
/// back bit for bit (CSV: shortest round trip; run: %.17g).
///   pkmcore_python_reference ik|fk|id ROBOT_YAML IN_CSV OUT_CSV
///   pkmcore_python_reference run RUN_YAML
///   pkmcore_python_reference terms|forward|holding ROBOT_YAML IN_CSV OUT_CSV
///     (dynamics terms of the rows q,qd / forward dynamics of q,qd,F /
///     holding forces of q; columns by position; out: <name>_<k>, row-major)
///   pkmcore_python_reference sim ROBOT_YAML FORCE_CSV OUT_CSV ida|ode DURATION SUBSTEPS Z ALPHA BETA
///     (open loop as `pkm sim`, forces t,F1,F2,F3 interpolated)
///   pkmcore_python_reference identify ROBOT_YAML IN_CSV FRICTION
///     (rows z..ddbeta,F1..F3; prints "name value sigma" per estimate)
///   pkmcore_python_reference excite ROBOT_YAML DURATION RATE ITERATIONS OUT_CSV
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pkm/io/csv.hpp"
#include "pkm/io/dynamics_table.hpp"
#include "pkm/io/kinematics_table.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/projected_dynamics.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/holding_forces.hpp"
#include "pkm/prs3/joint_space_dynamics.hpp"
#include "pkm/rt/tracking_summary.hpp"
#include "pkm/sim/force_table.hpp"
#include "pkm/sim/open_loop.hpp"
#ifdef PKM_PYTHON_IDENT
#include "pkm/ident/base_parameters.hpp"
#include "pkm/ident/excitation.hpp"
#include "pkm/ident/identify.hpp"
#endif
#include "pkm/runs/run_assembly.hpp"
#include "pkm/runs/run_config.hpp"

namespace {

using namespace pkm;

Vec3<double> at(const std::vector<double>& row, std::size_t k) { return {row[k], row[k + 1], row[k + 2]}; }

/// Output rows of named 3-vectors and 3x3 matrices, columns <name>_<k>.
struct Out {
  io::CsvTable table;
  std::vector<double> row;
  void header(const std::vector<std::pair<std::string, int>>& blocks) {
    for (const auto& [name, size] : blocks)
      for (int k = 0; k < size; ++k) table.columns.push_back(name + "_" + std::to_string(k));
  }
  void put(const Mat3<double>& m) {
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) row.push_back(m(i, k));
  }
  void put(const Vec3<double>& v) { row.insert(row.end(), {v[0], v[1], v[2]}); }
  void put(double x) { row.push_back(x); }
  void end_row() {
    row.resize(table.columns.size(), std::numeric_limits<double>::quiet_NaN());
    table.rows.push_back(row);
    row.clear();
  }
};

int dynamics(const std::string& what, const io::RobotDescription& robot, const io::CsvTable& in, const char* out_path) {
  Out out;
  const bool delta = robot.mechanism == io::Mechanism::kLinearDelta3;
  if (what == "terms" && !delta) {
    out.header({{"M", 9}, {"C_qd", 3}, {"G", 3}, {"J_h", 9}, {"M_h", 9}, {"M_I", 9}, {"kinetic_energy", 1},
                {"potential_energy", 1}});
    const prs3::Model<double> m(robot.prs3);
    prs3::DynamicsData<double> data;
    for (const auto& r : in.rows) {
      if (prs3::compute_dynamics_terms(m, at(r, 0), at(r, 3), data) == KinematicsStatus::kOk) {
        out.put(data.M), out.put(data.C_qd), out.put(data.G), out.put(data.vel.J_h_q);
        out.put(prs3::slider_space_inertia(data)), out.put(prs3::motor_side_inertia(m, data));
        out.put(prs3::kinetic_energy(data)), out.put(prs3::potential_energy(m, data));
      }
      out.end_row();
    }
  } else if (what == "terms") {
    out.header({{"M_bar", 9}, {"C_bar", 9}, {"C_bar_hd", 3}, {"g_bar", 3}, {"M_x", 9}, {"c_x", 3}, {"g_x", 3},
                {"J_h", 9}});
    const delta::Model<double> m(robot.delta);
    delta::DeltaDynamicsData<double> data;
    for (const auto& r : in.rows) {
      if (delta::compute_projected_dynamics_at_position(m, delta::DeltaDynamicsModel::kModel1RigidBars, at(r, 0),
                                                        at(r, 3), data) == KinematicsStatus::kOk) {
        const auto& p = data.projected;
        out.put(p.M_bar), out.put(p.C_bar), out.put(p.C_bar_hd), out.put(p.g_bar);
        out.put(p.M_x), out.put(p.c_x), out.put(p.g_x), out.put(data.state.vel.J_h_p);
      }
      out.end_row();
    }
  } else if (what == "forward") {
    out.header({{"qdd", 3}});
    const prs3::Model<double> m(robot.prs3);
    prs3::DynamicsData<double> data;
    for (const auto& r : in.rows) {
      Vec3<double> qdd;
      if (prs3::compute_forward_dynamics(m, at(r, 0), at(r, 3), at(r, 6), prs3::PlatformWrench<double>{}, data,
                                         qdd) == KinematicsStatus::kOk) {
        out.put(qdd);
      }
      out.end_row();
    }
  } else {  // holding
    out.header({{"force", 3}});
    const prs3::Model<double> m(robot.prs3);
    prs3::DynamicsData<double> data;
    for (const auto& r : in.rows) {
      Vec3<double> F;
      if (prs3::compute_holding_forces_at_pose(m, at(r, 0), data, F) == KinematicsStatus::kOk) out.put(F);
      out.end_row();
    }
  }
  io::write_csv(out.table, std::string(out_path));
  return 0;
}

/// `pkm sim` with --force-csv, --method, --duration, --substeps and --start (apps/pkm/sim.cpp).
int simulate(char** argv) {
  const io::RobotDescription robot = io::load_robot(argv[2]);
  const io::CsvTable forces = io::read_csv(argv[3]);
  auto table = std::make_shared<sim::ForceTable>();
  for (const auto& r : forces.rows) {
    table->t_s.push_back(r[0]);
    table->force_N.push_back(at(r, 1));
  }
  sim::OpenLoopOptions opt;
  opt.duration_s = std::stod(argv[6]);
  opt.start_q = {std::stod(argv[8]), std::stod(argv[9]), std::stod(argv[10])};
  opt.plant.method = std::string(argv[5]) == "ode" ? sim::Method::kOde : sim::Method::kIda;
  opt.plant.ode.substeps = std::stoi(argv[7]);
  opt.plant.encoder_noise = false;
  opt.plant.clamp_force = false;
  io::CsvTable out;
  out.columns = sim::open_loop_columns();
  const sim::OpenLoopSummary sum = sim::simulate_open_loop(
      robot.prs3, opt, [table](double t) { return sim::interpolate_force(*table, t); },
      [&](const sim::MechanismState& s, double work) {
        const auto row = sim::open_loop_row(s, work);
        out.rows.emplace_back(row.begin(), row.end());
      });
  io::write_csv(out, std::string(argv[4]));
  std::printf("periods %ld\nmax_energy_drift %.17g\n", sum.periods, sum.max_energy_drift_J);
  return 0;
}

#ifdef PKM_PYTHON_IDENT
int identify(char** argv) {
  const io::RobotDescription robot = io::load_robot(argv[2]);
  const io::CsvTable in = io::read_csv(argv[3]);
  std::vector<ident::TaskSample> motion;
  std::vector<Vec3<double>> F;
  for (const auto& r : in.rows) {
    motion.push_back({at(r, 0), at(r, 3), at(r, 6)});
    F.push_back(at(r, 9));
  }
  ident::IdentificationOptions o;
  o.friction = ident::parse_friction_model(argv[4]);
  const ident::IdentificationResult res = ident::identify(robot.prs3, motion, F, {}, o);
  auto print = [](const ident::ParameterEstimate& e) { std::printf("%s\t%.17g\t%.17g\n", e.name.c_str(), e.value, e.sigma); };
  for (const auto& e : res.base_estimates) print(e);
  for (const auto& e : res.friction_estimates) print(e);
  if (res.efficiency) print(*res.efficiency);
  return 0;
}

/// `pkm excite` (apps/pkm/ident.cpp) with --duration, --rate, --iterations.
int excite(char** argv) {
  const io::RobotDescription robot = io::load_robot(argv[2]);
  const prs3::Model<double> model(robot.prs3);
  ident::ExcitationOptions o;
  o.iterations = std::stoi(argv[5]);
  const ident::ExcitationResult r = ident::optimise_excitation(model, ident::compute_base_parameters(model), o);
  io::write_csv(ident::sample_trajectory(model, r.trajectory, std::stod(argv[3]), std::stod(argv[4])),
                std::string(argv[6]));
  std::printf("condition_number %.17g\n", r.condition_number);
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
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
    if ((what == "terms" || what == "forward" || what == "holding") && argc == 5) {
      return dynamics(what, io::load_robot(argv[2]), io::read_csv(argv[3]), argv[4]);
    }
    if (what == "sim" && argc == 11) return simulate(argv);
#ifdef PKM_PYTHON_IDENT
    if (what == "identify" && argc == 5) return identify(argv);
    if (what == "excite" && argc == 7) return excite(argv);
#endif
    std::fprintf(stderr, "usage: %s ik|fk|id ROBOT IN OUT | run RUN_FILE | terms|forward|holding ROBOT IN OUT | "
                 "sim ROBOT FORCES OUT METHOD DURATION SUBSTEPS Z ALPHA BETA | identify ROBOT IN FRICTION | "
                 "excite ROBOT DURATION RATE ITERATIONS OUT\n", argv[0]);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
