// A relative top file that is not in the current directory is found in the include
// directories: --include-path's, then BLOCKSIM_PATH's, then the installed diagrams
// (engine/loading/xml_loader.h), so `blocksim run cobot/exp_7_3_line.xml` works from anywhere
// once installed. The installed-diagrams part is checked on an installed tree
// (tests/package/deb_test.sh, pip_test.sh): a build tree has none.

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "blocksim/blocksim.h"
#include "engine/infra/errors.h"

namespace fs = std::filesystem;

namespace {

// A one-block diagram whose constant tells which copy was loaded.
void write_diagram(const fs::path& file, int value) {
  fs::create_directories(file.parent_path());
  std::ofstream(file)
      << "<diagram name=\"which\" t_end=\"1\" solver=\"euler\" step=\"0.5\" output_step=\"0.5\">\n"
         "  <block id=\"c\" type=\"Constant\" value=\""
      << value << "\"/>\n  <log signal=\"c.out\" name=\"y\"/>\n</diagram>\n";
}

double loaded_value(const blocksim::Model& m) {
  const blocksim::Result r = m.run();
  REQUIRE(r.completed());
  return r.column("y")(0);
}

struct TempTree {
  fs::path root;
  TempTree() {
    root = fs::temp_directory_path() / ("blocksim_search_path_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    unsetenv("BLOCKSIM_PATH");
  }
  ~TempTree() {
    unsetenv("BLOCKSIM_PATH");
    std::error_code ec;
    fs::remove_all(root, ec);
  }
};

}  // namespace

TEST_CASE("search path: a relative top file not in the current directory, found on BLOCKSIM_PATH") {
  TempTree t;
  write_diagram(t.root / "a/lib/which.xml", 1);
  write_diagram(t.root / "b/lib/which.xml", 2);
  // Not found anywhere: the message of a missing file, as before.
  CHECK_THROWS_WITH_AS(blocksim::Model::load("lib/which.xml"),
                       doctest::Contains("cannot open 'lib/which.xml': no such file"),
                       engine::DiagramError);
  // BLOCKSIM_PATH's entries in order (a missing and an empty entry are skipped).
  const std::string path = (t.root / "missing").string() + "::" + (t.root / "b").string() + ":" +
                           (t.root / "a").string();
  REQUIRE(setenv("BLOCKSIM_PATH", path.c_str(), 1) == 0);
  const auto m = blocksim::Model::load("lib/which.xml");
  CHECK(loaded_value(m) == 2.0);
  // The file loaded is named by its full path (run records, messages).
  CHECK(fs::path(m.compiled()->file) == fs::canonical(t.root / "b/lib/which.xml"));
  // --include-path directories come first.
  blocksim::Options o;
  o.include_paths = {(t.root / "a").string()};
  CHECK(loaded_value(blocksim::Model::load("lib/which.xml", o)) == 1.0);
}

TEST_CASE("search path: a file in the current directory is taken before the search path") {
  TempTree t;
  // The tests run in the source tree (WORKING_DIRECTORY): diagrams/demo/van_der_pol.xml is here,
  // and a different file of that relative name lies on BLOCKSIM_PATH.
  REQUIRE(fs::exists("diagrams/demo/van_der_pol.xml"));
  write_diagram(t.root / "diagrams/demo/van_der_pol.xml", 7);
  REQUIRE(setenv("BLOCKSIM_PATH", t.root.c_str(), 1) == 0);
  const auto m = blocksim::Model::load("diagrams/demo/van_der_pol.xml");
  CHECK(m.compiled()->file == "diagrams/demo/van_der_pol.xml");
  CHECK(m.compiled()->name == "van_der_pol");
}
