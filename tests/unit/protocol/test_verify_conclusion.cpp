// The verification's conclusion on counted or sampled states (VerifySummary::conclude_states): the
// comparison of X_E with T_eff, or why there is none, and the caveats only where an X_E is given.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "edwards/protocol/VerifySummary.hpp"

using namespace edwards;

namespace {

/// A summary whose quenched flat X_E is 2.0 +- 0.2 (with the bootstrap replicates given), diagnostics passed.
VerifySummary with_estimate(std::size_t failed_replicates = 0) {
    VerifySummary s;
    s.measure = "exchange";
    s.target = "quenched";
    s.diagnostics_pass = true;
    CompactivityEstimate raw;
    raw.target = "quenched";
    raw.measure = "raw";
    raw.X = 5.0, raw.X_err = 0.1, raw.outcome = "found";
    CompactivityEstimate flat = raw;
    flat.measure = "flat";
    flat.X = 2.0, flat.X_err = 0.2;
    flat.replicates = 200, flat.failed_replicates = failed_replicates;
    s.estimates = {raw, flat};
    return s;
}

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

TEST_CASE("conclude_states: X_E / T_eff from the target's flat estimate, its error in quadrature") {
    VerifySummary s = with_estimate();
    s.conclude_states(1.0, 0.1);
    CHECK(s.comparison.ratio == Approx(2.0));
    CHECK(s.comparison.ratio_err == Approx(2.0 * std::hypot(0.1, 0.1)));
    CHECK(s.comparison.sigma == Approx(1.0 / std::hypot(0.2, 0.1)));
    CHECK(s.comparison.verdict == fmt::format("X_E and T_eff differ by {:.1f} sigma: X_E / T_eff = 2 +- 0.28",
                                              1.0 / std::hypot(0.2, 0.1)));
}

TEST_CASE("conclude_states: an unmet exchange target ends the verdict where an X_E is given, and only there") {
    const std::string caveat = "the exchange's target was not met in its budget of 600 rounds (exchange.target)";
    VerifySummary s = with_estimate();
    s.caveats.push_back(caveat);
    s.conclude_states(1.0, 0.1);
    CHECK(std::isfinite(s.comparison.ratio));
    CHECK(ends_with(s.comparison.verdict, "; " + caveat));
    // Diagnostics failed: no X_E, and the verdict says why, not the caveat.
    VerifySummary failed = with_estimate();
    failed.caveats.push_back(caveat);
    failed.diagnostics_pass = false;
    failed.diagnostics = "not equilibrated";
    failed.conclude_states(1.0, 0.1);
    CHECK(std::isnan(failed.comparison.ratio));
    CHECK(failed.comparison.verdict == "no X_E: the exchange's diagnostics fail: not equilibrated");
    // No root for the target: its outcome is the verdict.
    VerifySummary below = with_estimate();
    below.caveats.push_back(caveat);
    below.estimates[1].outcome = "target below the range";
    below.conclude_states(1.0, 0.1);
    CHECK(below.comparison.verdict == "no X_E: target below the range");
    // A root without an error is not an X_E.
    VerifySummary no_err = with_estimate();
    no_err.caveats.push_back(caveat);
    no_err.estimates[1].X_err = NAN;
    no_err.conclude_states(1.0, 0.1);
    CHECK(std::isnan(no_err.comparison.ratio));
    CHECK(no_err.comparison.verdict == "no X_E: X_E = 2 G d^3 has no error (0 of 200 bootstrap replicates without a root)");
    // No flat estimate for the scene's target.
    VerifySummary other = with_estimate();
    other.caveats.push_back(caveat);
    other.target = "sheared";
    other.conclude_states(1.0, 0.1);
    CHECK(other.comparison.verdict == "no X_E: no estimate for the target");
}

TEST_CASE("conclude_states: bootstrap replicates without a root are a caveat above 5% of them") {
    VerifySummary ten = with_estimate(10);  // 5%: not yet
    ten.conclude_states(1.0, 0.1);
    CHECK(ten.caveats.empty());
    VerifySummary eleven = with_estimate(11);
    eleven.conclude_states(1.0, 0.1);
    REQUIRE(eleven.caveats.size() == 1);
    CHECK(ends_with(eleven.comparison.verdict,
                    "; 11 of 200 bootstrap replicates had no root in range, so the error is understated"));
}
