// The block library documents itself (`blocksim blocks`): every registered type has a
// datasheet whose ports match what an instance really declares, and the domain blocks cite
// the dissertation's equations.

#include <doctest/doctest.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <set>
#include <string>

#include "engine/attributes.h"
#include "engine/expression.h"
#include "engine/registry.h"
#include "tests/support/run_diagram.h"

namespace {

/// A documented port name matches an actual one: exactly, or as a numbered family
/// "in1..inN", which covers in1, in2, ... and the single-port form "in".
bool documented(const std::set<std::string>& names, const std::string& port) {
  if (names.count(port)) return true;
  for (const std::string& n : names) {
    const auto dots = n.find("..");
    if (dots == std::string::npos) continue;
    std::string prefix = n.substr(0, dots);
    while (!prefix.empty() && std::isdigit(static_cast<unsigned char>(prefix.back())))
      prefix.pop_back();
    if (port == prefix) return true;
    if (port.rfind(prefix, 0) == 0 && port.size() > prefix.size() &&
        port.find_first_not_of("0123456789", prefix.size()) == std::string::npos)
      return true;
  }
  return false;
}

}  // namespace

TEST_CASE("every registered block has a complete datasheet matching its ports") {
  const engine::Registry& reg = tests::registry();
  REQUIRE(reg.types().size() >= 29);
  for (const std::string& type : reg.types()) {
    CAPTURE(type);
    const engine::BlockDoc& doc = reg.find(type)->doc;
    CHECK(doc.type == type);
    CHECK_FALSE(doc.category.empty());
    CHECK_FALSE(doc.summary.empty());
    CHECK_FALSE(doc.equation.empty());
    if (doc.category == "cobot" || doc.category == "control")
      CHECK_FALSE(doc.reference.empty());  // equation numbers / SPEC sections
    // Build an instance from the documented examples of the required parameters.
    engine::Attributes::Raw raw;
    for (const engine::ParamDoc& p : doc.params) {
      CAPTURE(p.name);
      CHECK_FALSE(p.description.empty());
      if (p.default_value.empty()) {
        CHECK_FALSE(p.example.empty());  // a required parameter shows a valid value
        raw.emplace_back(p.name, p.example);
      }
    }
    const engine::ExpressionScope scope;
    engine::Attributes attrs("b", type, raw, scope);
    std::unique_ptr<engine::Block> block;
    REQUIRE_NOTHROW(block = reg.create(type, "b", attrs));
    std::set<std::string> documented_in, documented_out;
    for (const engine::PortDoc& p : doc.ports) {
      CHECK((p.dir == "in" || p.dir == "out"));
      (p.dir == "in" ? documented_in : documented_out).insert(p.name);
    }
    for (const auto& in : block->inputs()) {
      CAPTURE(in.name);
      CHECK(documented(documented_in, in.name));
    }
    for (const auto& out : block->outputs()) {
      CAPTURE(out.name);
      CHECK(documented(documented_out, out.name));
    }
  }
}

TEST_CASE("format_doc prints ports, parameters and the equation") {
  const engine::Registry& reg = tests::registry();
  const std::string text = engine::format_doc(reg.find("Integrator")->doc);
  CHECK(text.find("Integrator") != std::string::npos);
  CHECK(text.find("ports:") != std::string::npos);
  CHECK(text.find("parameters:") != std::string::npos);
  CHECK(text.find("dx/dt = u") != std::string::npos);
}

TEST_CASE("the README's block list names every registered block type") {
  std::ifstream f(std::string(BLOCKSIM_SOURCE_DIR) + "/README.md");
  REQUIRE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string readme = ss.str();
  for (const std::string& type : tests::registry().types()) {
    CAPTURE(type);
    CHECK(readme.find("| `" + type + "` |") != std::string::npos);
  }
}
