#include "blocks/register_all.h"

namespace blocks {

void register_all(engine::Registry& r) {
  // Every block type declared beside its block (engine::BlockRegistration).
  for (const engine::BlockType& t : engine::builtin_block_types()) r.add(t.doc, t.factory);

  // Basic library (Simulink-style generic blocks).
  register_math(r);
  register_continuous(r);
  register_discrete(r);
  register_nonlinear(r);

  register_control(r);

  // Domain libraries (declare their register functions in blocks/register_all.h).
  register_arm(r);
}

}  // namespace blocks
