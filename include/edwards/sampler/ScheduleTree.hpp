// A branched annealing schedule: a trunk, then several branches that start from the trunk's end state.
#pragma once
#include <fmt/format.h>

#include <string>
#include <vector>

#include "edwards/sampler/Schedule.hpp"

namespace edwards {

/// One branch: a path that starts at the trunk's end point (and state). With
/// `descent` the branch ends with T_aux -> 0 exactly: after its path, a pure
/// E_jammed minimisation (the limit T_aux = 0 of U = (T_aux/T*) E + E_jammed).
struct ScheduleBranch {
    std::string name;
    Schedule path;
    bool descent = true;
};

/// Trunk (e.g. equilibrate at A, anneal to B) and branches (the seed's Paths 1-3).
/// Every branch path must start where the trunk ends (checked).
struct ScheduleTree {
    Schedule trunk;
    std::vector<ScheduleBranch> branches;

    ScheduleTree() = default;
    ScheduleTree(Schedule t, std::vector<ScheduleBranch> b) : trunk(std::move(t)), branches(std::move(b)) {
        for (const auto& br : branches) {
            const TemperaturePoint a = trunk.end(), s = br.path.start();
            if (a.T_star != s.T_star || a.T_aux != s.T_aux)
                throw InputError(
                    fmt::format("ScheduleTree: branch '{}' starts at (T* = {}, T_aux = {}), not at the "
                                "trunk's end (T* = {}, T_aux = {})",
                                br.name, s.T_star, s.T_aux, a.T_star, a.T_aux));
        }
    }
    /// A branch path from the trunk's end through `segments`.
    Schedule branch_path(std::vector<ScheduleSegment> segments) const {
        return Schedule(trunk.end(), std::move(segments));
    }
};

}  // namespace edwards
