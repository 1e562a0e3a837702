/// \file core_consumer.cpp
/// Downstream use of pkm::core alone (Eigen only, -fno-exceptions -fno-rtti):
/// the huang2025 3-PRS built in code, inverse kinematics at the home pose.
/// Exits non-zero unless every slider sits at h = 0.2537715508 m.

#include <cmath>
#include <cstdio>

#include <pkm/prs3.hpp>

int main() {
  // huang2025: Huang 2025 Table 1 (config/robots/huang2025.yaml), slider above.
  pkm::prs3::Parameters<double> parameters;
  parameters.base_radius_m = 0.310;
  parameters.platform_radius_m = 0.150;
  parameters.rod_length_m = 0.300;
  parameters.slider_branch = pkm::prs3::SliderBranch::kAbove;
  const pkm::prs3::Model<double> model(parameters);

  pkm::prs3::Configuration<double> config;
  const pkm::Vec3<double> q_home = pkm::Vec3<double>::Zero();  // z = α = β = 0
  const pkm::KinematicsStatus status = pkm::prs3::compute_inverse_kinematics(model, q_home, config);
  if (status != pkm::KinematicsStatus::kOk) {
    std::printf("pkm_consumer_core: inverse kinematics failed: %.*s\n",
                static_cast<int>(pkm::to_string(status).size()), pkm::to_string(status).data());
    return 1;
  }

  // Level platform at z = 0: hᵢ = √(l² − (R − r)²) = √0.0644 (Huang 2025 eq. (9)).
  const double h_expected_m = 0.2537715508;
  int failures = 0;
  for (int i = 0; i < 3; ++i) {
    const double error_m = std::fabs(config.h_m[i] - h_expected_m);
    std::printf("pkm_consumer_core: h%d = %.10f m (expected %.10f, |error| %.1e)\n", i + 1,
                config.h_m[i], h_expected_m, error_m);
    if (!(error_m < 1e-10)) ++failures;
  }
  if (failures != 0) return 1;
  std::puts("pkm_consumer_core: OK");
  return 0;
}
