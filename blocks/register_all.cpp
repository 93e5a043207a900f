#include "blocks/register_all.h"

namespace blocks {

void register_all(engine::Registry& r) {
  // Every block type declared beside its block (engine::BlockRegistration).
  for (const engine::BlockType& t : engine::builtin_block_types()) r.add(t);

  // Domain libraries (declare their register functions in blocks/register_all.h).
  register_cobot(r);
  register_cobot_feedback(r);
  register_cobot_hardware(r);
}

}  // namespace blocks
