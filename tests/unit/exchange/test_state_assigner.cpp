// Bottom-rung assignment: a Gaussian sample of exp(-c |F|^2 / T_aux) about each rigid state of a count
// polishes back to that state, and the catalogue deduplicates repeated visits.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "edwards/core/Random.hpp"
#include "edwards/enumerate/EnumerationResult.hpp"
#include "edwards/enumerate/RandomStart.hpp"
#include "edwards/exchange/StateAssigner.hpp"
#include "edwards/sampler/JammedEnergy.hpp"

using namespace edwards;

TEST_CASE("StateAssigner: samples about each rigid state at the bottom rung's T_aux return to it") {
    EnumerationConfig ec;
    ec.n = 6;
    ec.phi = 0.8;
    ec.quenches = 4000;
    ec.threads = 2;
    const EnumerationResult er = run_enumeration(ec);
    REQUIRE(er.states.size() >= 10);
    const PeriodicBox box(Vec3(er.L, er.L, er.L));
    const HertzNormal law{1.0 / (1.0 - ec.poisson_ratio)};
    ExchangeParams prm;
    // The exchange_quick bottom: T_aux = 1e-5 T* at T* = 2.2e-3 (its largest), c = 1.
    const double T_aux = 2.2e-8;
    Random start_rng(9), rng(1);
    const Particles like = enumeration_start(6, ec.radius_ratio, er.L, start_rng);
    StateAssigner assigner(prm, er.L, law);
    std::vector<std::int32_t> index_of_state;
    for (const auto& s : er.states) {
        Particles p = like;
        p.x = s.x;
        JammedEnergy<PeriodicBox> e(law, prm.c, prm.polish.skin);
        e.set_overlap_limit(std::numeric_limits<double>::infinity());  // phi = 0.8: overlaps beyond R_S / 2
        e.update(p, box);
        e.forces(p);
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(e.dense_hessian(p.size()));
        int back = 0;
        std::int32_t code0 = -100;
        for (int t = 0; t < 40; ++t) {
            // exp(-c dx^T H^2 dx / T_aux): independent modes of standard deviation sqrt(T_aux / 2c) / |lambda|.
            Particles q = p;
            Eigen::VectorXd dx = Eigen::VectorXd::Zero(18);
            for (int m = 0; m < 18; ++m) {
                const double l = es.eigenvalues()[m];
                if (std::abs(l) > 1e-9) dx += es.eigenvectors().col(m) * (rng.normal() * std::sqrt(T_aux / 2) / std::abs(l));
            }
            for (int i = 0; i < 6; ++i) q.x[i] += dx.segment<3>(3 * i);
            const std::int32_t code = assigner.assign(polish_sample(q, box, law, prm), like.radius, like.species);
            if (t == 0) code0 = code;
            back += code >= 0 && code == code0;
        }
        INFO("state E = " << s.analysis.E << ", ln|det' H| = " << s.analysis.ln_det_H);
        // Measured: 200 of 200 for every state but the softest rigid one (199 of 200, one saddle).
        CHECK(back >= 38);
        index_of_state.push_back(code0);
    }
    // Each state of the count is one catalogue entry, with its own index, and the same energy.
    CHECK(assigner.size() == er.states.size());
    for (std::size_t k = 0; k < er.states.size(); ++k) {
        REQUIRE(index_of_state[k] >= 0);
        CHECK(assigner.states()[std::size_t(index_of_state[k])].analysis.E == Approx(er.states[k].analysis.E).epsilon(1e-9));
    }
}
