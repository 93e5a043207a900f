#pragma once
// A subsystem file on its own (`check`, `graph`, `draw` of fig_5_4_steering_rate.xml): its
// inports are the diagram's free inputs. They are bound to placeholder sources (FreeInput, zero
// of the size the consuming block declares) in a wrapper diagram, so that the file compiles and
// its shapes are known, instead of failing with "inport not connected".

#include <memory>
#include <string>
#include <vector>

#include "engine/model/diagram.h"

namespace blocksim {

/// Type name of the placeholder source blocks ("FreeInput").
inline constexpr const char* kFreeInputType = "FreeInput";

struct FreeInputs {
  std::shared_ptr<engine::Diagram> diagram;  ///< `d` itself, or the wrapper holding it
  std::vector<std::string> names;            ///< the free inputs (the file's inports), in order
  std::string sub_id;                        ///< id of `d` inside the wrapper ("" = no wrapper)
};

/// `d` unchanged when it has no inports; otherwise a wrapper diagram with `d` as subsystem
/// (id = d's name) and one FreeInput block "free_<name>" per inport connected to it. The size of
/// a free input is the declared size of the first input it feeds whose size is declared (1 when
/// every consumer inherits its size).
FreeInputs with_free_inputs(std::shared_ptr<engine::Diagram> d);

}  // namespace blocksim
