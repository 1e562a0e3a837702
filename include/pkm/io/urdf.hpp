#pragma once
/// \file urdf.hpp
/// The URDF route for a robot description (docs/robot-format.md §URDF):
/// each leg an ordinary branch base → slider (prismatic) → rod (revolute) →
/// massless cut link at the spherical joint, the platform hung from leg 1,
/// each loop closure a top-level `<loop_joint type="spherical">` element and the
/// actuated joints marked by `<transmission>` elements.

#include <string>

#include "pkm/io/robot_file.hpp"

namespace pkm::io {

/// Mass that write_prs3_urdf gives the links that move but are no body of
/// pkmcore's model (the dummy links rod_1_sphere_{x,y,z} of leg 1's spherical
/// joint), kg: MuJoCo refuses a moving body without mass and inertia (above
/// its mjMINVAL = 1e-15). read_prs3_urdf drops a mass up to this on a link that
/// is no body (docs/robot-format.md §Negligible inertia).
inline constexpr double kUrdfNegligibleMassKg = 1e-9;
/// Principal moments written with kUrdfNegligibleMassKg, and the rotational
/// inertia written for the sliders (a slider only translates, so the model has
/// none), kg m². read_prs3_urdf drops it likewise.
inline constexpr double kUrdfNegligibleInertiaKgm2 = 1e-12;
/// Slider speed limit written as the prismatic joints' `<limit velocity>` when
/// the robot has no limits.slider_speed_max, m/s.
inline constexpr double kUrdfDefaultSliderSpeedMps = 1.0;

/// URDF text for a parametric 3-PRS (what `pkm urdf --robot X` writes).
std::string write_prs3_urdf(const prs3::Parameters<double>& parameters,
                            const std::string& robot_name);

/// Reads the geometry and inertia of a 3-PRS from URDF text into `parameters`
/// (keys the URDF cannot hold — chart, actuator, limits — are left as given).
/// Throws RobotFileError naming `file_label` and the offending element.
void read_prs3_urdf(const std::string& urdf_text, const std::string& file_label,
                    prs3::Parameters<double>& parameters);

/// What read_prs3_urdf found besides the parameters.
struct UrdfReadInfo {
  bool has_payload_link{false};  ///< a link named "payload" fixed to the platform
};

/// As above, and reports what the URDF carried in `info`. Without a payload
/// link, `parameters.payload` is left as given.
void read_prs3_urdf(const std::string& urdf_text, const std::string& file_label,
                    prs3::Parameters<double>& parameters, UrdfReadInfo& info);

}  // namespace pkm::io
