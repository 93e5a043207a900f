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

#include <algorithm>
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

}  // namespace engine
