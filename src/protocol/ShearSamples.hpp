// What a shear measurement records of its state (internal to src/protocol, used by Shear.cpp): each
// sample's series, trajectory frames, species by id and the lab-frame state.
#pragma once
#include <vector>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/box/LeesEdwardsImages.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards::shear_samples {

/// sum_i m_i v_i v_i^T of the peculiar velocities.
Mat3 kinetic_tensor(const Particles& p);
/// Species, masses and radii by particle id into rec; returns the number of species.
int record_species(const Particles& p, ShearRecord& rec);
/// One measurement sample: time, strain, energy, stress, Z, unwrapped z by id (`tracers_only`: of the
/// tracers, rec.tracer_set >= 0), T_k per species.
void record_sample(const Particles& p, const LeesEdwardsBox& box, const ForceTotals& ft, double t, double strain,
                   int n_species, bool tracers_only, ShearRecord& rec);
/// Wrapped positions and lab velocities by id.
void lab_state(const Particles& p, const LeesEdwardsBox& box, std::vector<Vec3>& xs, std::vector<Vec3>& vs);
/// A trajectory frame: wrapped positions, lab velocities and images by id, the sheared box edges.
void record_frame(const Particles& p, const LeesEdwardsBox& box, const LeesEdwardsImages& images, long step,
                  ShearRecord& rec);
/// An extended XYZ frame: as record_frame, into the xyz_ arrays.
void record_xyz_frame(const Particles& p, const LeesEdwardsBox& box, long step, ShearRecord& rec);

}  // namespace edwards::shear_samples
