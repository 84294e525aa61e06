// Fuzz the checkpoint reader past its checksum: the input is sealed (length and CRC-32 appended, as
// ArchiveWriter::save does), so the fuzzer explores the records, the sampler state and the series.
// Random bytes would otherwise stop at the CRC (tested in tests/unit/io/test_archive.cpp).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "FuzzInput.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/HertzNormal.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"
#include "protocol/JobCheckpoint.hpp"

using namespace edwards;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string sealed(reinterpret_cast<const char*>(data), size);
    const std::uint64_t len = sealed.size();
    const std::uint32_t crc = archive_crc32(sealed.data(), sealed.size());
    sealed.push_back('Z');
    sealed.append(reinterpret_cast<const char*>(&len), sizeof len);
    sealed.append(reinterpret_cast<const char*>(&crc), sizeof crc);
    const auto path = fuzz::as_file(reinterpret_cast<const std::uint8_t*>(sealed.data()), sealed.size(), ".ckpt");
    try {
        Particles p;  // a sampler to load into: four separated spheres in a periodic box (replaced by the load)
        for (int i = 0; i < 4; ++i) p.add(Vec3(1.5 * i, 0.5, 0.5), 0.5, 1.0, 0);
        SamplerParams prm;
        EdwardsSampler<PeriodicBox> sampler(p, PeriodicBox(6.0), HertzNormal{1.25}, 1.0, 0.2, prm, 1);
        ArchiveReader a(path, job_checkpoint_kind);
        a.get_string();  // the fingerprint
        sampler.load(a);
        load_series(a);
    } catch (const std::runtime_error& e) {  // InputError, or PhysicsError for an unphysical loaded state
        if (std::getenv("EDWARDS_FUZZ_VERBOSE")) std::fprintf(stderr, "refused: %s\n", e.what());
        if (!dynamic_cast<const InputError*>(&e) && !dynamic_cast<const PhysicsError*>(&e)) throw;
    }
    return 0;
}
