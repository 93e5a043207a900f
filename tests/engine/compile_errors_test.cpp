// Every load/compile error a user can make, through the whole pipeline (XML text -> loader ->
// compile), one test each, asserting what the message tells the user: where (file:line),
// which block and port, expected vs got, and a hint.

#include <doctest/doctest.h>

#include <string>

#include "engine/infra/errors.h"
#include "engine/loading/xml_loader.h"
#include "tests/support/run_diagram.h"

namespace {

const std::string kHead =
    "<diagram name=\"e\" t_end=\"1\" solver=\"cvode-bdf\" rtol=\"1e-6\" atol=\"1e-8\" "
    "output_step=\"0.1\">\n";

std::string message_of(const std::string& xml) {
  try {
    tests::compile_text(xml, "bad.xml");
  } catch (const engine::DiagramError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("unknown block type: names the type, the line, and suggests the closest one") {
  const std::string xml = kHead + "  <block id=\"x\" type=\"Integrater\" x0=\"1\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("bad.xml:2") != std::string::npos);
  CHECK(m.find("unknown block type 'Integrater'") != std::string::npos);
  CHECK(m.find("did you mean 'Integrator'") != std::string::npos);
}

TEST_CASE("unknown port: names the block, its type, the port and the ports it has") {
  const std::string xml = kHead +
                          "  <block id=\"c\" type=\"Constant\" value=\"1\"/>\n"
                          "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n"
                          "  <connect from=\"c.out\" to=\"x.inp\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("bad.xml:4") != std::string::npos);
  CHECK(m.find("unknown input port 'inp' of block 'x' (Integrator)") != std::string::npos);
  CHECK(m.find("inputs: in") != std::string::npos);
  CHECK(m.find("did you mean 'in'") != std::string::npos);
}

TEST_CASE("unknown output port of a source block") {
  const std::string xml = kHead +
                          "  <block id=\"c\" type=\"Constant\" value=\"1\"/>\n"
                          "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n"
                          "  <connect from=\"c.y\" to=\"x.in\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("bad.xml:4") != std::string::npos);
  CHECK(m.find("unknown output port 'y' of block 'c' (Constant)") != std::string::npos);
  CHECK(m.find("outputs: out") != std::string::npos);
}

TEST_CASE("unconnected input: names the block, the port and where the block is") {
  const std::string xml = kHead + "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("bad.xml:2: block 'x' (Integrator): input 'in' is not connected") !=
        std::string::npos);
  CHECK(m.find("hint:") != std::string::npos);
}

TEST_CASE("input driven twice: names both sources and both lines") {
  const std::string xml = kHead +
                          "  <block id=\"a\" type=\"Constant\" value=\"1\"/>\n"
                          "  <block id=\"b\" type=\"Constant\" value=\"2\"/>\n"
                          "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n"
                          "  <connect from=\"a.out\" to=\"x.in\"/>\n"
                          "  <connect from=\"b.out\" to=\"x.in\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("bad.xml:6") != std::string::npos);
  CHECK(m.find("input 'in' of block 'x' (Integrator) is driven twice") != std::string::npos);
  CHECK(m.find("'a.out' (bad.xml:5)") != std::string::npos);
  CHECK(m.find("'b.out'") != std::string::npos);
}

TEST_CASE("dimension mismatch: expected size vs got, on the connection's line") {
  const std::string xml = kHead +
                          "  <block id=\"v\" type=\"Constant\" value=\"[1 2 3]\"/>\n"
                          "  <block id=\"g\" type=\"Gain\" k=\"[1 0; 0 1]\"/>\n"
                          "  <connect from=\"v.out\" to=\"g.in\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("bad.xml:4") != std::string::npos);
  CHECK(m.find("block 'g' (Gain)") != std::string::npos);
  CHECK(m.find("expects size 2, got 3") != std::string::npos);
}

TEST_CASE("algebraic loop: names every block in it and the connections with their lines") {
  const std::string xml = kHead +
                          "  <block id=\"s\" type=\"Sum\" signs=\"+-\"/>\n"
                          "  <block id=\"g\" type=\"Gain\" k=\"2\"/>\n"
                          "  <block id=\"c\" type=\"Constant\" value=\"1\"/>\n"
                          "  <connect from=\"c.out\" to=\"s.in1\"/>\n"
                          "  <connect from=\"s.out\" to=\"g.in\"/>\n"
                          "  <connect from=\"g.out\" to=\"s.in2\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("algebraic loop through 2 blocks") != std::string::npos);
  CHECK(m.find("'s' (Sum)") != std::string::npos);
  CHECK(m.find("'g' (Gain)") != std::string::npos);
  CHECK(m.find("line 6  's.out' -> 'g.in'") != std::string::npos);
  CHECK(m.find("line 7  'g.out' -> 's.in2'") != std::string::npos);
  CHECK(m.find("'c'") == std::string::npos);  // the constant is not part of the loop
  CHECK(m.find("hint: put a block with state in the loop") != std::string::npos);
}

TEST_CASE("an integrator in the loop breaks it: the same loop with state compiles") {
  const std::string xml = kHead +
                          "  <block id=\"s\" type=\"Sum\" signs=\"+-\"/>\n"
                          "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n"
                          "  <block id=\"c\" type=\"Constant\" value=\"1\"/>\n"
                          "  <connect from=\"c.out\" to=\"s.in1\"/>\n"
                          "  <connect from=\"s.out\" to=\"x.in\"/>\n"
                          "  <connect from=\"x.out\" to=\"s.in2\"/>\n</diagram>";
  CHECK(message_of(xml) == "(no error)");
}

TEST_CASE("bad parameter expression: names the attribute, the expression and the problem") {
  const std::string xml = kHead +
                          "  <param name=\"mu\" value=\"1\"/>\n"
                          "  <block id=\"g\" type=\"Gain\" k=\"mu*(1-\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("bad.xml:3") != std::string::npos);
  CHECK(m.find("block 'g' (Gain)") != std::string::npos);
  CHECK(m.find("attribute 'k'") != std::string::npos);
  CHECK(m.find("mu*(1-") != std::string::npos);
}

TEST_CASE("unknown name in an expression lists the known parameters") {
  const std::string xml = kHead +
                          "  <param name=\"mu\" value=\"1\"/>\n"
                          "  <block id=\"g\" type=\"Gain\" k=\"muu\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("unknown name 'muu'") != std::string::npos);
  CHECK(m.find("mu") != std::string::npos);
}

TEST_CASE("malformed XML: reports line and column") {
  const std::string xml = kHead + "  <block id=\"x\" type=\"Integrator\" x0=\"0\">\n</diagram>";
  const std::string m = message_of(xml);
  // The unclosed <block> on line 2 is detected when </diagram> (line 3) closes the wrong tag.
  CHECK(m.find("bad.xml:3:") != std::string::npos);
  CHECK(m.find("malformed XML") != std::string::npos);
}

TEST_CASE("missing subsystem file: names the resolved path and the including line") {
  const std::string xml = kHead + "  <subsystem id=\"k\" file=\"no_such_file.xml\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("cannot open") != std::string::npos);
  CHECK(m.find("no_such_file.xml") != std::string::npos);
  CHECK(m.find("included from bad.xml:2") != std::string::npos);
}

TEST_CASE("every problem is reported at once, not only the first") {
  const std::string xml = kHead +
                          "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n"
                          "  <block id=\"y\" type=\"Integrator\" x0=\"0\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("block 'x' (Integrator): input 'in' is not connected") != std::string::npos);
  CHECK(m.find("block 'y' (Integrator): input 'in' is not connected") != std::string::npos);
  CHECK(m.find("2 problems") != std::string::npos);
}

TEST_CASE("subsystem ports: unconnected inport and unknown outport are named") {
  const std::string xml = kHead +
                          "  <subsystem id=\"sub\">\n"
                          "    <inport name=\"u\"/>\n"
                          "    <block id=\"g\" type=\"Gain\" k=\"2\"/>\n"
                          "    <connect from=\"u\" to=\"g.in\"/>\n"
                          "    <outport name=\"y\" from=\"g.out\"/>\n"
                          "  </subsystem>\n"
                          "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n"
                          "  <connect from=\"sub.z\" to=\"x.in\"/>\n</diagram>";
  const std::string m = message_of(xml);
  CHECK(m.find("inport 'u' of subsystem 'sub' is not connected") != std::string::npos);
  CHECK(m.find("subsystem 'sub' has no outport 'z' (outports: y)") != std::string::npos);
}

TEST_CASE("missing run settings are named with the attribute and the CLI flag") {
  const std::string xml = "<diagram name=\"e\" t_end=\"1\" solver=\"cvode-bdf\" output_step=\"0.1\">"
                          "<block id=\"c\" type=\"Constant\" value=\"1\"/></diagram>";
  try {
    tests::run_text(xml);
    FAIL("expected an error");
  } catch (const engine::DiagramError& e) {
    const std::string m = e.what();
    CHECK(m.find("no rtol given for solver cvode-bdf") != std::string::npos);
    CHECK(m.find("--rtol") != std::string::npos);
    CHECK(m.find("no atol given") != std::string::npos);
  }
}
