// One in-process run judged by the property checker (properties.hpp): the
// record, every property's verdict and, when P5 or P8 need it, the distance of
// the same scenario without its faults. Used by abs-sim --properties and the
// dispersion campaign (docs/campaign.md).
#pragma once

#include <optional>
#include <vector>

#include "abs_hil/closed_loop.hpp"
#include "abs_hil/properties.hpp"

namespace abs_hil {

struct JudgedRun {
  RunRecord record;
  std::vector<PropertyResult> properties;
  std::optional<double> reference_distance_m;  // the one the checker was given
  bool reference_was_run = false;              // run_judged ran the fault-free scenario itself
};

// True when a reference distance changes a verdict of this run: a ground-speed
// fault on dry or wet (P5), or a short input gap alone (P8).
bool needs_reference(const RunFacts& f, const PropertyBounds& b = PropertyBounds{});

// Runs sc with opt (its on_period, if any, is still called) and judges it.
// reference_m: the fault-free distance when the caller knows it; otherwise,
// when run_reference is true and needs_reference(), the scenario is run again
// without its [[fault]] entries (same algorithm and substeps, no trace).
JudgedRun run_judged(const abs_hil::Scenario& sc, const RunOptions& opt,
                     std::optional<double> reference_m = std::nullopt, bool run_reference = false);

}  // namespace abs_hil
