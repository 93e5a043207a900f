// engine/infra/huge_pages.h: HugeHeap places the small objects allocated in its scope in memory
// advised MADV_HUGEPAGE, does nothing for small estimates, and gives the rest back at the end.

#include "engine/infra/huge_pages.h"

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <malloc.h>

namespace {

struct Vma {
  std::uintptr_t begin = 0, end = 0;
  bool huge = false;  // VmFlags has "hg" (MADV_HUGEPAGE)
};

std::vector<Vma> read_smaps() {
  std::vector<Vma> out;
  std::ifstream in("/proc/self/smaps");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmFlags:", 0) == 0) {
      if (!out.empty())
        out.back().huge = (line + " ").find(" hg ") != std::string::npos;
      continue;
    }
    const std::size_t dash = line.find('-');
    const std::size_t space = line.find(' ');
    if (dash == std::string::npos || space == std::string::npos || dash > space)
      continue;
    if (line.find_first_not_of("0123456789abcdef") != dash)
      continue;
    Vma v;
    v.begin = std::stoull(line.substr(0, dash), nullptr, 16);
    v.end = std::stoull(line.substr(dash + 1, space - dash - 1), nullptr, 16);
    out.push_back(v);
  }
  return out;
}

bool in_huge_vma(const std::vector<Vma>& vmas, const void* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  for (const Vma& v : vmas)
    if (a >= v.begin && a < v.end)
      return v.huge;
  return false;
}

}  // namespace

TEST_CASE("HugeHeap: nothing for an estimate below HugeHeap::kMin") {
  const engine::HugeHeap none(0);
  CHECK(none.advised() == 0);
  const engine::HugeHeap small(engine::HugeHeap::kMin - 1);
  CHECK(small.advised() == 0);
}

TEST_CASE("HugeHeap: the objects allocated in its scope lie in MADV_HUGEPAGE memory") {
  if (!engine::HugeHeap::supported()) {
    const engine::HugeHeap heap(std::size_t{100} << 20);
    CHECK(heap.advised() == 0);
    MESSAGE("HugeHeap not supported here (not glibc on Linux, a sanitizer, or THP off)");
    return;
  }
  const std::size_t arena_before = mallinfo2().arena;
  {
    const engine::HugeHeap heap(std::size_t{100} << 20);
    CHECK(heap.advised() >= std::size_t{90} << 20);
    std::vector<std::unique_ptr<char[]>> objects;
    for (int i = 0; i < 60000; ++i) objects.push_back(std::make_unique<char[]>(200 + i % 300));
    const std::vector<Vma> vmas = read_smaps();
    int huge = 0;
    for (const auto& o : objects) huge += in_huge_vma(vmas, o.get());
    // A few may come from chunks freed before (malloc's caches); the others from the pieces.
    CHECK(huge >= 57000);
  }
  // The unused rest went back to the kernel (glibc trims the top of the heap).
  CHECK(mallinfo2().arena < arena_before + (std::size_t{32} << 20));
}
