// SPDX-License-Identifier: Apache-2.0
#pragma once
// Strongly connected components of a graph given as a successor callback, iteratively (no recursion, so
// a reachability graph of millions of states cannot overflow the stack).

#include <cstdint>
#include <vector>

namespace cellnet::analysis::detail {

/// Components of a graph with `n` nodes: `component[v]` numbers them in the order Tarjan closes them (a
/// component closes after every component it reaches), `members` lists nodes grouped by component,
/// `begin[c]..begin[c+1]` the members of component c.
struct Components {
  std::vector<std::uint32_t> component;
  std::vector<std::uint32_t> members;
  std::vector<std::uint64_t> begin;
  [[nodiscard]] std::size_t count() const { return begin.empty() ? 0 : begin.size() - 1; }
};

/// Tarjan's algorithm; `degree(v)` is v's successor count and `successor(v, i)` its i-th successor.
template <typename Degree, typename Successor>
Components strongly_connected(std::uint32_t n, Degree&& degree, Successor&& successor) {
  constexpr std::uint32_t NONE = UINT32_MAX;
  Components out;
  out.component.assign(n, NONE);
  out.begin.push_back(0);
  std::vector<std::uint32_t> index(n, NONE);
  std::vector<std::uint32_t> low(n, 0);
  std::vector<std::uint32_t> stack;
  struct Frame {
    std::uint32_t v;
    std::uint64_t next;
  };
  std::vector<Frame> call;
  std::uint32_t counter = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (index[root] != NONE) continue;
    call.push_back(Frame{root, 0});
    index[root] = low[root] = counter++;
    stack.push_back(root);
    while (!call.empty()) {
      Frame& f = call.back();
      const std::uint32_t v = f.v;
      if (f.next < degree(v)) {
        const std::uint32_t w = successor(v, f.next++);
        if (index[w] == NONE) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          call.push_back(Frame{w, 0});
        } else if (out.component[w] == NONE && index[w] < low[v]) {
          low[v] = index[w];
        }
        continue;
      }
      if (low[v] == index[v]) {
        const auto c = static_cast<std::uint32_t>(out.count());
        std::uint32_t w = NONE;
        do {
          w = stack.back();
          stack.pop_back();
          out.component[w] = c;
          out.members.push_back(w);
        } while (w != v);
        out.begin.push_back(out.members.size());
      }
      call.pop_back();
      if (!call.empty()) {
        const std::uint32_t parent = call.back().v;
        if (low[v] < low[parent]) low[parent] = low[v];
      }
    }
  }
  return out;
}

}  // namespace cellnet::analysis::detail
