// Protocol states to SI configurations and to their extended XYZ and LAMMPS data files.
#include "edwards/protocol/PackingExport.hpp"

#include "edwards/io/AtomicFile.hpp"

namespace edwards {

Configuration si_configuration(const std::vector<Vec3>& x, const std::vector<double>& radius,
                               const std::vector<int>& species, const std::vector<Vec3>* v, const Mat3& box,
                               const Units& u) {
    Configuration c;
    for (std::size_t i = 0; i < x.size(); ++i) {
        c.positions.push_back(x[i] * u.length);
        c.radii.push_back(radius[i] * u.length);
        c.types.push_back(species[i] + 1);
        c.densities.push_back(u.density);
        if (v) c.velocities.push_back((*v)[i] * u.velocity());
    }
    c.box = box * u.length;
    return c;
}

void write_packing_files(const std::filesystem::path& dir, const std::string& name, const Configuration& c) {
    std::filesystem::create_directories(dir);
    TempPath xyz(dir / (name + ".xyz"));
    write_extxyz(xyz.temp(), c);
    xyz.commit();
    TempPath data(dir / (name + ".data"));
    write_lammps_data(data.temp(), c);
    data.commit();
}

}  // namespace edwards
