// What fresh memory costs on this machine: a load of a 100k-block
// diagram touches 250-290 MB that the process never had before, and the kernel must fault in
// and zero every page of it. This measures that cost alone, with no blocksim code: first
// touch of an anonymous mapping with 4 KiB pages and with transparent huge pages (madvise),
// against writing the same, already-mapped memory again (the memory's own bandwidth).
//
//   bench_fresh_memory [MiB]   (default 256; three repeats of each, CPU time of the process)
//
// Last line: the first touch with 4 KiB pages in ns per byte, and what it makes of 264 MB (the
// peak RSS of the 100k chain's load and compile, bench_scaling's RSS column).

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include <sys/mman.h>

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Result {
  double first = 0.0, again = 0.0;  // seconds
};

Result measure(std::size_t bytes, bool huge) {
  constexpr std::size_t kHuge = 2u << 20;
  void* m =
      mmap(nullptr, bytes + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (m == MAP_FAILED) {
    std::perror("mmap");
    std::exit(1);
  }
  char* a = reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(m) + kHuge - 1) &
                                    ~static_cast<std::uintptr_t>(kHuge - 1));
  if (huge)
    madvise(a, bytes, MADV_HUGEPAGE);
  const double c0 = cpu_seconds();
  for (std::size_t i = 0; i < bytes; i += 4096) a[i] = 1;  // one write per page: the fault
  const double c1 = cpu_seconds();
  std::memset(a, 2, bytes);  // the same memory, mapped now
  const double c2 = cpu_seconds();
  munmap(m, bytes + kHuge);
  return {c1 - c0, c2 - c1};
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t mib = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 256;
  const std::size_t bytes = mib << 20;
  double best4k = 1e9;
  for (const bool huge : {false, true}) {
    for (int rep = 0; rep < 3; ++rep) {
      const Result r = measure(bytes, huge);
      std::printf("%s  first touch %.3f s (%.2f GB/s)   writing it again %.3f s (%.2f GB/s)\n",
                  huge ? "THP    " : "4 KiB  ", r.first, static_cast<double>(bytes) / r.first / 1e9,
                  r.again, static_cast<double>(bytes) / r.again / 1e9);
      if (!huge)
        best4k = std::min(best4k, r.first);
    }
  }
  const double ns_per_byte = best4k / static_cast<double>(bytes) * 1e9;
  std::printf("fresh memory, 4 KiB pages: %.3f ns per byte, %.3f s for 264 MB\n", ns_per_byte,
              ns_per_byte * 264e6 * 1e-9);
  return 0;
}
