// Grouping aggregate elements into populations of similar appearance, so that each population
// gets its own contrast correction around its own mean (Eq 13). Materials give the first split;
// within each material, elements are split further by colour and size where the data has
// clearly separate populations (the paper's section 5 asks for this and leaves it open).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "stochastic/aggregate.h"

namespace thicket::hybrid {

struct GroupingSettings {
  size_t max_groups = 8;           // upper bound on groups per object
  size_t min_group_elements = 16;  // a split must leave at least this many on each side
  // A split is accepted when the element density along the axis joining the two clusters dips
  // between them to at most this fraction of the smaller of the two peaks: two populations, not
  // one spread-out population cut in half (a uniform spread has no dip and is never split).
  double max_valley_ratio = 0.25;
};

// Reassigns aggregate.groups (and group_count) so that every group is one material and one
// appearance population. Features: chromaticity, log luminance and log element area, each scaled
// to unit variance over the object. Bisecting 2-means, deterministic (farthest-point seeding). names, if
// given, holds a name per input group and receives one per output group ("leaf", "leaf/2", ...).
void group_by_appearance(stochastic::Aggregate& aggregate, const GroupingSettings& settings = {},
                         std::vector<std::string>* names = nullptr);

}  // namespace thicket::hybrid
