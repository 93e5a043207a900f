#pragma once
/// Registration of every block library. Each category has its own register function in
/// blocks/<category>/register.cpp.

#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

void register_math(engine::Registry& r);
void register_continuous(engine::Registry& r);
void register_discrete(engine::Registry& r);
void register_nonlinear(engine::Registry& r);
/// Generic control blocks: PID, first-order lag, backward difference, angle wrap
/// (blocks/control/register.cpp).
void register_control(engine::Registry& r);
/// Industrial-arm library of the KUKA KR C 125/2 chapter (blocks/arm/register.cpp).
void register_arm(engine::Registry& r);

/// All of the above (and the domain libraries as they are added).
void register_all(engine::Registry& r);

}  // namespace blocks
