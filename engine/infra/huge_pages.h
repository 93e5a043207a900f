#pragma once
/// advise_huge_pages: ask the kernel to back a large, freshly reserved array with transparent
/// huge pages (2 MiB) when it first touches it.
///
/// Loading a 100k-block diagram fills tables of tens of MB once. With 4 KiB pages every first
/// touch of a page is a fault; on the 2-core benchmark VM a fault costs 13-17 us (measured:
/// 256 MiB touched page by page, 0.8-1.1 s; with MADV_HUGEPAGE, 0.016 s), which made page
/// faults about half of the load time. Where transparent huge pages are in "madvise" mode (the
/// kernel default), this is the hint that enables them for one range. Only the 2 MiB-aligned
/// interior of the range is advised, so nothing outside the array changes; a failure (no THP,
/// another OS) is ignored: the hint changes speed, never behaviour.

///
/// HugeHeap: the same for the many small objects a large load or compile allocates (blocks,
/// ports, strings, parameter entries: about 1-2 KB per block, 80-130 MB for 100k blocks). They
/// come from glibc malloc's main heap, which grows by brk 128 KiB at a time, so each of their
/// pages is a 4 KiB fault. For the scope of a HugeHeap of `bytes` (an estimate; used only from
/// 32 MiB to 1 GiB, in the main thread, with glibc on Linux and THP not "never"):
///   1. malloc + free one 30 MiB piece: glibc's own dynamic threshold (what freeing any large
///      buffer does) then serves requests below 30 MiB from the heap instead of mmap, and keeps
///      up to 60 MiB free at the top of the heap instead of trimming it at once;
///   2. malloc ceil(bytes / 30 MiB) such pieces (the heap grows by brk; only their headers are
///      written), madvise the range MADV_HUGEPAGE (2 MiB-aligned interior);
///   3. shrink the last piece to a 4 KiB fence with realloc (in place; the rest joins the top of
///      the heap), the first to its head below its first 2 MiB boundary (not advised), and free
///      the others: one free chunk between head and fence that malloc then carves the load's
///      objects from, so they land in huge pages;
///   4. at the end of the scope free the fence and the head: the unused rest joins the top of
///      the heap and glibc trims it (returns it to the kernel) as it would any free memory there.
/// Measured on the 2-core VM (bench/bench_scaling, 100k blocks): page faults of a chain load
/// 45k -> 8.7k, load CPU time 5-20 % less. The memory itself is still touched once (zeroing
/// fresh pages stays the largest kernel cost), so fewer bytes per block remain the other lever.
/// The thresholds glibc is left with are those it sets itself after freeing a 30 MiB block.
/// Only mallopt-free calls (malloc, realloc, free, madvise) are made, so no allocator setting
/// is changed for good (a mallopt of M_TOP_PAD, M_TRIM_THRESHOLD or M_MMAP_THRESHOLD would
/// switch glibc's dynamic thresholds off for the rest of the process, and they cannot be
/// restored). What the program computes never depends on it: only where the allocator places
/// objects, and so how many page faults a large load takes. With another allocator, another
/// OS or THP off it does nothing.

#include <algorithm>
#include <array>
#include <cstddef>

namespace engine {

/// Advise [p, p + bytes) (its 2 MiB-aligned interior; nothing when smaller than 4 MiB).
void advise_huge_pages(const void* p, std::size_t bytes);

/// The same for the whole capacity of a vector (after reserve(), before it is filled).
template <class V>
void advise_huge_pages(const V& v) {
  advise_huge_pages(v.data(), v.capacity() * sizeof(typename V::value_type));
}

/// Room in vector `v` for `more` elements, growing at least geometrically (so repeated calls
/// stay linear), the new capacity advised as above: for the tables a load fills once.
template <class V>
void reserve_more(V& v, std::size_t more) {
  if (v.size() + more <= v.capacity())
    return;
  v.reserve(std::max(v.size() + more, 2 * v.capacity()));
  advise_huge_pages(v);
}

/// Whether the kernel backs advised memory with transparent huge pages (Linux, THP "always" or
/// "madvise").
bool huge_pages_advisable();

/// See the file comment: for its lifetime, malloc's next `bytes` come from THP-advised memory.
class HugeHeap {
 public:
  static constexpr std::size_t kMin = std::size_t{32} << 20;  ///< below: nothing is done
  static constexpr std::size_t kMax = std::size_t{1} << 30;   ///< at most this is prepared
  static constexpr std::size_t kPiece = std::size_t{30} << 20;

  explicit HugeHeap(std::size_t bytes);
  ~HugeHeap();
  HugeHeap(const HugeHeap&) = delete;
  HugeHeap& operator=(const HugeHeap&) = delete;

  /// Bytes advised (0 when nothing was done: small, or not supported()).
  std::size_t advised() const { return advised_; }
  /// Whether a HugeHeap from this thread acts: Linux, glibc's malloc (no sanitizer's), the main
  /// thread (others have their own malloc arenas), huge_pages_advisable().
  static bool supported();

 private:
  void* fence_ = nullptr;
  void* head_ = nullptr;
  std::size_t advised_ = 0;
};

}  // namespace engine
