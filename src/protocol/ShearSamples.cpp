// What a shear measurement records of its state: samples, frames, the end state (see ShearSamples.hpp).
#include "ShearSamples.hpp"

#include <algorithm>

namespace edwards::shear_samples {

Mat3 kinetic_tensor(const Particles& p) {
    Mat3 k = Mat3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) k.noalias() += p.mass[i] * p.v[i] * p.v[i].transpose();
    return k;
}

/// Species, masses and radii by particle id; returns the number of species.
int record_species(const Particles& p, ShearRecord& rec) {
    rec.species.resize(p.size());
    rec.mass.resize(p.size());
    rec.radius.resize(p.size());
    int n_species = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        rec.species[p.id[i]] = p.species[i];
        rec.mass[p.id[i]] = p.mass[i];
        rec.radius[p.id[i]] = p.radius[i];
        n_species = std::max(n_species, p.species[i] + 1);
    }
    return n_species;
}

/// One measurement sample: time, strain, energy, stress, Z, unwrapped z by id (`tracers_only`: of the
/// tracers), T_k per species.
void record_sample(const Particles& p, const LeesEdwardsBox& box, const ForceTotals& ft, double t, double strain,
                   int n_species, bool tracers_only, ShearRecord& rec) {
    const Mat3 sigma = (ft.virial + kinetic_tensor(p)) / box.volume();
    rec.t.push_back(t);
    rec.strain.push_back(strain);
    rec.energy.push_back(ft.energy);
    rec.stress.push_back(sigma);
    rec.pressure.push_back(sigma.trace() / 3.0);
    rec.pressure_static.push_back(ft.virial.trace() / (3.0 * box.volume()));
    // Shear stress: -sigma_xy (the flow pulls the top layer along +x).
    rec.shear_stress.push_back(-sigma(0, 1));
    rec.Z.push_back(2.0 * ft.contacts / p.size());
    const double Lz = box.lengths().z();
    std::vector<double> ek(n_species, 0.0);
    std::vector<int> cnt(n_species, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!tracers_only || rec.tracer_set[p.id[i]] >= 0) rec.z[p.id[i]].push_back(p.x[i].z() + p.image[i].z() * Lz);
        ek[p.species[i]] += p.mass[i] * p.v[i].squaredNorm() / 3.0;
        ++cnt[p.species[i]];
    }
    for (int s = 0; s < n_species; ++s) rec.T_k[s].push_back(cnt[s] ? ek[s] / cnt[s] : 0.0);
}

/// Wrapped positions and lab velocities by id.
void lab_state(const Particles& p, const LeesEdwardsBox& box, std::vector<Vec3>& xs, std::vector<Vec3>& vs) {
    xs.resize(p.size());
    vs.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        Vec3 x = p.x[i];
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        box.wrap(x, img);
        xs[p.id[i]] = x;
        vs[p.id[i]] = p.v[i] + Vec3(box.shear_rate() * x.y(), 0, 0);
    }
}

/// A trajectory frame: wrapped positions, lab velocities and images by id, the sheared box edges.
void record_frame(const Particles& p, const LeesEdwardsBox& box, const LeesEdwardsImages& images, long step,
                  ShearRecord& rec) {
    std::vector<Vec3> xs, vs;
    lab_state(p, box, xs, vs);
    rec.frame_image.push_back(images.images(p, box));
    rec.frame_x.push_back(std::move(xs));
    rec.frame_v.push_back(std::move(vs));
    rec.frame_box.push_back(box.matrix().transpose());
    rec.frame_step.push_back(step);
}

/// An extended XYZ frame: as record_frame, into the xyz_ arrays.
void record_xyz_frame(const Particles& p, const LeesEdwardsBox& box, long step, ShearRecord& rec) {
    rec.xyz_x.emplace_back();
    rec.xyz_v.emplace_back();
    lab_state(p, box, rec.xyz_x.back(), rec.xyz_v.back());
    rec.xyz_box.push_back(box.matrix());
    rec.xyz_step.push_back(step);
}

}  // namespace edwards::shear_samples
