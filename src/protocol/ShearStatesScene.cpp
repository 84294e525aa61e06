// The shear_states protocol's scene: [shear] as the shear protocol reads it, and [states.<name>].
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ShearStatesProtocol.hpp"

namespace edwards {

ShearScene ShearStatesScene::state_scene(const ShearState& s) const {
    ShearScene c = shear;
    if (s.pressure_Pa > 0) {
        c.base.pressure_Pa = s.pressure_Pa;
    } else {
        c.base.phi = s.phi;
        c.common_phi = false;
    }
    return c;
}

ShearStatesScene read_shear_states_scene(Scene& s) {
    ShearStatesScene c;
    c.shear = read_shear_scene(s);
    if (c.shear.base.phi > 0)
        throw InputError(fmt::format("scene file '{}': key 'shear.phi' is not read by the shear_states protocol: "
                                     "each [states.<name>] sets its own volume (pressure_MPa or phi)",
                                     s.source()));
    for (const std::string& name : s.table_keys("states")) {
        const std::string k = "states." + name;
        const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char ch) {
            return std::isalnum(ch) || ch == '_' || ch == '-';
        });
        if (!ok)
            throw InputError(fmt::format("scene file '{}': table '[{}]': a state's name may hold only letters, "
                                         "digits, '_' and '-' (it names files and run.h5 groups)",
                                         s.source(), k));
        ShearState st;
        st.name = name;
        const bool has_p = s.has(k + ".pressure_MPa"), has_phi = s.has(k + ".phi");
        if (has_p == has_phi)
            throw InputError(fmt::format("scene file '{}': table '[{}]' needs exactly one of 'pressure_MPa' (in "
                                         "(0, 1e4]) and 'phi' (in (0, 1)), got {}",
                                         s.source(), k, has_p ? "both" : "neither"));
        if (has_p) st.pressure_Pa = 1e6 * s.get_double(k + ".pressure_MPa", std::nullopt, Range::left_open(0, 1e4));
        if (has_phi) {
            st.phi = s.get_double(k + ".phi", std::nullopt, Range::open(0, 1));
            if (!(c.shear.base.equilibration_strain > 0))
                throw InputError(fmt::format("scene file '{}': key '{}.phi' needs 'shear.equilibration_strain' > 0 "
                                             "(the volume is ramped in during it)",
                                             s.source(), k));
        }
        if (s.has(k + ".from")) {
            st.from = s.get_string(k + ".from", std::nullopt);
            if (st.from.empty())
                throw InputError(fmt::format("scene file '{}': key '{}.from' is empty: give the path of an earlier "
                                             "run's summary.json, or leave the key out to run the state",
                                             s.source(), k));
        }
        c.states.push_back(st);
    }
    if (c.states.empty())
        throw InputError(fmt::format("scene file '{}': the shear_states protocol needs at least one state "
                                     "[states.<name>] with pressure_MPa or phi",
                                     s.source()));
    if (s.has("only_state")) {
        std::vector<std::string> names;
        for (const ShearState& st : c.states) names.push_back(st.name);
        c.only_state = s.get_string("only_state", std::nullopt, names);
        for (const ShearState& st : c.states)
            if (st.name == c.only_state && !st.from.empty())
                throw InputError(fmt::format("scene file '{}': key 'only_state' = '{}' names a state taken from a "
                                             "file (states.{}.from): nothing would run",
                                             s.source(), c.only_state, c.only_state));
    }
    // Every key is read: the states taken from earlier runs are loaded and checked against this scene now,
    // before any work.
    for (ShearState& st : c.states)
        if (!st.from.empty() && (c.only_state.empty() || c.only_state == st.name))
            st.loaded = load_shear_state(st.from, st.name, "states." + st.name + ".from", s);
    return c;
}

}  // namespace edwards
