// The arm category as its declarations (blocks/arm/*.cpp) give it: its block types, the
// documentation of the ports a trajectory takes from `ports`, the documented defaults that
// are no plain number, and the names an unknown-attribute message offers.

#include <memory>
#include <set>
#include <string>

#include <doctest/doctest.h>

#include "engine/loading/datasheet.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/run_diagram.h"

TEST_CASE("the arm category has exactly the sixteen types of the KUKA arm library") {
  std::set<std::string> arm;
  for (const std::string& type : tests::registry().types())
    if (tests::registry().find(type)->doc.category == "arm") arm.insert(type);
  const std::set<std::string> expected = {
      "ApplyTransform",    "CartesianPointStorage", "ComposeTransform",  "CubicTrajectory",
      "CuboidSource",      "DhChain",               "EulerToRotation",   "InverseKinematics",
      "InvertTransform",   "JointMotor",            "MakeTransform",     "PositionErrorCheck",
      "QuinticTrajectory", "RelativeTransform",     "RotationToEuler",   "SplitTransform"};
  CHECK(arm == expected);
}

TEST_CASE("arm trajectories: every boundary input named in ports is declared with unit and "
          "description") {
  // The datasheet's example instance has no boundary inputs; an instance with all of them
  // shows what each declaration says.
  const auto block = tests::make_block(
      "QuinticTrajectory", {{"ports", "q0 qf v0 vf a0 af tf"}, {"t0", "0.5"}});
  REQUIRE(block->inputs().size() == 7);
  const std::string units[] = {"rad or m", "rad or m", "/s", "/s", "/s^2", "/s^2", "s"};
  for (std::size_t k = 0; k < 7; ++k) {
    const auto& in = block->inputs()[k];
    CAPTURE(in.name);
    CHECK(in.unit == units[k]);
    CHECK_FALSE(in.description.empty());
  }
  // The generated port rows of this instance: the inputs first, each described.
  const auto rows =
      engine::declared_port_rows(tests::registry().find("QuinticTrajectory")->doc, *block);
  REQUIRE(rows.size() == 10);
  CHECK(rows[0].name == "q0");
  CHECK(rows[0].size == "n");
  CHECK(rows[6].name == "tf");
  CHECK(rows[6].size == "1");
  for (const auto& r : rows) CHECK_FALSE(r.description.empty());
}

TEST_CASE("arm trajectories: ports=\"none\", the documented default, is the block without ports") {
  for (const char* type : {"CubicTrajectory", "QuinticTrajectory"}) {
    CAPTURE(type);
    const engine::Attributes::Raw base = {{"q0", "[0 1]"}, {"qf", "[1 3]"}, {"tf", "2"}};
    auto with_none = base;
    with_none.emplace_back("ports", "none");
    const auto plain = tests::make_block(type, base);
    std::unique_ptr<engine::Block> none;
    REQUIRE_NOTHROW(none = tests::make_block(type, with_none));
    CHECK(none->inputs().empty());
    for (const double t : {0.0, 0.7, 1.9, 2.5}) {
      tests::BlockHarness a(*plain), b(*none);
      a.set_time(t);
      b.set_time(t);
      for (const char* out : {"q", "qd", "qdd"}) CHECK(a.eval(out) == b.eval(out));  // exact
    }
    // "none" among boundary names is no name.
    with_none.back().second = "q0 none";
    auto without_q0 = with_none;
    std::erase_if(without_q0, [](const auto& kv) { return kv.first == "q0"; });
    CHECK_THROWS_AS(tests::make_block(type, without_q0), engine::ParameterError);
  }
}

TEST_CASE("arm: a misspelt optional parameter is named in the unknown-attribute message") {
  // Parameters with a default are asked for even when absent, so they are 'known' and the
  // did-you-mean finds them.
  auto message = [](const std::string& type, const engine::Attributes::Raw& raw) {
    try {
      tests::make_block(type, raw);
    } catch (const engine::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string tr =
      message("CubicTrajectory", {{"q0", "0"}, {"qf", "1"}, {"tf", "1"}, {"port", "q0"}});
  CHECK(tr.find("(known: ports, q0, qf, v0, vf, tf, t0)") != std::string::npos);
  CHECK(tr.find("did you mean 'ports'") != std::string::npos);
  const std::string dh = message("DhChain", {{"dh", "[1 0 0 0 1]"}, {"jointz", "R"}});
  CHECK(dh.find("(known: angles, dh, joints, frames, links, jacobian)") != std::string::npos);
  CHECK(dh.find("did you mean 'joints'") != std::string::npos);
  const std::string m = message("JointMotor", {{"vmax", "2"}});
  CHECK(m.find("(known: angles, order, gain, tau, v_max, q0)") != std::string::npos);
}
