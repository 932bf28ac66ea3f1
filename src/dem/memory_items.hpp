// MemoryItem: one array (or group of arrays) the engine holds, for the footprint's breakdown
// (Simulation::memory_items, `dssdem bench --footprint`).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dem {

struct MemoryItem {
  std::string name;
  std::size_t bytes = 0;  // capacity times element size
  // Read or written by every step that needs no neighbour rebuild and no sort of the near pairs
  // (the data a step touches); the rest serves the rebuilds, the sorts or the outputs.
  bool per_step = false;
};

// Appends the item of a vector: its capacity's bytes.
template <class T>
void add_memory_item(std::vector<MemoryItem>& items, std::string name, const std::vector<T>& v,
                     bool per_step) {
  items.push_back({std::move(name), v.capacity() * sizeof(T), per_step});
}

// Resizes v to n elements, making room for an eighth more when it must grow. Arrays that grow a
// little from build to build (pairs, near pairs) would otherwise double their capacity on the
// first growth (std::vector's policy), and a fresh allocation at every build of the exact size
// would cost one page fault per 4 KiB page on first touch.
template <class T>
void resize_with_room(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 8);
  v.resize(n);
}

// The sum of the items' bytes (of those a step touches only, with `per_step_only`).
inline std::size_t memory_total(const std::vector<MemoryItem>& items, bool per_step_only = false) {
  std::size_t total = 0;
  for (const MemoryItem& m : items) {
    if (m.per_step || !per_step_only) total += m.bytes;
  }
  return total;
}

}  // namespace dem
