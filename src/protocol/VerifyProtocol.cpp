// Verification: the sheared <E> and T_eff, the T* whose annealed end energy matches <E>, and the path test.
#include "edwards/protocol/VerifyProtocol.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include "edwards/core/Error.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/io/H5Output.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/io/Summary.hpp"
#include "edwards/protocol/Run.hpp"

namespace edwards {

VerifyScene read_verify_scene(Scene& s) {
    VerifyScene c;
    ShearScene& sh = c.shear;
    ShearConfig& b = sh.base;
    b.material = read_material(s);
    b.seed = static_cast<std::uint64_t>(s.get_int("seed", 1, IntRange::non_negative()));
    sh.n = static_cast<std::size_t>(s.get_int("verify.n", 200, IntRange::between(8, 100000)));
    b.pressure_Pa = 1e6 * s.get_double("verify.pressure_MPa", 10.0, Range::left_open(0, 1e4));
    sh.models = {"frictionless"};  // only the frictionless system is conservative, so only it can be annealed
    b.restitution = s.get_double("verify.shear.restitution", 0.5, Range::left_open(0, 1));
    sh.inertial_numbers = {s.get_double("verify.shear.inertial_number", 1e-2, Range::left_open(0, 1))};
    sh.quasi_static_max_I = s.get_double("verify.shear.quasi_static_max_I", 1e-2, Range::left_open(0, 1));
    b.preshear_strain = s.get_double("verify.shear.preshear_strain", 0.5, Range::non_negative());
    b.equilibration_strain = s.get_double("verify.shear.equilibration_strain", 0.5, Range::non_negative());
    b.measure_strain = s.get_double("verify.shear.measure_strain", 20.0, Range::left_open(0, 1e6));
    b.samples = static_cast<int>(s.get_int("verify.shear.samples", 4000, IntRange::between(64, 10'000'000)));
    sh.replicas = static_cast<int>(s.get_int("verify.shear.replicas", 2, IntRange::between(1, 1000)));
    read_volume_keys(s, "verify.shear.", true, sh);  // by default one volume for the shear and the anneal
    const double F = s.get_double("verify.shear.force_over_Pd2", 0.05, Range::positive());
    b.quench_every = static_cast<int>(s.get_int("verify.shear.quench_every", 0, IntRange::non_negative()));
    c.target = s.get_string("verify.target", "sheared", {"sheared", "quenched"});
    c.anneal_at_shear_phi = s.get_bool("verify.anneal.at_shear_phi", true);
    if (c.target == "quenched" && b.quench_every == 0)
        throw InputError(fmt::format("scene file '{}': verify.target = \"quenched\" needs verify.shear.quench_every "
                                     "> 0 (samples between quenches of the sheared state)",
                                     s.source()));
    for (const char* sp : {"large", "small"}) {
        TracerSet t;
        t.name = sp;
        t.species = std::string(sp) == "large" ? 0 : 1;
        t.fraction = 0.5;
        b.tracers.push_back(t);
        sh.tracer_force_over_Pd2.push_back(F);
    }

    AnnealConfig& a = c.anneal;
    a.prepare.material = b.material;
    a.prepare.n = sh.n;
    a.prepare.pressures_Pa = {b.pressure_Pa};
    a.prepare.seed = b.seed;  // the packing of the first shear replica: one system
    a.energy_unit = EnergyUnit::G_d3;
    a.replicas = static_cast<int>(s.get_int("verify.anneal.replicas", 4, IntRange::between(2, 1000)));
    a.friction_per_contact_time = s.get_double("verify.anneal.friction", 0.5, Range::positive());
    a.c_factor = s.get_double("verify.anneal.c_factor", 1.0, Range::positive());
    c.steps_scale = s.get_double("verify.anneal.steps_scale", 1.0, Range::left_open(0, 100));
    auto steps = [&](const std::string& key) {
        const auto n = s.get_int(key, 40'000'000, IntRange::positive());
        return std::max<long>(1, std::lround(double(n) * c.steps_scale));
    };
    c.equilibrate_steps = steps("verify.anneal.equilibrate_steps");
    c.anneal_steps = steps("verify.anneal.anneal_steps");
    c.cool_steps = steps("verify.anneal.cool_steps");
    c.A_over_T_eff = s.get_double("verify.anneal.A_over_T_eff", 1214.0, Range::positive());
    c.B_over_T_eff = s.get_double("verify.anneal.B_over_T_eff", 12.1, Range::positive());
    c.T_aux_over_T_star = s.get_double("verify.anneal.T_aux_over_T_star", 8.8e-7, Range::positive());
    c.final_T_aux_factor = s.get_double("verify.anneal.final_T_aux_factor", 1e-4, Range::left_open(0, 1));
    const long samples = s.get_int("verify.anneal.samples_per_leg", 100, IntRange::positive());
    a.sampler.sample_interval = std::max<long>(1, std::min({c.equilibrate_steps, c.anneal_steps, c.cool_steps}) / samples);
    c.search_min_over_T_eff = s.get_double("verify.search.min_over_T_eff", 0.01, Range::positive());
    c.search_max_over_T_eff = s.get_double("verify.search.max_over_T_eff", 100.0, Range::positive());
    if (!(c.search_max_over_T_eff > c.search_min_over_T_eff))
        throw InputError(fmt::format("scene file '{}': key 'verify.search.max_over_T_eff' must exceed "
                                     "'verify.search.min_over_T_eff'", s.source()));
    c.max_evaluations = static_cast<int>(s.get_int("verify.search.max_evaluations", 12, IntRange::between(3, 1000)));
    c.resolution = s.get_double("verify.search.resolution", 0.25, Range::positive());
    return c;
}

namespace {

/// The annealing run for one final T* [G d^3]: A -> B trunk, then T* -> T_final with T_aux
/// falling by final_T_aux_factor, then T_aux = 0 exactly (descent). Replica k has the same
/// noise stream at every T_final (common random numbers).
AnnealConfig config_for(const VerifyScene& c, double T_eff, double phi, double T_final) {
    AnnealConfig a = c.anneal;
    a.target_phi = phi;
    const double TA = c.A_over_T_eff * T_eff, TB = c.B_over_T_eff * T_eff;
    a.trunk_start = {TA, c.T_aux_over_T_star * TA};
    ScheduleSegment eq{"equilibrate", c.equilibrate_steps, {TA, c.T_aux_over_T_star * TA}};
    ScheduleSegment an{"anneal", c.anneal_steps, {TB, c.T_aux_over_T_star * TB}};
    a.trunk = {eq, an};
    ScheduleSegment cool{"cool", c.cool_steps, {T_final, c.T_aux_over_T_star * TB * c.final_T_aux_factor}};
    a.branches = {AnnealBranchSpec{"path", {cool}, true}};
    return a;
}

std::vector<double> end_energies(const AnnealResult& r) {
    std::vector<double> e;
    for (const auto& rep : r.replicas) {
        const auto& br = rep.branches.front();
        e.push_back(br.descended ? br.descent.E : br.E_annealed);
    }
    return e;
}


/// The search's objective: the end energies of the annealing run to T* (one per replica).
/// With a checkpoint directory every run shares one trunk per replica (its checkpoint, loaded
/// bitwise), finished evaluations are kept in evaluations.json, and a resumed run replays them in
/// order (the search is deterministic, so it asks the same T* again) before annealing anew.
class CachedEvaluations {
public:
    /// phi: the volume fraction to anneal at (0: the packing prepared at the pressure).
    CachedEvaluations(const VerifyScene& cfg, double T_eff, double phi, const CheckpointOptions* checkpoint,
                      bool quiet)
        : m_cfg(cfg), m_T_eff(T_eff), m_phi(phi), m_checkpoint(checkpoint), m_quiet(quiet) {
        if (!checkpoint || !checkpoint->enabled()) return;
        m_anneal_dir = checkpoint->dir / "anneal";
        m_file = checkpoint->dir / "evaluations.json";
        std::filesystem::create_directories(m_anneal_dir);
        if (checkpoint->resume && std::filesystem::exists(m_file)) {
            std::ifstream in(m_file);
            m_cache = nlohmann::json::parse(in, nullptr, false);
            if (!m_cache.is_array())
                throw InputError(fmt::format("checkpoint '{}' is not a JSON array of evaluations", m_file.string()));
        }
    }

    std::vector<double> operator()(double T) {
        const std::size_t i = m_history.size();
        std::vector<double> e = i < m_cache.size() ? replay(i, T) : anneal(i, T);
        m_history.push_back({{"T_star", T}, {"E_end", e}});
        if (!m_quiet) std::fprintf(stderr, "verify: T* = %.4g G d^3 -> <E> = %.5g G d^3\n", T, mean_and_error(e).first);
        return e;
    }
    long steps() const { return m_steps; }
    const std::vector<nlohmann::json>& history() const { return m_history; }
    /// The packing the anneals start from, as measured (phi, pressure [Pa], residual); the same for
    /// every evaluation.
    const nlohmann::json& packing() const { return m_packing; }

private:
    std::vector<double> replay(std::size_t i, double T) {
        const nlohmann::json& c = m_cache[i];
        if (c.at("T_star").get<double>() != T)
            throw InputError(fmt::format("checkpoint '{}': evaluation {} was at T* = {}, the search now asks {}",
                                         m_file.string(), i, c.at("T_star").get<double>(), T));
        m_steps += c.at("steps").get<long>();
        m_packing = c.value("packing", nlohmann::json(nullptr));
        return c.at("E_end").get<std::vector<double>>();
    }
    std::vector<double> anneal(std::size_t i, double T) {
        AnnealConfig a = config_for(m_cfg, m_T_eff, m_phi, T);
        a.branches[0].name = fmt::format("eval{}", i);
        std::optional<CheckpointOptions> o;
        if (m_checkpoint) {
            o = *m_checkpoint;
            o->dir = m_anneal_dir;
            o->resume = true;  // the shared trunk (and this evaluation's branch, if interrupted)
        }
        const AnnealResult r = run_anneal(a, nullptr, o ? &*o : nullptr);
        m_steps += r.total_steps;
        std::vector<double> e = end_energies(r);
        const PackingReport& pr = r.packing.report;
        m_packing = {{"phi", pr.phi},
                     {"pressure_Pa", pr.pressure * Units(m_cfg.shear.base.material).stress},
                     {"residual_force", pr.residual},
                     {"rescaled_to_phi", a.target_phi > 0}};
        if (!m_file.empty()) {
            m_cache.push_back({{"T_star", T}, {"E_end", e}, {"steps", r.total_steps}, {"packing", m_packing}});
            write_file_atomic(m_file, m_cache.dump(1) + "\n");
            const std::string done = fmt::format("_eval{}.ckpt", i);  // this evaluation's branches
            for (const auto& f : std::filesystem::directory_iterator(m_anneal_dir))
                if (f.path().filename().string().find(done) != std::string::npos) std::filesystem::remove(f.path());
        }
        return e;
    }

    const VerifyScene& m_cfg;
    double m_T_eff;
    double m_phi;
    const CheckpointOptions* m_checkpoint;
    bool m_quiet;
    std::filesystem::path m_anneal_dir, m_file;  ///< empty without a checkpoint directory
    nlohmann::json m_cache = nlohmann::json::array();
    std::vector<nlohmann::json> m_history;
    nlohmann::json m_packing;
    long m_steps = 0;
};
/// What the annealed end energies must match: the mean, its error and the distribution's width.
struct EnergyTarget {
    double mean = 0, error = 0, std = 0;
};

EnergyTarget energy_target(const nlohmann::json& shear, bool quenched) {
    const nlohmann::json& src = quenched ? shear["inherent_structures"] : shear;
    return {src["E_mean"].get<double>(), src["E_mean_err"].get<double>(), src["E_std"].get<double>()};
}

/// The seed's path test: the end energy of the anneal with T* = T_eff, placed in the target distribution.
struct PathTest {
    double mean = 0, error = 0, z = NAN, percentile = NAN;
};

PathTest path_test(const std::vector<double>& end_energies, const EnergyTarget& t) {
    PathTest p;
    std::tie(p.mean, p.error) = mean_and_error(end_energies);
    p.z = t.std > 0 ? (p.mean - t.mean) / t.std : NAN;
    p.percentile = 100.0 * gsl_cdf_ugaussian_P(p.z);
    return p;
}

/// X_E / T_eff, its error, and how many sigma X_E and T_eff are apart (NaN without an X_E).
struct Comparison {
    double ratio = NAN, ratio_err = NAN, sigma = NAN;
    std::string verdict;
};

Comparison compare(const InverseSearchResult& s, double T_eff, double T_eff_err) {
    Comparison c;
    if (!s.converged) {
        c.verdict = "no X_E: the inverse search ended with '" + s.outcome + "'";
        return c;
    }
    c.ratio = s.T_star / T_eff;
    c.ratio_err = c.ratio * std::hypot(s.T_star_err / s.T_star, T_eff_err / T_eff);
    c.sigma = std::abs(s.T_star - T_eff) / std::hypot(s.T_star_err, T_eff_err);
    c.verdict = c.sigma <= 2 ? fmt::format("X_E and T_eff agree within 2 sigma ({:.2f} sigma)", c.sigma)
                             : fmt::format("X_E and T_eff differ by {:.1f} sigma", c.sigma);
    return c;
}

void write_search_h5(H5Output& h5, const InverseSearchResult& s) {
    std::vector<double> hT, hE, hEe;
    for (const auto& h : s.history) {
        hT.push_back(h.T_star);
        hE.push_back(h.mean);
        hEe.push_back(h.error);
    }
    h5.write_series("verify/search", "T_star", hT, "G d_L^3");
    h5.write_series("verify/search", "E_mean", hE, "G d_L^3");
    h5.write_series("verify/search", "E_err", hEe, "G d_L^3");
}

/// The printed table of the verification.
std::string verify_table(const nlohmann::json& shear, bool quenched, const InverseSearchResult& s,
                         const Comparison& cmp, const PathTest& p1, long steps, double wall) {
    const nlohmann::json& is = shear["inherent_structures"];
    std::string table;
    table += fmt::format("{:<34} {:>12} {:>12}  {}\n", "quantity", "value", "error", "unit / meaning");
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (D/chi, sheared, vorticity direction)\n", "T_eff",
                         shear["T_eff"].get<double>(), shear["T_eff_err"].get<double>());
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (slope of <dz^2> vs <dz>/F over 2)\n", "T_eff parametric",
                         shear["T_eff_parametric"].get<double>(), shear["T_eff_parametric_err"].get<double>());
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (sheared mean elastic energy; std {:.3g})\n",
                         quenched ? "<E> sheared" : "<E> sheared (E_target)", shear["E_mean"].get<double>(),
                         shear["E_mean_err"].get<double>(), shear["E_std"].get<double>());
    if (!is.is_null())
        table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (sheared states quenched to force balance; std {:.3g}, "
                             "{} quenches)\n",
                             quenched ? "<E> quenched (E_target)" : "<E> quenched", is["E_mean"].get<double>(),
                             is["E_mean_err"].get<double>(), is["E_std"].get<double>(), is["count"].get<int>());
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (T* whose annealed end energy is <E>; {})\n", "X_E",
                         s.converged ? s.T_star : NAN, s.converged ? s.T_star_err : NAN, s.outcome);
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  -\n", "X_E / T_eff", cmp.ratio, cmp.ratio_err);
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (end energy annealing to T* = T_eff)\n", "path 1 end energy",
                         p1.mean, p1.error);
    table += fmt::format("{:<34} {:>12.1f} {:>12}  % of the {} distribution below it (z = {:.2f}, normal approx.)\n",
                         "path 1 percentile", p1.percentile, "", quenched ? "quenched sheared" : "sheared", p1.z);
    table += fmt::format("verdict: {}\n", cmp.verdict);
    table += fmt::format("{} search evaluations, {} annealing steps, {:.0f} s\n", s.evaluations, steps, wall);
    return table;
}

}  // namespace

nlohmann::json run_verify_protocol(const VerifyScene& cfg, const std::filesystem::path& out_dir, H5Output& h5,
                                   bool quiet, const CheckpointOptions* checkpoint) {
    const auto t0 = std::chrono::steady_clock::now();
    // 1. Shear: T_eff and the distribution of E on the system.
    const nlohmann::json shear = run_shear_protocol(cfg.shear, out_dir, h5, quiet);
    const double T_eff = shear["T_eff"], T_eff_err = shear["T_eff_err"];
    const bool quenched = cfg.target == "quenched";
    const EnergyTarget target = energy_target(shear, quenched);

    // 2. Inverse search for X_E (common random numbers: every evaluation anneals the same trunk).
    const double phi = cfg.anneal_at_shear_phi ? shear["phi_mean"].get<double>() : 0.0;
    CachedEvaluations anneal_at(cfg, T_eff, phi, checkpoint, quiet);
    const ReplicaObjective objective = [&](double T) { return anneal_at(T); };
    InverseSearchOptions o;
    o.T_min = cfg.search_min_over_T_eff * T_eff;
    o.T_max = cfg.search_max_over_T_eff * T_eff;
    o.E_target = target.mean;
    o.E_target_err = target.error;
    o.max_evaluations = cfg.max_evaluations;
    o.resolution = cfg.resolution;
    o.seed = cfg.shear.base.seed;
    const InverseSearchResult s = inverse_search(objective, o);

    // 3. The seed's path test: anneal with T* = T_eff; where does the end energy fall?
    const PathTest p1 = path_test(objective(T_eff), target);
    const Comparison cmp = compare(s, T_eff, T_eff_err);
    write_search_h5(h5, s);

    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string table = verify_table(shear, quenched, s, cmp, p1, anneal_at.steps(), wall);
    std::fputs(table.c_str(), stdout);

    const nlohmann::json& is = shear["inherent_structures"];
    return {{"T_eff", T_eff}, {"T_eff_err", T_eff_err}, {"T_eff_parametric", shear["T_eff_parametric"]},
            {"T_eff_parametric_err", shear["T_eff_parametric_err"]},
            {"X_E", s.converged ? s.T_star : NAN}, {"X_E_err", s.converged ? s.T_star_err : NAN},
            {"ratio", cmp.ratio}, {"ratio_err", cmp.ratio_err}, {"sigma_difference", cmp.sigma},
            {"E_target", target.mean}, {"E_target_err", target.error}, {"E_target_std", target.std},
            {"target", cfg.target},
            {"anneal_phi", phi > 0 ? nlohmann::json(phi) : nlohmann::json(nullptr)},
            {"anneal_packing", anneal_at.packing()},
            {"E_sheared", shear["E_mean"]}, {"E_sheared_err", shear["E_mean_err"]}, {"E_sheared_std", shear["E_std"]},
            {"E_quenched", is.is_null() ? nlohmann::json(nullptr) : is["E_mean"]},
            {"E_quenched_err", is.is_null() ? nlohmann::json(nullptr) : is["E_mean_err"]},
            {"path1_E", p1.mean}, {"path1_E_err", p1.error}, {"path1_z", p1.z}, {"path1_percentile", p1.percentile},
            {"search_outcome", s.outcome}, {"dE_dTstar", s.slope}, {"evaluations", s.evaluations},
            {"annealing_steps", anneal_at.steps()}, {"wall_seconds", wall}, {"verdict", cmp.verdict},
            {"units", {{"T_eff", "G d_L^3"}, {"X_E", "G d_L^3"}, {"E_target", "G d_L^3"}, {"path1_E", "G d_L^3"},
                       {"path1_percentile", "%"}, {"ratio", "1"}}},
            {"search_history", anneal_at.history()},
            {"stages", {{"shear", shear}}},
            {"table", table}};
}

}  // namespace edwards
