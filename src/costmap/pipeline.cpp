#include "trav_costmap/costmap/pipeline.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "stage_timer.hpp"

namespace trav_costmap {
namespace {
using detail::Clock;
using detail::msSince;
}  // namespace

double StageTimes::total() const {
  double t = 0.0;
  for (const auto& s : stages) t += s.second;
  return t;
}

std::string StageTimes::toJson() const {
  std::ostringstream o;
  o << "{";
  char buf[64];
  for (const auto& [name, ms] : stages) {
    std::snprintf(buf, sizeof buf, "%.3f", ms);
    o << "\"" << name << "_ms\": " << buf << ", ";
  }
  std::snprintf(buf, sizeof buf, "%.3f", total());
  o << "\"total_ms\": " << buf << "}";
  return o.str();
}

TnsMethod::TnsMethod(const TnsConfig& config) : config_(config) { config_.validate(); }

void TnsMethod::predict(const LocalGrid& grid, const Velocity&, TraversabilityGrid& out, StageTimes& times) {
  const auto t0 = Clock::now();
  computeTns(grid, config_, out);
  times.add("tns", msSince(t0));
}

CostmapPipeline::CostmapPipeline(const PipelineConfig& config, std::unique_ptr<TraversabilityMethod> method)
    : config_(config), method_(std::move(method)), extractor_(config.geometry, config.features),
      grid_(config.geometry), result_(config.geometry) {
  if (!method_) throw std::invalid_argument("CostmapPipeline: no traversability method given");
  config_.safety_net.validate();
  method_->checkGeometry(config_.geometry);
}

const TraversabilityGrid& CostmapPipeline::update(const SemanticCloud& cloud, const Velocity& velocity) {
  times_.clear();
  const auto t0 = Clock::now();
  stats_ = extractor_.compute(cloud, grid_);
  times_.add("grid", msSince(t0));
  method_->predict(grid_, velocity, result_, times_);
  if (config_.safety_net.enabled) {
    const auto t1 = Clock::now();
    safety_net_cells_ = applySafetyNet(grid_, config_.safety_net, result_);
    times_.add("safety_net", msSince(t1));
  } else {
    safety_net_cells_ = 0;
  }
  return result_;
}

}  // namespace trav_costmap
