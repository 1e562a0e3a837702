#pragma once
/// \file prs3.hpp
/// Everything for the 3-PRS in one include.

#include "pkm/prs3/acceleration_kinematics.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/joint_reactions.hpp"
#include "pkm/prs3/joint_space_dynamics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/parameter_check.hpp"
#include "pkm/prs3/parasitic_motion.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"
#include "pkm/prs3/workspace.hpp"
