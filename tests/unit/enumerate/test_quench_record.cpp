// A quench's record between ranks (src/enumerate/QuenchRecord.hpp): every field back bitwise, damage refused.
#include <catch2/catch.hpp>

#include "../../../src/enumerate/QuenchRecord.hpp"
#include "EnumerateSupport.hpp"
#include "edwards/core/Error.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {

/// A real quench of 8 spheres at phi = 0.7, analysed: a jammed state with contacts, Newton steps and a spectrum.
QuenchRecord real_record() {
    QuenchRecord r;
    const std::size_t n = 8;
    const double phi = 0.7;
    r.p = quenched(n, phi, 11, 3, &r.quench);
    r.analysis = analyse_state(r.p, PeriodicBox(enumeration_box_length(n, 0.818, phi)), test_law(), 1e-9);
    return r;
}

}  // namespace

TEST_CASE("A quench record comes back from bytes field by field, bitwise", "[enumerate][ranks]") {
    QuenchRecord r = real_record();
    REQUIRE(r.analysis.contacts > 0);  // a state with something to carry
    REQUIRE(!r.analysis.eigenvalues.empty());
    REQUIRE(!r.quench.newton_residuals.empty());
    r.analysis.rattler.at(1) = 1;  // a rattler flag and a kind other than the default, to see them travel
    r.analysis.kind = StateKind::saddle;
    const std::string bytes = quench_record_bytes(r);
    const QuenchRecord b = quench_record_from_bytes(bytes);
    CHECK(b.p.x == r.p.x);
    CHECK(b.p.radius == r.p.radius);
    CHECK(b.p.species == r.p.species);
    CHECK(b.quench.fire_iterations == r.quench.fire_iterations);
    CHECK(b.quench.newton_iterations == r.quench.newton_iterations);
    CHECK(b.quench.newton_residuals == r.quench.newton_residuals);
    CHECK(b.quench.residual == r.quench.residual);
    CHECK(b.quench.converged == r.quench.converged);
    CHECK(b.quench.no_contacts == r.quench.no_contacts);
    const StateAnalysis &x = b.analysis, &y = r.analysis;
    CHECK(x.kind == y.kind);
    CHECK(x.E == y.E);
    CHECK(x.P == y.P);
    CHECK(x.residual == y.residual);
    CHECK(x.max_force == y.max_force);
    CHECK(x.mean_contact_force == y.mean_contact_force);
    CHECK(x.contacts == y.contacts);
    CHECK(x.Z_backbone == y.Z_backbone);
    CHECK(x.rattler == y.rattler);
    CHECK(x.rattlers == y.rattlers);
    CHECK(x.backbone == y.backbone);
    CHECK(x.eigenvalues == y.eigenvalues);
    CHECK(x.lambda_max == y.lambda_max);
    CHECK(x.zero_tol == y.zero_tol);
    CHECK(x.negative == y.negative);
    CHECK(x.zero == y.zero);
    CHECK(x.ln_det_H == y.ln_det_H);
    CHECK(x.nonzero == y.nonzero);
    // Every field at once: the restored record writes the same bytes.
    CHECK(quench_record_bytes(b) == bytes);
}

TEST_CASE("Damaged quench bytes are refused, not read", "[enumerate][ranks]") {
    const std::string bytes = quench_record_bytes(real_record());
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    CHECK_THROWS_AS(quench_record_from_bytes(flipped), InputError);
    CHECK_THROWS_AS(quench_record_from_bytes(bytes.substr(0, bytes.size() - 3)), InputError);
}
