#pragma once
/// Building blocks in tests as the loader does: a registered type from XML-style attributes,
/// with every block library registered (tests::registry()).

#include <Eigen/Core>
#include <initializer_list>
#include <memory>
#include <string>

#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/loading/expression.h"

namespace tests {

/// The block `type` with attributes `raw` (evaluated in `scope`), finish() checked.
/// Throws what the factory throws (engine::ParameterError for a rejected attribute).
std::unique_ptr<engine::Block> make_block(const std::string& type, engine::Attributes::Raw raw,
                                          const engine::ExpressionScope& scope = {},
                                          const std::string& id = "b");

/// A column vector from a list: vec({1, 2, 3}).
Eigen::VectorXd vec(std::initializer_list<double> v);

}  // namespace tests
