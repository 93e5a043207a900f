// Per-evaluation caches: WheelKinematics evaluates its closed form once per
// evaluation (two cached stages instead of once per output), ArcLengthEstimator its S-61
// iteration once (instead of once per output); the outputs are unchanged bit for bit.

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/cobot/arc_length_estimator.h"
#include "blocks/cobot/resize_kinematics.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"

namespace {

// Exact equality, element by element (the cache must not change a single bit).
bool same(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i])) return false;
  return true;
}

}  // namespace

TEST_CASE("WheelKinematics: the closed form (S-41..S-49) runs once per evaluation, same bits") {
  auto block = tests::make_block("WheelKinematics", {{"l_u", "0.7"}});
  tests::BlockHarness h(*block);
  const Eigen::Vector3d R(0.3, 0.4, 0.9), T(-0.33, 0.26, 0.907), kN(-0.235, -0.3, 0.05);
  const Eigen::Vector2d E(0.267, -0.52), dE(0.0145, 0.01), ddE(-0.0135, 0.002);
  const double U = 0.37;
  h.set("R", R).set("T", T).set("kN", kN).set("E", E).set("dE", dE).set("ddE", ddE).set("U", U);

  const blocks::cobot::WheelKinematics k = blocks::cobot::closed_form({R, T, kN}, {E, dE, ddE}, U, 0.7);
  const long before = h.cache_fills();
  CHECK(same(h.eval("t_i"), k.t));  // evaluates every output once
  // Two stages (first: from R, T, E, dE; second: adds kN, ddE), each filled once for all
  // seven outputs; before the cache the closed form ran once per output (six times).
  CHECK(h.cache_fills() - before == 2);
  CHECK(same(h.eval("kn_i"), k.kn));
  CHECK(same(h.eval("sigma_i"), Eigen::VectorXd::Constant(1, k.sigma)));
  CHECK(same(h.eval("u_i"), Eigen::VectorXd::Constant(1, k.u)));
  CHECK(same(h.eval("phi_dot_i"), Eigen::VectorXd::Constant(1, k.phi_dot)));
  CHECK(same(h.eval("phi_i"), Eigen::VectorXd::Constant(1, k.phi)));
  CHECK(h.cache_fills() - before == 2 * 6);  // six more evaluations, two fills each

  // A new input is seen: the cache belongs to one evaluation only.
  const Eigen::Vector3d T2(0.1, 0.99, 0.2);
  h.set("T", T2);
  CHECK(same(h.eval("t_i"), blocks::cobot::closed_form({R, T2, kN}, {E, dE, ddE}, U, 0.7).t));
}

TEST_CASE("ArcLengthEstimator: the S-61 iteration runs once per evaluation, same bits") {
  auto est = tests::make_block("ArcLengthEstimator", {{"path", "helix"}, {"init_iterations", "5"}});
  tests::BlockHarness h(*est);
  const Eigen::Vector3d R_c(0.46, 0.05, 0.1);
  h.set("R_c", R_c);
  const long before = h.cache_fills();
  const double s_hat = h.eval_scalar("s_hat");
  CHECK(h.cache_fills() - before == 1);  // four outputs, one iteration

  // The same numbers as the iteration done by hand with the block's own step (eq. (6.1)).
  auto ref = tests::make_block("WorkspaceReference", {{"path", "helix"}});
  tests::BlockHarness hr(*ref);
  const auto& block = dynamic_cast<const blocks::ArcLengthEstimator&>(*est);
  double s = 0.0;
  for (int k = 0; k < 6; ++k) s = block.step(s, R_c);
  CHECK(s_hat == s);
  hr.set("s", s);
  CHECK(same(h.eval("R_ref"), hr.eval("R")));
  CHECK(same(h.eval("T_ref"), hr.eval("T")));
  CHECK(same(h.eval("kN_ref"), hr.eval("kN")));
}
