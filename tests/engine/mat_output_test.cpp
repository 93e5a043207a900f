// The .mat front-end is part of the library (engine/output/mat_output.h): the command line and
// the Python module call it; only the plugin itself (engine/output/mat_plugin/) links matio.

#include "engine/output/mat_output.h"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

TEST_CASE("mat_variables: MATLAB identifiers, unique, t and run kept for the file's own") {
  using V = std::vector<std::pair<std::string, std::string>>;
  CHECK(engine::mat_variables({"pid.integral", "x"}) == V{{"pid_integral", "pid.integral"}, {"x", "x"}});
  CHECK(engine::mat_variables({"t", "run"}) == V{{"t_2", "t"}, {"run_2", "run"}});
  CHECK(engine::mat_variables({"end", "1x", "a.b", "a_b"}) ==
        V{{"end_", "end"}, {"s_1x", "1x"}, {"a_b", "a.b"}, {"a_b_2", "a_b"}});
  const std::string longer(70, 'a');
  const auto v = engine::mat_variables({longer, longer + "b"});
  CHECK(v[0].first == std::string(63, 'a'));
  CHECK(v[1].first == std::string(61, 'a') + "_2");
}

TEST_CASE("no library or module compiles a source of the command line (cli/)") {
  // One output layer: what the command line and Python both write is in the library, so no
  // other target reaches into cli/ for a source file.
  const fs::path root = BLOCKSIM_SOURCE_DIR;
  const std::regex kCliSource(R"((PROJECT_SOURCE_DIR\}|\.\.)/cli/[^ )]*\.cpp)");
  std::vector<std::string> found;
  for (const char* dir : {"python", "blocksim", "engine", "plot", "solvers", "blocks"}) {
    if (!fs::exists(root / dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      if (e.path().filename() != "CMakeLists.txt") continue;
      std::ifstream in(e.path());
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string text = ss.str();
      for (std::sregex_iterator m(text.begin(), text.end(), kCliSource), end; m != end; ++m)
        found.push_back(fs::relative(e.path(), root).string() + ": " + m->str());
    }
  }
  std::string listed;
  for (const auto& f : found) listed += f + "\n";
  INFO(listed);
  CHECK(found.empty());
}
