/// \file dynamics.cpp
/// pkmcore.Robot's rigid-body dynamics terms, forward dynamics and holding
/// forces (docs/python.md "Dynamics terms"), batched over rows with the GIL
/// released. Each row is one call of the library function the controllers
/// and the plant use: prs3::compute_dynamics_terms (M, C q̇, G; Huang 2025
/// eq. (28)–(29), docs/dynamics.md), prs3::compute_forward_dynamics,
/// prs3::compute_holding_forces_at_pose, and for a delta
/// delta::compute_projected_dynamics_at_position (Minh 2020 eq. (20)–(21),
/// docs/delta-dynamics.md §4). A row that cannot be solved gives NaN and
/// ok = False with the library's status; it is not an exception.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "pkm/core/status.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/projected_dynamics.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/holding_forces.hpp"
#include "pkm/prs3/joint_space_dynamics.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::python {

using namespace pybind11::literals;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Per-row outputs: named blocks of 3 (vectors) or 9 (matrices) values, or 1 (scalars).
struct Batch {
  std::vector<std::string> names;
  std::vector<int> sizes;
  std::vector<std::vector<double>> values;
  std::vector<bool> ok;
  std::vector<std::string> status;

  Batch(std::vector<std::string> n, std::vector<int> s, std::size_t rows)
      : names(std::move(n)), sizes(std::move(s)), values(names.size()) {
    for (std::size_t k = 0; k < names.size(); ++k) values[k].reserve(rows * static_cast<std::size_t>(sizes[k]));
  }

  void put(std::size_t k, const Mat3<double>& m) { append_matrix(m, values[k]); }
  void put(std::size_t k, const Vec3<double>& v) { append_vector(v, values[k]); }
  void put(std::size_t k, double x) { values[k].push_back(x); }

  /// A row that failed: NaN in every block.
  void fail(KinematicsStatus s) {
    for (std::size_t k = 0; k < names.size(); ++k) values[k].insert(values[k].end(), sizes[k], kNaN);
    ok.push_back(false);
    status.emplace_back(to_string(s));
  }
  void done() {
    ok.push_back(true);
    status.emplace_back(to_string(KinematicsStatus::kOk));
  }

  Result result(const std::string& kind) const {
    py::dict d;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (sizes[k] == 9) {
        d[py::str(names[k])] = mats3_array(values[k]);
      } else if (sizes[k] == 3) {
        d[py::str(names[k])] = rows3_array(values[k]);
      } else {
        d[py::str(names[k])] = to_array(values[k]);
      }
    }
    d["ok"] = bool_array(ok);
    d["status"] = status;
    return Result(kind, d);
  }
};

delta::DeltaDynamicsModel delta_model(const std::string& name) {
  if (name == "rigid_bars") return delta::DeltaDynamicsModel::kModel1RigidBars;
  if (name == "point_masses") return delta::DeltaDynamicsModel::kModel2PointMasses;
  throw py::value_error("dynamics_terms: model must be 'rigid_bars' (Minh 2020 Model 1) or 'point_masses' (Model 2), got '" +
                        name + "'");
}

Result dynamics_terms(const Robot& robot, const Array& q, const std::optional<Array>& qd, const std::string& model) {
  std::vector<std::vector<double>> rq;
  std::vector<std::vector<double>> rqd;
  if (qd) {
    auto rows = same_length_rows("dynamics_terms", {{&q, "q"}, {&*qd, "qd"}});
    rq = std::move(rows[0]);
    rqd = std::move(rows[1]);
  } else {
    rq = rows_of(q, 3, "dynamics_terms: q");
    rqd.assign(rq.size(), std::vector<double>(3, 0.0));
  }
  const std::size_t n = rq.size();
  if (!robot.is_delta()) {
    Batch b({"M", "C_qd", "G", "J_h", "M_h", "M_I", "kinetic_energy", "potential_energy"}, {9, 3, 3, 9, 9, 9, 1, 1}, n);
    {
      py::gil_scoped_release release;
      const prs3::Model<double> m(robot.description().prs3);
      prs3::DynamicsData<double> data;
      for (std::size_t r = 0; r < n; ++r) {
        const KinematicsStatus s = prs3::compute_dynamics_terms(m, vec3_of(rq[r]), vec3_of(rqd[r]), data);
        if (s != KinematicsStatus::kOk) {
          b.fail(s);
          continue;
        }
        b.put(0, data.M);
        b.put(1, data.C_qd);
        b.put(2, data.G);
        b.put(3, data.vel.J_h_q);
        b.put(4, prs3::slider_space_inertia(data));
        b.put(5, prs3::motor_side_inertia(m, data));
        b.put(6, prs3::kinetic_energy(data));
        b.put(7, prs3::potential_energy(m, data));
        b.done();
      }
    }
    return b.result("dynamics_terms");
  }
  const delta::DeltaDynamicsModel which = delta_model(model);
  Batch b({"M_bar", "C_bar", "C_bar_hd", "g_bar", "M_x", "c_x", "g_x", "J_h"}, {9, 9, 3, 3, 9, 3, 3, 9}, n);
  {
    py::gil_scoped_release release;
    const delta::Model<double> m(robot.description().delta);
    delta::DeltaDynamicsData<double> data;
    for (std::size_t r = 0; r < n; ++r) {
      const KinematicsStatus s =
          delta::compute_projected_dynamics_at_position(m, which, vec3_of(rq[r]), vec3_of(rqd[r]), data);
      if (s != KinematicsStatus::kOk) {
        b.fail(s);
        continue;
      }
      const delta::ProjectedDynamics<double>& p = data.projected;
      b.put(0, p.M_bar);
      b.put(1, p.C_bar);
      b.put(2, p.C_bar_hd);
      b.put(3, p.g_bar);
      b.put(4, p.M_x);
      b.put(5, p.c_x);
      b.put(6, p.g_x);
      b.put(7, data.state.vel.J_h_p);
      b.done();
    }
  }
  return b.result("dynamics_terms");
}

Result forward_dynamics(const Robot& robot, const Array& q, const Array& qd, const Array& force) {
  require_prs3(robot, "forward_dynamics");
  auto rows = same_length_rows("forward_dynamics", {{&q, "q"}, {&qd, "qd"}, {&force, "force"}});
  const std::size_t n = rows[0].size();
  Batch b({"qdd"}, {3}, n);
  {
    py::gil_scoped_release release;
    const prs3::Model<double> m(robot.description().prs3);
    prs3::DynamicsData<double> data;
    for (std::size_t r = 0; r < n; ++r) {
      Vec3<double> qdd;
      const KinematicsStatus s = prs3::compute_forward_dynamics(m, vec3_of(rows[0][r]), vec3_of(rows[1][r]),
                                                                vec3_of(rows[2][r]), prs3::PlatformWrench<double>{},
                                                                data, qdd);
      if (s != KinematicsStatus::kOk) {
        b.fail(s);
        continue;
      }
      b.put(0, qdd);
      b.done();
    }
  }
  return b.result("forward_dynamics");
}

Result holding_forces(const Robot& robot, const Array& q) {
  const auto rq = rows_of(q, 3, "holding_forces: q");
  const std::size_t n = rq.size();
  Batch b({"force"}, {3}, n);
  {
    py::gil_scoped_release release;
    if (robot.is_delta()) {
      const delta::Model<double> m(robot.description().delta);
      delta::DeltaDynamicsData<double> data;
      for (std::size_t r = 0; r < n; ++r) {
        const KinematicsStatus s = delta::compute_projected_dynamics_at_position(
            m, delta::DeltaDynamicsModel::kModel1RigidBars, vec3_of(rq[r]), Vec3<double>(Vec3<double>::Zero()), data);
        if (s != KinematicsStatus::kOk) {
          b.fail(s);
          continue;
        }
        b.put(0, data.projected.g_bar);  // F = ḡ at ḣ = ḧ = 0 (Minh 2020 eq. (20))
        b.done();
      }
    } else {
      const prs3::Model<double> m(robot.description().prs3);
      prs3::DynamicsData<double> data;
      for (std::size_t r = 0; r < n; ++r) {
        Vec3<double> F;
        const KinematicsStatus s = prs3::compute_holding_forces_at_pose(m, vec3_of(rq[r]), data, F);
        if (s != KinematicsStatus::kOk) {
          b.fail(s);
          continue;
        }
        b.put(0, F);
        b.done();
      }
    }
  }
  return b.result("holding_forces");
}

}  // namespace

void add_dynamics(py::module_& /*m*/, py::class_<Robot>& robot) {
  robot
      .def("dynamics_terms", &dynamics_terms, "q"_a, "qd"_a = py::none(), py::kw_only(), "model"_a = "rigid_bars",
           "Rigid-body dynamics terms at each row of q, qd (N, 3 each; qd None: at rest). A 3-PRS, "
           "q = (z, alpha, beta): M(q) q'' + C q' + G = J_h^T F (Huang 2025 eq. (28)-(29)); returns a "
           "Result with M (N, 3, 3) task-space inertia, C_qd (N, 3) Coriolis/centrifugal force C(q, q') q', "
           "G (N, 3) gravity force, J_h (N, 3, 3) dh/dq, M_h (N, 3, 3) slider-space inertia J_h^-T M J_h^-1 "
           "[kg], M_I (N, 3, 3) motor-side inertia (P/2pi) M_h [kg m] (Wang 2016 eq. (25)), kinetic_energy, "
           "potential_energy (N,) [J]. A delta, q = platform position p [m]: the minimal form "
           "M_bar h'' + C_bar h' + g_bar = F of model 'rigid_bars' or 'point_masses' (Minh 2020 eq. (20)-(21)): "
           "M_bar, C_bar, C_bar_hd, g_bar, the task-space M_x, c_x, g_x, J_h = dh/dp. Always ok (N,) bool and "
           "status (list of str); NaN where ok is False.")
      .def("forward_dynamics", &forward_dynamics, "q"_a, "qd"_a, "force"_a,
           "Accelerations q'' = M^-1 (J_h^T F - C q' - G) of a 3-PRS at each row of q, qd under slider "
           "forces force (N, 3 each, N along +Z), frictionless, no external wrench. Returns a Result with "
           "qdd (N, 3), ok, status.")
      .def("holding_forces", &holding_forces, "q"_a,
           "Slider forces [N, along +Z] that hold the platform at rest at each row of q (a 3-PRS: "
           "J_h^T F = G(q); a delta at position p: F = g_bar of the rigid-bar model). Returns a Result "
           "with force (N, 3), ok, status.");
}

}  // namespace pkm::python
