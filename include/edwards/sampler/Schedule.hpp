// An annealing path in the (T*, T_aux) plane: waypoints with durations, linear or logarithmic in each
// coordinate.
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "edwards/core/Error.hpp"

namespace edwards {

/// A set-point of the flat sampler: T* (weight of E) and T_aux (thermostat) [G d^3].
struct TemperaturePoint {
    double T_star = 1;
    double T_aux = 0;
};

/// How a coordinate goes from its start to its end value over a segment, with
/// t = (step - segment start) / segment steps in [0, 1]:
/// linear: a + t (b - a); log: a (b/a)^t (equal time per decade; a, b > 0).
enum class Interpolation { linear, log };

/// One leg of a path: `steps` integration steps to the waypoint `to`.
/// steps = 0 is a jump (the set-point is `to` from that step on).
struct ScheduleSegment {
    std::string name;
    long steps = 0;
    TemperaturePoint to;
    Interpolation T_star_interpolation = Interpolation::log;
    Interpolation T_aux_interpolation = Interpolation::log;
};

/// A path as a function of the step, like HOOMD's Variant (Ramp, Power): a start
/// point and segments walked in order; value(step) for step in [0, total_steps()]
/// (clamped outside). T* > 0 everywhere; T_aux >= 0, and T_aux reaches 0 only
/// through linear interpolation (log interpolation needs both ends > 0).
/// The end value of each segment is returned exactly (not through exp(log)).
class Schedule {
public:
    Schedule() = default;
    Schedule(TemperaturePoint start, std::vector<ScheduleSegment> segments)
        : m_start(start), m_segments(std::move(segments)) {
        check_point(m_start, "start");
        m_begin.clear();
        long s = 0;
        TemperaturePoint a = m_start;
        for (const auto& g : m_segments) {
            if (g.steps < 0)
                throw InputError(
                    fmt::format("Schedule: segment '{}' has steps = {}, must be >= 0", g.name, g.steps));
            check_point(g.to, "segment '" + g.name + "'");
            if (g.T_star_interpolation == Interpolation::log && g.steps > 0 &&
                !(a.T_star > 0 && g.to.T_star > 0))
                throw InputError(
                    fmt::format("Schedule: segment '{}' interpolates T* logarithmically between {} and {}; "
                                "both must be > 0",
                                g.name, a.T_star, g.to.T_star));
            if (g.T_aux_interpolation == Interpolation::log && g.steps > 0 &&
                !(a.T_aux > 0 && g.to.T_aux > 0))
                throw InputError(
                    fmt::format("Schedule: segment '{}' interpolates T_aux logarithmically between {} and "
                                "{}; both must be > 0 (reach T_aux = 0 with 'linear')",
                                g.name, a.T_aux, g.to.T_aux));
            m_begin.push_back(s);
            s += g.steps;
            a = g.to;
        }
        m_total = s;
    }

    TemperaturePoint start() const { return m_start; }
    TemperaturePoint end() const { return m_segments.empty() ? m_start : m_segments.back().to; }
    long total_steps() const { return m_total; }
    const std::vector<ScheduleSegment>& segments() const { return m_segments; }

    /// Index of the segment that contains `step` (the last one with begin <= step < end);
    /// segments().size() at or after the end.
    std::size_t segment_at(long step) const {
        for (std::size_t k = 0; k < m_segments.size(); ++k)
            if (step < m_begin[k] + m_segments[k].steps) return k;
        return m_segments.size();
    }

    /// The set-point at `step`.
    TemperaturePoint value(long step) const {
        if (step >= m_total) return end();
        if (step <= 0 && (m_segments.empty() || m_segments[0].steps > 0)) return m_start;
        const std::size_t k = segment_at(step);
        const ScheduleSegment& g = m_segments[k];
        const TemperaturePoint a = k == 0 ? m_start : m_segments[k - 1].to;
        const double t = static_cast<double>(step - m_begin[k]) / static_cast<double>(g.steps);
        return {interpolate(a.T_star, g.to.T_star, t, g.T_star_interpolation),
                interpolate(a.T_aux, g.to.T_aux, t, g.T_aux_interpolation)};
    }

    static double interpolate(double a, double b, double t, Interpolation how) {
        if (t <= 0) return a;
        if (t >= 1) return b;
        if (how == Interpolation::linear) return a + t * (b - a);
        return a * std::exp(t * std::log(b / a));
    }

private:
    static void check_point(const TemperaturePoint& p, const std::string& where) {
        if (!(p.T_star > 0) || !std::isfinite(p.T_star))
            throw InputError(fmt::format("Schedule: T* of {} must be in (0, inf), got {}", where, p.T_star));
        if (!(p.T_aux >= 0) || !std::isfinite(p.T_aux))
            throw InputError(
                fmt::format("Schedule: T_aux of {} must be in [0, inf), got {}", where, p.T_aux));
    }

    TemperaturePoint m_start;
    std::vector<ScheduleSegment> m_segments;
    std::vector<long> m_begin;
    long m_total = 0;
};

}  // namespace edwards
