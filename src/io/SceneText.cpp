// Text for Scene's messages: number formatting, quoting, key paths, node descriptions, did-you-mean.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "SceneImpl.hpp"

namespace edwards::scene_io {

namespace {

/// "1e+04" -> "1e4", "2.5e-05" -> "2.5e-5"; strings without an exponent unchanged.
std::string compact_exponent(const std::string& s) {
    const auto e = s.find('e');
    if (e == std::string::npos) return s;
    const int exponent = std::atoi(s.c_str() + e + 1);
    return fmt::format("{}e{}", s.substr(0, e), exponent);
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

bool is_bare_key_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

}  // namespace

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

namespace {

/// A float as TOML would write it: always with a '.' or exponent ("2.0", "1e4").
std::string format_float(double x) {
    std::string s = format_number(x);
    if (s.find_first_of(".eni") == std::string::npos) s += ".0";
    return s;
}

}  // namespace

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

}  // namespace edwards::scene_io
