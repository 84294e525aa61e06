// Scene's keys: has, table_keys, the unknown-key report of finish, and resolved (the values used).
#include <algorithm>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "SceneImpl.hpp"

namespace edwards {

using namespace scene_io;

// ---------------------------------------------------------------- Scene::Impl, for finish()

void Scene::Impl::collect_leaves(const toml::table& table, const std::string& prefix_key,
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

std::vector<std::string> Scene::Impl::known_children(const std::string& table) const {
    std::set<std::string> names;
    const std::string start = table.empty() ? std::string() : table + ".";
    for (const auto& key : requested) {
        if (!key.starts_with(start)) continue;
        const std::string rest = key.substr(start.size());
        names.insert(rest.substr(0, rest.find('.')));
    }
    return {names.begin(), names.end()};
}

bool Scene::Impl::table_known(const std::string& key) const {
    if (visited_tables.count(key)) return true;
    const std::string start = key + ".";
    for (const auto& d : requested)
        if (d.starts_with(start)) return true;
    for (const auto& v : visited_tables)
        if (v.starts_with(start)) return true;
    return false;
}

// ---------------------------------------------------------------- Scene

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

void Scene::mark_execution_only(const std::string& key) {
    if (!m_impl->declared.count(key))
        throw std::logic_error("Scene::mark_execution_only: key '" + key + "' was not read by a getter");
    m_impl->execution_only.insert(key);
}

nlohmann::json Scene::results_fingerprint() const {
    nlohmann::json out = resolved();
    for (const std::string& key : m_impl->execution_only) {
        const auto path = key_path(key);
        nlohmann::json* node = &out;
        for (std::size_t i = 0; i + 1 < path.size(); ++i) node = &(*node)[path[i]];
        node->erase(path.back());
    }
    return out;
}

std::vector<std::string> Scene::execution_only_keys() const {
    return {m_impl->execution_only.begin(), m_impl->execution_only.end()};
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

}  // namespace edwards
