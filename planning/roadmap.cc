// SPDX-License-Identifier: BSD-3-Clause
#include "planning/roadmap.h"

#include <algorithm>

namespace dexplan {

Roadmap::Roadmap(const NodeMetric& metric, double regrasp_cost)
    : graph_(metric), regrasp_cost_(regrasp_cost) {}

void Roadmap::AddGsPathEdge(int u, int v, std::vector<ManipulationConfiguration> path) {
  const double distance = graph_.metric().Distance(graph_.node(u), graph_.node(v));
  gs_paths_.push_back(std::move(path));
  graph_.AddEdge({u, v, GraphEdgeType::kGsPath, distance,
                  static_cast<int>(gs_paths_.size()) - 1});
}

void Roadmap::AddSequenceEdge(int u, int v, MotionSequence sequence) {
  const int regrasps = CountRegrasps(sequence.steps);
  sequences_.push_back(std::move(sequence.steps));
  sequence_ends_.push_back(std::move(sequence.end));
  graph_.AddEdge({u, v, GraphEdgeType::kTransferRegrasp,
                  graph_.metric().Distance(graph_.node(u), graph_.node(v)) +
                      regrasp_cost_ * regrasps,
                  static_cast<int>(sequences_.size()) - 1});
}

void Roadmap::Block(int e) {
  const GraphEdge& edge = graph_.edge(e);
  blocked_.insert({std::min(edge.a, edge.b), std::max(edge.a, edge.b)});
  graph_.RemoveEdge(e);
}

bool Roadmap::Blocked(int u, int v) const {
  return blocked_.count({std::min(u, v), std::max(u, v)}) > 0;
}

}  // namespace dexplan
