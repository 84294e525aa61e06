// The sampler series in job checkpoints (see JobCheckpoint.hpp).
#include "JobCheckpoint.hpp"

#include <algorithm>

namespace edwards {

void save_series(ArchiveWriter& a, const std::vector<SamplerSample>& v) {
    a.put(static_cast<std::int64_t>(v.size()));
    for (const SamplerSample& o : v) {
        a.put(static_cast<std::int64_t>(o.step));
        for (double x : {o.time, o.T_star, o.T_aux, o.E, o.E_jammed, o.U, o.T_kin, o.T_conf, o.grad2,
                         o.laplacian, o.moving_fraction, o.Z, o.residual, o.dt})
            a.put(x);
    }
}

std::vector<SamplerSample> load_series(ArchiveReader& a) {
    const std::int64_t n = a.get_int();
    if (n < 0 || n > (std::int64_t{1} << 40))
        throw InputError(fmt::format("checkpoint '{}': bad series length {}", a.path().string(), n));
    // Grown as the samples are read, not sized by n: a length that the archive's bytes cannot hold
    // (crafted under a valid checksum) fails at the first missing record instead of allocating
    // gigabytes first (found by fuzz_checkpoint: 16 million samples announced, 2 GB and 12 s).
    std::vector<SamplerSample> v;
    v.reserve(static_cast<std::size_t>(std::min<std::int64_t>(n, 4096)));
    for (std::int64_t i = 0; i < n; ++i) {
        SamplerSample& o = v.emplace_back();
        o.step = a.get_int();
        for (double* x : {&o.time, &o.T_star, &o.T_aux, &o.E, &o.E_jammed, &o.U, &o.T_kin, &o.T_conf,
                          &o.grad2, &o.laplacian, &o.moving_fraction, &o.Z, &o.residual, &o.dt})
            *x = a.get_double();
    }
    return v;
}

}  // namespace edwards
