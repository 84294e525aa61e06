// Anneal protocol: the scene's keys ([prepare], [anneal], the schedule in a stated energy unit) read into an
// AnnealScene.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/AnnealProtocol.hpp"
#include "edwards/protocol/ConfigReaders.hpp"

namespace edwards {

namespace {

Interpolation read_interpolation(Scene& s, const std::string& key, const std::string& def) {
    return s.get_string(key, def, {"log", "linear"}) == "log" ? Interpolation::log : Interpolation::linear;
}

/// One waypoint: T_star or T_star_over_T_eff (else T* stays), T_aux or T_aux_over_T_star (else T_aux stays).
TemperaturePoint read_point(Scene& s, const std::string& table, const TemperaturePoint& prev, double T_eff) {
    TemperaturePoint p = prev;
    const bool abs_s = s.has(table + ".T_star"), rel_s = s.has(table + ".T_star_over_T_eff");
    if (abs_s && rel_s)
        throw InputError(
            fmt::format("scene file '{}': table '{}' gives both T_star and T_star_over_T_eff; give one",
                        s.source(), table));
    if (abs_s) p.T_star = s.get_double(table + ".T_star", std::nullopt, Range::positive());
    if (rel_s) p.T_star = T_eff * s.get_double(table + ".T_star_over_T_eff", std::nullopt, Range::positive());
    const bool abs_a = s.has(table + ".T_aux"), rel_a = s.has(table + ".T_aux_over_T_star");
    if (abs_a && rel_a)
        throw InputError(
            fmt::format("scene file '{}': table '{}' gives both T_aux and T_aux_over_T_star; give one",
                        s.source(), table));
    if (abs_a) p.T_aux = s.get_double(table + ".T_aux", std::nullopt, Range::non_negative());
    if (rel_a)
        p.T_aux = p.T_star * s.get_double(table + ".T_aux_over_T_star", std::nullopt, Range::non_negative());
    return p;
}

/// The segments of `table` (its sub-tables, in file order), starting from `start`.
std::vector<ScheduleSegment> read_segments(Scene& s, const std::string& table, TemperaturePoint start,
                                           double T_eff, double steps_scale) {
    std::vector<ScheduleSegment> segs;
    for (const auto& name : s.table_keys(table)) {
        const std::string t = table + "." + name;
        ScheduleSegment g;
        g.name = name;
        const std::int64_t steps = s.get_int(t + ".steps", std::nullopt, IntRange::non_negative());
        // The scaled count must be a step count this run can hold; 1e15 steps is centuries of
        // compute at any N, so a larger product is a typo, refused instead of clamped.
        constexpr double max_steps = 1e15;
        const double scaled = double(steps) * steps_scale;
        if (scaled > max_steps)
            throw InputError(fmt::format("scene file '{}': {}.steps x anneal.steps_scale = {} x {} = {:.3g} "
                                         "steps; must be at most {:.0e}",
                                         s.source(), t, steps, steps_scale, scaled, max_steps));
        g.steps = steps == 0 ? 0 : std::max<long>(1, std::lround(scaled));
        g.to = read_point(s, t, start, T_eff);
        const std::string interp = s.get_string(t + ".interpolation", "log", {"log", "linear"});
        g.T_star_interpolation = read_interpolation(s, t + ".T_star_interpolation", interp);
        g.T_aux_interpolation = read_interpolation(s, t + ".T_aux_interpolation", interp);
        segs.push_back(g);
        start = g.to;
    }
    return segs;
}

DescentMethod read_descent_method(Scene& s) {
    const std::string m =
        s.get_string("anneal.descent.method", "automatic", {"automatic", "jammed", "energy"});
    if (m == "jammed") return DescentMethod::jammed;
    if (m == "energy") return DescentMethod::energy;
    return DescentMethod::automatic;
}

/// [anneal.descent]: how the end states are brought to force balance.
DescentParams read_descent(Scene& s) {
    DescentParams d;
    d.method = read_descent_method(s);
    d.fire_max_iterations = s.get_int("anneal.descent.fire_iterations", 2000, IntRange::non_negative());
    d.newton = s.get_bool("anneal.descent.newton", true);
    d.floor_factor = s.get_double("anneal.descent.floor_factor", 100, Range::at_least(1));
    d.quench_force_tol = s.get_double("anneal.descent.quench_force_tol", 1e-10, Range::left_open(0, 1e-3));
    return d;
}

/// The schedule, in the scene's energy unit: [anneal.trunk] (its start point and segments) and
/// [anneal.branches.*]; every path validated; the sample interval from the longest segment when the
/// scene gives none (samples_per_leg samples on it).
void read_schedule(Scene& s, AnnealScene& c, std::int64_t sample_interval, std::int64_t samples_per_leg) {
    AnnealConfig& a = c.config;
    if (!s.has("anneal.trunk"))
        throw InputError(fmt::format(
            "scene file '{}': table [anneal.trunk] (start point and segments) is missing", s.source()));
    if (!s.has("anneal.trunk.T_star") && !s.has("anneal.trunk.T_star_over_T_eff"))
        throw InputError(
            fmt::format("scene file '{}': [anneal.trunk] needs the start point: T_star (or "
                        "T_star_over_T_eff) and T_aux (or T_aux_over_T_star)",
                        s.source()));
    a.trunk_start = read_point(s, "anneal.trunk", TemperaturePoint{1.0, 0.0}, c.T_eff);
    a.trunk = read_segments(s, "anneal.trunk", a.trunk_start, c.T_eff, c.steps_scale);
    const Schedule trunk(a.trunk_start, a.trunk);
    std::vector<ScheduleBranch> branches;
    for (const auto& name : s.table_keys("anneal.branches")) {
        const std::string t = "anneal.branches." + name;
        AnnealBranchSpec b;
        b.name = name;
        b.descent = s.get_bool(t + ".descent", true);
        b.segments = read_segments(s, t, trunk.end(), c.T_eff, c.steps_scale);
        branches.push_back({b.name, Schedule(trunk.end(), b.segments), b.descent});
        a.branches.push_back(std::move(b));
    }
    if (a.branches.empty())
        throw InputError(
            fmt::format("scene file '{}': [anneal.branches] has no branch (e.g. [anneal.branches.path1] "
                        "with a segment [anneal.branches.path1.cool])",
                        s.source()));
    const ScheduleTree tree(trunk, branches);  // validates every path
    long longest = 0;
    for (const auto& g : a.trunk) longest = std::max(longest, g.steps);
    for (const auto& b : a.branches)
        for (const auto& g : b.segments) longest = std::max(longest, g.steps);
    a.sampler.sample_interval = sample_interval > 0
                                    ? sample_interval
                                    : std::max<long>(1, longest / static_cast<long>(samples_per_leg));
}

}  // namespace

AnnealScene read_anneal_scene(Scene& s) {
    AnnealScene c;
    AnnealConfig& a = c.config;
    PrepareConfig& p = a.prepare;
    p = read_prepare_config(s, 100'000, p);  // the Hessians are dense: at most 1e5 grains
    p.pressures_Pa = {1e6 * s.get_double("prepare.pressure_MPa", 10, Range::left_open(0, 1e4))};
    p.frictional = false;
    // Optional: after the compression to the pressure, bring the packing to this volume fraction (e.g. the
    // sheared system's, which runs at constant volume), relaxed by FIRE (rescale_to_phi).
    if (s.has("prepare.phi")) a.target_phi = s.get_double("prepare.phi", std::nullopt, Range::open(0, 1));

    const std::string unit = s.get_string("anneal.energy_unit", "seed", {"seed", "G_d3", "J"});
    a.energy_unit = unit == "seed" ? EnergyUnit::seed : unit == "G_d3" ? EnergyUnit::G_d3 : EnergyUnit::J;
    a.seed_mean_energy = s.get_double("anneal.seed_mean_energy", 8.4e-4, Range::positive());
    c.T_eff = s.get_double("anneal.T_eff", 2.8e-5, Range::positive());
    if (s.has("anneal.sheared_mean_energy"))
        c.sheared_mean_energy = s.get_double("anneal.sheared_mean_energy", std::nullopt, Range::positive());
    else if (a.energy_unit == EnergyUnit::seed)
        c.sheared_mean_energy = a.seed_mean_energy;
    if (s.has("anneal.sheared_energy_std"))
        c.sheared_energy_std = s.get_double("anneal.sheared_energy_std", std::nullopt, Range::positive());
    c.steps_scale = s.get_double("anneal.steps_scale", 1.0, Range::left_open(0, 100));
    a.replicas = static_cast<int>(s.get_int("anneal.replicas", 2, IntRange::between(1, 1000)));
    a.threads = static_cast<int>(s.get_int("anneal.threads", 0, IntRange::between(0, 1024)));
    s.mark_execution_only("anneal.threads");  // results do not depend on the thread count
    a.c_factor = s.get_double("anneal.c_factor", 1.0, Range::positive());
    a.friction_per_contact_time = s.get_double("anneal.friction", 0.5, Range::positive());
    a.sampler.dt_safety = s.get_double("anneal.dt_safety", 0.2, Range::open(0, 1));
    a.sampler.dt_interval = s.get_int("anneal.dt_interval", 1000, IntRange::positive());
    a.sampler.moving_threshold = s.get_double("anneal.moving_threshold", 1e-3, Range::positive());
    const std::int64_t sample_interval = s.get_int("anneal.sample_interval", 0, IntRange::non_negative());
    const std::int64_t samples_per_leg = s.get_int("anneal.samples_per_leg", 200, IntRange::positive());
    a.tail_fraction = s.get_double("anneal.tail_fraction", 0.1, Range::left_open(0, 1));
    a.skin = s.get_double("anneal.skin", 0.1, Range::left_open(0, 1));
    c.checkpoint_seconds = s.get_double("anneal.checkpoint_seconds", 300, Range::positive());
    s.mark_execution_only("anneal.checkpoint_seconds");
    a.hessian_zero_tol = s.get_double("anneal.hessian_zero_tol", 1e-9, Range::open(0, 1e-3));
    a.descent = read_descent(s);

    read_schedule(s, c, sample_interval, samples_per_leg);
    return c;
}

}  // namespace edwards
