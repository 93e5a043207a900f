#pragma once
/// Test tolerances and the element-wise comparison near(a, b, tol):
///   |a - b| <= tol.abs + tol.rel * |b|   for every element
/// On failure it prints both values and the worst index (through doctest's INFO/CHECK).

#include <Eigen/Core>
#include <string>

namespace tests {

struct Tol {
  double abs = 0.0;
  double rel = 0.0;
};

inline constexpr Tol kExact{0.0, 0.0};          ///< sizes, indices, topology
inline constexpr Tol kRoundoff{1e-12, 1e-12};   ///< closed-form algebra
inline constexpr Tol kFiniteDiff{1e-7, 1e-7};   ///< central differences, h = 1e-5 max(1, |s|)
/// Trajectories against closed-form solutions: a run at (rtol, atol) is trusted to 10x.
inline constexpr Tol solver_tol(double rtol, double atol) { return {10.0 * atol, 10.0 * rtol}; }

/// Result of a comparison, convertible to bool; `message` says where it failed.
struct NearResult {
  bool ok = true;
  std::string message;
  explicit operator bool() const { return ok; }
};

NearResult near(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Tol tol);
NearResult near(double a, double b, Tol tol);

}  // namespace tests

/// CHECK_NEAR(a, b, tol): doctest check printing the near() message on failure. The
/// tolerance may be written inline: CHECK_NEAR(x, y, tests::Tol{1e-9, 0}).
#define CHECK_NEAR(a, b, ...)                                         \
  do {                                                                \
    const auto near_result_ = ::tests::near((a), (b), (__VA_ARGS__)); \
    INFO(near_result_.message);                                       \
    CHECK(near_result_.ok);                                           \
  } while (0)
#define REQUIRE_NEAR(a, b, ...)                                       \
  do {                                                                \
    const auto near_result_ = ::tests::near((a), (b), (__VA_ARGS__)); \
    INFO(near_result_.message);                                       \
    REQUIRE(near_result_.ok);                                         \
  } while (0)
