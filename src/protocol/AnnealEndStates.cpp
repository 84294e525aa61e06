// The anneal's packing and end states as extended XYZ and LAMMPS data files (AnnealSummary::write_end_states).
#include <fmt/format.h>

#include "edwards/protocol/AnnealSummary.hpp"
#include "edwards/protocol/PackingExport.hpp"

namespace edwards {

void AnnealSummary::write_end_states(const std::filesystem::path& dir) const {
    const Units u(config.prepare.material);
    const PreparedPacking& pk = result.packing;
    const Particles& p = pk.particles;
    const std::vector<int> species(p.species.begin(), p.species.end());
    std::vector<Vec3> xs;
    for (Vec3 x : p.x) {
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        pk.box.wrap(x, img);
        xs.push_back(x);
    }
    const std::filesystem::path out = dir / "end_states";
    const Mat3 box = pk.box.matrix();
    write_packing_files(out, "anneal_prepared", si_configuration(xs, p.radius, species, nullptr, box, u));
    for (const AnnealReplicaResult& rr : result.replicas)
        for (const AnnealBranchResult& b : rr.branches)
            write_packing_files(out, fmt::format("anneal_r{}_{}", rr.replica, b.name),
                                si_configuration(b.positions, p.radius, species, nullptr, box, u));
}

}  // namespace edwards
