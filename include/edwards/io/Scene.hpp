// Scene files: typed, range-checked access to a TOML scene, the only place that sees TOML.
#pragma once
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace edwards {

/// Allowed interval for a floating-point key. Each bound is open or closed.
/// A closed infinite bound admits that infinity (`(0, inf]` accepts inf);
/// otherwise non-finite values are refused. NaN is always refused.
struct Range {
    static constexpr double inf = std::numeric_limits<double>::infinity();

    double lower = -inf;
    double upper = inf;
    bool lower_closed = false;
    bool upper_closed = false;

    /// (-inf, inf): any finite value.
    static constexpr Range any() { return {-inf, inf, false, false}; }
    /// (0, inf)
    static constexpr Range positive() { return {0.0, inf, false, false}; }
    /// [0, inf)
    static constexpr Range non_negative() { return {0.0, inf, true, false}; }
    /// [a, b]
    static constexpr Range closed(double a, double b) { return {a, b, true, true}; }
    /// (a, b)
    static constexpr Range open(double a, double b) { return {a, b, false, false}; }
    /// (a, b]
    static constexpr Range left_open(double a, double b) { return {a, b, false, true}; }
    /// [a, b)
    static constexpr Range right_open(double a, double b) { return {a, b, true, false}; }
    /// (a, inf)
    static constexpr Range above(double a) { return {a, inf, false, false}; }
    /// [a, inf)
    static constexpr Range at_least(double a) { return {a, inf, true, false}; }
    /// (-inf, b)
    static constexpr Range below(double b) { return {-inf, b, false, false}; }
    /// (-inf, b]
    static constexpr Range at_most(double b) { return {-inf, b, false, true}; }

    /// True if x lies in the interval (NaN never does).
    bool contains(double x) const;
    /// Interval notation, e.g. "(0, inf)", "[1, 100]", "(0, 1e4]".
    std::string to_string() const;
};

/// Allowed closed interval [lower, upper] for an integer key. The int64
/// extremes print as infinities: IntRange::at_least(1) prints "[1, inf)".
struct IntRange {
    std::int64_t lower = std::numeric_limits<std::int64_t>::min();
    std::int64_t upper = std::numeric_limits<std::int64_t>::max();

    /// Any integer.
    static constexpr IntRange any() { return {}; }
    /// [1, inf)
    static constexpr IntRange positive() { return {1, std::numeric_limits<std::int64_t>::max()}; }
    /// [0, inf)
    static constexpr IntRange non_negative() {
        return {0, std::numeric_limits<std::int64_t>::max()};
    }
    /// [a, inf)
    static constexpr IntRange at_least(std::int64_t a) {
        return {a, std::numeric_limits<std::int64_t>::max()};
    }
    /// [a, b]
    static constexpr IntRange between(std::int64_t a, std::int64_t b) { return {a, b}; }

    bool contains(std::int64_t x) const { return x >= lower && x <= upper; }
    /// Interval notation, e.g. "[1, inf)", "[0, 100]".
    std::string to_string() const;
};

/// A scene file. Protocol code declares every key it reads through a typed
/// getter (type, default, allowed range); a bad value throws InputError at once,
/// naming the source, the key and the allowed range:
///   scene file 'protocols/prepare.toml': key 'prepare.pressures_MPa' must be in (0, 1e4], got -1
/// Keys are dotted paths into nested tables ("prepare.N" is key N of [prepare]).
///
/// Intended order of use, so that every input error surfaces before any
/// computation starts:
///   auto scene = Scene::from_file(path);
///   for (auto& s : cli_sets) scene.set_override(s);
///   Config cfg = read_config(scene);   // all get_* calls
///   scene.finish();                    // unknown / misspelt keys
///   ... run; write scene.resolved() into summary.json
///
/// Getters are not const: each records the key as declared, with the value used.
/// Declaring the same key twice is allowed (the last declaration is recorded).
/// Defaults are checked against the range too; a default outside its own range
/// is a programming error (std::logic_error), as is an ill-formed key path.
class Scene {
public:
    /// Reads and parses a TOML file. InputError if the file cannot be read or
    /// has a syntax error (message names the file, line and column).
    static Scene from_file(const std::filesystem::path& path);
    /// Parses TOML text; source_name stands in for the file name in messages.
    static Scene from_string(std::string_view toml, std::string source_name);

    Scene(const Scene& other);
    Scene(Scene&& other) noexcept;
    Scene& operator=(const Scene& other);
    Scene& operator=(Scene&& other) noexcept;
    ~Scene();

    /// Applies one command-line `--set key=value`. The key is a dotted path of
    /// bare TOML keys; the value is parsed as a TOML value (`200`, `[1e-5, 2e-5]`,
    /// `"x"`, `true`), and text that is not a TOML value is taken as a string
    /// (`--set shear.mode=steady`). The override replaces the file's value and
    /// creates missing tables. Overrides of keys no getter declares are reported
    /// by finish() like unknown keys. InputError for a malformed assignment;
    /// std::logic_error if the key was already read by a getter.
    void set_override(std::string_view assignment);

    /// Floating-point key. TOML integers are accepted and converted.
    double get_double(const std::string& key, std::optional<double> def,
                      Range range = Range::any());
    /// Integer key. TOML floats are refused, even integral ones (2.0).
    std::int64_t get_int(const std::string& key, std::optional<std::int64_t> def,
                         IntRange range = IntRange::any());
    bool get_bool(const std::string& key, std::optional<bool> def);
    /// String key; if `allowed` is not empty the value must be one of them.
    std::string get_string(const std::string& key, std::optional<std::string> def,
                           const std::vector<std::string>& allowed = {});
    /// Array of numbers, each in `range`, with at least min_size elements.
    std::vector<double> get_double_list(const std::string& key,
                                        std::optional<std::vector<double>> def,
                                        Range range = Range::any(), std::size_t min_size = 1);
    /// Array of integers, each in `range`, with at least min_size elements.
    std::vector<std::int64_t> get_int_list(const std::string& key,
                                           std::optional<std::vector<std::int64_t>> def,
                                           IntRange range = IntRange::any(),
                                           std::size_t min_size = 1);

    /// True if the key (a value or a table) is present in the file or overrides.
    /// Does not declare a value key; it does mark a table as known, so an empty
    /// table that is only tested with has() is not reported by finish().
    bool has(const std::string& key) const;

    /// Names of the sub-tables directly under table `prefix` ("" for the top
    /// level), in file order; tables created only by overrides come last, in
    /// alphabetical order. Empty if `prefix` is absent; InputError if `prefix`
    /// is not a table. Only sub-tables are listed, not value keys.
    std::vector<std::string> table_keys(const std::string& prefix) const;

    /// Throws InputError listing, one per line, every key present in the file or
    /// the overrides that no getter declared, with its line (or "set on the
    /// command line"), a did-you-mean suggestion and the known keys of its table.
    void finish() const;

    /// Every declared key with the value used (file, override or default),
    /// nested by dotted path. Infinite doubles (allowed only by a closed
    /// infinite bound) are written as the strings "inf" / "-inf".
    nlohmann::json resolved() const;

    /// Marks a key already read by a getter as one that cannot change any result (a thread
    /// count, a checkpoint interval): it stays in resolved() but not in results_fingerprint().
    /// std::logic_error if the key was not declared.
    void mark_execution_only(const std::string& key);
    /// resolved() without the execution-only keys: what a resumed run must match.
    nlohmann::json results_fingerprint() const;
    /// The execution-only keys (dotted, sorted), as summary.json records them ("execution_only_keys"), so
    /// that a later run can compare its scene with this one's results fingerprint.
    std::vector<std::string> execution_only_keys() const;

    /// The file name (or the source_name given to from_string).
    const std::string& source() const;

private:
    struct Impl;
    explicit Scene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

}  // namespace edwards
