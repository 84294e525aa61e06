// Every field of a ShearRecord through one list, for writing and reading.
#include "ShearRecordArchive.hpp"

#include "edwards/io/FieldArchive.hpp"

namespace edwards {

namespace {

constexpr const char* kind = "shear record";

/// The fields of `r`, in order (R is ShearRecord or const ShearRecord).
template <class R, class F>
void fields(R& r, F&& f) {
    f(r.dt), f(r.dt_sample), f(r.shear_rate), f(r.phi), f(r.volume), f(r.preshear_phi_start);
    f(r.preshear_pressure_end), f(r.steps);
    f(r.t), f(r.energy), f(r.pressure), f(r.pressure_static), f(r.shear_stress), f(r.Z), f(r.strain);
    f(r.T_k), f(r.stress), f(r.z), f(r.species), f(r.mass), f(r.radius), f(r.tracer_set);
    f(r.frame_x), f(r.frame_v), f(r.frame_box), f(r.frame_step), f(r.frame_image);
    f(r.xyz_x), f(r.xyz_v), f(r.xyz_box), f(r.xyz_step);
    f(r.end_x), f(r.end_v), f(r.end_box);
    f(r.quenched_energy), f(r.quenched_pressure), f(r.quenched_shear_stress), f(r.quenched_sample);
    f(r.quenched_converged), f(r.quench_iterations), f(r.wall_seconds);
}

}  // namespace

std::string shear_record_bytes(const ShearRecord& r) {
    return sealed_bytes(kind, [&](ArchiveWriter& a) { fields(r, FieldWriter{a}); });
}

void save_shear_record(ArchiveWriter& a, const ShearRecord& r) { fields(r, FieldWriter{a}); }

void load_shear_record(ArchiveReader& a, ShearRecord& r) { fields(r, FieldReader{a}); }

ShearRecord shear_record_from_bytes(const std::string& bytes) {
    ShearRecord r;
    read_sealed(bytes, kind, [&](ArchiveReader& a) { fields(r, FieldReader{a}); });
    return r;
}

}  // namespace edwards
