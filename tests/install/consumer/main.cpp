// Links the installed edwards library: the Hertz energy and forces of two touching spheres
// (evaluate_configuration, compiled into libedwards.a) against the closed form.
#include <cmath>
#include <cstdio>

#include "edwards/core/Version.hpp"
#include "edwards/protocol/Evaluate.hpp"

int main() {
    edwards::Material m;
    m.shear_modulus = 29e9;  // Pa
    m.poisson_ratio = 0.2;
    const double R1 = 1e-3, R2 = 0.7e-3, delta = 1e-6;  // m
    edwards::Configuration c;
    c.box = edwards::Mat3::Identity() * 0.02;  // a 2 cm cube, far larger than the pair
    c.positions = {edwards::Vec3(0.005, 0.01, 0.01), edwards::Vec3(0.005 + R1 + R2 - delta, 0.01, 0.01)};
    c.radii = {R1, R2};
    c.types = {1, 2};
    const edwards::EvaluationResult r = edwards::evaluate_configuration(c, m);

    // V = (2/5) K delta^(5/2), F = K delta^(3/2), K = (4/3) E* sqrt(R*), E* = G / (1 - nu).
    const double E_star = m.shear_modulus / (1 - m.poisson_ratio);
    const double K = 4.0 / 3.0 * E_star * std::sqrt(R1 * R2 / (R1 + R2));
    const double V = 0.4 * K * std::pow(delta, 2.5), F = K * std::pow(delta, 1.5);
    // 1e-9: the centre distance R1 + R2 - delta carries a rounding of ~2e-19 m, a few 1e-13 of
    // delta, which moves V by ~5e-13 relative; 1e-9 leaves room and still catches any wrong factor.
    const bool ok = std::abs(r.energy - V) <= 1e-9 * V && r.contacts == 1 &&
                    std::abs(r.forces[0].x() + F) <= 1e-9 * F && std::abs(r.forces[1].x() - F) <= 1e-9 * F;
    std::printf("edwards %s: E = %.17g J (Hertz %.17g J), F = %.17g N (Hertz %.17g N): %s\n", edwards::version,
                r.energy, V, r.forces[1].x(), F, ok ? "ok" : "MISMATCH");
    return ok ? 0 : 1;
}
