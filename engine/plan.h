#pragma once
/// ExecPlan: the minor-step evaluation order of a CompiledDiagram as one contiguous array of
/// steps over the workspace's flat buffers. A step whose block returns a kernel
/// (Block::kernel(), engine/kernel.h) runs through one switch, with its offsets resolved at
/// compile time; the others call the output's calc function. Built once by compile();
/// immutable (indices and pointers to block parameters only), shared like the model.

#include <vector>

#include "engine/kernel.h"

namespace engine {

class CompiledDiagram;

struct PlanStep {
  Kernel kernel;        ///< op kNone: generic (the output's calc function)
  int entry = 0;        ///< index into CompiledDiagram::order
  int y = 0, ny = 0;    ///< output offset in signals, size
  int in_begin = 0;     ///< first of the block's inputs in ExecPlan::in_offset / in_size
  int nin = 0;
  int x = 0, xd = 0, mem = 0;  ///< the block's first continuous state, discrete state, memory
};

struct ExecPlan {
  std::vector<PlanStep> minor;  ///< CompiledDiagram::minor_order, as steps
  std::vector<int> in_offset;   ///< per (block, input) used by a step: offset in signals
  std::vector<int> in_size;
  int fast_steps = 0;           ///< steps that run a kernel
};

/// The plan of a compiled diagram (called by compile()).
ExecPlan build_plan(const CompiledDiagram& cd);

}  // namespace engine
