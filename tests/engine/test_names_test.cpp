// ctest runs every doctest case by name (doctest_discover_tests). A name with ';' is split by
// CMake into filters that match nothing, and an unbalanced '[' or ']' breaks the generated
// add_test: in both cases a test would silently not run. This guard reads the test sources,
// names written as several adjacent string literals (over several lines) included, and fails
// when a TEST_CASE's name is not one it can read.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

TEST_CASE("every doctest case name is safe for ctest discovery") {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(BLOCKSIM_SOURCE_DIR) / "tests";
  // The macro, then one or more string literals (adjacent ones are one name), then ) or ,
  const std::regex test_case(R"re(\bTEST_CASE\(\s*((?:"(?:[^"\\]|\\.)*"\s*)+)[,)])re");
  const std::regex literal(R"re("((?:[^"\\]|\\.)*)")re");
  const std::regex any_case(R"re(\bTEST_CASE\()re");
  int cases = 0, multiline = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".cpp") continue;
    std::ifstream f(entry.path());
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    int read = 0;
    for (std::sregex_iterator it(text.begin(), text.end(), test_case), end; it != end; ++it) {
      const std::string literals = (*it)[1];
      std::string name;
      int parts = 0;
      for (std::sregex_iterator l(literals.begin(), literals.end(), literal), e; l != e; ++l, ++parts)
        name += (*l)[1];
      multiline += parts > 1;
      ++read;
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
    // Every test case of the file was read (none whose name the pattern above cannot parse).
    const auto all = std::distance(std::sregex_iterator(text.begin(), text.end(), any_case),
                                   std::sregex_iterator());
    CAPTURE(entry.path().string());
    CHECK(read == all);
  }
  CHECK(cases > 100);    // the scan found the suite
  CHECK(multiline > 0);  // and names written over several lines
}
