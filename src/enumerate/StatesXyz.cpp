// Multi-frame extended XYZ of the enumerated states (SI units, observables in the comment line).
#include "edwards/enumerate/StatesXyz.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <stdexcept>

namespace edwards {

void write_states_xyz(const std::filesystem::path& path, const EnumerationResult& r, const Units& u) {
    std::FILE* f = std::fopen(path.string().c_str(), "w");
    if (!f) throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
    const double L = r.L * u.length;
    const double K = double(r.outcome.size());
    for (std::size_t k = 0; k < r.states.size(); ++k) {
        const EnumeratedState& s = r.states[k];
        const StateAnalysis& a = s.analysis;
        std::string text = fmt::format("{}\n", s.x.size());
        text += fmt::format(
            "Lattice=\"{:.17g} 0 0 0 {:.17g} 0 0 0 {:.17g}\" "
            "Properties=species:S:1:pos:R:3:radius:R:1:type:I:1:rattler:I:1 pbc=\"T T T\" state={} E={:.17g} "
            "P={:.17g} ln_det_H={:.17g} frequency={:.17g} count={} automorphisms={} mean_contact_force={:.17g} "
            "max_force={:.17g}\n",
            L, L, L, k, a.E * u.energy(), a.P * u.stress, a.ln_det_H, double(s.count) / K, s.count, s.automorphisms,
            a.mean_contact_force * u.force(), a.max_force * u.force());
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            const int type = s.species[i] + 1;
            text += fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {} {}\n", type, s.x[i].x() * u.length,
                                s.x[i].y() * u.length, s.x[i].z() * u.length, s.radius[i] * u.length, type,
                                int(a.rattler[i]));
        }
        if (std::fputs(text.c_str(), f) < 0) {
            std::fclose(f);
            throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
        }
    }
    if (std::fclose(f) != 0) throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
}

}  // namespace edwards
