#include "engine/loading/create_block.h"

#include <stdexcept>

#include "engine/infra/errors.h"

namespace engine {

std::unique_ptr<Block> create_block(const Registry& registry, const std::string& type,
                                    const std::string& id, Attributes& attrs) {
  const Registry::Entry* e = registry.find(type);
  if (!e)
    throw std::out_of_range("unknown block type '" + type + "'");
  attrs.set_documented(&e->doc.params);
  std::unique_ptr<Block> block = e->factory(id, attrs);
  attrs.set_documented(nullptr);
  ENGINE_DEMAND(block != nullptr);
  attrs.finish();
  return block;
}

}  // namespace engine
