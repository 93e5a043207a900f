// ctest runs every doctest case by name (doctest_discover_tests). A name with ';' is split by
// CMake into filters that match nothing, and an unbalanced '[' or ']' breaks the generated
// add_test: in both cases a test would silently not run. This guard reads the test sources.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

TEST_CASE("every doctest case name is safe for ctest discovery") {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(BLOCKSIM_SOURCE_DIR) / "tests";
  const std::regex test_case(R"re(TEST_CASE\("((?:[^"\\]|\\.)*)"\))re");
  int cases = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".cpp") continue;
    std::ifstream f(entry.path());
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    for (std::sregex_iterator it(text.begin(), text.end(), test_case), end; it != end; ++it) {
      const std::string name = (*it)[1];
      CAPTURE(entry.path().string());
      CAPTURE(name);
      ++cases;
      CHECK(name.find(';') == std::string::npos);
      int depth = 0;
      bool balanced = true;
      for (char c : name) {
        depth += c == '[' ? 1 : (c == ']' ? -1 : 0);
        balanced = balanced && depth >= 0;
      }
      CHECK((balanced && depth == 0));
    }
  }
  CHECK(cases > 100);  // the scan found the suite
}
