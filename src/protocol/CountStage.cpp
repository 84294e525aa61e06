// The count as a protocol stage: the enumeration with its progress line, and the states file.
#include "edwards/protocol/CountStage.hpp"

#include <functional>

#include "edwards/core/Progress.hpp"
#include "edwards/enumerate/StatesXyz.hpp"
#include "edwards/io/AtomicFile.hpp"

namespace edwards {

EnumerationResult count_states(const EnumerationConfig& cfg, const std::string& label, bool quiet) {
    Progress p(label, static_cast<long>(cfg.quenches), !quiet);
    EnumerationResult r = run_enumeration(cfg, p.enabled() ? std::function<void(std::size_t)>([&](std::size_t done) {
        p.update(static_cast<long>(done), "quenches");
    })
                                                           : nullptr);
    p.finish();
    return r;
}

void write_counted_states(const std::filesystem::path& path, const EnumerationResult& r, const Material& material) {
    TempPath xyz(path);
    write_states_xyz(xyz.temp(), r, Units(material));
    xyz.commit();
}

}  // namespace edwards
