// The cold path of a failed force pass: find the pair that broke it and throw a PhysicsError naming it.
#include "edwards/contact/OverlapError.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/neighbor/ForEachContact.hpp"

namespace edwards {

namespace {

[[noreturn]] void throw_pair(const char* who, const Particles& p, std::size_t i, std::size_t j, double delta,
                             double limit, const std::vector<Vec3>* forces) {
    const std::string force =
        forces ? fmt::format(", force on id {} = ({:.6g}, {:.6g}, {:.6g})", p.id[i], (*forces)[i].x(),
                             (*forces)[i].y(), (*forces)[i].z())
               : std::string();
    throw PhysicsError(fmt::format(
        "{}: pair (id {}, id {}) has overlap delta = {:.6g} d = {:.4g} of the smaller radius (limit {}){}; "
        "positions ({:.6g}, {:.6g}, {:.6g}) and ({:.6g}, {:.6g}, {:.6g})",
        who, p.id[i], p.id[j], delta, delta / std::min(p.radius[i], p.radius[j]), limit, force, p.x[i].x(),
        p.x[i].y(), p.x[i].z(), p.x[j].x(), p.x[j].y(), p.x[j].z()));
}

}  // namespace

void throw_bad_pair(const char* who, const NeighborList& list, const Particles& p, double overlap_limit,
                    const std::vector<Vec3>* forces) {
    const int passes = forces ? 3 : 2;
    for (int pass = 0; pass < passes; ++pass)
        for_each_pair(list, p, [&](const ListedPair& pr) {
            const std::size_t i = pr.i, j = pr.j;
            const double delta = p.radius[i] + p.radius[j] - pr.dr.norm();
            const double ratio = delta / std::min(p.radius[i], p.radius[j]);
            const bool bad = pass == 0 ? ratio > overlap_limit
                           : pass == 1 ? !std::isfinite(delta)
                                       : delta > 0 && (!(*forces)[i].allFinite() || !(*forces)[j].allFinite());
            if (bad) throw_pair(who, p, i, j, delta, overlap_limit, forces);
        });
    throw PhysicsError(fmt::format("{}: non-finite force or energy (no single pair identified; check "
                                   "velocities and positions for NaN)",
                                   who));
}

}  // namespace edwards
