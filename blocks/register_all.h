#pragma once
/// The block library: every block type, declared beside its block (engine::BlockRegistration,
/// engine/model/registry.h), copied into a Registry.

#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {

/// Every built-in block type.
void register_all(engine::Registry& r);

}  // namespace blocks
