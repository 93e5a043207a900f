#include "blocks/register_all.h"

namespace blocks {

void register_all(engine::Registry& r) {
  // Basic library (Simulink-style generic blocks).
  register_sources(r);
  register_math(r);
  register_continuous(r);
  register_discrete(r);
  register_nonlinear(r);

  // Domain libraries: added here by the lead as they land (declare their register functions
  // in blocks/register_all.h), e.g. register_control(r); register_arm(r);
  register_cobot(r);
}

}  // namespace blocks
