// The block library documents itself (`blocksim blocks`): every registered type has a
// datasheet whose ports match what an instance really declares, and the domain blocks cite
// the dissertation's equations.

#include <doctest/doctest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <set>
#include <string>

#include "engine/loading/attributes.h"
#include "engine/loading/create_block.h"
#include "engine/loading/datasheet.h"
#include "engine/loading/expression.h"
#include "engine/model/registry.h"
#include "tests/support/block_harness.h"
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

namespace {

// What an instance does, probed through the harness: every output, the derivatives and the
// zero-crossing functions at t = 1.3 with every input held at 0.37 (declared shape, or a
// scalar when inherited), and its states' initial values. "error: ..." when the probe throws.
std::vector<std::string> behaviour(const engine::Block& block) {
  std::vector<std::string> out;
  auto text = [](const Eigen::VectorXd& v) {
    std::ostringstream os;
    os.precision(17);
    for (Eigen::Index i = 0; i < v.size(); ++i) os << v[i] << ' ';
    return os.str();
  };
  try {
    tests::BlockHarness h(block);
    for (const auto& in : block.inputs())
      h.set(in.name, Eigen::MatrixXd::Constant(in.shape.known() ? in.shape.rows : 1,
                                               in.shape.known() ? in.shape.cols : 1, 0.37));
    h.set_time(1.3);
    for (const auto& o : block.outputs()) out.push_back(o.name + ": " + text(h.eval(o.name)));
    out.push_back("x0: " + text(h.states()) + "xd0: " + text(h.discrete_states()) +
                  "mem0: " + text(h.memory()));
    out.push_back("dx: " + text(h.derivatives()));
    out.push_back("g: " + text(h.zero_crossings()));
  } catch (const std::exception& e) {
    out.push_back(std::string("error: ") + e.what());
  }
  for (const auto& in : block.inputs()) out.push_back("in " + in.name + " " + in.shape.str());
  out.push_back(block.sample_time().str());
  return out;
}

std::unique_ptr<engine::Block> build(const std::string& type, engine::Attributes::Raw raw) {
  const engine::ExpressionScope scope;
  engine::Attributes attrs("b", type, std::move(raw), scope);
  return engine::create_block(tests::registry(), type, "b", attrs);
}

// The attributes of the example instance: the example of every required parameter.
engine::Attributes::Raw examples(const engine::BlockDoc& doc) {
  engine::Attributes::Raw raw;
  for (const engine::ParamDoc& p : doc.params)
    if (p.default_value.empty() && !p.example.empty()) raw.emplace_back(p.name, p.example);
  return raw;
}

// Two values just outside a range written in the grammar of ParamDoc::range, or none.
std::vector<std::string> outside(const std::string& range, bool integer) {
  auto num = [](double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
  };
  double lo = 0, hi = 0;
  char open = 0, close = 0;
  if (range == "> 0") return {"0", "-1"};
  if (range == ">= 0") return {integer ? "-1" : "-1e-9"};
  if (std::sscanf(range.c_str(), "%c%lf, %lf%c", &open, &lo, &hi, &close) == 4 &&
      (open == '[' || open == '(') && (close == ']' || close == ')')) {
    const double step_lo = integer ? 1 : 1e-9 * (1 + std::abs(lo));
    const double step_hi = integer ? 1 : 1e-9 * (1 + std::abs(hi));
    return {num(open == '[' ? lo - step_lo : lo), num(close == ']' ? hi + step_hi : hi)};
  }
  return {};
}

}  // namespace

TEST_CASE("every documented default is the default the factory applies") {
  // The instance built without the attribute and the one built with the attribute written at
  // its documented default behave the same, bit for bit: the datasheet tells the truth.
  const engine::Registry& reg = tests::registry();
  int compared = 0;
  for (const std::string& type : reg.types()) {
    CAPTURE(type);
    const engine::BlockDoc& doc = reg.find(type)->doc;
    const auto base = examples(doc);
    std::unique_ptr<engine::Block> plain;
    REQUIRE_NOTHROW(plain = build(type, base));
    const auto expected = behaviour(*plain);
    for (const engine::ParamDoc& p : doc.params) {
      if (p.default_value.empty() || p.default_value.front() == '(') continue;  // no value
      CAPTURE(p.name);
      CAPTURE(p.default_value);
      auto raw = base;
      raw.emplace_back(p.name, p.default_value);
      std::unique_ptr<engine::Block> explicit_default;
      try {
        explicit_default = build(type, raw);
      } catch (const std::exception& e) {
        FAIL_CHECK("the documented default does not load: " << e.what());
        continue;
      }
      CHECK(behaviour(*explicit_default) == expected);
      ++compared;
    }
  }
  CHECK(compared > 100);
}

TEST_CASE("every documented range is enforced: a value just outside is refused") {
  const engine::Registry& reg = tests::registry();
  int probed = 0;
  for (const std::string& type : reg.types()) {
    CAPTURE(type);
    const engine::BlockDoc& doc = reg.find(type)->doc;
    for (const engine::ParamDoc& p : doc.params) {
      if (p.type != "double" && p.type != "int") continue;
      for (const std::string& v : outside(p.range, p.type == "int")) {
        CAPTURE(p.name);
        CAPTURE(v);
        auto raw = examples(doc);
        std::erase_if(raw, [&](const auto& kv) { return kv.first == p.name; });
        raw.emplace_back(p.name, v);
        CHECK_THROWS_AS(build(type, raw), engine::ParameterError);
        ++probed;
      }
    }
  }
  CHECK(probed > 0);
}

TEST_CASE("the range probe reads the documented grammar") {
  CHECK(outside("> 0", false) == std::vector<std::string>{"0", "-1"});
  CHECK(outside("[0, 1]", true) == std::vector<std::string>{"-1", "2"});
  CHECK(outside("(0, 1)", false) == std::vector<std::string>{"0", "1"});
  CHECK(outside("finite", false).empty());
  CHECK(outside("a sample time", false).empty());
}

TEST_CASE("a port is described once: the BlockDoc lists only families and absent optional ports") {
  // Every port the example instance declares is described by its declaration (unit,
  // description, size rule); a BlockDoc row is allowed only for a numbered family
  // ("in1..inN") or for an optional port the example instance does not have.
  const engine::Registry& reg = tests::registry();
  for (const std::string& type : reg.types()) {
    CAPTURE(type);
    const engine::BlockDoc& doc = reg.find(type)->doc;
    const auto block = engine::example_block(reg, type);
    for (const engine::PortDoc& p : doc.ports) {
      CAPTURE(p.name);
      if (p.name.find("..") != std::string::npos) continue;  // a family
      const bool declared =
          p.dir == "in" ? block->input_index(p.name) >= 0 : block->output_index(p.name) >= 0;
      CHECK_FALSE(declared);
    }
    for (const auto& in : block->inputs()) {
      CAPTURE(in.name);
      CHECK_FALSE(in.description.empty());
    }
    for (const auto& out : block->outputs()) {
      CAPTURE(out.name);
      CHECK_FALSE(out.description.empty());
    }
  }
}
