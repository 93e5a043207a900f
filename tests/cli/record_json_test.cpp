// Run records are valid UTF-8 JSON whatever bytes a name holds (engine::json_string), and
// `blocksim rerun` reads the bytes back (cli::parse_json).

#include <doctest/doctest.h>

#include <string>

#include "cli/json_read.h"
#include "engine/output/output.h"

namespace {

std::string q(const std::string& body) { return "\"" + body + "\""; }

}  // namespace

TEST_CASE("json_string: well-formed UTF-8 is kept, every other byte is \\udcXX") {
  CHECK(engine::json_string("caf\xC3\xA9") == q("caf\xC3\xA9"));              // é, 2 bytes
  CHECK(engine::json_string("\xE2\x82\xAC") == q("\xE2\x82\xAC"));              // €, 3 bytes
  CHECK(engine::json_string("\xF0\x9F\x98\x80") == q("\xF0\x9F\x98\x80"));      // U+1F600
  CHECK(engine::json_string("\xEF\xBF\xBD") == q("\xEF\xBF\xBD"));              // U+FFFD itself
  CHECK(engine::json_string("r\xFFx") == q("r\\udcffx"));                        // never UTF-8
  CHECK(engine::json_string("caf\xE9") == q("caf\\udce9"));                      // Latin-1 é
  CHECK(engine::json_string("\xC0\x80") == q("\\udcc0\\udc80"));                 // overlong NUL
  CHECK(engine::json_string("\xED\xA0\x80") == q("\\udced\\udca0\\udc80"));      // a surrogate
  CHECK(engine::json_string("\xF4\x90\x80\x80") == q("\\udcf4\\udc90\\udc80\\udc80"));  // > U+10FFFF
  CHECK(engine::json_string("\xE2\x82") == q("\\udce2\\udc82"));                 // cut short
  CHECK(engine::json_string("\xE2\x82x") == q("\\udce2\\udc82x"));
  CHECK(engine::json_string("\x80") == q("\\udc80"));                            // lone continuation
  CHECK(engine::json_string("a\"b\\c\n\x01") == q("a\\\"b\\\\c\\n\\u0001"));   // the usual escapes
}

TEST_CASE("json_string then parse_json gives back every byte string") {
  for (int b = 0; b < 256; ++b) {
    const std::string s = "a" + std::string(1, static_cast<char>(b)) + "z";
    CHECK_MESSAGE(cli::parse_json(engine::json_string(s)).string == s, "byte " << b);
  }
  // Deterministic mixes of valid sequences, invalid bytes and escapes.
  const std::string pieces[] = {"\xC3\xA9", "\xFF", "\xE2\x82", "\xF0\x9F\x98\x80", "\"", "\\",
                                "\n", "\x7F", "\xED\xB2\x80", "x", "\xC2"};
  unsigned state = 12345;
  for (int round = 0; round < 500; ++round) {
    std::string s;
    for (int k = 0; k < 8; ++k) {
      state = state * 1103515245u + 12345u;
      s += pieces[(state >> 16) % (sizeof pieces / sizeof pieces[0])];
    }
    CHECK(cli::parse_json(engine::json_string(s)).string == s);
  }
  // A surrogate pair written by another program is the 4-byte character.
  CHECK(cli::parse_json("\"\\ud83d\\ude00\"").string == "\xF0\x9F\x98\x80");
}
