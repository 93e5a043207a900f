// Tests of the diagram-loading layer: engine/xml_loader, engine/attributes, engine/registry.
// The block types used here are tiny test doubles registered below; the real block libraries
// are tested in tests/blocks/.

#include <memory>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "engine/loading/attributes.h"
#include "engine/loading/create_block.h"
#include "engine/infra/suggest.h"
#include "engine/model/diagram.h"
#include "engine/infra/errors.h"
#include "engine/model/registry.h"
#include "engine/loading/xml_loader.h"

#ifndef BLOCKSIM_TEST_DATA_DIR
#define BLOCKSIM_TEST_DATA_DIR "tests/data"
#endif

namespace {

using engine::DiagramError;

const std::string kData = std::string(BLOCKSIM_TEST_DATA_DIR) + "/loader/";

// y = k u; rejects negative k.
class TestGain final : public engine::Block {
 public:
  TestGain(std::string id, double k) : Block(std::move(id), "TestGain"), k_(k) {
    if (k < 0)
      throw engine::ParameterError("k", "must be >= 0, got " + std::to_string(k));
    declare_input("in", engine::Shape::inherited());
    declare_output("out", engine::Shape::inherited(), &TestGain::calc);
  }
  double k() const { return k_; }

 private:
  void calc(const engine::Eval&, engine::VectorRef y) const { y.setZero(); }
  double k_;
};

// Constant vector output; `value` is required.
class TestSource final : public engine::Block {
 public:
  TestSource(std::string id, Eigen::VectorXd value)
      : Block(std::move(id), "TestSource"), value_(std::move(value)) {
    declare_output("out", engine::Shape::vector(static_cast<int>(value_.size())), &TestSource::calc,
                   engine::kNoFeedthrough);
  }
  const Eigen::VectorXd& value() const { return value_; }

 private:
  void calc(const engine::Eval&, engine::VectorRef y) const { y = value_; }
  Eigen::VectorXd value_;
};

// Holds one attribute of each type, for the typed-access tests.
class TestHolder final : public engine::Block {
 public:
  explicit TestHolder(std::string id) : Block(std::move(id), "TestHolder") {}
  Eigen::MatrixXd m;
  Eigen::VectorXd v;
  int n = 0;
  long big = 0;
  bool flag = false;
  std::string label;
};

engine::BlockDoc doc_of(std::string type, std::string category, std::string summary) {
  engine::BlockDoc doc;
  doc.type = std::move(type);
  doc.category = std::move(category);
  doc.summary = std::move(summary);
  return doc;
}

// doctest::Contains over a composed message (paths depend on BLOCKSIM_TEST_DATA_DIR).
doctest::Contains contains(const std::string& s) {
  return doctest::Contains(s.c_str());
}

const engine::Registry& test_registry() {
  static const engine::Registry registry = [] {
    engine::Registry r;
    r.add(doc_of("TestGain", "math", "y = k u"), [](const std::string& id, engine::Attributes& p) {
      return std::make_unique<TestGain>(id, p.get<double>("k", 1.0));
    });
    r.add(doc_of("TestSource", "sources", "constant"),
          [](const std::string& id, engine::Attributes& p) {
            auto b = std::make_unique<TestSource>(id, p.require<Eigen::VectorXd>("value"));
            p.finish();
            return b;
          });
    r.add(doc_of("TestHolder", "math", "attribute holder"),
          [](const std::string& id, engine::Attributes& p) {
            auto b = std::make_unique<TestHolder>(id);
            b->m = p.get<Eigen::MatrixXd>("m", Eigen::MatrixXd::Zero(1, 1));
            b->v = p.get<Eigen::VectorXd>("v", Eigen::VectorXd::Zero(1));
            b->n = p.get<int>("n", 1);
            b->big = p.get<long>("big", 0);
            b->flag = p.get<bool>("flag", false);
            b->label = p.get<std::string>("label", "");
            return b;
          });
    return r;
  }();
  return registry;
}

std::unique_ptr<engine::Diagram> load_text(const std::string& text,
                                           const engine::LoadOptions& options = {}) {
  return engine::load_diagram_text(text, "test.xml", test_registry(), options);
}

std::unique_ptr<engine::Diagram> load_file(const std::string& name,
                                           const engine::LoadOptions& options = {}) {
  return engine::load_diagram(kData + name, test_registry(), options);
}

template <class B>
const B& block(const engine::Diagram& d, const std::string& id) {
  const engine::Block* b = d.find_block(id);
  REQUIRE(b != nullptr);
  const B* typed = dynamic_cast<const B*>(b);
  REQUIRE(typed != nullptr);
  return *typed;
}

double param_k(const engine::Diagram& d, const std::string& id) {
  return block<TestGain>(d, id).k();
}

}  // namespace

// ---- the format ---------------------------------------------------------------------------------

TEST_CASE("loader: settings, params, blocks, connections, logs and metadata") {
  const auto d = load_text(R"(<diagram name="vdp" figure="5.4" title="Van der Pol" t_end="2*T"
         solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.01" max_step="T/100">
  <param name="T" value="10" unit="s" description="horizon"/>
  <block id="x1" type="TestGain" k="T/2"/>
  <block id="src" type="TestSource" value="[1 2 3]"/>
  <connect from="src.out" to="x1.in"/>
  <log signal="x1.out" name="x"/>
  <log signal="src.out"/>
</diagram>)");
  CHECK(d->name() == "vdp");
  CHECK(d->file() == "test.xml");
  CHECK(d->loc().str() == "test.xml:1");
  CHECK(d->settings.t_end == 20.0);
  CHECK(d->settings.solver == "cvode-bdf");
  CHECK(d->settings.rtol == 1e-8);
  CHECK(d->settings.atol == 1e-10);
  CHECK(d->settings.output_step == 0.01);
  CHECK(d->settings.max_step == 0.1);
  CHECK_FALSE(d->settings.step.has_value());
  CHECK(d->attributes.at("figure") == "5.4");
  CHECK(d->attributes.at("title") == "Van der Pol");
  CHECK(d->attributes.count("t_end") == 0);

  REQUIRE(d->blocks().size() == 2);
  CHECK(param_k(*d, "x1") == 5.0);
  CHECK(d->blocks()[0].loc.str() == "test.xml:4");
  CHECK(block<TestSource>(*d, "src").value() == Eigen::Vector3d(1, 2, 3));

  REQUIRE(d->connections().size() == 1);
  CHECK(d->connections()[0].from == "src.out");
  CHECK(d->connections()[0].to == "x1.in");
  CHECK(d->connections()[0].loc.line == 6);
  REQUIRE(d->logs().size() == 2);
  CHECK(d->logs()[0].name == "x");
  CHECK(d->logs()[1].name == "src.out");
  CHECK(d->logs()[1].loc.line == 8);
  CHECK(d->source_hash.size() == 16);
}

TEST_CASE("loader: the diagram name defaults to the file stem") {
  const auto d =
      engine::load_diagram_text("<diagram/>", "dir/fig_5_4_steering.xml", test_registry());
  CHECK(d->name() == "fig_5_4_steering");
}

TEST_CASE("loader: params depend on earlier params and are recorded") {
  const auto d = load_text(R"(<diagram>
  <param name="mu" value="2"/>
  <param name="k" value="mu^2 + 1"/>
  <param name="v" value="[mu k]"/>
  <block id="g" type="TestGain" k="k"/>
</diagram>)");
  REQUIRE(d->params.size() == 3);
  CHECK(d->params[1].name == "k");
  CHECK(d->params[1].expression == "mu^2 + 1");
  CHECK(d->params[1].value == "5");
  CHECK(d->params[2].value == "[2 5]");
  CHECK(param_k(*d, "g") == 5.0);
}

TEST_CASE("loader: --set overrides change the params that depend on them") {
  engine::LoadOptions options;
  options.overrides = {{"mu", "3"}};
  const auto d = load_text(R"(<diagram t_end="mu">
  <param name="mu" value="2"/>
  <param name="k" value="2*mu"/>
  <block id="g" type="TestGain" k="k"/>
</diagram>)",
                           options);
  CHECK(d->params[0].expression == "3");
  CHECK(d->params[1].value == "6");
  CHECK(param_k(*d, "g") == 6.0);
  CHECK(d->settings.t_end == 3.0);
}

TEST_CASE("loader: an override may use earlier params") {
  engine::LoadOptions options;
  options.overrides = {{"k", "10*mu"}};
  const auto d = load_text(R"(<diagram>
  <param name="mu" value="2"/>
  <param name="k" value="1"/>
  <block id="g" type="TestGain" k="k"/>
</diagram>)",
                           options);
  CHECK(param_k(*d, "g") == 20.0);
}

TEST_CASE("loader: an unknown --set name is an error listing the parameters") {
  engine::LoadOptions options;
  options.overrides = {{"muu", "3"}};
  const std::string text = R"(<diagram>
  <param name="mu" value="2"/>
  <param name="k" value="2*mu"/>
</diagram>)";
  CHECK_THROWS_WITH_AS(
      load_text(text, options),
      doctest::Contains("--set: unknown parameter 'muu' (parameters: mu, k); did you mean 'mu'?"),
      DiagramError);
}

TEST_CASE("loader: vectors, matrices and typed attributes") {
  const auto d = load_text(R"(<diagram>
  <param name="w" value="[1 2]"/>
  <block id="h" type="TestHolder" m="[1 2 3; 4 5 6]" v="[w -3]" n="2*2" big="3e9"
         flag="true" label="hello world"/>
  <block id="s" type="TestHolder" v="7"/>
  <block id="r" type="TestHolder" v="[1; 2]"/>
</diagram>)");
  const auto& h = block<TestHolder>(*d, "h");
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  CHECK(h.m == m);
  CHECK(h.v == Eigen::Vector3d(1, 2, -3));
  CHECK(h.n == 4);
  CHECK(h.big == 3000000000L);
  CHECK(h.flag);
  CHECK(h.label == "hello world");
  CHECK(block<TestHolder>(*d, "s").v == Eigen::VectorXd::Constant(1, 7.0));
  CHECK(block<TestHolder>(*d, "r").v == Eigen::Vector2d(1, 2));
  CHECK(block<TestHolder>(*d, "s").n == 1);  // default path
}

TEST_CASE("loader: rejected typed attributes name the attribute") {
  auto load_holder = [](const std::string& attrs) {
    return load_text("<diagram>\n  <block id=\"h\" type=\"TestHolder\" " + attrs +
                     "/>\n</diagram>");
  };
  CHECK_THROWS_WITH_AS(load_holder("v=\"[1 2 3; 4 5 6]\""),
                       doctest::Contains("test.xml:2: block 'h' (TestHolder): attribute 'v': "
                                         "expected a vector, got 2x3"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_holder("n=\"2.5\""),
                       doctest::Contains("attribute 'n' must be an integer, got 2.5"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_holder("flag=\"yes\""),
                       doctest::Contains("attribute 'flag' must be true, false, 1 or 0, got 'yes'"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_holder("m=\"[1 2; 3]\""),
                       doctest::Contains("attribute 'm': in '[1 2; 3]': row 2 has 1 element, "
                                         "row 1 has 2 elements"),
                       DiagramError);
}

// ---- errors ----------------------------------------------------------------------------------

TEST_CASE("loader: unknown block type suggests the closest registered types") {
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n\n  <block id=\"g\" type=\"TestGian\"/>\n</diagram>"),
                       doctest::Contains("test.xml:3: block 'g': unknown block type 'TestGian' "
                                         "(did you mean 'TestGain'?)"),
                       DiagramError);
}

TEST_CASE("loader: unknown block attribute lists the known ones") {
  CHECK_THROWS_WITH_AS(
      load_text("<diagram>\n  <block id=\"g\" type=\"TestGain\" kk=\"2\"/>\n</diagram>"),
      doctest::Contains("test.xml:2: block 'g' (TestGain): unknown attribute 'kk' (known: k); "
                        "did you mean 'k'?"),
      DiagramError);
  CHECK_THROWS_WITH_AS(
      load_text("<diagram>\n  <block id=\"s\" type=\"TestSource\" value=\"1\" gain=\"2\"/>"
                "\n</diagram>"),
      doctest::Contains("unknown attribute 'gain' (known: value)"), DiagramError);
}

TEST_CASE("loader: a missing required block attribute") {
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <block id=\"s\" type=\"TestSource\"/>\n</diagram>"),
                       doctest::Contains("test.xml:2: block 's' (TestSource): missing required "
                                         "attribute 'value'"),
                       DiagramError);
}

TEST_CASE("loader: a bad parameter expression names the attribute and the expression") {
  CHECK_THROWS_WITH_AS(
      load_text("<diagram>\n  <block id=\"g\" type=\"TestGain\" k=\"2*\"/>\n</diagram>"),
      doctest::Contains("test.xml:2: block 'g' (TestGain): attribute 'k': in '2*': Unexpected end "
                        "of expression at position 2"),
      DiagramError);
  CHECK_THROWS_WITH_AS(
      load_text("<diagram>\n  <param name=\"mu\" value=\"1\"/>\n"
                "  <block id=\"g\" type=\"TestGain\" k=\"muu\"/>\n</diagram>"),
      doctest::Contains("attribute 'k': in 'muu': unknown name 'muu' (known: mu, pi, e)"),
      DiagramError);
  CHECK_THROWS_WITH_AS(
      load_text("<diagram>\n  <param name=\"mu\" value=\"1\"/>\n"
                "  <param name=\"k\" value=\"mu*(1-\"/>\n</diagram>"),
      doctest::Contains("test.xml:3: parameter 'k': in 'mu*(1-': Unexpected end of expression "
                        "at position 6"),
      DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram t_end=\"2*T\"/>"),
                       doctest::Contains("attribute 't_end' of <diagram>: in '2*T': unknown "
                                         "name 'T'"),
                       DiagramError);
}

TEST_CASE("loader: a factory's ParameterError gets the XML location, block id and type") {
  CHECK_THROWS_WITH_AS(
      load_text("<diagram>\n  <block id=\"g\" type=\"TestGain\" k=\"-1\"/>\n</diagram>"),
      doctest::Contains("test.xml:2: block 'g' (TestGain): attribute 'k': must be >= 0"),
      DiagramError);
  try {
    load_text("<diagram>\n  <block id=\"g\" type=\"TestGain\" k=\"-1\"/>\n</diagram>");
  } catch (const DiagramError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    const engine::Diagnostic& d = e.diagnostics()[0];
    CHECK(d.loc.file == "test.xml");
    CHECK(d.loc.line == 2);
    CHECK(d.block == "g");
    CHECK(d.block_type == "TestGain");
    CHECK(d.port.empty());
  }
}

TEST_CASE("loader: malformed XML reports line and column") {
  // pugixml stops at the '<' of "</diagram>" on line 3: the <block> tag was never closed.
  CHECK_THROWS_WITH_AS(
      load_text("<diagram>\n  <block id=\"a\" type=\"TestGain\"\n</diagram>\n"),
      doctest::Contains("test.xml:3:1: malformed XML: Error parsing start element tag"),
      DiagramError);
  // Mismatched end tag: reported at the name after "</".
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <block id=\"a\" type=\"TestGain\">\n</diagram>\n"),
                       doctest::Contains("test.xml:3:3: malformed XML: Start-end tags mismatch"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<block/>"),
                       doctest::Contains("test.xml:1: root element must be <diagram>, got <block>"),
                       DiagramError);
}

TEST_CASE("loader: unknown elements and attributes of the format") {
  CHECK_THROWS_WITH_AS(
      load_text("<diagram>\n  <blok id=\"g\" type=\"TestGain\"/>\n</diagram>"),
      doctest::Contains("test.xml:2: unknown element <blok> (known: param, block, subsystem, "
                        "inport, outport, connect, log); did you mean <block>?"),
      DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram tend=\"10\"/>"),
                       doctest::Contains("test.xml:1: unknown attribute 'tend' of <diagram> "
                                         "(known: name, t_end,"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram tend=\"10\"/>"),
                       doctest::Contains("did you mean 't_end'?"), DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <connect from=\"a.out\" too=\"b.in\"/>\n</diagram>"),
                       doctest::Contains("test.xml:2: unknown attribute 'too' of <connect> "
                                         "(known: from, to); did you mean 'to'?"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <param name=\"a\" value=\"1\" units=\"m\"/>\n"
                                 "</diagram>"),
                       doctest::Contains("unknown attribute 'units' of <param>"), DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <log name=\"x\" signal=\"a.y\" sample=\"1\"/>\n"
                                 "</diagram>"),
                       doctest::Contains("unknown attribute 'sample' of <log>"), DiagramError);
}

TEST_CASE("loader: missing required attributes name the element and the attribute") {
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <connect from=\"a.out\"/>\n</diagram>"),
                       doctest::Contains("test.xml:2: <connect> is missing required attribute "
                                         "'to'"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <block type=\"TestGain\"/>\n</diagram>"),
                       doctest::Contains("<block> is missing required attribute 'id'"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <param name=\"a\"/>\n</diagram>"),
                       doctest::Contains("<param> is missing required attribute 'value'"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <outport name=\"y\"/>\n</diagram>"),
                       doctest::Contains("<outport> is missing required attribute 'from'"),
                       DiagramError);
}

TEST_CASE("loader: duplicate ids and params") {
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <block id=\"g\" type=\"TestGain\"/>\n"
                                 "  <block id=\"g\" type=\"TestGain\"/>\n</diagram>"),
                       doctest::Contains("test.xml:3: duplicate id 'g'"), DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <param name=\"a\" value=\"1\"/>\n"
                                 "  <param name=\"a\" value=\"2\"/>\n</diagram>"),
                       doctest::Contains("test.xml:3: duplicate parameter 'a' (first at line 2)"),
                       DiagramError);
}

// ---- subsystems ---------------------------------------------------------------------------------

TEST_CASE("loader: an inline subsystem sees the enclosing params - its attributes override") {
  const auto d = load_text(R"(<diagram>
  <param name="gain" value="4"/>
  <subsystem id="inner" offset="gain + 1">
    <param name="offset" value="0"/>
    <param name="scaled" value="10*offset"/>
    <inport name="u"/>
    <block id="g" type="TestGain" k="gain"/>
    <block id="h" type="TestGain" k="scaled"/>
    <connect from="u" to="g.in"/>
    <outport name="y" from="g.out"/>
  </subsystem>
  <connect from="inner.y" to="inner.u"/>
</diagram>)");
  const engine::Diagram* inner = d->find_subsystem("inner");
  REQUIRE(inner != nullptr);
  CHECK(inner->name() == "inner");
  CHECK(inner->file() == "test.xml");
  CHECK(inner->loc().str() == "test.xml:3");
  CHECK(d->subsystems()[0].loc.line == 3);
  CHECK(param_k(*inner, "g") == 4.0);
  CHECK(param_k(*inner, "h") == 50.0);
  REQUIRE(inner->params.size() == 2);
  CHECK(inner->params[0].expression == "gain + 1");
  CHECK(inner->params[0].value == "5");
  CHECK(d->params.size() == 1);
  REQUIRE(inner->inports().size() == 1);
  CHECK(inner->inports()[0].name == "u");
  REQUIRE(inner->outports().size() == 1);
  CHECK(inner->outports()[0].from == "g.out");
  CHECK(inner->outports()[0].loc.line == 10);
  CHECK(inner->connections().size() == 1);
  CHECK(d->connections().size() == 1);
}

TEST_CASE("loader: a subsystem override of a non-existing param is an error") {
  CHECK_THROWS_WITH_AS(load_text(R"(<diagram>
  <subsystem id="inner" gian="2">
    <param name="gain" value="1"/>
    <param name="bias" value="0"/>
  </subsystem>
</diagram>)"),
                       doctest::Contains("test.xml:2: subsystem 'inner': unknown parameter 'gian' "
                                         "(parameters: gain, bias); did you mean 'gain'?"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_file("bad_override.xml"),
                       contains("bad_override.xml:3: subsystem 's' (" + kData +
                                "nested/level3.xml): unknown parameter 'kk' "
                                "(parameters: k); did you mean 'k'?"),
                       DiagramError);
}

TEST_CASE("loader: a file subsystem does not see the including file's params") {
  CHECK_THROWS_WITH_AS(load_file("file_scope.xml"),
                       doctest::Contains("uses_outer.xml:3: block 's.g' (TestGain): attribute "
                                         "'k': in 'outer': unknown name 'outer' (known: pi, e)"),
                       DiagramError);
}

TEST_CASE("loader: nested file subsystems, 3 levels, with their files and locations") {
  const auto d = load_file("nested_top.xml");
  CHECK(d->name() == "nested_top");
  CHECK(d->file() == kData + "nested_top.xml");
  CHECK(d->settings.t_end == 10.0);
  CHECK(d->settings.solver == "rk4");
  CHECK(d->settings.step == 0.01);

  const engine::Diagram* a = d->find_subsystem("a");
  REQUIRE(a != nullptr);
  CHECK(d->subsystems()[0].loc.str() == kData + "nested_top.xml:5");
  CHECK(a->file() == kData + "nested/level1.xml");
  CHECK(a->name() == "level1");
  CHECK(a->loc().str() == kData + "nested/level1.xml:2");  // after the comment line
  CHECK_FALSE(a->settings.t_end.has_value());              // subsystem settings are ignored
  CHECK(a->params[0].value == "3");

  const engine::Diagram* b = a->find_subsystem("b");
  REQUIRE(b != nullptr);
  CHECK(a->subsystems()[0].loc.str() == kData + "nested/level1.xml:5");
  CHECK(b->file() == kData + "nested/deeper/level2.xml");
  CHECK(b->name() == "level2");
  CHECK(b->params[0].value == "6");

  const engine::Diagram* c = b->find_subsystem("c");
  REQUIRE(c != nullptr);
  CHECK(b->subsystems()[0].loc.str() == kData + "nested/deeper/level2.xml:5");
  CHECK(c->file() == kData + "nested/level3.xml");
  CHECK(c->params[0].value == "7");
  CHECK(param_k(*c, "g") == 7.0);
  CHECK(c->blocks()[0].loc.str() == kData + "nested/level3.xml:4");
  CHECK(c->outports()[0].loc.line == 6);

  // The hash covers every file and is reproducible.
  CHECK(d->source_hash.size() == 16);
  CHECK(load_file("nested_top.xml")->source_hash == d->source_hash);
}

TEST_CASE("loader: --set reaches into file subsystems through their overrides") {
  engine::LoadOptions options;
  options.overrides = {{"gain", "10"}};
  const auto d = load_file("nested_top.xml", options);
  const engine::Diagram* c = d->find_subsystem("a")->find_subsystem("b")->find_subsystem("c");
  CHECK(param_k(*c, "g") == 21.0);  // (2 * 10) + 1
}

TEST_CASE("loader: a missing subsystem file names the file and the including line") {
  CHECK_THROWS_WITH_AS(load_file("missing_sub.xml"),
                       contains("cannot open '" + kData +
                                "does_not_exist.xml' (included "
                                "from " +
                                kData + "missing_sub.xml:3)"),
                       DiagramError);
  CHECK_THROWS_WITH_AS(load_file("no_such_top.xml"),
                       contains("cannot open '" + kData + "no_such_top.xml'"), DiagramError);
}

TEST_CASE("loader: an include cycle names the chain") {
  CHECK_THROWS_WITH_AS(load_file("cycle_a.xml"),
                       contains("cycle_b.xml:3: include cycle: " + kData + "cycle_a.xml -> " +
                                kData + "cycle_b.xml -> " + kData + "cycle_a.xml"),
                       DiagramError);
}

TEST_CASE("loader: extra elements are kept with their children - others are errors") {
  engine::LoadOptions options;
  options.extra_tags = {"figure"};
  const auto d = load_text(R"(<diagram>
  <figure id="fig1" title="Steering">
    <axis signal="x1.out" label="x"/>
    <axis signal="x2.out"/>
  </figure>
  <subsystem id="inner">
    <figure id="fig2"/>
  </subsystem>
</diagram>)",
                           options);
  REQUIRE(d->extras.size() == 1);
  const engine::ExtraElement& fig = d->extras[0];
  CHECK(fig.tag == "figure");
  CHECK(fig.get("title") == "Steering");
  CHECK(fig.get("missing", "none") == "none");
  CHECK(fig.loc.str() == "test.xml:2");
  REQUIRE(fig.children.size() == 2);
  CHECK(fig.children[0].tag == "axis");
  CHECK(fig.children[0].get("label") == "x");
  CHECK(fig.children[1].loc.line == 4);
  CHECK_FALSE(fig.children[1].has("label"));
  REQUIRE(d->find_subsystem("inner")->extras.size() == 1);
  CHECK(d->find_subsystem("inner")->extras[0].get("id") == "fig2");

  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <figure/>\n</diagram>"),
                       doctest::Contains("test.xml:2: unknown element <figure>"), DiagramError);
  CHECK_THROWS_WITH_AS(load_text("<diagram>\n  <figre/>\n</diagram>", options),
                       doctest::Contains("(known: param, block, subsystem, inport, outport, "
                                         "connect, log, figure); did you mean <figure>?"),
                       DiagramError);
}

TEST_CASE("loader: the source hash follows the text") {
  const auto a = load_text("<diagram>\n  <param name=\"a\" value=\"1\"/>\n</diagram>");
  const auto b = load_text("<diagram>\n  <param name=\"a\" value=\"2\"/>\n</diagram>");
  CHECK(a->source_hash != b->source_hash);
  CHECK(a->source_hash ==
        load_text("<diagram>\n  <param name=\"a\" value=\"1\"/>\n</diagram>")->source_hash);
}

// ---- attributes and registry --------------------------------------------------------------------

TEST_CASE("Attributes: get marks absent names known - finish lists them in asked order") {
  engine::ExpressionScope scope;
  engine::Attributes p("pid_1", "Pid", {{"kp", "1"}, {"kd_filter", "2"}}, scope);
  CHECK(p.get<double>("kp", 0.0) == 1.0);
  CHECK(p.get<double>("ki", 0.0) == 0.0);
  CHECK(p.get<double>("kd", 0.0) == 0.0);
  CHECK(p.get<double>("tau_d", 0.0) == 0.0);
  CHECK_THROWS_WITH_AS(p.finish(), "unknown attribute 'kd_filter' (known: kp, ki, kd, tau_d)",
                       engine::ParameterError);
  engine::Attributes q("g", "Gain", {{"kdd", "1"}}, scope);
  q.get<double>("kd", 0.0);
  CHECK_THROWS_WITH_AS(q.finish(), doctest::Contains("did you mean 'kd'?"), engine::ParameterError);
  engine::Attributes r("g", "Gain", {{"x", "1"}}, scope);
  CHECK(r.raw("x") == "1");
  CHECK_NOTHROW(r.finish());
  CHECK_THROWS_AS(r.raw("y"), engine::ParameterError);
}

TEST_CASE("Registry: types, suggestions, create, format_doc") {
  const engine::Registry& r = test_registry();
  CHECK(r.types() == std::vector<std::string>{"TestGain", "TestHolder", "TestSource"});
  CHECK(r.suggestions("testgain").front() == "TestGain");
  CHECK(r.suggestions("Integrator").empty());
  CHECK(engine::edit_distance("kitten", "sitting") == 3);
  CHECK(engine::edit_distance("", "abc") == 3);

  engine::ExpressionScope scope;
  engine::Attributes attrs("x", "Nope", {}, scope);
  CHECK_THROWS_AS(engine::create_block(r, "Nope", "x", attrs), std::out_of_range);

  engine::BlockDoc doc{.type = "Integrator",
                       .category = "continuous",
                       .summary = "Integrates its input.",
                       .ports = {{"in", "in", "n", "", "u"}, {"out", "out", "n", "", "x"}},
                       .params = {{"x0", "vector", "0", "", "initial state", ""}},
                       .equation = "x' = u, y = x",
                       .reference = "eq. (2.1)",
                       .notes = "n states; no feedthrough."};
  const std::string s = engine::format_doc(doc);
  CHECK(s.find("Integrator (continuous)") == 0);
  CHECK(s.find("x' = u, y = x") != std::string::npos);
  CHECK(s.find("eq. (2.1)") != std::string::npos);
  CHECK(s.find("    name  dir  size  unit  description\n") != std::string::npos);
  CHECK(s.find("    out   out  n     -     x\n") != std::string::npos);
  CHECK(s.find("    x0    vector  0        -     initial state\n") != std::string::npos);
  CHECK(s.find("no feedthrough.") != std::string::npos);
}
