// The inherent-structure quenches of a shear run (see ShearQuench.hpp).
#include "ShearQuench.hpp"

#include <cmath>

#include "edwards/contact/ForceField.hpp"
#include "edwards/contact/WithContactModel.hpp"
#include "edwards/integrate/Fire.hpp"

namespace edwards::shear_stages {

bool quench_due(const ShearConfig& cfg, std::size_t index, double offset, double last_offset) {
    if (cfg.quench_unstrained) return offset < last_offset;
    return index % static_cast<std::size_t>(cfg.quench_every) == 0;
}

void unstrain_to_cubic(Particles& q, LeesEdwardsBox& b) {
    const Vec3 L = b.lengths();
    const double s = b.offset() - L.x() * std::round(b.offset() / L.x());
    for (std::size_t i = 0; i < q.size(); ++i) q.x[i].x() -= (s / L.y()) * q.x[i].y();
    b.set_strain(0.0);
    for (std::size_t i = 0; i < q.size(); ++i) b.wrap(q.x[i], q.image[i]);
}

void quench_copy(const ShearConfig& cfg, const Particles& p, const LeesEdwardsBox& box, ShearRecord& rec) {
    Particles q;
    for (std::size_t i = 0; i < p.size(); ++i) q.add(p.x[i], p.radius[i], p.mass[i], p.species[i]);
    q.id = p.id;
    q.image = p.image;
    LeesEdwardsBox b = box;
    b.set_shear_rate(0.0);
    if (cfg.quench_unstrained) unstrain_to_cubic(q, b);
    const ReducedElastic el(cfg.material.poisson_ratio);
    ForceField<FrictionlessContact, LeesEdwardsBox> ff(FrictionlessContact{HertzNormal{el.E_star}}, cfg.skin);
    const double P = cfg.pressure_Pa / cfg.material.shear_modulus;
    FireParams fp = fire_params_for_pressure(P, el.E_star, cfg.quench_force_tol);
    const FireResult fr = fire_minimize(q, b, ff, fp);
    const Mat3 sigma = fr.totals.virial / b.volume();
    rec.quenched_energy.push_back(fr.totals.energy);
    rec.quenched_pressure.push_back(sigma.trace() / 3.0);
    rec.quenched_shear_stress.push_back(-sigma(0, 1));
    rec.quenched_sample.push_back(static_cast<long>(rec.t.size()) - 1);
    rec.quenched_converged.push_back(fr.converged ? 1 : 0);
    rec.quench_iterations += fr.iterations;
}

}  // namespace edwards::shear_stages
