// The floors of the source tree (docs/architecture.md): a folder includes only its own floor and
// the floors below it, and no file includes itself through a chain of others. The guard reads
// every #include "..." of the library's sources (not tests, benchmarks or examples).

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// Lowest first. A path belongs to the longest prefix listed.
const std::vector<std::string>& floors() {
  static const std::vector<std::string> kFloors = {
      "solvers/",          "engine/infra/",  "engine/model/", "engine/loading/",
      "engine/compiling/", "engine/running/", "engine/output/", "engine/analysis/",
      "blocks/",
      "blocksim/",         "plot/",           "anim/",          "report/",        "cli/",
      "python/"};
  return kFloors;
}

int floor_of(const std::string& path) {
  int best = -1;
  std::size_t best_len = 0;
  for (std::size_t i = 0; i < floors().size(); ++i) {
    const std::string& f = floors()[i];
    if (path.rfind(f, 0) == 0 && f.size() > best_len) {
      best = static_cast<int>(i);
      best_len = f.size();
    }
  }
  return best;
}

struct Include {
  std::string target;
  int line = 0;
};

// The quoted includes of `text`, in order.
std::vector<Include> quoted_includes(const std::string& text) {
  static const std::regex kInclude(R"re(^\s*#\s*include\s*"([^"]+)")re");
  std::vector<Include> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::smatch m;
    if (std::regex_search(line, m, kInclude)) out.push_back({m[1].str(), n});
  }
  return out;
}

// Each include that goes up a floor: "from:line includes to (floor a < floor b)".
std::vector<std::string> upward_includes(const std::map<std::string, std::vector<Include>>& graph) {
  std::vector<std::string> bad;
  for (const auto& [from, includes] : graph) {
    const int f = floor_of(from);
    for (const Include& inc : includes) {
      const int t = floor_of(inc.target);
      if (f >= 0 && t > f)
        bad.push_back(from + ":" + std::to_string(inc.line) + " includes " + inc.target + " (" +
                      floors()[f] + " may include only the floors below it, not " + floors()[t] +
                      ")");
    }
  }
  return bad;
}

// One include cycle among the files of `graph` as "a -> b -> a", or "" (iterative DFS: linear).
std::string find_cycle(const std::map<std::string, std::vector<Include>>& graph) {
  std::map<std::string, int> colour;  // 0 new, 1 on the stack, 2 done
  for (const auto& [root, unused] : graph) {
    if (colour[root] != 0) continue;
    std::vector<std::pair<std::string, std::size_t>> stack{{root, 0}};
    colour[root] = 1;
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      const auto it = graph.find(node);
      if (it == graph.end() || next >= it->second.size()) {
        colour[node] = 2;
        stack.pop_back();
        continue;
      }
      const std::string target = it->second[next++].target;
      if (!graph.count(target)) continue;  // a system or generated header
      if (colour[target] == 1) {
        std::string path;
        bool on = false;
        for (const auto& [n, unused2] : stack) {
          on = on || n == target;
          if (on) path += n + " -> ";
        }
        return path + target;
      }
      if (colour[target] == 0) {
        colour[target] = 1;
        stack.emplace_back(target, 0);
      }
    }
  }
  return "";
}

std::map<std::string, std::vector<Include>> library_graph() {
  const fs::path root = BLOCKSIM_SOURCE_DIR;
  std::map<std::string, std::vector<Include>> graph;
  for (const char* top : {"solvers", "engine", "blocks", "blocksim", "plot", "anim", "report", "cli", "python"})
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      std::ifstream f(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      graph[fs::relative(e.path(), root).generic_string()] = quoted_includes(ss.str());
    }
  return graph;
}

}  // namespace

TEST_CASE("include graph: no source includes a folder above its own floor") {
  const auto graph = library_graph();
  REQUIRE(graph.size() > 100);  // the tree was found
  for (const auto& [file, includes] : graph)
    CHECK_MESSAGE(floor_of(file) >= 0, file << " lies in no floor of docs/architecture.md");
  const auto bad = upward_includes(graph);
  for (const std::string& b : bad) INFO(b);
  CHECK_MESSAGE(bad.empty(), bad.size() << " upward include(s), the first: "
                                        << (bad.empty() ? "" : bad.front()));
}

TEST_CASE("include graph: no file includes itself through others") {
  const std::string cycle = find_cycle(library_graph());
  CHECK_MESSAGE(cycle.empty(), "include cycle: " << cycle);
}

TEST_CASE("include graph: the guard sees an upward include and a cycle") {
  std::map<std::string, std::vector<Include>> g;
  g["engine/model/block.h"] = quoted_includes("#include \"engine/running/workspace.h\"\n");
  g["engine/running/workspace.h"] = quoted_includes("// x\n  #include \"engine/model/block.h\"\n");
  const auto bad = upward_includes(g);
  REQUIRE(bad.size() == 1);
  CHECK(bad.front().find("engine/model/block.h:1 includes engine/running/workspace.h") == 0);
  CHECK(find_cycle(g) == "engine/model/block.h -> engine/running/workspace.h -> engine/model/block.h");
  g["engine/model/block.h"].clear();
  CHECK(upward_includes(g).empty());
  CHECK(find_cycle(g).empty());
  CHECK(floor_of("engine/infra/text.h") < floor_of("engine/model/block.h"));
  CHECK(floor_of("tests/engine/x.cpp") == -1);
}
