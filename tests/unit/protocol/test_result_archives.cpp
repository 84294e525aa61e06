// Results sent between ranks: a shear record and an anneal branch come back bitwise, and damaged
// bytes are refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "../../../src/protocol/AnnealResultArchive.hpp"
#include "../../../src/protocol/ShearRecordArchive.hpp"
#include "edwards/core/Error.hpp"

using namespace edwards;

namespace {

ShearRecord filled_record() {
    ShearRecord r;
    r.dt = 1e-3, r.dt_sample = 0.05, r.shear_rate = 0.01, r.phi = 0.65, r.volume = 123.25;
    r.preshear_phi_start = 0.64, r.preshear_pressure_end = 3e-4, r.steps = 12345;
    r.t = {0.0, 0.05, 0.1}, r.energy = {1e-3, std::nextafter(1e-3, 1.0), -0.0};
    r.pressure = {3e-4, 3.1e-4, std::numeric_limits<double>::quiet_NaN()};
    r.pressure_static = r.pressure, r.shear_stress = {1, 2, 3}, r.Z = {6, 6.1, 6.2}, r.strain = {0, 5e-4, 1e-3};
    r.T_k = {{1e-7, 2e-7, 3e-7}, {4e-7, 5e-7, 6e-7}};
    Mat3 m;
    m << 1, 2, 3, 4, 5, 6, 7, 8, 9.5;
    r.stress = {m, 2 * m};
    r.z = {{0.1, 0.2, 0.3}, {}, {1.5}};
    r.species = {0, 1, 1}, r.mass = {1.0, 0.55, 0.55}, r.radius = {0.5, 0.409, 0.409}, r.tracer_set = {-1, 0, 1};
    r.frame_x = {{Vec3(0.1, 0.2, 0.3), Vec3(1, 2, 3)}}, r.frame_v = r.frame_x, r.frame_box = {m};
    r.frame_step = {7}, r.frame_image = {{Eigen::Vector3i(1, -2, 3), Eigen::Vector3i(0, 0, -1)}};
    r.xyz_x = r.frame_x, r.xyz_v = r.frame_v, r.xyz_box = {3 * m}, r.xyz_step = {8, 9};
    r.end_x = {Vec3(4, 5, 6)}, r.end_v = {Vec3(-1, -2, -3)}, r.end_box = m.transpose();
    r.quenched_energy = {1e-4}, r.quenched_pressure = {2e-4}, r.quenched_shear_stress = {3e-4};
    r.quenched_sample = {10}, r.quenched_converged = {1}, r.quench_iterations = 4321, r.wall_seconds = 2.5;
    return r;
}

}  // namespace

TEST_CASE("A shear record comes back from bytes field by field, bitwise", "[protocol][ranks]") {
    const ShearRecord r = filled_record();
    const std::string bytes = shear_record_bytes(r);
    const ShearRecord b = shear_record_from_bytes(bytes);
    CHECK(b.dt == r.dt);
    CHECK(b.steps == r.steps);
    CHECK(b.volume == r.volume);
    CHECK(b.t == r.t);
    CHECK(b.energy == r.energy);
    CHECK(std::signbit(b.energy[2]));  // -0.0 stays -0.0
    CHECK(std::isnan(b.pressure[2]));
    CHECK(b.T_k == r.T_k);
    REQUIRE(b.stress.size() == 2);
    CHECK(b.stress[1] == r.stress[1]);
    CHECK(b.z == r.z);
    CHECK(b.tracer_set == r.tracer_set);
    CHECK(b.frame_x == r.frame_x);
    CHECK(b.frame_image == r.frame_image);
    CHECK(b.xyz_box[0] == r.xyz_box[0]);
    CHECK(b.xyz_step == r.xyz_step);
    CHECK(b.end_box == r.end_box);
    CHECK(b.end_v == r.end_v);
    CHECK(b.quenched_sample == r.quenched_sample);
    CHECK(b.quench_iterations == r.quench_iterations);
    CHECK(b.wall_seconds == r.wall_seconds);
    // Every field, at once: the restored record writes the same bytes.
    CHECK(shear_record_bytes(b) == bytes);
}

TEST_CASE("Damaged result bytes are refused, not read", "[protocol][ranks]") {
    std::string bytes = shear_record_bytes(filled_record());
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    CHECK_THROWS_AS(shear_record_from_bytes(flipped), InputError);
    CHECK_THROWS_AS(shear_record_from_bytes(bytes.substr(0, bytes.size() - 3)), InputError);
    CHECK_THROWS_AS(anneal_branch_from_bytes(bytes), InputError);  // another kind of record
}

TEST_CASE("An anneal branch comes back from bytes, bitwise", "[protocol][ranks]") {
    AnnealBranchResult br;
    br.name = "path 2";
    br.series.resize(3);
    br.series[1].E = 2.5e-3;
    br.descent.E = 1e-3, br.descent.fire_iterations = 77, br.descent.at_floor = true, br.descent.newton_iterations = 3;
    br.hessian.dof = 597, br.hessian.zero = 3, br.hessian.lowest = {0.0, 1e-12, 0.5}, br.hessian.mean_log_lambda = -1.25;
    br.descended = true, br.E_annealed = 3e-3, br.E_tail = {1e-3, 1e-5, 40.0};
    br.positions = {Vec3(1, 2, 3)}, br.wall_seconds = 9.0;
    const std::string bytes = anneal_branch_bytes(br);
    const AnnealBranchResult b = anneal_branch_from_bytes(bytes);
    CHECK(b.name == br.name);
    CHECK(b.series.size() == 3);
    CHECK(b.series[1].E == br.series[1].E);
    CHECK(b.descent.fire_iterations == 77);
    CHECK(b.descent.at_floor);
    CHECK(b.hessian.dof == 597);
    CHECK(b.hessian.lowest == br.hessian.lowest);
    CHECK(b.hessian.rigid());
    CHECK(b.E_tail.n_effective == 40.0);
    CHECK(b.positions == br.positions);
    CHECK(anneal_branch_bytes(b) == bytes);
}
