// The verification protocol: shear (T_eff, <E>), inverse search (X_E), the seed's path test, verdict.
#pragma once
#include <string>
#include <vector>

#include "edwards/protocol/Anneal.hpp"
#include "edwards/protocol/ExchangeProtocol.hpp"
#include "edwards/protocol/RunContext.hpp"
#include "edwards/protocol/ShearProtocol.hpp"
#include "edwards/protocol/VerifySummary.hpp"

namespace edwards {

class Scene;

/// The shear stage of a verification before its keys are read: the defaults that differ from a
/// shear scene's (200 grains, frictionless, I = 1e-2, 2 replicas at a common phi, a longer
/// measurement of 20 strain units in 4000 samples, large and small tracers at F = 0.05 P d^2).
ShearScene verify_shear_defaults();

/// The annealing path of the verification, stated relative to the measured T_eff (PHYSICS.md
/// section 4: the seed's path is T*/T_eff = 1214 at A, 12.1 at B, T_aux/T* = 8.8e-7 at both).
struct VerifyScene {
    /// Where X_E comes from: "anneal" (the seed's annealing paths and an NLopt search), "count" (the
    /// canonical <E>_X over every counted mechanically stable state of the shear's system in the
    /// cubic box, exact up to unfound states) or "exchange" (the replica-exchange sampler's MBAR curve,
    /// optionally checked against a count). With "count" and "exchange" the shear runs at
    /// verify.shear.phi and its copies are quenched in the cubic box (ShearConfig::quench_unstrained).
    std::string measure = "anneal";
    ShearScene shear = verify_shear_defaults();  ///< one model (frictionless), one rate
    AnnealConfig anneal;            ///< prepare, sampler, descent; schedule built per evaluation
    double A_over_T_eff = 1214, B_over_T_eff = 12.1, T_aux_over_T_star = 8.8e-7;
    double final_T_aux_factor = 1e-4;  ///< T_aux at the end of the cooling leg / T_aux at B (then T_aux = 0)
    long equilibrate_steps = 0, anneal_steps = 0, cool_steps = 0;  ///< already scaled by steps_scale
    double steps_scale = 1;
    double search_min_over_T_eff = 0.01, search_max_over_T_eff = 100;
    int max_evaluations = 12;
    double resolution = 0.25;
    /// E_target: "sheared" (the sheared states' mean Hertz energy, as the seed) or "quenched" (the
    /// mean of the sheared states quenched to force balance, verify.shear.quench_every).
    std::string target = "sheared";
    /// Anneal at the sheared system's volume fraction (its mean over shear replicas; the shear runs
    /// at constant volume after a pressure-controlled pre-shear) instead of the packing prepared at
    /// the pressure: Edwards' ensemble is at fixed volume.
    bool anneal_at_shear_phi = true;
    /// measure = "count" or "exchange": the system (states.system: n, phi, material, seed; for
    /// "count" its quenches) and the exchange settings (ladder rows, rounds, ...; for "exchange").
    ExchangeScene states;
    std::size_t count_bootstrap = 200;       ///< measure = "count": resamples of the quenches
    std::vector<double> T_star_over_T_eff;   ///< measure = "exchange": the T* columns / T_eff
};

/// Every key of [verify] (and [material], seed); the shear stage through read_shear_config under
/// "verify.shear.", its defaults those of verify_shear_defaults().
VerifyScene read_verify_scene(Scene& scene);
/// The shear stage (its run.h5 series and table), the search and the path test; the search's
/// series into run.h5 and the table on stdout. With ctx.checkpoint, the search evaluations share
/// one annealed trunk per replica (computed once, checkpointed) and are cached, so a stop
/// (Interrupted) can be resumed; results are bitwise those of an uninterrupted run.
VerifySummary run_verify_protocol(const VerifyScene& cfg, RunContext& ctx);

}  // namespace edwards
