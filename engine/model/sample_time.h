#pragma once
/// Sample times of blocks (Simulink semantics):
///   continuous  outputs computed at every solver evaluation (the default)
///   discrete    outputs and discrete states change only at hits t = offset + k * period and
///               are held in between; hits are counted in integer ticks of a base rate
///   constant    outputs depend on parameters only, computed once before the run
///   inherited   takes no rate of its own; evaluated like a continuous block (its inputs are
///               held between hits when they come from discrete blocks)

#include <string>

#include "engine/infra/errors.h"

namespace engine {

struct SampleTime {
  enum class Kind { kContinuous, kDiscrete, kConstant, kInherited };
  Kind kind = Kind::kContinuous;
  double period = 0.0;  ///< s, discrete only (> 0)
  double offset = 0.0;  ///< s, discrete only, 0 <= offset < period

  static SampleTime continuous() { return {}; }
  static SampleTime discrete(double period, double offset = 0.0) {
    return {Kind::kDiscrete, period, offset};
  }
  static SampleTime constant() { return {Kind::kConstant, 0.0, 0.0}; }
  static SampleTime inherited() { return {Kind::kInherited, 0.0, 0.0}; }

  bool is_discrete() const { return kind == Kind::kDiscrete; }
  std::string str() const {
    switch (kind) {
      case Kind::kContinuous: return "continuous";
      case Kind::kConstant: return "constant";
      case Kind::kInherited: return "inherited";
      case Kind::kDiscrete:
        return "discrete(" + format_double(period) + ", " + format_double(offset) + ")";
    }
    return "?";
  }
};

}  // namespace engine
