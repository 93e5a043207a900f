#pragma once
/// HashIndex: the positions 0..n-1 of a caller's vector, found by a string key each position
/// has (a block id, a parameter path), in constant expected time.
///
/// An open-addressing table of 64-bit slots (32 bits of the key's hash, the position + 1; 0 is
/// empty), linear probing, at most half full. It stores no keys: `key_of(pos)` gives the key of
/// a position when a hash matches, so a miss (the common case when ids are checked for
/// duplicates while loading) usually touches one slot and nothing else, and a table of 100k
/// keys is 2 MB in one array instead of 100k heap nodes. Growing rehashes from the stored hash
/// bits alone. Copyable (Diagram::share copies it with the vector it indexes).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "engine/infra/huge_pages.h"

namespace engine {

class HashIndex {
 public:
  /// Position of `key`, -1 when absent; `key_of(pos)` returns the key at `pos`.
  template <class KeyOf>
  long find(std::string_view key, KeyOf&& key_of) const {
    if (slots_.empty())
      return -1;
    const std::uint32_t h = hash(key);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      const std::uint64_t s = slots_[i];
      if (s == 0)
        return -1;
      if (static_cast<std::uint32_t>(s >> 32) == h) {
        const long pos = static_cast<long>(static_cast<std::uint32_t>(s)) - 1;
        if (std::string_view(key_of(static_cast<std::size_t>(pos))) == key)
          return pos;
      }
    }
  }
  /// Record that `key` (not present) is at `pos`.
  void insert(std::string_view key, std::size_t pos) {
    if (2 * (size_ + 1) > slots_.size())
      rehash(slots_.empty() ? 16 : 2 * slots_.size());
    place(hash(key), pos);
    ++size_;
  }
  /// Room for `n` keys without growing.
  void reserve(std::size_t n) {
    std::size_t cap = slots_.empty() ? 16 : slots_.size();
    while (cap < 2 * n) cap *= 2;
    if (cap > slots_.size())
      rehash(cap);
  }
  std::size_t size() const { return size_; }

 private:
  static std::uint32_t hash(std::string_view key) {
    return static_cast<std::uint32_t>(std::hash<std::string_view>{}(key));
  }
  void place(std::uint32_t h, std::size_t pos) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = h & mask;
    while (slots_[i] != 0) i = (i + 1) & mask;
    slots_[i] = (static_cast<std::uint64_t>(h) << 32) | static_cast<std::uint64_t>(pos + 1);
  }
  void rehash(std::size_t cap) {
    std::vector<std::uint64_t> old;
    old.reserve(cap);
    advise_huge_pages(old);  // a 100k-key table is 2 MB, touched at once
    old.resize(cap, 0);
    old.swap(slots_);
    for (std::uint64_t s : old)
      if (s != 0)
        place(static_cast<std::uint32_t>(s >> 32), static_cast<std::uint32_t>(s) - 1);
  }

  std::vector<std::uint64_t> slots_;  // capacity a power of two (or empty)
  std::size_t size_ = 0;
};

}  // namespace engine
