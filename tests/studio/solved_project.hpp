// A pick-place project file with one solved run (seed 3, mrrt from the build tree's plugin
// folder), for the studio's export tests.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "afford/cell/examples.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/session/solve_and_store.hpp"
#include "afford/storage/project_writer.hpp"

/// Writes the project at `project` and stores one solved run in it; a failed assertion when
/// the solve does not succeed (call through ASSERT_NO_FATAL_FAILURE).
inline void writeSolvedPickPlace(const std::string& project) {
  afford::SolveSettings settings;
  settings.seed = 3;
  settings.maxIterations = 20000;
  afford::storage::writeProject(afford::exampleCell("pick-place"), settings, project, false);
  afford::PluginRegistry registry;
  registry.loadDefault();
  auto db = afford::storage::ProjectDatabase::open(project);
  const afford::CellDescription cell = afford::exampleCell("pick-place");
  const auto stored = afford::session::solveAndStore(
      db, registry, cell, afford::buildSolveProblem(cell, 500, 3), settings);
  ASSERT_EQ(stored.outcome.status, afford::PlannerStatus::Solved);
}
