#pragma once
/// Prefetch hints for the passes of load and compile that visit every block of a diagram.
///
/// The passes walk the blocks in a known order, but the Block objects and their port arrays
/// lie scattered over the heap: at 100k blocks (a few hundred MB) nearly every visit would
/// wait for main memory, one miss after another. Asking for the data a few visits early lets
/// those waits overlap. A hint changes no result; it only moves loads earlier.

#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "engine/model/block.h"

namespace engine::detail {

/// How many visits ahead the ports are requested; the object itself twice as far ahead, so
/// that its port pointers can be read (from cache) when the ports are requested.
inline constexpr std::size_t kPrefetchAhead = 8;

/// The benchmarks' switch (bench/README.md): BLOCKSIM_PREFETCH=0 turns the hints off.
inline const bool prefetch_on = [] {
  const char* v = std::getenv("BLOCKSIM_PREFETCH");
  return v == nullptr || std::strcmp(v, "0") != 0;
}();

inline void prefetch_object(const Block* b) {
  const char* p = reinterpret_cast<const char*>(b);
  __builtin_prefetch(p);
  __builtin_prefetch(p + 64);
  __builtin_prefetch(p + 128);
  __builtin_prefetch(p + 192);
}

inline void prefetch_ports(const Block* b) {
  __builtin_prefetch(b->inputs().data());
  __builtin_prefetch(b->outputs().data());
}

/// Before visiting item i of n whose block is block_at(j) for any j: request the object of
/// item i + 2 * kPrefetchAhead and the ports of item i + kPrefetchAhead.
template <class BlockAt>
inline void prefetch_blocks(BlockAt&& block_at, std::size_t i, std::size_t n) {
  if (!prefetch_on)
    return;
  if (i + 2 * kPrefetchAhead < n)
    prefetch_object(block_at(i + 2 * kPrefetchAhead));
  if (i + kPrefetchAhead < n)
    prefetch_ports(block_at(i + kPrefetchAhead));
}

/// The same for a pass that reads the objects but not their ports: request the object of item
/// i + kPrefetchAhead.
template <class BlockAt>
inline void prefetch_objects(BlockAt&& block_at, std::size_t i, std::size_t n) {
  if (!prefetch_on)
    return;
  if (i + kPrefetchAhead < n)
    prefetch_object(block_at(i + kPrefetchAhead));
}

}  // namespace engine::detail
