#pragma once
/// \file delta.hpp
/// Everything for the linear delta (Minh & Quyen 2020) in one include.

#include "pkm/delta/acceleration_kinematics.hpp"
#include "pkm/delta/configuration.hpp"
#include "pkm/delta/dynamics_model1.hpp"
#include "pkm/delta/dynamics_model2.hpp"
#include "pkm/delta/forward_kinematics.hpp"
#include "pkm/delta/inverse_kinematics.hpp"
#include "pkm/delta/leg_angles.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/motion_state.hpp"
#include "pkm/delta/projected_dynamics.hpp"
#include "pkm/delta/velocity_kinematics.hpp"
#include "pkm/delta/workspace.hpp"
