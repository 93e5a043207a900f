// Libraries loaded only when a run needs them. The .mat writer is a plugin
// (engine/output/mat_plugin/mat_plugin.h): the blocksim executable must not link matio (its
// dependencies cost every run ~20 ms of start-up), --format mat must work from the build tree,
// and a blocksim without its plugin must refuse a .mat run before it starts. SUNDIALS's KLU solver and
// SuiteSparse are dlopened by the first linear_solver="klu" run (solvers/cvode_solver.cpp).

#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "tests/support/shell.h"
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

fs::path mat_test_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_mat_plugin_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

const std::string kVdp = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/demo/van_der_pol.xml";

}  // namespace

TEST_CASE("mat plugin: the blocksim executable does not need matio or HDF5") {
  const tests::ShellResult r = tests::run_shell("readelf -d '" + std::string(BLOCKSIM_EXE) + "'");
  REQUIRE(r.status == 0);
  INFO(r.out);
  REQUIRE(r.out.find("(NEEDED)") != std::string::npos);  // the listing is the dynamic section
  CHECK(r.out.find("libmatio") == std::string::npos);
  CHECK(r.out.find("libhdf5") == std::string::npos);
}

TEST_CASE("lazy KLU: blocksim does not need KLU at start-up, a --linear-solver klu run loads it") {
  const tests::ShellResult needed =
      tests::run_shell("readelf -d '" + std::string(BLOCKSIM_EXE) + "'");
  REQUIRE(needed.status == 0);
  REQUIRE(needed.out.find("(NEEDED)") != std::string::npos);
  CHECK(needed.out.find("klu") == std::string::npos);
  CHECK(needed.out.find("sunmatrixsparse") == std::string::npos);
  // LD_DEBUG=files: the loader names every object it maps, with the one that asked for it.
  const fs::path d = mat_test_dir("klu");
  const std::string run = std::string(BLOCKSIM_EXE) + " run '" + kVdp +
                          "' --t-end 1 --quiet --out '" + d.string() + "' --linear-solver ";
  const tests::ShellResult klu = tests::run_shell("LD_DEBUG=files " + run + "klu");
  CHECK(klu.status == 0);
  CHECK(klu.out.find("file=libsundials_sunlinsolklu") != std::string::npos);
  CHECK(klu.out.find("file=libklu") != std::string::npos);
  const tests::ShellResult dense = tests::run_shell("LD_DEBUG=files " + run + "dense");
  CHECK(dense.status == 0);
  CHECK(dense.out.find("file=libklu") == std::string::npos);
  fs::remove_all(d);
}

#ifdef BLOCKSIM_MAT_PLUGIN
TEST_CASE("mat plugin: --format mat from the build tree loads it and writes a MATLAB v5 file") {
  REQUIRE(fs::exists(BLOCKSIM_MAT_PLUGIN));
  const fs::path d = mat_test_dir("build_tree");
  const tests::ShellResult r =
      tests::run_shell(std::string(BLOCKSIM_EXE) + " run '" + kVdp +
                       "' --t-end 1 --format mat --quiet --out '" + d.string() + "'");
  INFO(r.out);
  REQUIRE(r.status == 0);
  const std::string mat = tests::read_file(d / "van_der_pol.mat");
  CHECK(mat.rfind("MATLAB 5.0 MAT-file", 0) == 0);
  CHECK(mat.size() > 128);  // header + variables
  CHECK_FALSE(fs::exists(d / "van_der_pol.csv"));
  fs::remove_all(d);
}

TEST_CASE("mat plugin: without it --format mat is refused before the run, csv still runs") {
  // A copy of the executable and of libblocksim.so (the engine, which looks for the plugin
  // beside itself; LD_LIBRARY_PATH makes the copy load it) in a directory without
  // blocksim_mat.so (nor ../lib/blocksim/).
  const fs::path d = mat_test_dir("missing");
  fs::create_directories(d / "bin");
  fs::copy_file(BLOCKSIM_EXE, d / "bin" / "blocksim");
  for (const auto& f : fs::directory_iterator(fs::path(BLOCKSIM_EXE).parent_path()))
    if (f.path().filename().string().rfind("libblocksim.so", 0) == 0)
      fs::copy_file(fs::canonical(f.path()), d / "bin" / f.path().filename());
  const std::string exe = "LD_LIBRARY_PATH='" + (d / "bin").string() + "' " +
                          (d / "bin" / "blocksim").string();
  const tests::ShellResult r =
      tests::run_shell(exe + " run '" + kVdp + "' --t-end 1 --format both --quiet --out '" +
                       (d / "out").string() + "'");
  INFO(r.out);
  CHECK(r.status == 1);
  CHECK(r.out.find("--format both") != std::string::npos);
  CHECK(r.out.find((d / "bin" / "blocksim_mat.so").string()) != std::string::npos);  // looked for
  CHECK(r.out.find("No such file") != std::string::npos);                            // dlerror()
  CHECK_FALSE(fs::exists(d / "out" / "van_der_pol.csv"));  // refused before anything ran
  CHECK_FALSE(fs::exists(d / "out" / "van_der_pol.json"));
  const tests::ShellResult csv = tests::run_shell(
      exe + " run '" + kVdp + "' --t-end 1 --quiet --out '" + (d / "out").string() + "'");
  INFO(csv.out);
  CHECK(csv.status == 0);
  CHECK(fs::exists(d / "out" / "van_der_pol.csv"));
  fs::remove_all(d);
}
#endif
