// engine::load_block_plugin's process-wide cache and the per-model registry, with the test
// plugins of the build tree (tests/package/plugins/): this executable links libblocksim.so, as
// a program that loads plugins must (one engine for the host and its plugins).

#include <doctest/doctest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "blocksim/blocksim.h"
#include "engine/loading/parameters.h"
#include "engine/loading/plugins.h"

namespace {

const std::string kPlugins = BLOCKSIM_TEST_PLUGIN_DIR;
const std::string kThrowing = kPlugins + "/libblocksim_test_throwing.so";

std::string diagram() {
  const auto dir = std::filesystem::temp_directory_path() / "blocksim_plugin_cache_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "thrower.xml";
  FILE* f = std::fopen(file.c_str(), "w");
  std::fputs("<diagram name=\"thrower\" t_end=\"1\" solver=\"rk4\" step=\"0.25\" output_step=\"0.25\">\n"
             "  <block id=\"c\" type=\"Constant\" value=\"2\"/>\n"
             "  <block id=\"t\" type=\"TestThrower\"/>\n"
             "  <connect from=\"c.out\" to=\"t.in\"/>\n"
             "  <log signal=\"t.out\" name=\"x\"/>\n"
             "</diagram>\n", f);
  std::fclose(f);
  return file.string();
}

}  // namespace

TEST_CASE("plugins: a second load of the same file, by any path to it, is the first one") {
  const auto a = engine::load_block_plugin(kThrowing);
  const auto b = engine::load_block_plugin(kPlugins + "/../plugins/libblocksim_test_throwing.so");
  CHECK(a.get() == b.get());
  REQUIRE(a->types.size() == 1);
  CHECK(a->types[0].doc.type == "TestThrower");
  CHECK(a->sha256.size() == 64);
  // another file declaring the same type is another plugin
  const auto twin = engine::load_block_plugin(kPlugins + "/libblocksim_test_twin.so");
  CHECK(twin.get() != a.get());
  engine::Registry reg;
  engine::add_plugin_types(reg, *a);
  engine::add_plugin_types(reg, *a);  // the same plugin again: nothing to add, no error
  CHECK_THROWS_WITH_AS(engine::add_plugin_types(reg, *twin),
                       doctest::Contains("block type 'TestThrower' is already declared by plugin"),
                       engine::PluginError);
}

TEST_CASE("plugins: models loaded on several threads at once share the plugin, not its types") {
  const std::string file = diagram();
  blocksim::Options with;
  with.plugins = {kThrowing};
  std::vector<double> last(4, 0.0);
  std::vector<std::string> errors(4);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      try {
        const auto m = blocksim::Model::load(file, with);
        const Eigen::VectorXd x = m.run().column("x");
        last[static_cast<std::size_t>(k)] = x[x.size() - 1];
      } catch (const std::exception& e) {
        errors[static_cast<std::size_t>(k)] = e.what();
      }
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 4; ++k) {
    CAPTURE(k);
    CHECK(errors[static_cast<std::size_t>(k)] == "");
    CHECK(last[static_cast<std::size_t>(k)] == doctest::Approx(2.0).epsilon(1e-12));  // x' = 2
  }
  // A model loaded without the plugin does not know its type, though the process loaded it.
  CHECK_THROWS_WITH_AS(blocksim::Model::load(file), doctest::Contains("unknown block type 'TestThrower'"),
                       engine::DiagramError);
  const auto m = blocksim::Model::load(file, with);
  CHECK(m.registry().find("TestThrower") != nullptr);
  CHECK(m.registry().find("TestThrower")->plugin == std::filesystem::canonical(kThrowing).string());
  // set() makes the plugin's block again through the model's registry
  blocksim::Model m2 = m;
  m2.set("t.at", 0.5);
  m2.set("c.value", 3.0);
  const Eigen::VectorXd x = m2.run().column("x");
  CHECK(x[x.size() - 1] == doctest::Approx(3.0).epsilon(1e-12));
}

TEST_CASE("plugins: the content hash of a load includes its plugins' bytes") {
  const auto dir = std::filesystem::temp_directory_path() / "blocksim_plugin_cache_test";
  std::filesystem::create_directories(dir);
  const auto file = (dir / "plain.xml").string();
  FILE* f = std::fopen(file.c_str(), "w");
  std::fputs("<diagram name=\"plain\" t_end=\"1\" solver=\"rk4\" step=\"0.5\" output_step=\"0.5\">\n"
             "  <block id=\"c\" type=\"Constant\" value=\"2\"/>\n"
             "  <log signal=\"c.out\" name=\"c\"/>\n"
             "</diagram>\n", f);
  std::fclose(f);
  blocksim::Options with;
  with.plugins = {kThrowing};
  const auto plain = blocksim::Model::load(file);
  const auto plugged = blocksim::Model::load(file, with);
  CHECK(plain.diagram().source_hash != plugged.diagram().source_hash);
  CHECK(plugged.diagram().source_hash == blocksim::Model::load(file, with).diagram().source_hash);
  REQUIRE(plugged.diagram().parameters->plugins.size() == 1);
  CHECK(plugged.diagram().parameters->plugins[0].file == kThrowing);
  CHECK(plugged.diagram().parameters->plugins[0].sha256 == engine::load_block_plugin(kThrowing)->sha256);
  CHECK(plain.diagram().parameters->plugins.empty());
}
