// Inside sky_core: runs a bake's rows on every core.
#pragma once

#include <algorithm>
#include <functional>
#include <thread>
#include <vector>

namespace sky::detail {

// Runs rows(first, step) on every core (first = 0 .. step - 1): the bakes' rows, interleaved.
template <class Rows>
void onEveryCore(Rows& rows) {
  const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(std::ref(rows), k, threads);
  rows(0, threads);
  for (auto& t : pool) t.join();
}

}  // namespace sky::detail
