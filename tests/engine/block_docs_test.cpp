// The block library documents itself (`blocksim blocks`): every registered type has a
// datasheet whose ports match what an instance really declares, and the domain blocks cite
// the dissertation's equations.

#include <doctest/doctest.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <set>
#include <string>

#include "engine/loading/attributes.h"
#include "engine/loading/create_block.h"
#include "engine/loading/datasheet.h"
#include "engine/loading/expression.h"
#include "engine/model/registry.h"
#include "tests/support/run_diagram.h"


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
    REQUIRE_NOTHROW(block = engine::create_block(reg, type, "b", attrs));
    for (const engine::PortDoc& p : doc.ports) CHECK((p.dir == "in" || p.dir == "out"));
    // The printed table is generated from the declared ports; each needs a description, from
    // its declaration or from the doc.
    for (const engine::PortDoc& row : engine::declared_port_rows(doc, *block)) {
      CAPTURE(row.name);
      CHECK_FALSE(row.description.empty());
    }
  }
}

TEST_CASE("documented port rows agree with the declared ports: sizes and units") {
  // The datasheet's port table is generated from the declarations (engine/loading/datasheet.h); the
  // BlockDoc rows that remain must not contradict them: a plain-number documented size is the
  // declared one, and a documented unit is the declared unit (a declared "" or "-" means
  // dimensionless or unstated, then the doc's unit stands).
  const engine::Registry& reg = tests::registry();
  for (const std::string& type : reg.types()) {
    CAPTURE(type);
    const engine::BlockDoc& doc = reg.find(type)->doc;
    std::unique_ptr<engine::Block> block;
    REQUIRE_NOTHROW(block = engine::example_block(reg, type));
    auto check = [&](const std::string& dir, const std::string& name, const engine::Shape& shape,
                     const std::string& unit) {
      for (const engine::PortDoc& p : doc.ports) {
        if (p.dir != dir || p.name != name) continue;
        CAPTURE(name);
        if (engine::plain_size(p.size) && shape.known()) CHECK(p.size == shape.str());
        if (!unit.empty() && unit != "-") CHECK(engine::port_unit(p.unit) == unit);
      }
    };
    for (const auto& in : block->inputs()) check("in", in.name, in.shape, in.unit);
    for (const auto& out : block->outputs()) check("out", out.name, out.shape, out.unit);
    // The generated table has a row for every declared port.
    const auto rows = engine::declared_port_rows(doc, *block);
    CHECK(rows.size() >= block->inputs().size() + block->outputs().size());
  }
}

TEST_CASE("the generated port table takes unit and size from the declaration") {
  // Derivative: the doc once said unit "1/s" while the code declared ""; the printed table
  // now shows what the block declares.
  const engine::Registry& reg = tests::registry();
  const auto block = engine::example_block(reg, "Derivative");
  const auto rows = engine::declared_port_rows(reg.find("Derivative")->doc, *block);
  bool found = false;
  for (const auto& r : rows) {
    if (r.name != "out") continue;
    found = true;
    CHECK(r.unit == engine::port_unit(block->outputs()[0].unit));
  }
  CHECK(found);
  CHECK(engine::format_datasheet(reg, "Gain").find("ports:") != std::string::npos);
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
