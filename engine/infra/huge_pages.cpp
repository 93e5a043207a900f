#include "engine/infra/huge_pages.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

// Under a sanitizer, malloc is the sanitizer's: HugeHeap does nothing there.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define BLOCKSIM_FOREIGN_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define BLOCKSIM_FOREIGN_MALLOC 1
#endif
#endif

namespace engine {
namespace {

// The benchmarks' switch (bench/README.md), BLOCKSIM_HUGE_PAGES: 0 turns every hint of this
// file off; "arrays" keeps the arrays' hints and turns HugeHeap off; "heap" keeps HugeHeap and
// turns the arrays' hints off; unset (or anything else): all on.
enum class Mode { kAll, kArrays, kHeap, kOff };

Mode mode() {
  static const Mode m = [] {
    const char* v = std::getenv("BLOCKSIM_HUGE_PAGES");
    if (v == nullptr)
      return Mode::kAll;
    if (std::strcmp(v, "0") == 0)
      return Mode::kOff;
    if (std::strcmp(v, "heap") == 0)
      return Mode::kHeap;
    return std::strcmp(v, "arrays") == 0 ? Mode::kArrays : Mode::kAll;
  }();
  return m;
}

// The 2 MiB-aligned interior of [p, p + bytes), when it is at least 4 MiB.
void advise_range(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (p == nullptr || bytes < 2 * kHuge)
    return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin)
    (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace

void advise_huge_pages(const void* p, std::size_t bytes) {
  if (mode() == Mode::kAll || mode() == Mode::kArrays)
    advise_range(p, bytes);
}

bool huge_pages_advisable() {
  std::FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
  if (f == nullptr)
    return false;
  char buf[128] = {};
  const std::size_t got = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[got] = '\0';
  return std::strstr(buf, "[never]") == nullptr && std::strchr(buf, '[') != nullptr;
}

bool HugeHeap::supported() {
#if defined(__linux__) && defined(__GLIBC__) && defined(MADV_HUGEPAGE) && \
    !defined(BLOCKSIM_FOREIGN_MALLOC)
  return (mode() == Mode::kAll || mode() == Mode::kHeap) && gettid() == getpid() &&
         huge_pages_advisable();
#else
  return false;
#endif
}

HugeHeap::HugeHeap(std::size_t bytes) {
#if defined(__linux__) && defined(__GLIBC__) && defined(MADV_HUGEPAGE) && \
    !defined(BLOCKSIM_FOREIGN_MALLOC)
  if (bytes < kMin || !supported())
    return;
  bytes = std::min(bytes, kMax);
  // 1. glibc's dynamic mmap threshold rises to the size of a freed mmapped chunk.
  // (Through a volatile pointer: the compiler may drop a malloc whose block is only freed.)
  void* volatile probe = std::malloc(kPiece);
  std::free(probe);
  // 2. The pieces, from the heap (their interiors untouched until madvised).
  std::array<char*, kMax / kPiece + 1> pieces{};
  std::size_t n = 0;
  for (std::size_t total = 0; total < bytes && n < pieces.size(); total += kPiece) {
    pieces[n] = static_cast<char*>(std::malloc(kPiece));
    if (pieces[n] == nullptr)
      break;
    ++n;
  }
  if (n == 0)
    return;
  bool contiguous = true;
  for (std::size_t i = 1; i < n; ++i)
    contiguous = contiguous && pieces[i] > pieces[i - 1] &&
                 static_cast<std::size_t>(pieces[i] - pieces[i - 1]) <= kPiece + 64;
  if (contiguous) {
    advise_range(pieces[0], static_cast<std::size_t>(pieces[n - 1] - pieces[0]) + kPiece);
    advised_ = static_cast<std::size_t>(pieces[n - 1] - pieces[0]) + kPiece;
  } else {
    for (std::size_t i = 0; i < n; ++i) advise_range(pieces[i], kPiece);
    advised_ = n * kPiece;
  }
  // 3. The fence (more than tcache and fastbins take, so freeing it coalesces), then the rest.
  fence_ = std::realloc(pieces[n - 1], 4096);
  if (fence_ == nullptr)
    fence_ = pieces[n - 1];
  // The head of the first piece, below its first 2 MiB boundary, is not advised: it stays
  // allocated too, so malloc carves the objects from the advised part first.
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::size_t head = (kHuge - reinterpret_cast<std::uintptr_t>(pieces[0]) % kHuge) % kHuge;
  if (n > 1 && head >= 8192) {
    head_ = std::realloc(pieces[0], head - 64);  // in place: glibc shrinks without moving
    if (head_ != nullptr)
      pieces[0] = nullptr;  // (else realloc failed and left it to be freed below)
  }
  for (std::size_t i = 0; i + 1 < n; ++i) std::free(pieces[i]);
#else
  (void)bytes;
#endif
}

HugeHeap::~HugeHeap() {
  std::free(fence_);
  std::free(head_);
}

}  // namespace engine
