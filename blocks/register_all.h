#pragma once
/// Registration of every block library. Each category has its own register function in
/// blocks/<category>/register.cpp.

#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

/// Resize kinematics of the cobot (blocks/cobot/register.cpp).
void register_cobot(engine::Registry& r);
/// Feedback of chapter 6: arc-length estimator, workspace and resize compensation
/// (blocks/cobot/register_feedback.cpp).
void register_cobot_feedback(engine::Registry& r);
/// The cobot's plant model, steering motor and sensors of chapter 7
/// (blocks/cobot/register_hardware.cpp).
void register_cobot_hardware(engine::Registry& r);

/// All of the above (and the domain libraries as they are added).
void register_all(engine::Registry& r);

}  // namespace blocks
