// Multi-frame extended XYZ: every frame checked as write_extxyz checks one, then written in order.
#include "edwards/io/XyzTrajectory.hpp"

#include "ConfigurationText.hpp"

namespace edwards {

void write_xyz_trajectory(const std::filesystem::path& path, const std::vector<XyzFrame>& frames) {
    for (const XyzFrame& f : frames) {
        config_io::check_writable(path.string(), f.config, false, 0.0);
        if (f.config.positions.size() != frames.front().config.positions.size())
            throw InputError(fmt::format("config '{}': frame at step {} has {} particles, the first frame {}",
                                         path.string(), f.step, f.config.positions.size(),
                                         frames.front().config.positions.size()));
    }
    config_io::FileWriter out(path);
    for (const XyzFrame& f : frames) {
        const Configuration& c = f.config;
        const bool velocities = !c.velocities.empty();
        const Mat3& b = c.box;
        out.print("{}\n", c.positions.size());
        out.print("Lattice=\"{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\" Origin=\"0 0 0\" ",
                  b(0, 0), b(1, 0), b(2, 0), b(0, 1), b(1, 1), b(2, 1), b(0, 2), b(1, 2), b(2, 2));
        out.print("Properties=species:S:1:pos:R:3:radius:R:1{}:type:I:1 Time={:.17g} Step={} pbc=\"T T T\"\n",
                  velocities ? ":velo:R:3" : "", f.time, f.step);
        for (std::size_t i = 0; i < c.positions.size(); ++i) {
            const Vec3& x = c.positions[i];
            out.print("{} {:.17g} {:.17g} {:.17g} {:.17g}", c.types[i], x.x(), x.y(), x.z(), c.radii[i]);
            if (velocities) out.print(" {:.17g} {:.17g} {:.17g}", c.velocities[i].x(), c.velocities[i].y(),
                                      c.velocities[i].z());
            out.print(" {}\n", c.types[i]);
        }
    }
    out.close();
}

}  // namespace edwards
