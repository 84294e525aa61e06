// Unit tests for Scene: typed getters, ranges, overrides, unknown keys, resolved().
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"

using edwards::InputError;
using edwards::IntRange;
using edwards::Range;
using edwards::Scene;
using Catch::Matchers::Contains;

namespace {

constexpr const char* k_file = "protocols/prepare.toml";

Scene scene(const std::string& text) { return Scene::from_string(text, k_file); }

/// The message of the InputError thrown by f (fails the test if none is thrown).
template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    FAIL("no InputError thrown");
    return {};
}

/// Checks the message names the file, the key and (if given) the range text.
void check_message(const std::string& msg, const std::string& key, const std::string& range = {}) {
    INFO(msg);
    CHECK_THAT(msg, Contains(std::string("'") + k_file + "'"));
    CHECK_THAT(msg, Contains(key));
    if (!range.empty()) CHECK_THAT(msg, Contains(range));
}

}  // namespace

TEST_CASE("Range and IntRange print in interval notation") {
    CHECK(Range::positive().to_string() == "(0, inf)");
    CHECK(Range::non_negative().to_string() == "[0, inf)");
    CHECK(Range::closed(1, 100).to_string() == "[1, 100]");
    CHECK(Range::left_open(0, 1e4).to_string() == "(0, 1e4]");
    CHECK(Range::right_open(-0.5, 0.5).to_string() == "[-0.5, 0.5)");
    CHECK(Range::any().to_string() == "(-inf, inf)");
    CHECK(Range::above(1e-5).to_string() == "(1e-5, inf)");
    CHECK(Range::at_most(0.001).to_string() == "(-inf, 0.001]");
    CHECK(IntRange::positive().to_string() == "[1, inf)");
    CHECK(IntRange::between(0, 100).to_string() == "[0, 100]");
    CHECK(IntRange::any().to_string() == "(-inf, inf)");
}

TEST_CASE("Range::contains respects open and closed bounds and infinities") {
    CHECK_FALSE(Range::positive().contains(0.0));
    CHECK(Range::non_negative().contains(0.0));
    CHECK(Range::closed(1, 2).contains(2.0));
    CHECK_FALSE(Range::right_open(1, 2).contains(2.0));
    CHECK_FALSE(Range::any().contains(INFINITY));
    CHECK_FALSE(Range::any().contains(NAN));
    const Range with_inf{0.0, Range::inf, false, true};
    CHECK(with_inf.contains(INFINITY));
    CHECK_FALSE(with_inf.contains(NAN));
    CHECK_FALSE(with_inf.contains(-INFINITY));
}

TEST_CASE("getters read typed values") {
    auto s = scene(R"(
name = "run1"
[prepare]
N = 200
phi = 0.64
E = 10          # an integer for a double key is accepted
frictional = true
pressures_MPa = [1, 2.5, 1e3]
seeds = [1, 2, 3]
)");
    CHECK(s.get_string("name", std::nullopt) == "run1");
    CHECK(s.get_int("prepare.N", std::nullopt, IntRange::positive()) == 200);
    CHECK(s.get_double("prepare.phi", std::nullopt, Range::open(0, 1)) == Approx(0.64));
    CHECK(s.get_double("prepare.E", std::nullopt, Range::positive()) == Approx(10.0));
    CHECK(s.get_bool("prepare.frictional", std::nullopt));
    const auto p = s.get_double_list("prepare.pressures_MPa", std::nullopt, Range::left_open(0, 1e4));
    REQUIRE(p.size() == 3);
    CHECK(p[1] == Approx(2.5));
    CHECK(p[2] == Approx(1e3));
    CHECK(s.get_int_list("prepare.seeds", std::nullopt, IntRange::non_negative()) ==
          std::vector<std::int64_t>{1, 2, 3});
    CHECK_NOTHROW(s.finish());
    CHECK(s.source() == k_file);
}

TEST_CASE("out of range at each bound, open and closed") {
    auto s = scene("[prepare]\nx = 0\ny = 1\nz = -1\nn = 0\nm = 101\n");
    check_message(error_of([&] { s.get_double("prepare.x", std::nullopt, Range::positive()); }),
                  "'prepare.x'", "(0, inf)");
    CHECK_NOTHROW(s.get_double("prepare.x", std::nullopt, Range::non_negative()));
    check_message(error_of([&] { s.get_double("prepare.y", std::nullopt, Range::open(0, 1)); }),
                  "'prepare.y'", "(0, 1)");
    CHECK_NOTHROW(s.get_double("prepare.y", std::nullopt, Range::left_open(0, 1)));
    check_message(error_of([&] { s.get_double("prepare.y", std::nullopt, Range::closed(2, 3)); }),
                  "'prepare.y'", "[2, 3]");
    const auto msg = error_of(
        [&] { s.get_double("prepare.z", std::nullopt, Range::left_open(0, 1e4)); });
    CHECK(msg == "scene file 'protocols/prepare.toml': key 'prepare.z' must be in (0, 1e4], got -1");
    check_message(error_of([&] { s.get_int("prepare.n", std::nullopt, IntRange::positive()); }),
                  "'prepare.n'", "[1, inf)");
    check_message(error_of([&] { s.get_int("prepare.m", std::nullopt, IntRange::between(0, 100)); }),
                  "'prepare.m'", "[0, 100]");
    CHECK(s.get_int("prepare.m", std::nullopt, IntRange::between(0, 101)) == 101);
}

TEST_CASE("non-finite doubles are refused unless the range admits infinity") {
    auto s = scene("a = inf\nb = nan\nc = -inf\n");
    check_message(error_of([&] { s.get_double("a", std::nullopt, Range::positive()); }), "'a'",
                  "(0, inf)");
    check_message(error_of([&] { s.get_double("b", std::nullopt, Range::any()); }), "'b'",
                  "(-inf, inf)");
    check_message(error_of([&] { s.get_double("c", std::nullopt, Range::any()); }), "'c'",
                  "(-inf, inf)");
    const Range with_inf{0.0, Range::inf, false, true};
    CHECK(std::isinf(s.get_double("a", std::nullopt, with_inf)));
    check_message(error_of([&] { s.get_double("b", std::nullopt, with_inf); }), "'b'", "(0, inf]");
    CHECK(s.resolved()["a"] == "inf");
}

TEST_CASE("wrong types name the expected type and what was found") {
    auto s = scene("[prepare]\nN = 2.0\nphi = \"dense\"\nflag = 1\nmode = 3\nlist = 5\n");
    auto msg = error_of([&] { s.get_int("prepare.N", std::nullopt, IntRange::positive()); });
    check_message(msg, "'prepare.N'", "[1, inf)");
    CHECK_THAT(msg, Contains("an integer") && Contains("float 2.0"));
    msg = error_of([&] { s.get_double("prepare.phi", std::nullopt, Range::open(0, 1)); });
    check_message(msg, "'prepare.phi'", "(0, 1)");
    CHECK_THAT(msg, Contains("a number") && Contains("string \"dense\""));
    msg = error_of([&] { s.get_bool("prepare.flag", std::nullopt); });
    check_message(msg, "'prepare.flag'", "true or false");
    CHECK_THAT(msg, Contains("integer 1"));
    msg = error_of([&] { s.get_string("prepare.mode", std::nullopt, {"steady", "oscillatory"}); });
    check_message(msg, "'prepare.mode'", "\"steady\", \"oscillatory\"");
    CHECK_THAT(msg, Contains("integer 3"));
    msg = error_of([&] { s.get_double_list("prepare.list", std::nullopt, Range::positive()); });
    check_message(msg, "'prepare.list'", "(0, inf)");
    CHECK_THAT(msg, Contains("list") && Contains("integer 5"));
}

TEST_CASE("a key under something that is not a table is a type error") {
    auto s = scene("prepare = 3\n");
    const auto msg = error_of([&] { s.get_int("prepare.N", 10, IntRange::positive()); });
    check_message(msg, "'prepare'");
    CHECK_THAT(msg, Contains("must be a table") && Contains("integer 3"));
}

TEST_CASE("strings can be restricted to a set of choices") {
    auto s = scene("[shear]\nmode = \"stedy\"\n");
    const auto msg =
        error_of([&] { s.get_string("shear.mode", std::nullopt, {"steady", "oscillatory"}); });
    check_message(msg, "'shear.mode'", "\"steady\", \"oscillatory\"");
    CHECK_THAT(msg, Contains("did you mean \"steady\"?"));
}

TEST_CASE("missing required keys") {
    auto s = scene("[prepare]\n");
    auto msg = error_of([&] { s.get_double("prepare.phi", std::nullopt, Range::open(0, 1)); });
    check_message(msg, "'prepare.phi'", "(0, 1)");
    CHECK_THAT(msg, Contains("is required"));
    msg = error_of([&] { s.get_int_list("other.seeds", std::nullopt, IntRange::positive()); });
    check_message(msg, "'other.seeds'", "[1, inf)");
    CHECK_THAT(msg, Contains("is required"));
}

TEST_CASE("defaults are used and appear in resolved()") {
    auto s = scene("[prepare]\nN = 50\n");
    CHECK(s.get_int("prepare.N", 200, IntRange::positive()) == 50);
    CHECK(s.get_double("prepare.phi", 0.64, Range::open(0, 1)) == Approx(0.64));
    CHECK(s.get_string("prepare.name", std::string("x")) == "x");
    CHECK_FALSE(s.get_bool("output.h5md", false));
    CHECK(s.get_double_list("shear.rates", std::vector<double>{1e-5, 2e-5}, Range::positive()) ==
          std::vector<double>{1e-5, 2e-5});
    s.finish();
    const auto j = s.resolved();
    CHECK(j["prepare"]["N"] == 50);
    CHECK(j["prepare"]["phi"].get<double>() == Approx(0.64));
    CHECK(j["prepare"]["name"] == "x");
    CHECK(j["output"]["h5md"] == false);
    CHECK(j["shear"]["rates"].size() == 2);
    CHECK(j["shear"]["rates"][1].get<double>() == Approx(2e-5));
}

TEST_CASE("execution-only keys stay in resolved() but leave the results fingerprint") {
    auto s = scene("[anneal]\nthreads = 2\nreplicas = 4\n");
    CHECK(s.get_int("anneal.threads", 0, IntRange::non_negative()) == 2);
    CHECK(s.get_int("anneal.replicas", 2, IntRange::positive()) == 4);
    CHECK_THROWS_AS(s.mark_execution_only("anneal.checkpoint_seconds"), std::logic_error);  // not read
    s.mark_execution_only("anneal.threads");
    CHECK(s.resolved()["anneal"]["threads"] == 2);
    const auto f = s.results_fingerprint();
    CHECK_FALSE(f["anneal"].contains("threads"));
    CHECK(f["anneal"]["replicas"] == 4);
}

TEST_CASE("a default outside its own range is a programming error") {
    auto s = scene("");
    CHECK_THROWS_AS(s.get_double("x", -1.0, Range::positive()), std::logic_error);
    CHECK_THROWS_AS(s.get_int("n", 0, IntRange::positive()), std::logic_error);
    CHECK_THROWS_AS(s.get_string("m", std::string("z"), {"a", "b"}), std::logic_error);
    CHECK_THROWS_AS(s.get_double_list("l", std::vector<double>{}, Range::any()), std::logic_error);
}

TEST_CASE("lists are validated elementwise and by size") {
    auto s = scene("a = [1.0, -1, 3]\nb = [1, 2.5]\nc = []\nd = [1, \"two\"]\ne = [1e300, inf]\n");
    auto msg = error_of([&] { s.get_double_list("a", std::nullopt, Range::left_open(0, 1e4)); });
    check_message(msg, "'a'", "(0, 1e4]");
    CHECK_THAT(msg, Contains("got -1 at index 1"));
    msg = error_of([&] { s.get_int_list("b", std::nullopt, IntRange::positive()); });
    check_message(msg, "'b'", "[1, inf)");
    CHECK_THAT(msg, Contains("float 2.5 at index 1"));
    msg = error_of([&] { s.get_double_list("c", std::nullopt, Range::positive()); });
    check_message(msg, "'c'", "(0, inf)");
    CHECK_THAT(msg, Contains("non-empty") && Contains("got 0 elements"));
    CHECK(s.get_double_list("c", std::nullopt, Range::positive(), 0).empty());
    msg = error_of([&] { s.get_double_list("b", std::nullopt, Range::positive(), 3); });
    CHECK_THAT(msg, Contains("at least 3") && Contains("got 2 elements"));
    msg = error_of([&] { s.get_double_list("d", std::nullopt, Range::positive()); });
    check_message(msg, "'d'", "(0, inf)");
    CHECK_THAT(msg, Contains("string \"two\" at index 1"));
    msg = error_of([&] { s.get_double_list("e", std::nullopt, Range::positive()); });
    check_message(msg, "'e'", "(0, inf)");
    CHECK_THAT(msg, Contains("got inf at index 1"));
}

TEST_CASE("unknown keys are reported by finish() with suggestions") {
    auto s = scene("[prepare]\nN = 10\npresure = 5\n[shear]\nseed = 3\n");
    s.get_int("prepare.N", std::nullopt, IntRange::positive());
    s.get_double("prepare.pressure", 1.0, Range::positive());
    s.get_int("prepare.seed", 1, IntRange::any());
    const auto msg = error_of([&] { s.finish(); });
    check_message(msg, "unknown key 'prepare.presure'");
    CHECK_THAT(msg, Contains("line 3"));
    CHECK_THAT(msg, Contains("did you mean 'prepare.pressure'?"));
    CHECK_THAT(msg, Contains("known keys in [prepare]: N, pressure, seed"));
    CHECK_THAT(msg, Contains("unknown key 'shear.seed'"));
    CHECK_THAT(msg, Contains("did you mean 'prepare.seed'?"));
}

TEST_CASE("did-you-mean handles swapped letters and stays quiet for unrelated keys") {
    auto s = scene("[shear]\nmdoe = 1\nzz = 2\n");
    s.get_int("shear.mode", 0, IntRange::any());
    s.get_int("shear.N", 0, IntRange::any());
    const auto msg = error_of([&] { s.finish(); });
    CHECK_THAT(msg, Contains("unknown key 'shear.mdoe' (line 2; did you mean 'shear.mode'?)"));
    CHECK_THAT(msg, Contains("unknown key 'shear.zz' (line 3);"));
}

TEST_CASE("unknown tables and keys in unread tables are reported") {
    auto s = scene("[prepar]\nN = 10\n[empty]\n");
    s.get_int("prepare.N", 5, IntRange::positive());
    const auto msg = error_of([&] { s.finish(); });
    check_message(msg, "unknown key 'prepar.N'");
    CHECK_THAT(msg, Contains("did you mean 'prepare.N'?"));
    CHECK_THAT(msg, Contains("known top-level keys: prepare"));
    CHECK_THAT(msg, Contains("unknown table [empty]"));
}

TEST_CASE("an empty table tested with has() is known") {
    auto s = scene("[output]\n");
    CHECK(s.has("output"));
    CHECK_FALSE(s.has("output.x"));
    CHECK_FALSE(s.has("missing"));
    CHECK_NOTHROW(s.finish());
}

TEST_CASE("TOML syntax errors name the file, line and column") {
    const auto msg = error_of([] { scene("[prepare]\nN = 10\nphi = \n"); });
    check_message(msg, "line 3");
    CHECK_THAT(msg, Contains("column"));
    CHECK_THAT(msg, Contains("syntax error"));
}

TEST_CASE("from_file reads a file and reports missing files") {
    const auto dir = std::filesystem::temp_directory_path() / "edwards_test_scene";
    std::filesystem::create_directories(dir);
    const auto path = dir / "scene.toml";
    {
        std::ofstream out(path);
        out << "[prepare]\nN = 7\n";
    }
    auto s = Scene::from_file(path);
    CHECK(s.source() == path.string());
    CHECK(s.get_int("prepare.N", std::nullopt, IntRange::positive()) == 7);

    const auto missing = dir / "nope.toml";
    auto msg = error_of([&] { Scene::from_file(missing); });
    CHECK_THAT(msg, Contains(missing.string()) && Contains("not found"));

    const auto bad = dir / "bad.toml";
    {
        std::ofstream out(bad);
        out << "a = 1\nb = [1,\n";
    }
    msg = error_of([&] { Scene::from_file(bad); });
    CHECK_THAT(msg, Contains(bad.string()) && Contains("line"));
    std::filesystem::remove_all(dir);
}

TEST_CASE("overrides replace file values and are typed as TOML") {
    auto s = scene("[prepare]\nN = 100\n[shear]\nrates = [1.0]\n");
    s.set_override("prepare.N=200");
    s.set_override("shear.rates=[1e-5,2e-5]");
    s.set_override("name=\"x y\"");
    s.set_override("shear.mode = steady");
    s.set_override("new.table.flag=true");
    CHECK(s.get_int("prepare.N", std::nullopt, IntRange::positive()) == 200);
    CHECK(s.get_double_list("shear.rates", std::nullopt, Range::positive()) ==
          std::vector<double>{1e-5, 2e-5});
    CHECK(s.get_string("name", std::nullopt) == "x y");
    CHECK(s.get_string("shear.mode", std::nullopt, {"steady"}) == "steady");
    CHECK(s.get_bool("new.table.flag", false));
    CHECK_NOTHROW(s.finish());
    CHECK(s.resolved()["prepare"]["N"] == 200);
}

TEST_CASE("an override with a table merges into the table: the file's other keys stay") {
    auto s = scene("[prepare]\nN = 100\nphi = 0.5\n[prepare.sub]\na = 1\nb = 2\n");
    s.set_override("prepare={N=3, sub={b=5}}");
    CHECK(s.get_int("prepare.N", std::nullopt, IntRange::positive()) == 3);
    CHECK(s.get_double("prepare.phi", std::nullopt, Range::positive()) == 0.5);  // kept, not reset
    CHECK(s.get_int("prepare.sub.a", std::nullopt, IntRange::positive()) == 1);
    CHECK(s.get_int("prepare.sub.b", std::nullopt, IntRange::positive()) == 5);
    CHECK_NOTHROW(s.finish());
    // A scalar over a table would drop every key of it: refused, naming the key and the ways to set it.
    auto t = scene("[prepare]\nN = 100\n");
    const auto msg = error_of([&] { t.set_override("prepare=3"); });
    check_message(msg, "bad override");
    CHECK_THAT(msg, Contains("'prepare' is a table") && Contains("prepare.name=value"));
}

TEST_CASE("bad overrides") {
    auto s = scene("[prepare]\nN = 100\n");
    for (const char* bad : {"prepare.N", "=5", "prepare..N=1", "prepare.N=", "a b=1",
                            "prepare.N.x=1"}) {
        const auto msg = error_of([&] { s.set_override(bad); });
        check_message(msg, "bad override");
        CHECK_THAT(msg, Contains(bad));
    }
}

TEST_CASE("overridden values are validated and named as such") {
    auto s = scene("[prepare]\nN = 100\n");
    s.set_override("prepare.N=-5");
    const auto msg = error_of([&] { s.get_int("prepare.N", std::nullopt, IntRange::positive()); });
    check_message(msg, "'prepare.N'", "[1, inf)");
    CHECK_THAT(msg, Contains("set on the command line") && Contains("got -5"));
}

TEST_CASE("overrides of undeclared keys are reported by finish()") {
    auto s = scene("[prepare]\nN = 100\n");
    s.set_override("prepare.n=3");
    s.get_int("prepare.N", std::nullopt, IntRange::positive());
    const auto msg = error_of([&] { s.finish(); });
    check_message(msg, "unknown key 'prepare.n'");
    CHECK_THAT(msg, Contains("set on the command line") && Contains("did you mean 'prepare.N'?"));
}

TEST_CASE("an override after the key was read is a programming error") {
    auto s = scene("[prepare]\nN = 100\n");
    s.get_int("prepare.N", std::nullopt, IntRange::positive());
    CHECK_THROWS_AS(s.set_override("prepare.N=3"), std::logic_error);
}

TEST_CASE("table_keys lists named stages in file order") {
    auto s = scene(R"(
[stages.compress]
rate = 1
[stages.anneal]
rate = 2
[stages.shear]
rate = 3
[stages]
note = "x"
)");
    s.set_override("stages.extra.rate=4");
    const auto names = s.table_keys("stages");
    CHECK(names == std::vector<std::string>{"compress", "anneal", "shear", "extra"});
    for (const auto& n : names) s.get_double("stages." + n + ".rate", std::nullopt, Range::positive());
    CHECK(s.table_keys("absent").empty());
    CHECK(s.table_keys("") == std::vector<std::string>{"stages"});
    const auto msg = error_of([&] { s.table_keys("stages.compress.rate"); });
    check_message(msg, "'stages.compress.rate'");
    const auto unknown = error_of([&] { s.finish(); });
    CHECK_THAT(unknown, Contains("unknown key 'stages.note'"));
}

TEST_CASE("copies are independent") {
    auto a = scene("x = 1\n");
    Scene b = a;
    b.set_override("x=2");
    CHECK(a.get_int("x", std::nullopt, IntRange::any()) == 1);
    CHECK(b.get_int("x", std::nullopt, IntRange::any()) == 2);
}
