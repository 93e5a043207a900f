#pragma once
/// Port naming of the basic blocks: "in"/"out" when a block has one such port, "in1".."inN"
/// ("out1".."outN") when it has several.

#include <string>

namespace blocks {

/// Name of port i (0-based) of n ports with stem `stem`: "in" when n == 1, else "in<i+1>".
inline std::string numbered_port(const std::string& stem, int i, int n) {
  return n == 1 ? stem : stem + std::to_string(i + 1);
}

}  // namespace blocks
