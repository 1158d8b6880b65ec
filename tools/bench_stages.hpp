// Per-stage time samples of a pipeline run again and again (bench segment, bench vectorize).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "celkit/segment/segment.hpp"

namespace celkit::cli {

// Adds one run's stage times to `into` (a list of samples per stage name), sets `names` to the run's
// stages in order, and returns the run's total.
inline double add_stage_times(const std::vector<segment::StageTime>& times, std::vector<std::string>& names,
                              std::map<std::string, std::vector<double>>& into)
{
    double total = 0.0;
    names.clear();
    for (const segment::StageTime& t : times) {
        names.push_back(t.name);
        into[t.name].push_back(t.ms);
        total += t.ms;
    }
    return total;
}

}  // namespace celkit::cli
