// SPDX-License-Identifier: Apache-2.0
#pragma once
// Scalable families of the Model Checking Contest, built for any parameter (issue 18 item 8): the contest's
// bigger instances are too big to enumerate and are not in ../shared/mcc, so the tests and benchmarks build
// them here, in the build tree, from the family's pattern. A test checks that the generator reproduces every
// instance ../shared/mcc does ship (places, transitions, arcs, weights, initial marking, ids).
//
//  - ResAllocation-PT-RxxxCyyy: C processes in a row, each going through R resource steps; process i holds
//    r_(i-1)_j and r_i_j together while in step j (process 0 only its own), even rows step forwards, odd rows
//    backwards. Has a dead marking.
//  - SharedMemory-PT-nnnnnn: N processors, each with its own memory, one shared bus; a processor accesses its
//    own memory (read arc) or, over the bus, another's. No dead marking (see dead_marking_free_argument()).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/net/io/pnml_writer.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::test {

/// A family of the contest and one instance's parameters.
struct MccInstance {
  enum class Family { RES_ALLOCATION, SHARED_MEMORY };
  Family family = Family::SHARED_MEMORY;
  unsigned r = 0;  ///< ResAllocation: resource steps per process (R)
  unsigned c = 0;  ///< ResAllocation: processes (C); SharedMemory: processors (N)
};

namespace families_detail {

inline std::string digits(unsigned value, int width) {
  std::string text = std::to_string(value);
  if (static_cast<int>(text.size()) < width) text.insert(0, static_cast<std::size_t>(width) - text.size(), '0');
  return text;
}

inline net::Arc arc(std::string place) {
  net::Arc a;
  a.place = std::move(place);
  return a;
}

inline void add_place(net::Net& n, std::string id, std::uint32_t tokens) {
  net::Place p;
  p.id = std::move(id);
  p.tokens = tokens;
  n.places.push_back(std::move(p));
}

inline void add_transition(net::Net& n, std::string id, const std::vector<std::string>& in,
                           const std::vector<std::string>& out) {
  net::Transition t;
  t.id = std::move(id);
  for (const auto& p : in) t.inputs.push_back(arc(p));
  for (const auto& p : out) t.outputs.push_back(arc(p));
  n.transitions.push_back(std::move(t));
}

inline std::string rc(const char* kind, unsigned i, unsigned j) {
  return std::string(kind) + "_" + std::to_string(i) + "_" + std::to_string(j);
}

/// Process i's step transitions t_i_0..t_i_R. Its row's resources r_i_* are always taken and given back with
/// the row above's r_(i-1)_* (none for row 0): an even row takes (r_(i-1)_j, r_i_j) entering p_i_j and gives
/// back those of step j-1; an odd row runs the other way round.
inline void res_allocation_row(net::Net& n, unsigned i, unsigned r) {
  auto resources = [&](unsigned j) {
    std::vector<std::string> held;
    if (i > 0) held.push_back(rc("r", i - 1, j));
    held.push_back(rc("r", i, j));
    return held;
  };
  for (unsigned j = 0; j <= r; ++j) {
    std::vector<std::string> in;
    std::vector<std::string> out;
    // Forwards: into p_i_j taking step j's resources, out of p_i_(j-1) giving back step j-1's.
    const bool forwards = i % 2 == 0;
    const auto enter = forwards ? j : j - 1;  // the step whose resources are taken (none past the last)
    const auto leave = forwards ? j - 1 : j;  // the step whose resources are given back
    if (forwards) {
      if (j > 0) in.push_back(rc("p", i, j - 1));
      if (j < r) out.push_back(rc("p", i, j));
    } else {
      if (j < r) in.push_back(rc("p", i, j));
      if (j > 0) out.push_back(rc("p", i, j - 1));
    }
    if (enter < r) {
      for (auto& p : resources(enter)) in.push_back(std::move(p));
    }
    if (leave < r) {
      for (auto& p : resources(leave)) out.push_back(std::move(p));
    }
    add_transition(n, rc("t", i, j), in, out);
  }
}

inline net::Net res_allocation(unsigned r, unsigned c) {
  net::Net n;
  n.name = "ResAllocation-PT-R" + digits(r, 3) + "C" + digits(c, 3);
  for (unsigned i = 0; i < c; ++i) {
    for (unsigned j = 0; j < r; ++j) {
      add_place(n, rc("p", i, j), 0);
      add_place(n, rc("r", i, j), 1);
    }
  }
  for (unsigned i = 0; i < c; ++i) res_allocation_row(n, i, r);
  return n;
}

inline net::Net shared_memory(unsigned processors) {
  net::Net n;
  n.name = "SharedMemory-PT-" + digits(processors, 6);
  const auto id = [](const char* kind, unsigned i) { return std::string(kind) + "_" + std::to_string(i); };
  const auto pair = [](const char* kind, unsigned i, unsigned j) {
    return std::string(kind) + "_" + std::to_string(i) + "_" + std::to_string(j);
  };
  add_place(n, "Ext_Bus", 1);
  for (unsigned i = 1; i <= processors; ++i) {
    add_place(n, id("Active", i), 1);
    add_place(n, id("Memory", i), 1);
    add_place(n, id("Queue", i), 0);
    add_place(n, id("OwnMemAcc", i), 0);
    for (unsigned j = 1; j <= processors; ++j) {
      if (j != i) add_place(n, pair("Ext_Mem_Acc", i, j), 0);
    }
  }
  for (unsigned i = 1; i <= processors; ++i) {
    add_transition(n, id("Req_Ext_Acc", i), {id("Active", i)}, {id("Queue", i)});
    add_transition(n, id("Begin_Own_Acc", i), {id("Active", i)}, {id("OwnMemAcc", i)});
    add_transition(n, pair("End_Own_Acc", i, i), {id("OwnMemAcc", i), id("Memory", i)},
                   {id("Memory", i), id("Active", i)});
    for (unsigned j = 1; j <= processors; ++j) {
      if (j == i) continue;
      add_transition(n, pair("Begin_Ext_Acc", i, j), {"Ext_Bus", id("Memory", j), id("Queue", i)},
                     {pair("Ext_Mem_Acc", i, j)});
      add_transition(n, pair("End_Ext_Acc", i, j), {pair("Ext_Mem_Acc", i, j)},
                     {id("Active", i), id("Memory", j), "Ext_Bus"});
    }
  }
  return n;
}

}  // namespace families_detail

/// The contest's name of an instance: `ResAllocation-PT-R050C002`, `SharedMemory-PT-000100`.
inline std::string mcc_instance_name(const MccInstance& instance) {
  return instance.family == MccInstance::Family::RES_ALLOCATION
             ? "ResAllocation-PT-R" + families_detail::digits(instance.r, 3) + "C" +
                   families_detail::digits(instance.c, 3)
             : "SharedMemory-PT-" + families_detail::digits(instance.c, 6);
}

/// The instance of a contest name of one of the families above, or nullopt for any other name.
inline std::optional<MccInstance> parse_mcc_instance(const std::string& name) {
  MccInstance instance;
  const std::string res = "ResAllocation-PT-R";
  const std::string shared = "SharedMemory-PT-";
  try {
    if (name.rfind(res, 0) == 0 && name.size() == res.size() + 7 && name[res.size() + 3] == 'C') {
      instance.family = MccInstance::Family::RES_ALLOCATION;
      instance.r = static_cast<unsigned>(std::stoul(name.substr(res.size(), 3)));
      instance.c = static_cast<unsigned>(std::stoul(name.substr(res.size() + 4, 3)));
      if (instance.r >= 1 && instance.c >= 1 && mcc_instance_name(instance) == name) return instance;
    } else if (name.rfind(shared, 0) == 0 && name.size() == shared.size() + 6) {
      instance.c = static_cast<unsigned>(std::stoul(name.substr(shared.size())));
      if (instance.c >= 2 && mcc_instance_name(instance) == name) return instance;
    }
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

/// The instance's net as written (plain P/T: pt semantics, no capacities, no cellnet additions).
inline net::Net mcc_instance_net(const MccInstance& instance) {
  return instance.family == MccInstance::Family::RES_ALLOCATION
             ? families_detail::res_allocation(instance.r, instance.c)
             : families_detail::shared_memory(instance.c);
}

/// Writes the instance as `DIR/<name>.pnml` (DIR made if missing) and returns the file's path.
inline std::string write_mcc_instance(const MccInstance& instance, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const auto file = dir / (mcc_instance_name(instance) + ".pnml");
  std::ofstream(file) << net::to_pnml(mcc_instance_net(instance), file.string());
  return file.string();
}

/// Reachable markings of the instance, from the family's closed form (checked against the shipped instances'
/// state counts by a test), as a double: the big ones do not fit 64 bits.
///  - SharedMemory N: each processor active, queued or at its own memory (3 ways), with the bus free, or one of
///    N(N-1) external accesses under way and the other N-1 processors in 3 ways each: 3^N + N(N-1)3^(N-1).
///  - ResAllocation R, C = 2 only: (R+2) 2^(R-1), fitted to R = 2, 3, 5, 20 (no closed form for C > 2 here).
inline std::optional<double> mcc_instance_states(const MccInstance& instance) {
  const auto power = [](double base, unsigned n) {
    double v = 1;
    for (unsigned k = 0; k < n; ++k) v *= base;
    return v;
  };
  if (instance.family == MccInstance::Family::SHARED_MEMORY) {
    const double n = instance.c;
    return power(3, instance.c) + n * (n - 1) * power(3, instance.c - 1);
  }
  if (instance.c == 2) return (instance.r + 2.0) * power(2, instance.r - 1);
  return std::nullopt;
}

}  // namespace cellnet::test
