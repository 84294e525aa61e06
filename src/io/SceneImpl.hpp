// Internal to the Scene*.cpp files: the parsed scene's state (Scene::Impl) and its message text helpers.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"

namespace edwards::scene_io {

// ------------------------------------------------------------------ text (SceneText.cpp)

/// Shortest round-trip text of a double, in exponent form when that is clearly
/// shorter: 1e4 -> "1e4", 0.001 -> "0.001", 1e-5 -> "1e-5", -1 -> "-1".
std::string format_number(double x);

/// s in double quotes, '"', '\\' and control characters escaped, cut after 60 characters.
std::string quote(std::string_view s);

/// The items with `sep` between them.
std::string join(const std::vector<std::string>& items, std::string_view sep);

/// s with ASCII letters in lower case.
std::string lower_case(std::string s);

/// The closest candidate to `word` (case-insensitive edit distance), if close
/// enough to be a plausible typo: about one edit per three characters of the
/// last dotted segment, between 1 and 3.
std::optional<std::string> closest(const std::string& word,
                                   const std::vector<std::string>& candidates);

/// Splits "a.b.c" into segments; nullopt if a segment is empty or not a bare TOML key.
std::optional<std::vector<std::string>> split_key(std::string_view key);

/// split_key() of a key given by protocol code: std::logic_error if ill-formed.
std::vector<std::string> key_path(const std::string& key);

/// Parent table of a dotted key ("" for a top-level key).
std::string parent_of(const std::string& key);

/// s without leading and trailing white space.
std::string_view trim(std::string_view s);

/// What a node holds, for "got ..." in messages: `integer 5`, `float 2.0`,
/// `string "abc"`, `array [ 1, 2 ]`, `table`.
std::string describe(const toml::node& n);

/// x for resolved(): a JSON number, or the string "inf" / "-inf".
nlohmann::json json_number(double x);

}  // namespace edwards::scene_io

namespace edwards {

// ------------------------------------------------------------------ Scene::Impl

struct Scene::Impl {
    std::string source;
    toml::table root;
    std::set<std::string> overridden;                 ///< keys given to set_override
    std::map<std::string, nlohmann::json> declared;   ///< key -> value used
    std::set<std::string> requested;                  ///< keys asked for, even if refused
    std::set<std::string> execution_only;             ///< declared keys that cannot change results
    mutable std::set<std::string> visited_tables;     ///< tables seen by has()/table_keys()

    std::string prefix() const { return fmt::format("scene file '{}': ", source); }

    [[noreturn]] void fail(const std::string& what) const { throw InputError(prefix() + what); }

    /// True if the key, or a table containing it, was set by an override.
    bool is_overridden(const std::string& key) const {
        for (const auto& o : overridden)
            if (key == o || key.starts_with(o + ".")) return true;
        return false;
    }

    /// "key 'a.b'" plus where the value came from when it was not the file.
    std::string key_ref(const std::string& key) const {
        return fmt::format("key '{}'{}", key,
                           is_overridden(key) ? " (set on the command line)" : "");
    }

    /// The node at `key`, or nullptr if absent. InputError if a table on the
    /// way is something else.
    const toml::node* find(const std::string& key) const {
        const auto path = scene_io::key_path(key);
        const toml::table* table = &root;
        std::string walked;
        for (std::size_t i = 0; i < path.size(); ++i) {
            const toml::node* n = table->get(path[i]);
            if (!n) return nullptr;
            if (i + 1 == path.size()) return n;
            walked += (i ? "." : "") + path[i];
            if (!n->is_table())
                fail(fmt::format("{} must be a table (it should hold '{}'), got {}",
                                 key_ref(walked), key, scene_io::describe(*n)));
            table = n->as_table();
        }
        return nullptr;
    }

    [[noreturn]] void fail_type(const std::string& key, const std::string& expected,
                                const toml::node& n, const std::string& where = {}) const {
        fail(fmt::format("{} must be {}, got {}{}", key_ref(key), expected,
                         scene_io::describe(n), where));
    }

    // ---------------------------------------------------------- for the getters (Scene.cpp)

    /// find() for a getter: the key counts as asked for even if it is then refused,
    /// so finish() does not also call it unknown.
    const toml::node* lookup(const std::string& key);

    [[noreturn]] void fail_missing(const std::string& key, const std::string& expected) const;

    /// Records a declaration; a key that is both a value and a table is a bug.
    void declare(const std::string& key, nlohmann::json value);

    double number(const std::string& key, const toml::node& n, const std::string& expected,
                  const std::string& where = {}) const;

    std::int64_t integer(const std::string& key, const toml::node& n, const std::string& expected,
                         const std::string& where = {}) const;

    /// An array key of at least min_size elements, each converted by `convert`
    /// and accepted by `check`; declared with the values used.
    template <class T, class Convert, class Check>
    std::vector<T> list(const std::string& key, const std::optional<std::vector<T>>& def,
                        std::size_t min_size, const std::string& element_kind,
                        const std::string& range_text, Convert convert, Check check);

    static std::string to_text(double v);
    static std::string to_text(std::int64_t v);
    static nlohmann::json to_json(double v);
    static nlohmann::json to_json(std::int64_t v);

    // ---------------------------------------------------------- for finish() (SceneKeys.cpp)

    /// Every key in `table` that finish() should account for: values, arrays,
    /// and empty tables (a non-empty table is accounted for by its contents).
    void collect_leaves(const toml::table& table, const std::string& prefix_key,
                        std::vector<std::pair<std::string, const toml::node*>>& out) const;

    /// Names one level below `table` ("" = top level) that getters asked for.
    std::vector<std::string> known_children(const std::string& table) const;

    /// True if an empty table `key` is used: a requested key or a visited table
    /// lies in or under it.
    bool table_known(const std::string& key) const;
};

}  // namespace edwards
