#pragma once
/// \file mjcf.hpp
/// The MuJoCo export of a 3-PRS (docs/robot-format.md §MJCF export): the
/// frames of the URDF export (urdf.hpp) written as MJCF — per leg a slider
/// body on a `slide` joint along +Z and a rod body on a `hinge` about the
/// leg's hinge axis; the platform hung from rod 1 by a `ball` joint; the
/// spherical joints of legs 2 and 3 closed by `<equality><connect>` between
/// sites; a `<motor>` on each slide joint; the rotor inertia reflected on the
/// slider as the slide joint's `armature`. MuJoCo loads it as it is, and its
/// loops close (softly, by MuJoCo's constraint solver).

#include <string>

#include "pkm/prs3/model.hpp"

namespace pkm::io {

/// Integration step written in `<option timestep>`, s: 0.1 ms, ten steps per
/// 1 ms control period of `pkm sim` and `pkm run`.
inline constexpr double kMjcfTimestepS = 1e-4;

/// MJCF text for a parametric 3-PRS (what `pkm mjcf --robot X` writes); the
/// zero configuration (all qpos 0, the ball joint's quaternion 1 0 0 0) is the
/// home pose of the URDF export: sliders at h = 0, platform level and centred.
std::string write_prs3_mjcf(const prs3::Parameters<double>& parameters, const std::string& robot_name);

}  // namespace pkm::io
