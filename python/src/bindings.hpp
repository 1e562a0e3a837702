#pragma once
/// \file bindings.hpp
/// What the translation units of the Python module `pkmcore` share
/// (docs/python.md): NumPy rows in, the Table and Result types out, the
/// robot names, and the functions each concept's file (dynamics.cpp,
/// simulation.cpp, identification.cpp) registers on the module. Not a public
/// header of the library.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/kinematics_table.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/rt/telemetry_csv.hpp"

namespace pkm::python {

namespace py = pybind11;

/// Any array-like NumPy turns into C-contiguous float64.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---- names --------------------------------------------------------------

inline const char* mechanism_name(io::Mechanism mechanism) {
  return mechanism == io::Mechanism::kLinearDelta3 ? "linear_delta3" : "prs3";
}

inline std::vector<std::string> axis_names(io::Mechanism mechanism) {
  const rt::AxisNames a =
      mechanism == io::Mechanism::kLinearDelta3 ? rt::delta_axis_names() : rt::prs3_axis_names();
  return {a.begin(), a.end()};
}

inline std::vector<std::string> robot_directories() {
  std::vector<std::string> d;
  d.emplace_back(PKM_SOURCE_ROBOT_DIR);
  d.emplace_back(PKM_INSTALL_ROBOT_DIR);
  return d;
}

// ---- NumPy ⇄ tables -----------------------------------------------------

/// Rows of an (N, k) float64 array (a 1-D array of k values is one row);
/// ValueError naming the argument and the shape otherwise.
inline std::vector<std::vector<double>> rows_of(const Array& a, py::ssize_t k, const char* what) {
  py::ssize_t n = 0;
  if (a.ndim() == 1 && a.shape(0) == k) {
    n = 1;
  } else if (a.ndim() == 2 && a.shape(1) == k) {
    n = a.shape(0);
  } else {
    std::ostringstream s;
    s << what << ": expected an array of shape (N, " << k << ") or (" << k << ",), got shape (";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s << (d ? ", " : "") << a.shape(d);
    s << (a.ndim() == 1 ? ",)" : ")");
    throw py::value_error(s.str());
  }
  const double* data = a.data();
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(k)));
  for (py::ssize_t r = 0; r < n; ++r) {
    std::copy(data + r * k, data + (r + 1) * k, rows[static_cast<std::size_t>(r)].begin());
  }
  return rows;
}

/// A finished table, column-major, ready to become NumPy arrays (built without the GIL).
struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  ///< values[c][row]
  std::vector<std::string> reasons;         ///< per row, "" when the row was solved
  std::size_t rows{0};
};

inline Columns columns_of(const io::TableResult& result) {
  Columns c;
  const io::CsvTable& t = result.table;
  c.names = t.columns;
  c.rows = t.row_count();
  c.values.assign(t.columns.size(), std::vector<double>(c.rows));
  for (std::size_t r = 0; r < c.rows; ++r) {
    for (std::size_t k = 0; k < t.columns.size(); ++k) c.values[k][r] = t.rows[r][k];
  }
  c.reasons.assign(c.rows, std::string());
  for (const io::RowFailure& f : result.failures) {
    if (f.row >= 1 && f.row <= c.rows) c.reasons[f.row - 1] = f.reason;
  }
  return c;
}

inline py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// ---- results ------------------------------------------------------------

/// A table result: named columns as 1-D float64 arrays, the per-row reasons,
/// and groups of three columns as (N, 3) arrays (h, theta, q, force, ...).
class Table {
 public:
  Table(Columns c, std::map<std::string, std::vector<std::string>> groups)
      : names_(std::move(c.names)), reasons_(std::move(c.reasons)), groups_(std::move(groups)), rows_(c.rows) {
    for (std::size_t k = 0; k < names_.size(); ++k) columns_[names_[k]] = to_array(c.values[k]);
  }

  std::size_t rows() const { return rows_; }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::string>& reasons() const { return reasons_; }

  py::dict columns() const {
    py::dict d;
    for (const std::string& n : names_) d[py::str(n)] = columns_.at(n);
    return d;
  }

  bool has(const std::string& name) const { return columns_.count(name) != 0 || groups_.count(name) != 0; }

  py::object get(const std::string& name) const {
    if (name == "reachable" || name == "friction_converged") return as_bool(name);
    if (auto it = columns_.find(name); it != columns_.end()) return it->second;
    if (auto g = groups_.find(name); g != groups_.end()) return stack(g->second);
    throw py::key_error(name);
  }

  py::array stack(const std::vector<std::string>& names) const {
    py::array_t<double> out({static_cast<py::ssize_t>(rows_), static_cast<py::ssize_t>(names.size())});
    auto o = out.mutable_unchecked<2>();
    for (std::size_t k = 0; k < names.size(); ++k) {
      auto it = columns_.find(names[k]);
      if (it == columns_.end()) throw py::key_error(names[k]);
      auto c = it->second.unchecked<1>();
      for (std::size_t r = 0; r < rows_; ++r) o(r, k) = c(r);
    }
    return out;
  }

  py::array as_bool(const std::string& name) const {
    auto it = columns_.find(name);
    if (it == columns_.end()) throw py::key_error(name);
    py::array_t<bool> out(static_cast<py::ssize_t>(rows_));
    auto c = it->second.unchecked<1>();
    bool* o = out.mutable_data();
    for (std::size_t r = 0; r < rows_; ++r) o[r] = c(r) == 1.0;
    return out;
  }

  /// What is not per row (a simulation's or an excitation's summary); {} for the batch tables.
  const py::dict& summary() const { return summary_; }
  void set_summary(py::dict summary) { summary_ = std::move(summary); }

  std::vector<std::string> attributes() const {
    std::vector<std::string> a = names_;
    for (const auto& [g, _] : groups_) a.push_back(g);
    return a;
  }

 private:
  std::vector<std::string> names_;
  std::vector<std::string> reasons_;
  std::map<std::string, std::vector<std::string>> groups_;
  std::map<std::string, py::array_t<double>> columns_;
  std::size_t rows_{0};
  py::dict summary_;
};

inline std::vector<std::string> numbered(const std::string& stem) { return {stem + "1", stem + "2", stem + "3"}; }

/// Values of a result that are not rows of a table (dynamics terms,
/// identification), by attribute or item: r.M, r["M"], r.keys().
class Result {
 public:
  Result(std::string kind, py::dict values) : kind_(std::move(kind)), values_(std::move(values)) {}
  const std::string& kind() const { return kind_; }
  const py::dict& values() const { return values_; }
  bool has(const std::string& name) const { return values_.contains(py::str(name)); }
  py::object get(const std::string& name) const {
    if (!has(name)) throw py::key_error(name);
    return values_[py::str(name)];
  }
  py::list keys() const {
    py::list k;
    for (auto item : values_) k.append(item.first);
    return k;
  }

 private:
  std::string kind_;
  py::dict values_;
};

/// Row r of a 3-column row list as a vector.
inline Vec3<double> vec3_of(const std::vector<double>& row) { return {row[0], row[1], row[2]}; }

/// A (3,) float64 array.
inline py::array_t<double> vec3_array(const Vec3<double>& v) { return to_array({v[0], v[1], v[2]}); }

/// An (n, 3) float64 array from n·3 values, row-major.
inline py::array_t<double> rows3_array(const std::vector<double>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size() / 3), py::ssize_t{3}});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// An (n, 3, 3) float64 array from n·9 values, row-major.
inline py::array_t<double> mats3_array(const std::vector<double>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size() / 9), py::ssize_t{3}, py::ssize_t{3}});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// An (n,) bool array.
inline py::array_t<bool> bool_array(const std::vector<bool>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) a.mutable_data()[k] = v[k];
  return a;
}

/// Appends the 9 entries of m, row-major.
inline void append_matrix(const Mat3<double>& m, std::vector<double>& out) {
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) out.push_back(m(i, k));
}

/// Appends the 3 entries of v.
inline void append_vector(const Vec3<double>& v, std::vector<double>& out) {
  out.insert(out.end(), {v[0], v[1], v[2]});
}

/// A pkmcore.Robot for `description` (pkmcore.cpp, where Robot is bound).
py::object make_robot(io::RobotDescription description);

/// The rows of `arrays` (each (N, 3), named for errors), all with the same N;
/// ValueError naming `method`, the arrays and their row counts otherwise.
std::vector<std::vector<std::vector<double>>> same_length_rows(
    const char* method, const std::vector<std::pair<const Array*, const char*>>& arrays);

/// A robot loaded from a robot file: pkmcore.Robot. The kinematics, maps and
/// inverse dynamics are defined in pkmcore.cpp; dynamics.cpp, simulation.cpp
/// and identification.cpp add their methods from the description.
class Robot {
 public:
  explicit Robot(io::RobotDescription d) : d_(std::move(d)) {}

  const io::RobotDescription& description() const { return d_; }
  bool is_delta() const { return d_.mechanism == io::Mechanism::kLinearDelta3; }
  const Limits<double>& limits() const { return is_delta() ? d_.delta.limits : d_.prs3.limits; }

  Table inverse_kinematics(const Array& q) const;
  Table forward_kinematics(const Array& h, std::optional<std::array<double, 3>> guess = std::nullopt) const;
  Table inverse_dynamics(const Array& q, const Array& qd, const Array& qdd, bool friction,
                         std::optional<double> payload_mass, int max_iterations, double tolerance) const;
  Table workspace(std::optional<double> z, std::optional<std::tuple<double, double, int>> first,
                  std::optional<std::tuple<double, double, int>> second) const;
  Table ici(std::tuple<double, double, int> alpha, std::tuple<double, double, int> beta,
            std::tuple<double, double, int> z) const;
  py::tuple jacobian(const Array& q) const;

  std::map<std::string, std::vector<std::string>> groups() const {
    return {{"h", numbered("h")}, {"theta", numbered("theta")}, {"q", axis_names(d_.mechanism)}};
  }

 private:
  static void store(const Mat3<double>& m, double* out) {
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) out[3 * i + k] = m(i, k);
  }

  template <class F>
  Columns compute(std::vector<std::string> names, std::vector<std::vector<double>> rows, const F& f) const {
    io::CsvTable t;
    t.source = "<numpy>";
    t.columns = std::move(names);
    t.rows = std::move(rows);
    py::gil_scoped_release release;
    return columns_of(f(t));
  }

  io::RobotDescription d_;
};

/// Raises ValueError naming `method` unless `robot` is a prs3.
void require_prs3(const Robot& robot, const char* method);

// What each concept's file adds to pkmcore.Robot and the module.
void add_dynamics(py::module_& m, py::class_<Robot>& robot);     // dynamics.cpp
void add_simulation(py::module_& m, py::class_<Robot>& robot);   // simulation.cpp
void add_identification(py::module_& m, py::class_<Robot>& robot);  // identification.cpp

}  // namespace pkm::python
