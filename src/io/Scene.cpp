// Scene file parsing and validation on top of toml++; no other file includes toml++.
#include "edwards/io/Scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <tuple>
#include <utility>

#include <toml++/toml.h>

#include "edwards/core/Error.hpp"

namespace edwards {

namespace {

constexpr std::int64_t k_int_min = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t k_int_max = std::numeric_limits<std::int64_t>::max();

/// "1e+04" -> "1e4", "2.5e-05" -> "2.5e-5"; strings without an exponent unchanged.
std::string compact_exponent(const std::string& s) {
    const auto e = s.find('e');
    if (e == std::string::npos) return s;
    const int exponent = std::atoi(s.c_str() + e + 1);
    return fmt::format("{}e{}", s.substr(0, e), exponent);
}

/// Shortest round-trip text of a double, in exponent form when that is clearly
/// shorter: 1e4 -> "1e4", 0.001 -> "0.001", 1e-5 -> "1e-5", -1 -> "-1".
std::string format_number(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    const std::string plain = compact_exponent(fmt::format("{}", x));
    std::string sci = plain;
    for (int digits = 0; digits <= 17; ++digits) {
        const std::string s = fmt::format("{:.{}e}", x, digits);
        if (std::strtod(s.c_str(), nullptr) == x) {
            sci = compact_exponent(s);
            break;
        }
    }
    return sci.size() + 2 <= plain.size() ? sci : plain;
}

/// A float as TOML would write it: always with a '.' or exponent ("2.0", "1e4").
std::string format_float(double x) {
    std::string s = format_number(x);
    if (s.find_first_of(".eni") == std::string::npos) s += ".0";
    return s;
}

std::string quote(std::string_view s) {
    constexpr std::size_t max_chars = 60;
    std::string out = "\"";
    for (std::size_t i = 0; i < s.size() && i < max_chars; ++i) {
        const char c = s[i];
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (c == '\n') {
            out += "\\n";
        } else if (static_cast<unsigned char>(c) < 0x20) {
            out += fmt::format("\\u{:04x}", static_cast<int>(c));
        } else {
            out += c;
        }
    }
    if (s.size() > max_chars) out += "...";
    return out + "\"";
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i) {
        if (i) out += sep;
        out += items[i];
    }
    return out;
}

std::string lower_case(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// Optimal-string-alignment distance: insertions, deletions, substitutions and
/// swaps of adjacent characters each cost 1.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    }
    return d[n][m];
}

/// The closest candidate to `word` (case-insensitive edit distance), if close
/// enough to be a plausible typo: about one edit per three characters of the
/// last dotted segment, between 1 and 3.
std::optional<std::string> closest(const std::string& word,
                                   const std::vector<std::string>& candidates) {
    const std::string w = lower_case(word);
    const auto dot = w.rfind('.');
    const std::size_t leaf = dot == std::string::npos ? w.size() : w.size() - dot - 1;
    const std::size_t limit = std::clamp<std::size_t>(leaf / 3, 1, 3);
    std::optional<std::string> best;
    std::size_t best_distance = limit + 1;
    for (const auto& c : candidates) {
        const std::size_t d = edit_distance(w, lower_case(c));
        if (d < best_distance) {
            best_distance = d;
            best = c;
        }
    }
    return best;
}

bool is_bare_key_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

/// Splits "a.b.c" into segments; nullopt if a segment is empty or not a bare TOML key.
std::optional<std::vector<std::string>> split_key(std::string_view key) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t dot = key.find('.', start);
        const std::string_view part =
            key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
        if (part.empty() || !std::all_of(part.begin(), part.end(), is_bare_key_char))
            return std::nullopt;
        parts.emplace_back(part);
        if (dot == std::string_view::npos) break;
        start = dot + 1;
    }
    return parts;
}

std::vector<std::string> key_path(const std::string& key) {
    auto parts = split_key(key);
    if (!parts)
        throw std::logic_error(
            fmt::format("Scene: '{}' is not a dotted path of bare TOML keys", key));
    return *parts;
}

/// Parent table of a dotted key ("" for a top-level key).
std::string parent_of(const std::string& key) {
    const auto dot = key.rfind('.');
    return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

std::string_view trim(std::string_view s) {
    const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

/// What a node holds, for "got ..." in messages: `integer 5`, `float 2.0`,
/// `string "abc"`, `array [ 1, 2 ]`, `table`.
std::string describe(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::integer:
            return fmt::format("integer {}", n.as_integer()->get());
        case toml::node_type::floating_point:
            return "float " + format_float(n.as_floating_point()->get());
        case toml::node_type::boolean:
            return fmt::format("boolean {}", n.as_boolean()->get());
        case toml::node_type::string:
            return "string " + quote(n.as_string()->get());
        case toml::node_type::array: {
            std::ostringstream os;
            os << *n.as_array();
            std::string s = os.str();
            if (s.size() > 60) s = s.substr(0, 57) + "...";
            return "array " + s;
        }
        case toml::node_type::table:
            return "table";
        case toml::node_type::date:
        case toml::node_type::time:
        case toml::node_type::date_time:
            return "date/time";
        case toml::node_type::none:
            break;
    }
    return "nothing";
}

nlohmann::json json_number(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return x;
}

}  // namespace

// ---------------------------------------------------------------- Range

bool Range::contains(double x) const {
    if (std::isnan(x)) return false;
    const bool above = lower_closed ? x >= lower : x > lower;
    const bool below = upper_closed ? x <= upper : x < upper;
    return above && below;
}

std::string Range::to_string() const {
    return fmt::format("{}{}, {}{}", lower_closed ? '[' : '(', format_number(lower),
                       format_number(upper), upper_closed ? ']' : ')');
}

std::string IntRange::to_string() const {
    const std::string lo = lower == k_int_min ? "(-inf" : fmt::format("[{}", lower);
    const std::string hi = upper == k_int_max ? "inf)" : fmt::format("{}]", upper);
    return lo + ", " + hi;
}

// ---------------------------------------------------------------- Scene::Impl

struct Scene::Impl {
    std::string source;
    toml::table root;
    std::set<std::string> overridden;                 ///< keys given to set_override
    std::map<std::string, nlohmann::json> declared;   ///< key -> value used
    std::set<std::string> requested;                  ///< keys asked for, even if refused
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
        const auto path = key_path(key);
        const toml::table* table = &root;
        std::string walked;
        for (std::size_t i = 0; i < path.size(); ++i) {
            const toml::node* n = table->get(path[i]);
            if (!n) return nullptr;
            if (i + 1 == path.size()) return n;
            walked += (i ? "." : "") + path[i];
            if (!n->is_table())
                fail(fmt::format("{} must be a table (it should hold '{}'), got {}",
                                 key_ref(walked), key, describe(*n)));
            table = n->as_table();
        }
        return nullptr;
    }

    /// find() for a getter: the key counts as asked for even if it is then refused,
    /// so finish() does not also call it unknown.
    const toml::node* lookup(const std::string& key) {
        requested.insert(key);
        return find(key);
    }

    [[noreturn]] void fail_missing(const std::string& key, const std::string& expected) const {
        fail(fmt::format("key '{}' is required ({})", key, expected));
    }

    [[noreturn]] void fail_type(const std::string& key, const std::string& expected,
                                const toml::node& n, const std::string& where = {}) const {
        fail(fmt::format("{} must be {}, got {}{}", key_ref(key), expected, describe(n), where));
    }

    /// Records a declaration; a key that is both a value and a table is a bug.
    void declare(const std::string& key, nlohmann::json value) {
        for (const auto& [other, unused] : declared) {
            (void)unused;
            if (other.starts_with(key + ".") || key.starts_with(other + "."))
                throw std::logic_error(fmt::format(
                    "Scene: '{}' and '{}' cannot both be declared: one is inside the other",
                    key, other));
        }
        declared[key] = std::move(value);
    }

    double number(const std::string& key, const toml::node& n, const std::string& expected,
                  const std::string& where = {}) const {
        if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
        if (const auto* f = n.as_floating_point()) return f->get();
        fail_type(key, expected, n, where);
    }

    std::int64_t integer(const std::string& key, const toml::node& n, const std::string& expected,
                         const std::string& where = {}) const {
        if (const auto* i = n.as_integer()) return i->get();
        fail_type(key, expected, n, where);
    }

    template <class T, class Convert, class Check>
    std::vector<T> list(const std::string& key, const std::optional<std::vector<T>>& def,
                        std::size_t min_size, const std::string& element_kind,
                        const std::string& range_text, Convert convert, Check check) {
        const std::string size_text =
            min_size == 0   ? "a list of"
            : min_size == 1 ? "a non-empty list of"
                            : fmt::format("a list of at least {}", min_size);
        const std::string expected = fmt::format("{} {} in {}", size_text, element_kind, range_text);
        const toml::node* n = lookup(key);
        std::vector<T> values;
        if (!n) {
            if (!def) fail_missing(key, expected);
            values = *def;
            if (values.size() < min_size)
                throw std::logic_error(fmt::format("Scene: default of '{}' is not {}", key, expected));
            for (const T& v : values)
                if (!check(v))
                    throw std::logic_error(
                        fmt::format("Scene: default of '{}' is not {}", key, expected));
        } else {
            const auto* array = n->as_array();
            if (!array) fail_type(key, expected, *n);
            if (array->size() < min_size)
                fail(fmt::format("{} must be {}, got {} element{}", key_ref(key), expected,
                                 array->size(), array->size() == 1 ? "" : "s"));
            for (std::size_t i = 0; i < array->size(); ++i) {
                const std::string where = fmt::format(" at index {}", i);
                const T v = convert(key, *array->get(i), expected, where);
                if (!check(v))
                    fail(fmt::format("{} must be in {}, got {}{}", key_ref(key), range_text,
                                     to_text(v), where));
                values.push_back(v);
            }
        }
        nlohmann::json j = nlohmann::json::array();
        for (const T& v : values) j.push_back(to_json(v));
        declare(key, std::move(j));
        return values;
    }

    static std::string to_text(double v) { return format_number(v); }
    static std::string to_text(std::int64_t v) { return fmt::format("{}", v); }
    static nlohmann::json to_json(double v) { return json_number(v); }
    static nlohmann::json to_json(std::int64_t v) { return v; }

    /// Every key in `table` that finish() should account for: values, arrays,
    /// and empty tables (a non-empty table is accounted for by its contents).
    void collect_leaves(const toml::table& table, const std::string& prefix_key,
                        std::vector<std::pair<std::string, const toml::node*>>& out) const {
        for (const auto& [k, node] : table) {
            const std::string key =
                prefix_key.empty() ? std::string(k.str()) : prefix_key + "." + std::string(k.str());
            if (const auto* sub = node.as_table(); sub && !sub->empty())
                collect_leaves(*sub, key, out);
            else
                out.emplace_back(key, &node);
        }
    }

    /// Names one level below `table` ("" = top level) that getters asked for.
    std::vector<std::string> known_children(const std::string& table) const {
        std::set<std::string> names;
        const std::string start = table.empty() ? std::string() : table + ".";
        for (const auto& key : requested) {
            if (!key.starts_with(start)) continue;
            const std::string rest = key.substr(start.size());
            names.insert(rest.substr(0, rest.find('.')));
        }
        return {names.begin(), names.end()};
    }

    /// True if an empty table `key` is used: a requested key or a visited table
    /// lies in or under it.
    bool table_known(const std::string& key) const {
        if (visited_tables.count(key)) return true;
        const std::string start = key + ".";
        for (const auto& d : requested)
            if (d.starts_with(start)) return true;
        for (const auto& v : visited_tables)
            if (v.starts_with(start)) return true;
        return false;
    }
};

// ---------------------------------------------------------------- Scene

Scene::Scene(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
Scene::Scene(const Scene& other) : m_impl(std::make_unique<Impl>(*other.m_impl)) {}
Scene::Scene(Scene&& other) noexcept = default;
Scene& Scene::operator=(const Scene& other) {
    if (this != &other) m_impl = std::make_unique<Impl>(*other.m_impl);
    return *this;
}
Scene& Scene::operator=(Scene&& other) noexcept = default;
Scene::~Scene() = default;

Scene Scene::from_file(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw InputError(fmt::format("scene file '{}': file not found", name));
    if (std::filesystem::is_directory(path, ec))
        throw InputError(fmt::format("scene file '{}': is a directory, not a file", name));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("scene file '{}': cannot be opened for reading", name));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(fmt::format("scene file '{}': read error", name));
    return from_string(text.str(), name);
}

Scene Scene::from_string(std::string_view toml, std::string source_name) {
    auto impl = std::make_unique<Impl>();
    impl->source = std::move(source_name);
    try {
        impl->root = toml::parse(toml, std::string_view(impl->source));
    } catch (const toml::parse_error& e) {
        const auto& where = e.source().begin;
        throw InputError(fmt::format("scene file '{}': TOML syntax error at line {}, column {}: {}",
                                     impl->source, where.line, where.column, e.description()));
    }
    return Scene(std::move(impl));
}

void Scene::set_override(std::string_view assignment) {
    Impl& s = *m_impl;
    const auto bad = [&](const std::string& why) {
        s.fail(fmt::format("bad override '{}': {}", assignment, why));
    };
    const auto eq = assignment.find('=');
    if (eq == std::string_view::npos) bad("expected key=value");
    const std::string key(trim(assignment.substr(0, eq)));
    const std::string_view value = trim(assignment.substr(eq + 1));
    const auto path = split_key(key);
    if (!path) bad("the key must be a dotted path of letters, digits, '_' and '-'");
    if (value.empty()) bad("no value (write key=\"\" for an empty string)");
    for (const auto& d : s.requested) {
        if (d == key || d.starts_with(key + ".") || key.starts_with(d + "."))
            throw std::logic_error(fmt::format(
                "Scene: override of '{}' after '{}' was already read", key, d));
    }

    // The value as TOML; text that is not one TOML value is taken as a string.
    toml::table parsed;
    bool is_toml = false;
    try {
        parsed = toml::parse("value = " + std::string(value), std::string_view("--set"));
        is_toml = parsed.size() == 1 && parsed.contains("value");
    } catch (const toml::parse_error&) {
        is_toml = false;
    }
    if (!is_toml) {
        parsed = toml::table{};
        parsed.insert_or_assign("value", std::string(value));
    }

    toml::table* table = &s.root;
    std::string walked;
    for (std::size_t i = 0; i + 1 < path->size(); ++i) {
        const std::string& part = (*path)[i];
        walked += (i ? "." : "") + part;
        toml::node* n = table->get(part);
        if (!n) {
            table->insert_or_assign(part, toml::table{});
            n = table->get(part);
            s.overridden.insert(walked);  // all of a new table comes from overrides
        } else if (!n->is_table()) {
            bad(fmt::format("'{}' is {}, not a table", walked, describe(*n)));
        }
        table = n->as_table();
    }
    const std::string& leaf = path->back();
    parsed.get("value")->visit([&](auto& v) { table->insert_or_assign(leaf, std::move(v)); });
    s.overridden.insert(key);
}

double Scene::get_double(const std::string& key, std::optional<double> def, Range range) {
    Impl& s = *m_impl;
    const std::string range_text = range.to_string();
    const std::string expected = "a number in " + range_text;
    double v;
    if (const toml::node* n = s.lookup(key)) {
        v = s.number(key, *n, expected);
        if (!range.contains(v))
            s.fail(fmt::format("{} must be in {}, got {}", s.key_ref(key), range_text,
                               format_number(v)));
    } else {
        if (!def) s.fail_missing(key, expected);
        if (!range.contains(*def))
            throw std::logic_error(fmt::format("Scene: default {} of '{}' is not in {}",
                                               format_number(*def), key, range_text));
        v = *def;
    }
    s.declare(key, json_number(v));
    return v;
}

std::int64_t Scene::get_int(const std::string& key, std::optional<std::int64_t> def,
                            IntRange range) {
    Impl& s = *m_impl;
    const std::string range_text = range.to_string();
    const std::string expected = "an integer in " + range_text;
    std::int64_t v;
    if (const toml::node* n = s.lookup(key)) {
        v = s.integer(key, *n, expected);
        if (!range.contains(v))
            s.fail(fmt::format("{} must be in {}, got {}", s.key_ref(key), range_text, v));
    } else {
        if (!def) s.fail_missing(key, expected);
        if (!range.contains(*def))
            throw std::logic_error(
                fmt::format("Scene: default {} of '{}' is not in {}", *def, key, range_text));
        v = *def;
    }
    s.declare(key, v);
    return v;
}

bool Scene::get_bool(const std::string& key, std::optional<bool> def) {
    Impl& s = *m_impl;
    const std::string expected = "a boolean (true or false)";
    bool v;
    if (const toml::node* n = s.lookup(key)) {
        const auto* b = n->as_boolean();
        if (!b) s.fail_type(key, expected, *n);
        v = b->get();
    } else {
        if (!def) s.fail_missing(key, expected);
        v = *def;
    }
    s.declare(key, v);
    return v;
}

std::string Scene::get_string(const std::string& key, std::optional<std::string> def,
                              const std::vector<std::string>& allowed) {
    Impl& s = *m_impl;
    std::vector<std::string> quoted;
    for (const auto& a : allowed) quoted.push_back(quote(a));
    const std::string choices = join(quoted, ", ");
    const std::string expected = allowed.empty() ? "a string" : "a string, one of " + choices;
    const auto is_allowed = [&](const std::string& v) {
        return allowed.empty() || std::find(allowed.begin(), allowed.end(), v) != allowed.end();
    };
    std::string v;
    if (const toml::node* n = s.lookup(key)) {
        const auto* str = n->as_string();
        if (!str) s.fail_type(key, expected, *n);
        v = str->get();
        if (!is_allowed(v)) {
            const auto guess = closest(v, allowed);
            s.fail(fmt::format("{} must be one of {}, got {}{}", s.key_ref(key), choices, quote(v),
                               guess ? fmt::format(" (did you mean {}?)", quote(*guess)) : ""));
        }
    } else {
        if (!def) s.fail_missing(key, expected);
        if (!is_allowed(*def))
            throw std::logic_error(fmt::format("Scene: default {} of '{}' is not one of {}",
                                               quote(*def), key, choices));
        v = *def;
    }
    s.declare(key, v);
    return v;
}

std::vector<double> Scene::get_double_list(const std::string& key,
                                           std::optional<std::vector<double>> def, Range range,
                                           std::size_t min_size) {
    Impl& s = *m_impl;
    return s.list<double>(
        key, def, min_size, "numbers", range.to_string(),
        [&](const std::string& k, const toml::node& n, const std::string& expected,
            const std::string& where) { return s.number(k, n, expected, where); },
        [&](double v) { return range.contains(v); });
}

std::vector<std::int64_t> Scene::get_int_list(const std::string& key,
                                              std::optional<std::vector<std::int64_t>> def,
                                              IntRange range, std::size_t min_size) {
    Impl& s = *m_impl;
    return s.list<std::int64_t>(
        key, def, min_size, "integers", range.to_string(),
        [&](const std::string& k, const toml::node& n, const std::string& expected,
            const std::string& where) { return s.integer(k, n, expected, where); },
        [&](std::int64_t v) { return range.contains(v); });
}

bool Scene::has(const std::string& key) const {
    const auto path = key_path(key);
    const toml::table* table = &m_impl->root;
    for (std::size_t i = 0; i < path.size(); ++i) {
        const toml::node* n = table->get(path[i]);
        if (!n) return false;
        if (i + 1 == path.size()) {
            if (n->is_table()) m_impl->visited_tables.insert(key);
            return true;
        }
        if (!n->is_table()) return false;
        table = n->as_table();
    }
    return false;
}

std::vector<std::string> Scene::table_keys(const std::string& prefix) const {
    const Impl& s = *m_impl;
    const toml::table* table = &s.root;
    if (!prefix.empty()) {
        const toml::node* n = s.find(prefix);
        if (!n) return {};
        if (!n->is_table()) s.fail_type(prefix, "a table", *n);
        table = n->as_table();
        s.visited_tables.insert(prefix);
    }
    // File order from source positions; override-made tables last, by name.
    using Entry = std::tuple<bool, std::uint32_t, std::uint32_t, std::string>;
    std::vector<Entry> entries;
    for (const auto& [k, node] : *table) {
        if (!node.is_table()) continue;
        const std::string name(k.str());
        const std::string full = prefix.empty() ? name : prefix + "." + name;
        const bool from_override = s.is_overridden(full);
        const auto& begin = node.source().begin;
        entries.emplace_back(from_override, from_override ? 0 : begin.line,
                             from_override ? 0 : begin.column, name);
    }
    std::sort(entries.begin(), entries.end());
    std::vector<std::string> names;
    for (auto& e : entries) names.push_back(std::move(std::get<3>(e)));
    return names;
}

void Scene::finish() const {
    const Impl& s = *m_impl;
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    s.collect_leaves(s.root, "", leaves);

    const std::vector<std::string> candidates(s.requested.begin(), s.requested.end());

    using Problem = std::tuple<bool, std::uint32_t, std::string, std::string>;
    std::vector<Problem> problems;
    for (const auto& [key, node] : leaves) {
        const bool empty_table = node->is_table();
        if (empty_table ? s.table_known(key) : s.requested.count(key) > 0) continue;

        const bool from_override = s.is_overridden(key);
        const std::uint32_t line = from_override ? 0 : node->source().begin.line;
        std::vector<std::string> notes;
        notes.push_back(from_override ? "set on the command line" : fmt::format("line {}", line));

        std::vector<std::string> pool = candidates;
        if (empty_table) {
            std::set<std::string> tables;
            for (const auto& c : candidates)
                for (auto p = parent_of(c); !p.empty(); p = parent_of(p)) tables.insert(p);
            pool.assign(tables.begin(), tables.end());
        }
        auto guess = closest(key, pool);
        if (!guess && !empty_table) {
            // Same name in another table, e.g. 'shear.seed' for 'prepare.seed'.
            const std::string name = lower_case(key.substr(key.rfind('.') + 1));
            for (const auto& c : candidates)
                if (lower_case(c.substr(c.rfind('.') + 1)) == name) {
                    guess = c;
                    break;
                }
        }
        if (guess)
            notes.push_back(empty_table ? fmt::format("did you mean [{}]?", *guess)
                                        : fmt::format("did you mean '{}'?", *guess));

        const std::string table = parent_of(key);
        std::string known;
        const auto children = s.known_children(table);
        if (!children.empty()) {
            known = table.empty()
                        ? fmt::format("; known top-level keys: {}", join(children, ", "))
                        : fmt::format("; known keys in [{}]: {}", table, join(children, ", "));
        } else if (table.empty()) {
            known = "; no keys are read from this scene";
        } else {
            const auto top = s.known_children("");
            known = fmt::format("; nothing is read from [{}]; known top-level keys: {}", table,
                                top.empty() ? "none" : join(top, ", "));
        }
        const std::string what =
            empty_table ? fmt::format("unknown table [{}]", key) : fmt::format("unknown key '{}'", key);
        problems.emplace_back(from_override, line, key,
                              fmt::format("{}{} ({}){}", s.prefix(), what, join(notes, "; "), known));
    }
    if (problems.empty()) return;
    std::sort(problems.begin(), problems.end());
    std::vector<std::string> lines;
    for (const auto& p : problems) lines.push_back(std::get<3>(p));
    throw InputError(join(lines, "\n"));
}

nlohmann::json Scene::resolved() const {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : m_impl->declared) {
        const auto path = key_path(key);
        nlohmann::json* node = &out;
        for (std::size_t i = 0; i + 1 < path.size(); ++i) node = &(*node)[path[i]];
        (*node)[path.back()] = value;
    }
    return out;
}

const std::string& Scene::source() const { return m_impl->source; }

}  // namespace edwards
