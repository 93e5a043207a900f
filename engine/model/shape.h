#pragma once
/// Signal shapes: scalar, n-vector, r x c matrix, or inherited (inferred at compile time).
/// Values are stored column-major (Eigen's default), so an n-vector and an n x 1 matrix are the
/// same signal.

#include <string>

namespace engine {

struct Shape {
  int rows = -1;  ///< -1: inherited (not yet known)
  int cols = -1;

  static constexpr Shape scalar() { return {1, 1}; }
  static constexpr Shape vector(int n) { return {n, 1}; }
  static constexpr Shape matrix(int r, int c) { return {r, c}; }
  static constexpr Shape inherited() { return {-1, -1}; }

  constexpr bool known() const { return rows >= 0 && cols >= 0; }
  constexpr int size() const { return known() ? rows * cols : -1; }
  constexpr bool is_scalar() const { return rows == 1 && cols == 1; }
  constexpr bool is_vector() const { return known() && cols == 1; }
  constexpr bool operator==(const Shape& o) const { return rows == o.rows && cols == o.cols; }

  /// "1", "3", "2x3" or "inherited"; vectors print their length only.
  std::string str() const {
    if (!known()) return "inherited";
    if (cols == 1) return std::to_string(rows);
    return std::to_string(rows) + "x" + std::to_string(cols);
  }
};

}  // namespace engine
