// docs/blocks.md is the block table generated from the registry (each type's declaration): the
// file in the tree must be what the declarations give today. To regenerate it after adding or
// changing a block: BLOCKSIM_UPDATE_DOCS=1 build/tests/engine_tests -tc="docs/blocks.md*"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/loading/datasheet.h"
#include "tests/support/run_diagram.h"

namespace {

const char* const kHead =
    "# Blocks\n\n"
    "Every block type of blocksim, by category, generated from the blocks' declarations. "
    "`blocksim blocks TYPE` prints a type's datasheet: its ports, parameters with defaults and "
    "units, equation and notes. To write a new block, see [adding-a-block.md](adding-a-block.md).\n";

}  // namespace

TEST_CASE("docs/blocks.md is the block table the declarations generate") {
  const std::string path = tests::source_path("docs/blocks.md");
  const std::string expected = kHead + engine::block_table_markdown(tests::registry());
  if (const char* update = std::getenv("BLOCKSIM_UPDATE_DOCS"); update && *update == '1') {
    std::ofstream(path, std::ios::binary) << expected;
  }
  std::ifstream f(path, std::ios::binary);
  REQUIRE_MESSAGE(f.good(), path << " is missing");
  std::stringstream ss;
  ss << f.rdbuf();
  CHECK_MESSAGE(ss.str() == expected,
                "docs/blocks.md is stale: regenerate it (see the top of this test's file)");
}

TEST_CASE("the block table has a row per registered type, with the file of its declaration") {
  const engine::Registry& reg = tests::registry();
  const std::string table = engine::block_table_markdown(reg);
  for (const std::string& t : reg.types()) {
    CAPTURE(t);
    CHECK(table.find("| `" + t + "` |") != std::string::npos);
  }
  // Step is declared beside its block.
  CHECK(table.find("| `Step` | Step from `before` to `after` at t = time | - | "
                   "`blocks/sources/step.cpp` |") != std::string::npos);
}
