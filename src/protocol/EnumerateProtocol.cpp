// Enumerate protocol: the count on threads, then states.xyz, run.h5 series, the stdout table and the results.
#include "edwards/protocol/EnumerateProtocol.hpp"

#include <cstdio>
#include <functional>

#include "edwards/core/Progress.hpp"
#include "edwards/enumerate/StatesXyz.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/io/H5Output.hpp"

namespace edwards {

namespace {

void write_series(H5Output& h5, const EnumerateSummary& s) {
    const EnumerationResult& r = s.result;
    std::vector<double> curve;
    for (std::size_t v : r.discovery_curve()) curve.push_back(double(v));
    h5.write_series("enumerate", "discovery_curve", curve, "1");
    std::vector<double> outcome(r.outcome.begin(), r.outcome.end());
    h5.write_series("enumerate", "quench_outcome", outcome, "1");
    std::vector<double> E, P, Z, ratt, lndet, freq, aut;
    for (const auto& st : r.states) {
        E.push_back(st.analysis.E);
        P.push_back(st.analysis.P);
        Z.push_back(st.analysis.Z_backbone);
        ratt.push_back(double(st.analysis.rattlers));
        lndet.push_back(st.analysis.ln_det_H);
        freq.push_back(double(st.count) / double(r.outcome.size()));
        aut.push_back(st.automorphisms);
    }
    h5.write_series("enumerate/states", "E", E, "G d_L^3");
    h5.write_series("enumerate/states", "P", P, "G");
    h5.write_series("enumerate/states", "Z_backbone", Z, "1");
    h5.write_series("enumerate/states", "rattlers", ratt, "1");
    h5.write_series("enumerate/states", "ln_det_H", lndet, "ln (G d_L)^n");
    h5.write_series("enumerate/states", "frequency", freq, "1");
    h5.write_series("enumerate/states", "automorphisms", aut, "1");
    std::vector<double> X, ef, efe, eb, ebe, ed, ede;
    for (const auto& p : s.canonical) {
        X.push_back(p.X);
        ef.push_back(p.E_flat);
        efe.push_back(p.E_flat_err);
        eb.push_back(p.E_basin);
        ebe.push_back(p.E_basin_err);
        ed.push_back(p.E_detH);
        ede.push_back(p.E_detH_err);
    }
    h5.write_series("enumerate/canonical", "X", X, "G d_L^3");
    h5.write_series("enumerate/canonical", "E_flat", ef, "G d_L^3");
    h5.write_series("enumerate/canonical", "E_flat_err", efe, "G d_L^3");
    h5.write_series("enumerate/canonical", "E_basin", eb, "G d_L^3");
    h5.write_series("enumerate/canonical", "E_basin_err", ebe, "G d_L^3");
    h5.write_series("enumerate/canonical", "E_detH", ed, "G d_L^3");
    h5.write_series("enumerate/canonical", "E_detH_err", ede, "G d_L^3");
    h5.write_series("enumerate/entropy", "bin_edges", s.entropy.edges, "G d_L^3");
    h5.write_series("enumerate/entropy", "Sigma", s.entropy.sigma, "1");
    h5.write_series("enumerate/entropy", "S", s.entropy.S, "1");
    h5.write_series("enumerate/entropy", "E", s.entropy.E_grid, "G d_L^3");
    h5.write_series("enumerate/entropy", "X_E", s.entropy.X_E, "G d_L^3");
    h5.write_series("enumerate/entropy", "X_E_lo", s.entropy.X_E_lo, "G d_L^3");
    h5.write_series("enumerate/entropy", "X_E_hi", s.entropy.X_E_hi, "G d_L^3");
}

}  // namespace

nlohmann::json run_enumerate_protocol(const EnumerateScene& cfg, const std::filesystem::path& out_dir, H5Output& h5,
                                      bool quiet) {
    Progress progress("enumerate", static_cast<long>(cfg.config.quenches), !quiet);
    EnumerationResult r = run_enumeration(
        cfg.config, progress.enabled() ? std::function<void(std::size_t)>([&](std::size_t done) {
            progress.update(static_cast<long>(done), "quenches");
        })
                                       : nullptr);
    progress.finish();
    const EnumerateSummary s = summarise_enumeration(std::move(r), cfg.ensemble);
    if (cfg.write_states) {
        TempPath xyz(out_dir / "states.xyz");
        write_states_xyz(xyz.temp(), s.result, Units(cfg.material));
        xyz.commit();
    }
    write_series(h5, s);
    const std::string text = s.table();
    std::fputs(text.c_str(), stdout);
    nlohmann::json results = s.json();
    results["table"] = text;
    return results;
}

}  // namespace edwards
