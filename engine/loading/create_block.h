#pragma once
/// A block built from its XML attributes by its registered factory.

#include <memory>
#include <string>

#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/registry.h"

namespace engine {

/// Build a block of a registered type; throws ParameterError (bad attribute, or an attribute
/// no parameter of the type reads) or what the factory throws; an unknown type throws
/// std::out_of_range.
std::unique_ptr<Block> create_block(const Registry& registry, const std::string& type,
                                    const std::string& id, Attributes& attrs);

}  // namespace engine
