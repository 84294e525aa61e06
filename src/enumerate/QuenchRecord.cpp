// A quench's record between ranks, bitwise: the particles, then one field list.
#include "QuenchRecord.hpp"

#include <cstdint>
#include <vector>

#include "edwards/io/Archive.hpp"
#include "edwards/io/FieldArchive.hpp"

namespace edwards {

namespace {

/// A quench's record through one field list (the same order both ways).
template <class R, class F>
void record_fields(R& r, F&& f) {
    f(r.quench.fire_iterations), f(r.quench.newton_iterations), f(r.quench.newton_residuals);
    f(r.quench.residual), f(r.quench.converged), f(r.quench.no_contacts);
    auto& a = r.analysis;
    f(a.E), f(a.P), f(a.residual), f(a.max_force), f(a.mean_contact_force), f(a.contacts), f(a.Z_backbone);
    f(a.rattlers), f(a.backbone), f(a.eigenvalues), f(a.lambda_max), f(a.zero_tol), f(a.negative), f(a.zero);
    f(a.ln_det_H), f(a.nonzero);
}

constexpr const char* kind = "quench";

}  // namespace

std::string quench_record_bytes(const QuenchRecord& r) {
    return sealed_bytes(kind, [&](ArchiveWriter& a) {
        save_particles(a, r.p);
        record_fields(r, FieldWriter{a});
        a.put(static_cast<std::int64_t>(r.analysis.kind));
        a.put(std::vector<int>(r.analysis.rattler.begin(), r.analysis.rattler.end()));
    });
}

QuenchRecord quench_record_from_bytes(const std::string& bytes) {
    QuenchRecord r;
    read_sealed(bytes, kind, [&](ArchiveReader& a) {
        load_particles(a, r.p);
        record_fields(r, FieldReader{a});
        StateAnalysis& an = r.analysis;
        an.kind = static_cast<StateKind>(a.get_int());
        const auto rattler = a.get_vector<int>();
        an.rattler.assign(rattler.begin(), rattler.end());
    });
    return r;
}

}  // namespace edwards
