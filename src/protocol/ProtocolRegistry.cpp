// The protocol registry: adding a protocol is its own files plus one line (and its #include) here.
#include "edwards/protocol/ProtocolRegistry.hpp"

#include "edwards/protocol/AnnealProtocol.hpp"
#include "edwards/protocol/EntropyProtocol.hpp"
#include "edwards/protocol/EnumerateProtocol.hpp"
#include "edwards/protocol/ExchangeProtocol.hpp"
#include "edwards/protocol/PrepareProtocol.hpp"
#include "edwards/protocol/ShearProtocol.hpp"
#include "edwards/protocol/ShearStatesProtocol.hpp"
#include "edwards/protocol/VerifyProtocol.hpp"

namespace edwards {

const std::vector<ProtocolEntry>& protocols() {
    static const std::vector<ProtocolEntry> table = {
        make_protocol("prepare", false, read_prepare_scene, run_prepare_protocol),
        make_protocol("shear", true, read_shear_scene, run_shear_protocol),
        make_protocol("shear_states", true, read_shear_states_scene, run_shear_states_protocol),
        make_protocol("anneal", true, read_anneal_scene, run_anneal_protocol),
        make_protocol("verify", true, read_verify_scene, run_verify_protocol),
        make_protocol("enumerate", false, read_enumerate_scene, run_enumerate_protocol),
        make_protocol("exchange", true, read_exchange_scene, run_exchange_protocol),
        make_protocol("entropy", true, read_entropy_scene, run_entropy_protocol),
    };
    return table;
}

const ProtocolEntry* find_protocol(const std::string& name) {
    for (const ProtocolEntry& p : protocols())
        if (p.name == name) return &p;
    return nullptr;
}

std::vector<std::string> protocol_names() {
    std::vector<std::string> names;
    for (const ProtocolEntry& p : protocols()) names.push_back(p.name);
    return names;
}

}  // namespace edwards
