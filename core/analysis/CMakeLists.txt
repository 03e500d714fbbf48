# SPDX-License-Identifier: Apache-2.0
# Reachability, properties, structure, decomposition and composition. Never uses the engine.
cellnet_add_core_library(analysis
  SOURCES
    src/state_space/store.cpp
    src/state_space/reserved_buffer.cpp
    src/state_space/watch.cpp
    src/state_space/explorer.cpp
    src/state_space/level_search.cpp
    src/state_space/crew.cpp
    src/analysis.cpp
    src/report.cpp
    src/stubborn_set.cpp
    src/contest_formulas.cpp
    src/structural.cpp
    src/structural_reduction.cpp
    src/implicit_places.cpp
    src/deadlock_proof.cpp
    src/clause_search.cpp
    src/decomposition.cpp
    src/composition.cpp
    src/equivalence.cpp
    src/quiescence_search.cpp
    src/refinement.cpp
    src/compositional.cpp
  PUBLIC cellnet::net
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
