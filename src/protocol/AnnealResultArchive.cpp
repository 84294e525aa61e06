// Every field of an anneal job's result through one list, for writing and reading.
#include "AnnealResultArchive.hpp"

#include "edwards/io/FieldArchive.hpp"
#include "JobCheckpoint.hpp"

namespace edwards {

namespace {

template <class D, class F>
void descent_fields(D& d, F& f) {
    f(d.E_start), f(d.E_jammed_start), f(d.residual_start), f(d.fire_iterations), f(d.newton_iterations);
    f(d.quenched), f(d.quench_iterations), f(d.E_jammed_before_quench), f(d.residual_before_quench);
    f(d.E), f(d.E_jammed), f(d.residual), f(d.floor), f(d.at_floor);
}

template <class H, class F>
void hessian_fields(H& h, F& f) {
    f(h.dof), f(h.rattlers), f(h.negative), f(h.zero), f(h.zero_tol), f(h.lambda_max), f(h.lowest);
    f(h.Z_without_rattlers), f(h.mean_log_lambda), f(h.nonzero);
}

/// The branch's fields but its series (save_series/load_series carry that).
template <class B, class F>
void branch_fields(B& b, F&& f) {
    f(b.name);
    descent_fields(b.descent, f);
    hessian_fields(b.hessian, f);
    f(b.descended), f(b.E_annealed), f(b.E_tail.mean), f(b.E_tail.error), f(b.E_tail.n_effective);
    f(b.positions), f(b.wall_seconds);
}

}  // namespace

std::string anneal_trunk_bytes(const AnnealReplicaResult& rr, const EdwardsSampler<PeriodicBox>& s) {
    return sealed_bytes("anneal trunk", [&](ArchiveWriter& a) {
        save_series(a, rr.trunk);
        FieldWriter w{a};
        w(rr.trunk_positions), w(rr.trunk_wall_seconds);
        s.save(a);
    });
}

void read_anneal_trunk(const std::string& bytes, AnnealReplicaResult& rr, EdwardsSampler<PeriodicBox>& s) {
    read_sealed(bytes, "anneal trunk", [&](ArchiveReader& a) {
        rr.trunk = load_series(a);
        FieldReader r{a};
        r(rr.trunk_positions), r(rr.trunk_wall_seconds);
        s.load(a);
    });
}

std::string anneal_branch_bytes(const AnnealBranchResult& br) {
    return sealed_bytes("anneal branch", [&](ArchiveWriter& a) {
        save_series(a, br.series);
        branch_fields(br, FieldWriter{a});
    });
}

AnnealBranchResult anneal_branch_from_bytes(const std::string& bytes) {
    AnnealBranchResult br;
    read_sealed(bytes, "anneal branch", [&](ArchiveReader& a) {
        br.series = load_series(a);
        branch_fields(br, FieldReader{a});
    });
    return br;
}

}  // namespace edwards
