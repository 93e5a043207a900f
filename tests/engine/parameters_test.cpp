// Parameters by dotted path (engine/loading/parameters.h), the re-initialisation fast path
// (engine/compiling/reinit.h), SHA-256 (engine/infra/sha256.h) and state logging.

#include "engine/loading/parameters.h"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <doctest/doctest.h>

#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"
#include "engine/compiling/reinit.h"
#include "engine/infra/sha256.h"
#include "engine/running/simulation.h"
#include "engine/loading/xml_loader.h"
#include "tests/support/run_diagram.h"

using engine::DiagramError;

namespace {

std::shared_ptr<engine::Diagram> load(const std::string& xml, const tests::Sets& sets = {}) {
  engine::LoadOptions lo;
  lo.overrides = sets;
  return std::shared_ptr<engine::Diagram>(
      engine::load_diagram_text(xml, "test.xml", tests::registry(), lo));
}

std::string value(const engine::Diagram& d, const std::string& path) {
  const engine::ParameterEntry* e = d.parameters->find(path);
  REQUIRE_MESSAGE(e != nullptr, "no entry " << path);
  return e->value;
}

// Two levels of subsystems: an inline one inside a file-less inline one, with a number, a
// vector, a string and an expression.
const char* kNested = R"(<diagram t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <param name="g" value="2"/>
  <subsystem id="outer" k="g" shape="line">
    <param name="k" value="1"/>
    <param name="shape" type="string" value="helix"/>
    <param name="twice" value="2*k"/>
    <inport name="u"/>
    <subsystem id="inner" gain="twice">
      <param name="gain" value="1"/>
      <inport name="u"/>
      <block id="amp" type="Gain" k="gain"/>
      <block id="c" type="Constant" value="[1 2 3]"/>
      <connect from="u" to="amp.in"/>
      <outport name="y" from="amp.out"/>
      <outport name="v" from="c.out"/>
    </subsystem>
    <connect from="u" to="inner.u"/>
    <outport name="y" from="inner.y"/>
    <outport name="v" from="inner.v"/>
  </subsystem>
  <block id="one" type="Constant" value="1"/>
  <block id="x" type="Integrator" x0="0"/>
  <connect from="one.out" to="outer.u"/>
  <connect from="outer.y" to="x.in"/>
  <log signal="x.out" name="x"/>
  <log signal="outer.v" name="v"/>
</diagram>)";

}  // namespace

TEST_CASE("SHA-256: the FIPS 180-2 test vectors") {
  CHECK(engine::sha256_hex("") ==
        "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(engine::sha256_hex("abc") ==
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(engine::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(engine::sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // 55 and 56 bytes: the padding fits in one block, then needs a second.
  CHECK(engine::sha256_hex(std::string(55, 'a')) ==
        "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  CHECK(engine::sha256_hex(std::string(56, 'a')) ==
        "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
}

TEST_CASE("SHA-256: the SHA-NI code gives the portable code's digest") {
  // The known answers through both paths, then pseudo-random texts of every length near the
  // block and padding boundaries and a long one (a wrong schedule word or state order in either
  // path changes every digest).
  for (const std::string& s : {std::string(), std::string("abc"), std::string(1000000, 'a')})
    CHECK(engine::sha256_hex_sha_ni(s) == engine::sha256_hex_portable(s));
  CHECK(engine::sha256_hex_sha_ni("abc") ==
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  std::uint64_t x = 0x9e3779b97f4a7c15ull;
  auto next = [&x] {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return static_cast<char>(x >> 24);
  };
  std::string text;
  for (int i = 0; i < 3 * 1000 * 1000 + 17; ++i) text += next();
  CHECK(engine::sha256_hex_sha_ni(text) == engine::sha256_hex_portable(text));
  CHECK(engine::sha256_hex(text) == engine::sha256_hex_portable(text));
  for (std::size_t n = 0; n <= 200; ++n) {
    const std::string_view s(text.data() + n, n);
    CHECK(engine::sha256_hex_sha_ni(s) == engine::sha256_hex_portable(s));
  }
  const std::string used = engine::sha256_has_sha_ni() ? "SHA-NI: used" : "SHA-NI: not on this CPU";
  MESSAGE(used);
}

TEST_CASE("parameters: every param and block attribute has a dotted path, a value and a site") {
  const auto d = load(kNested);
  CHECK(value(*d, "g") == "2");
  CHECK(value(*d, "outer.k") == "2");  // the subsystem element's k="g"
  CHECK(value(*d, "outer.shape") == "line");
  CHECK(value(*d, "outer.twice") == "4");
  CHECK(value(*d, "outer.inner.gain") == "4");
  CHECK(value(*d, "outer.inner.amp.k") == "4");
  CHECK(value(*d, "outer.inner.c.value") == "[1 2 3]");
  const engine::ParameterEntry* k = d->parameters->find("outer.k");
  CHECK(k->defined.str() == "test.xml:4");
  CHECK(k->set_at.str() == "test.xml:3");
  CHECK(k->origin == "subsystem");
  CHECK(k->feeds == std::vector<std::string>{"outer.twice"});
  CHECK(d->parameters->find("g")->feeds == std::vector<std::string>{"outer.k"});
  CHECK(d->parameters->find("outer.inner.gain")->feeds ==
        std::vector<std::string>{"outer.inner.amp.k"});
  // An attribute's type and unit come from the block's datasheet.
  std::string doc_type;
  for (const auto& pd : tests::registry().find("Gain")->doc.params)
    if (pd.name == "k") doc_type = pd.type;
  CHECK_FALSE(doc_type.empty());
  CHECK(d->parameters->find("outer.inner.amp.k")->type == doc_type);
}

TEST_CASE("--set by path: number, vector, string, expression, two levels down") {
  // A parameter of a subsystem beats the subsystem element's attribute; what depends on it is
  // evaluated again.
  auto d = load(kNested, {{"outer.k", "5"}});
  CHECK(value(*d, "outer.twice") == "10");
  CHECK(value(*d, "outer.inner.amp.k") == "10");
  CHECK(d->parameters->find("outer.k")->origin == "--set");
  // An expression over the params before it, where the param stands.
  d = load(kNested, {{"outer.twice", "3*k + 1"}});
  CHECK(value(*d, "outer.inner.amp.k") == "7");
  // Two levels down, a parameter and a block attribute (number and vector).
  d = load(kNested, {{"outer.inner.gain", "0.5"}, {"outer.inner.c.value", "[4 5 6]"}});
  CHECK(value(*d, "outer.inner.amp.k") == "0.5");
  CHECK(value(*d, "outer.inner.c.value") == "[4 5 6]");
  // A string parameter.
  d = load(kNested, {{"outer.shape", "offset"}});
  CHECK(value(*d, "outer.shape") == "offset");
  // A top-level parameter keeps its short name and flows down.
  d = load(kNested, {{"g", "3"}});
  CHECK(value(*d, "outer.inner.amp.k") == "6");
  // The run sees it: x' = gain * 1, x(1) = gain.
  const tests::Run r = tests::run_text(kNested, {}, {{"outer.inner.gain", "0.25"}});
  CHECK(r.col("x")[r.col("x").size() - 1] == doctest::Approx(0.25).epsilon(1e-12));
}

TEST_CASE("--set by path: an unknown path is an error with the closest paths") {
  CHECK_THROWS_WITH_AS(load(kNested, {{"outer.kk", "1"}}),
                       doctest::Contains("--set: unknown parameter 'outer.kk'; did you mean "
                                         "'outer.k'"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load(kNested, {{"gain", "1"}}),
                       doctest::Contains("--set: unknown parameter 'gain' (parameters: g); did "
                                         "you mean 'outer.inner.gain'?"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load(kNested, {{"outer.inner.amp.kk", "1"}}),
                       doctest::Contains("block 'outer.inner.amp' (Gain) has no attribute 'kk'"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load(kNested, {{"outer.inner.amp.kk", "1"}}),
                       doctest::Contains("did you mean 'outer.inner.amp.k'?"), DiagramError);
}

TEST_CASE("reinitialize: a value change swaps the blocks in, a size change needs a compile") {
  const auto d0 = load(kNested);
  const auto cd0 = engine::compile(d0);
  // Same sizes: the tables are kept, the new initial state and gain are in.
  const auto d1 = load(kNested, {{"outer.inner.gain", "3"}, {"x.x0", "1"}});
  engine::ReinitReport rep;
  const auto cd1 = engine::reinitialize(*cd0, d1, &rep);
  REQUIRE_MESSAGE(cd1 != nullptr, rep.why);
  CHECK(rep.blocks == cd0->num_blocks());
  CHECK(rep.changed_blocks == 2);  // amp (k) and x (x0)
  CHECK(cd1->x0[0] == 1.0);
  CHECK(cd1->order.size() == cd0->order.size());
  const auto settings = engine::resolve_settings(d1->settings, {}, "test");
  engine::Simulation fast(cd1, settings);
  engine::Simulation full(engine::compile(d1), settings);
  const auto a = fast.run().log.column("x"), b = full.run().log.column("x");
  CHECK(a == b);  // identical computations: exact
  CHECK(a[a.size() - 1] == doctest::Approx(1.0 + 3.0).epsilon(1e-12));
  // A vector of another length changes a size: no swap, and why.
  const auto d2 = load(kNested, {{"outer.inner.c.value", "[1 2]"}});
  const auto cd2 = engine::reinitialize(*cd0, d2, &rep);
  CHECK(cd2 == nullptr);
  CHECK(rep.why.find("outer.inner.c") != std::string::npos);
  CHECK(engine::compile(d2)->logs[1].columns.size() == 2);  // the recompile has v[1], v[2]
}

TEST_CASE("log state: the states of a block are columns <name>.<state>") {
  const tests::Run r = tests::run_text(R"(<diagram t_end="1" solver="rk4" step="0.01" output_step="0.1">
  <block id="one" type="Constant" value="[1 2]"/>
  <block id="x" type="Integrator" x0="[0 1]"/>
  <connect from="one.out" to="x.in"/>
  <log signal="x.out" name="y"/>
  <log state="x"/>
  <log state="x" name="again"/>
</diagram>)");
  CHECK(r.result.log.columns ==
        std::vector<std::string>{"t", "y[1]", "y[2]", "x.x[1]", "x.x[2]", "again.x[1]", "again.x[2]"});
  CHECK(r.col("x.x[2]") == r.col("y[2]"));  // Integrator: y = x
  CHECK(r.col("x.x[2]")[10] == doctest::Approx(1.0 + 2.0).epsilon(1e-12));
  CHECK_THROWS_WITH_AS(tests::compile_text(R"(<diagram>
  <block id="one" type="Constant" value="1"/>
  <log state="onee"/>
</diagram>)"),
                       doctest::Contains("log state: no block 'onee'"), DiagramError);
  CHECK_THROWS_WITH_AS(tests::compile_text(R"(<diagram>
  <block id="one" type="Constant" value="1"/>
  <log state="one"/>
</diagram>)"),
                       doctest::Contains("block 'one' (Constant) has no states"), DiagramError);
}
