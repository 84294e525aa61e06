// Annealing schedules: interpolation in each coordinate, exact waypoints, jumps, validation, branching.
#include <catch2/catch.hpp>
#include <cmath>

#include "edwards/sampler/Schedule.hpp"
#include "edwards/sampler/ScheduleTree.hpp"

using namespace edwards;

TEST_CASE("Schedule: linear and logarithmic interpolation, waypoints exact") {
    const Schedule s({3.4e-2, 3e-8},
                     {{"equilibrate", 100, {3.4e-2, 3e-8}, Interpolation::log, Interpolation::log},
                      {"anneal", 100, {3.4e-4, 3e-10}, Interpolation::log, Interpolation::linear}});
    CHECK(s.total_steps() == 200);
    CHECK(s.value(0).T_star == 3.4e-2);
    CHECK(s.value(50).T_aux == 3e-8);
    CHECK(s.value(100).T_star == Approx(3.4e-2).epsilon(1e-14));
    // Half way through the log leg of T*: the geometric mean; T_aux linear: the arithmetic mean.
    CHECK(s.value(150).T_star == Approx(3.4e-3).epsilon(1e-12));
    CHECK(s.value(150).T_aux == Approx(0.5 * (3e-8 + 3e-10)).epsilon(1e-12));
    CHECK(s.value(200).T_star == 3.4e-4);  // exactly the waypoint
    CHECK(s.value(200).T_aux == 3e-10);
    CHECK(s.value(10'000).T_aux == 3e-10);  // clamped after the end
    CHECK(s.segment_at(0) == 0);
    CHECK(s.segment_at(99) == 0);
    CHECK(s.segment_at(100) == 1);
    CHECK(s.segment_at(200) == 2);
}

TEST_CASE("Schedule: T_aux reaches 0 linearly; zero-length segments are jumps") {
    const Schedule s({1e-3, 1e-9}, {{"jump", 0, {2e-3, 1e-9}, Interpolation::log, Interpolation::log},
                                    {"quench", 10, {2e-3, 0.0}, Interpolation::log, Interpolation::linear}});
    CHECK(s.value(0).T_star == 2e-3);
    CHECK(s.value(5).T_aux == Approx(0.5e-9));
    CHECK(s.value(10).T_aux == 0.0);
    CHECK(s.end().T_aux == 0.0);
}

TEST_CASE("Schedule: invalid paths are refused with the segment named") {
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(Schedule({1, 1e-9}, {{"cool", 10, {1, 0.0}, Interpolation::log, Interpolation::log}}),
                      Contains("cool") && Contains("linear"));
    CHECK_THROWS_AS(Schedule({0.0, 1e-9}, {}), InputError);
    CHECK_THROWS_AS(Schedule({1, -1e-9}, {}), InputError);
    CHECK_THROWS_WITH(Schedule({1, 1}, {{"back", -1, {1, 1}}}), Contains("back"));
}

TEST_CASE("ScheduleTree: branches start at the trunk's end") {
    const Schedule trunk({3.4e-2, 3e-8}, {{"anneal", 10, {3.4e-4, 3e-10}}});
    ScheduleTree tree(trunk, {{"path1", Schedule(trunk.end(), {{"c", 5, {2.8e-5, 3e-14}}}), true}});
    CHECK(tree.branches.size() == 1);
    const Schedule p2 = tree.branch_path({{"c", 5, {3.4e-6, 3e-14}}});
    CHECK(p2.start().T_star == 3.4e-4);
    CHECK_THROWS_AS(ScheduleTree(trunk, {{"bad", Schedule({1.0, 1.0}, {}), true}}), InputError);
}
