// Scene: construction from a file or string, command-line overrides, and the typed getters.
#include "edwards/io/Scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "SceneImpl.hpp"

namespace edwards {

using namespace scene_io;

namespace {

constexpr std::int64_t k_int_min = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t k_int_max = std::numeric_limits<std::int64_t>::max();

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

// ---------------------------------------------------------------- Scene::Impl, for the getters

const toml::node* Scene::Impl::lookup(const std::string& key) {
    requested.insert(key);
    return find(key);
}

void Scene::Impl::fail_missing(const std::string& key, const std::string& expected) const {
    fail(fmt::format("key '{}' is required ({})", key, expected));
}

void Scene::Impl::declare(const std::string& key, nlohmann::json value) {
    for (const auto& [other, unused] : declared) {
        (void)unused;
        if (other.starts_with(key + ".") || key.starts_with(other + "."))
            throw std::logic_error(fmt::format(
                "Scene: '{}' and '{}' cannot both be declared: one is inside the other", key,
                other));
    }
    declared[key] = std::move(value);
}

double Scene::Impl::number(const std::string& key, const toml::node& n,
                           const std::string& expected, const std::string& where) const {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) return f->get();
    fail_type(key, expected, n, where);
}

std::int64_t Scene::Impl::integer(const std::string& key, const toml::node& n,
                                  const std::string& expected, const std::string& where) const {
    if (const auto* i = n.as_integer()) return i->get();
    fail_type(key, expected, n, where);
}

template <class T, class Convert, class Check>
std::vector<T> Scene::Impl::list(const std::string& key, const std::optional<std::vector<T>>& def,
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

std::string Scene::Impl::to_text(double v) { return format_number(v); }
std::string Scene::Impl::to_text(std::int64_t v) { return fmt::format("{}", v); }
nlohmann::json Scene::Impl::to_json(double v) { return json_number(v); }
nlohmann::json Scene::Impl::to_json(std::int64_t v) { return v; }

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

const std::string& Scene::source() const { return m_impl->source; }

namespace {
/// Sets every key of `from` in `into`, merging nested tables; each key set is recorded as overridden.
void merge_override(toml::table& into, toml::table& from, const std::string& prefix, std::set<std::string>& overridden) {
    for (auto&& [k, v] : from) {
        const std::string key = prefix + "." + std::string(k.str());
        toml::node* existing = into.get(k.str());
        if (v.is_table() && existing && existing->is_table()) {
            merge_override(*existing->as_table(), *v.as_table(), key, overridden);
            continue;
        }
        const std::string name(k.str());  // a named copy: lambdas cannot capture structured bindings in C++17 compilers
        v.visit([&](auto& x) { into.insert_or_assign(name, std::move(x)); });
        overridden.insert(key);
    }
}
}  // namespace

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
    toml::node* value_node = parsed.get("value");
    toml::node* existing = table->get(leaf);
    if (value_node->is_table() && existing && existing->is_table()) {
        // key={a=1} on a table sets its key a and keeps the others (never a silent reset).
        merge_override(*existing->as_table(), *value_node->as_table(), key, s.overridden);
        return;
    }
    if (existing && existing->is_table())
        bad(fmt::format("'{}' is a table; give one of its keys ({}.name=value) or a table ({}={{name=value}})", key,
                        key, key));
    value_node->visit([&](auto& v) { table->insert_or_assign(leaf, std::move(v)); });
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

}  // namespace edwards
