#include "tests/support/make_block.h"
#include "engine/loading/create_block.h"

#include "tests/support/run_diagram.h"

namespace tests {

std::unique_ptr<engine::Block> make_block(const std::string& type, engine::Attributes::Raw raw,
                                          const engine::ExpressionScope& scope,
                                          const std::string& id) {
  engine::Attributes attrs(id, type, std::move(raw), scope);
  auto block = engine::create_block(registry(), type, id, attrs);
  attrs.finish();
  return block;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

}  // namespace tests
