// `edwards eval`: read a configuration and a material, print its Hertz energy, forces and stress as JSON.
#include "EvalCommand.hpp"

#include <charconv>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "edwards/core/Error.hpp"
#include "edwards/core/Printable.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/io/Configuration.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/Evaluate.hpp"

namespace {

using edwards::InputError;
using edwards::Range;
using json = nlohmann::ordered_json;  // keeps keys in the order written

/// Command-line text as given; numbers are parsed in the callback so that a bad
/// value is an InputError like any other (prefix, exit code 2), not a CLI11 error.
struct EvalArgs {
    std::string config;
    std::string scene;
    std::string shear_modulus, poisson_ratio, density;
    CLI::Option* shear_modulus_opt = nullptr;
    CLI::Option* poisson_ratio_opt = nullptr;
    CLI::Option* density_opt = nullptr;
};

/// One material value and where it came from.
struct Sourced {
    std::optional<double> value;
    std::string source;
};

double parse_flag(const std::string& flag, const std::string& text, const Range& range, const char* unit) {
    double x = 0;
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (!text.empty() && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, x);
    if (ec != std::errc() || ptr != last || !range.contains(x))
        throw InputError(fmt::format("{} must be a number in {}{}{}, got '{}'", flag, range.to_string(),
                                     *unit ? " " : "", unit, text));
    return x;
}

/// Scene value (if the key is present) overridden by the flag (if given).
Sourced resolve(edwards::Scene* scene, const std::string& key, const CLI::Option* flag,
                const std::string& text, const Range& range, const char* unit) {
    Sourced s;
    if (scene && scene->has(key)) {
        s.value = scene->get_double(key, std::nullopt, range);
        s.source = fmt::format("scene '{}'", scene->source());
    }
    if (flag && flag->count() > 0) {
        s.value = parse_flag(flag->get_name(), text, range, unit);
        s.source = flag->get_name();
    }
    return s;
}

json vec_json(const edwards::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json mat_json(const edwards::Mat3& m) {
    json rows = json::array();
    for (int r = 0; r < 3; ++r) rows.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
    return rows;
}

bool scalar_array(const json& j) {
    if (!j.is_array()) return false;
    for (const auto& e : j)
        if (e.is_structured()) return false;
    return true;
}

/// JSON with one key per line and one innermost array (a force, a stress row) per line.
/// Numbers use nlohmann's serialiser, which prints the shortest text that parses back to the
/// same double (checked by the eval tests).
void print_json(std::string& out, const json& j, int indent) {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        std::size_t k = 0;
        for (auto it = j.begin(); it != j.end(); ++it, ++k) {
            out += pad + json(it.key()).dump() + ": ";
            print_json(out, it.value(), indent + 2);
            out += k + 1 < j.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
    } else if (j.is_array() && !j.empty() && !scalar_array(j)) {
        out += "[\n";
        for (std::size_t k = 0; k < j.size(); ++k) {
            out += pad;
            print_json(out, j[k], indent + 2);
            out += k + 1 < j.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + "]";
    } else if (j.is_array()) {
        out += "[";
        for (std::size_t k = 0; k < j.size(); ++k) out += (k ? ", " : "") + j[k].dump();
        out += "]";
    } else {
        out += j.dump();
    }
}

/// The material of the flags and the --scene file, each value with where it came from.
struct EvalMaterial {
    edwards::Material material;
    Sourced G, nu, rho;
};

/// Reads the --scene file (if any), resolves G, nu and rho against the flags and checks that G and
/// nu are given.
EvalMaterial resolve_material(const EvalArgs& a) {
    std::optional<edwards::Scene> scene;
    if (!a.scene.empty()) scene = edwards::Scene::from_file(a.scene);
    edwards::Scene* sp = scene ? &*scene : nullptr;
    EvalMaterial em;
    em.G =
        resolve(sp, "material.shear_modulus", a.shear_modulus_opt, a.shear_modulus, Range::positive(), "Pa");
    em.nu =
        resolve(sp, "material.poisson_ratio", a.poisson_ratio_opt, a.poisson_ratio, Range::open(-1, 0.5), "");
    em.rho = resolve(sp, "material.density", a.density_opt, a.density, Range::positive(), "kg/m^3");
    if (scene) {
        // Accepted so that the [material] block of a protocol scene can be reused; eval takes its
        // length scale from the configuration and does not use them.
        if (scene->has("material.radius_large"))
            scene->get_double("material.radius_large", std::nullopt, Range::positive());
        if (scene->has("material.radius_ratio"))
            scene->get_double("material.radius_ratio", std::nullopt, Range::left_open(0, 1));
        scene->finish();
    }
    if (!em.G.value)
        throw InputError(
            "the shear modulus is required: give --shear-modulus PA or [material] shear_modulus in a --scene "
            "file");
    if (!em.nu.value)
        throw InputError(
            "the Poisson ratio is required: give --poisson-ratio NU or [material] poisson_ratio in a --scene "
            "file");
    em.material.shear_modulus = *em.G.value;
    em.material.poisson_ratio = *em.nu.value;
    if (em.rho.value) em.material.density = *em.rho.value;
    return em;
}

/// evaluate_configuration on the file `path`, its errors prefixed with the file.
edwards::EvaluationResult evaluate_file(const std::string& path, const edwards::Material& m) {
    const edwards::Configuration config = edwards::read_configuration(path);
    try {
        return edwards::evaluate_configuration(config, m);
    } catch (const InputError& e) {
        throw InputError(fmt::format("config '{}': {}", path, e.what()));
    } catch (const edwards::PhysicsError& e) {
        throw edwards::PhysicsError(fmt::format("config '{}': {}", path, e.what()));
    }
}

/// The "material" block: the moduli, their sources and the matching LAMMPS pair_coeff line.
json material_json(const EvalMaterial& em) {
    const edwards::Material& m = em.material;
    const double E = 2.0 * m.shear_modulus * (1.0 + m.poisson_ratio);
    return {
        {"shear_modulus", m.shear_modulus},
        {"poisson_ratio", m.poisson_ratio},
        {"density", em.rho.value ? json(*em.rho.value) : json(nullptr)},
        {"youngs_modulus", E},
        {"effective_modulus", m.shear_modulus / (1.0 - m.poisson_ratio)},
        {"units",
         {{"shear_modulus", "Pa"},
          {"density", "kg/m^3"},
          {"youngs_modulus", "Pa"},
          {"effective_modulus", "Pa"}}},
        {"source",
         {{"shear_modulus", em.G.source},
          {"poisson_ratio", em.nu.source},
          {"density", em.rho.value ? em.rho.source : "not given"}}},
        {"lammps_pair_coeff",
         fmt::format("pair_coeff * * hertz/material {} 0.0 {} tangential linear_nohistory 0.0 0.0", E,
                     m.poisson_ratio)},
    };
}

std::string run_eval(const EvalArgs& a) {
    if (a.config.empty())
        throw InputError(
            "CONFIG is required: an extended XYZ (.xyz, .extxyz) or LAMMPS data (.data, .lmp) file");
    const EvalMaterial em = resolve_material(a);
    const edwards::EvaluationResult r = evaluate_file(a.config, em.material);

    json forces = json::array();
    for (const auto& f : r.forces) forces.push_back(vec_json(f));
    json out;
    out["energy"] = r.energy;
    out["forces"] = forces;
    out["stress"] = mat_json(r.stress);
    out["pressure"] = r.pressure;
    out["contacts"] = r.contacts;
    out["n_particles"] = r.forces.size();
    out["volume"] = r.volume;
    out["max_overlap_ratio"] = r.max_overlap_ratio;
    out["units"] = {
        {"energy", "J"}, {"forces", "N"}, {"stress", "Pa"}, {"pressure", "Pa"}, {"volume", "m^3"}};
    out["sign_convention"] = "stress = sum_contacts r_ij (x) F_ij / V, positive in compression";
    out["material"] = material_json(em);
    out["config"] = a.config;

    std::string text;
    print_json(text, out, 0);
    return text + "\n";
}

}  // namespace

void add_eval_command(CLI::App& app) {
    auto args = std::make_shared<EvalArgs>();
    CLI::App* cmd = app.add_subcommand(
        "eval", "Hertz energy, per-particle forces and stress of a configuration (JSON on stdout, SI units)");
    cmd->add_option("config", args->config,
                    "Configuration (required): extended XYZ (.xyz, .extxyz) or LAMMPS data (.data, .lmp)")
        ->type_name("CONFIG");
    args->shear_modulus_opt =
        cmd->add_option("--shear-modulus", args->shear_modulus, "Shear modulus G [Pa] (overrides the scene)")
            ->type_name("PA");
    args->poisson_ratio_opt = cmd->add_option("--poisson-ratio", args->poisson_ratio,
                                              "Poisson ratio nu, in (-1, 0.5) (overrides the scene)")
                                  ->type_name("NU");
    args->density_opt = cmd->add_option("--density", args->density,
                                        "Grain density [kg/m^3], recorded only (overrides the scene)")
                            ->type_name("KG_M3");
    cmd->add_option("--scene", args->scene,
                    "Scene file whose [material] block gives shear_modulus, poisson_ratio, density")
        ->type_name("FILE");
    cmd->callback([args] {
        try {
            const std::string text = run_eval(*args);
            std::fwrite(text.data(), 1, text.size(), stdout);
            std::fflush(stdout);
        } catch (const InputError& e) {
            std::fprintf(stderr, "edwards eval: %s\n", edwards::printable(e.what()).c_str());
            throw CLI::RuntimeError(2);
        } catch (const edwards::PhysicsError& e) {
            std::fprintf(stderr, "edwards eval: %s\n", edwards::printable(e.what()).c_str());
            throw CLI::RuntimeError(3);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "edwards eval: internal error: %s\n", edwards::printable(e.what()).c_str());
            throw CLI::RuntimeError(1);
        }
    });
}
