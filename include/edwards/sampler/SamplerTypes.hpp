// The value types of the sampler's interface: dynamics and descent settings, samples, cursor, run control,
// descent and Hessian reports.
#pragma once
#include <atomic>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

namespace edwards {

/// Parameters of the sampler dynamics (reduced units).
struct SamplerParams {
    double friction = 0.1;  ///< Langevin gamma [1/t0]
    /// dt = dt_safety * 2 / omega_max, omega_max^2 the largest eigenvalue of
    /// M^{-1/2} [w H + 2c H^2] M^{-1/2} (the Hessian of U without its F . grad grad F
    /// term, which vanishes at balance): BAOAB is stable for omega dt < 2, and
    /// 0.2 keeps the stiffest mode at omega dt = 0.4 (its full-step kinetic temperature
    /// then reads 1 - (omega dt)^2/4, 4% low; the configurations stay exact in the
    /// harmonic limit) with a margin of 25 in the stiffness for the neglected term
    /// and the power-iteration estimate.
    double dt_safety = 0.2;
    double dt_max = std::numeric_limits<double>::infinity();  ///< cap on dt [t0]
    /// If > 0: this dt [t0] throughout, no adaptation. (The adaptive dt depends on the state at
    /// each re-estimate; at N >~ 30 omega_max is a bulk property that hardly fluctuates, so the
    /// bias is negligible, but an exactness test on a two-body system wants a fixed step.)
    double dt_fixed = 0;
    long dt_interval = 1000;         ///< steps between re-estimates of omega_max (and whenever w grew by 10%)
    int power_iterations = 30;       ///< for the first estimate; later ones warm start with a third as many
    long sample_interval = 1000;     ///< steps between samples
    double moving_threshold = 1e-3;  ///< displacement between samples that makes a particle "moving" [d_L]
    bool configurational_temperature = true;  ///< compute lap U at samples (one more contact pass)
    /// Overlaps beyond this fraction of the smaller radius stop the run (PhysicsError naming the pair),
    /// from the first force pass on; infinity where large overlaps are states of the measure.
    double overlap_limit = 0.5;
};

/// One sample of the observables (reduced units; energies and temperatures [G d^3]).
struct SamplerSample {
    long step = 0;                    ///< steps since the start of the path
    double time = 0;                  ///< [t0] since the start of the path
    double T_star = 0, T_aux = 0;     ///< set-point of the last step
    double E = 0;                     ///< Hertz elastic energy
    double E_jammed = 0;              ///< c sum |F_a|^2
    double U = 0;                     ///< (T_aux/T*) E + E_jammed
    double T_kin = 0;                 ///< sum m v^2 / 3N
    double T_conf = 0;                ///< |grad U|^2 / lap U of this configuration (average numerator and
                                      ///< denominator separately for the estimator)
    double grad2 = 0, laplacian = 0;  ///< |grad U|^2 [G^2 d^4], lap U [G d]
    double moving_fraction =
        0;  ///< fraction of particles displaced by more than moving_threshold since the previous sample
    double Z = 0;         ///< 2 contacts / N
    double residual = 0;  ///< max_a |F_a| / mean contact force
    double dt = 0;        ///< time step in use [t0]
};

/// Where a run along a path stands; a checkpoint stores it with the state.
struct SamplerCursor {
    long step = 0;      ///< steps done on the current path
    double t_path = 0;  ///< time since the start of the path [t0]
    long since_dt = 0;  ///< steps since the last estimate of dt
    double w_dt = -1;   ///< weight w at the last estimate of dt
};

/// Optional control of a run: a stop request and periodic checkpoints (neither changes the
/// trajectory: a run stopped, saved, loaded and continued is bitwise the uninterrupted one).
struct RunControl {
    /// Checked after every step: when true, advance() returns false after the step in progress.
    const std::atomic<bool>* stop = nullptr;
    /// Called after a step once `checkpoint_seconds` of wall time passed since the last call
    /// (or the start); the sampler is then between steps and save() captures it exactly.
    std::function<void()> checkpoint;
    double checkpoint_seconds = 0;  ///< 0: never
};

/// How the T_aux = 0 descent ends in a force-balanced state.
enum class DescentMethod {
    jammed,     ///< minimise E_jammed only (reaches F = 0 if the state is in the basin of a balanced one)
    energy,     ///< quench E (FIRE to a minimum of E), then polish E_jammed to its floor
    automatic,  ///< jammed; if E_jammed stays above the floor (a minimum of |F|^2 with F != 0), energy
};

/// Settings of the T_aux = 0 descent (T_aux -> 0 exactly: U -> E_jammed).
struct DescentParams {
    DescentMethod method = DescentMethod::automatic;
    /// FIRE on E_jammed until max_a |F_a| < fire_force_tol * mean contact force (or the budget ends).
    /// Its Hessian is ~2c H^2, so FIRE converges slowly (condition number squared): a short budget.
    long fire_max_iterations = 2000;
    double fire_force_tol = 1e-7;
    /// Then Levenberg-Marquardt (Gauss-Newton near balance) on F(x) = 0 in the eigenbasis of the
    /// dense H (modes with |lambda| <= newton_zero_tol lambda_max are left alone); dense, so only
    /// for 3N <= newton_max_dof. Each step moves no particle by more than newton_max_step [d_L].
    /// It stops early when 5 iterations gain less than 10% (stagnation).
    bool newton = true;
    int newton_max_iterations = 50;
    std::size_t newton_max_dof = 6000;
    double newton_zero_tol = 1e-10;
    double newton_max_step = 1e-3;
    /// "At the floor": E_jammed <= floor_factor * round_off_floor().
    double floor_factor = 100;
    /// The energy quench: FIRE on E to max |F_a| < quench_force_tol * mean contact force.
    double quench_force_tol = 1e-10;
    long quench_max_iterations = 1000000;
};

struct DescentResult {
    double E_start = 0, E_jammed_start = 0, residual_start = 0;  ///< before [G d^3, G d^3, -]
    long fire_iterations = 0;                                    ///< FIRE on E_jammed
    int newton_iterations = 0;  ///< Levenberg-Marquardt iterations (all stages)
    bool quenched = false;      ///< the energy quench ran
    long quench_iterations = 0;
    double E_jammed_before_quench = 0, residual_before_quench = 0;
    double E = 0, E_jammed = 0;  ///< at the end [G d^3]
    double residual = 0;         ///< max |F_a| / mean contact force at the end
    double floor = 0;            ///< round-off floor of E_jammed at the end [G d^3]
    bool at_floor = false;       ///< E_jammed <= floor_factor * floor
};

/// Eigenvalues of the dense Hessian H of E at a state, rattlers removed.
struct HessianReport {
    std::size_t dof = 0;       ///< 3 (N - rattlers)
    std::size_t rattlers = 0;  ///< fewer than 4 backbone contacts, removed iteratively
    int negative = 0;          ///< eigenvalues < -zero_tol * lambda_max
    int zero = 0;              ///< |lambda| <= zero_tol * lambda_max (3 expected: the translations)
    double zero_tol = 0;
    double lambda_max = 0;       ///< [G d]
    std::vector<double> lowest;  ///< up to 10 lowest eigenvalues [G d]
    double Z_without_rattlers = 0;
    /// Mean of ln |lambda| over the non-zero modes [ln(G d)]: (1/n) ln |det' H|. The T_aux -> 0
    /// limit of exp(-E_jammed/T_aux) weighs a balanced state by 1/|det' dF/dx| = 1/|det' H| (the
    /// delta function of F), so states with softer spectra weigh more: between two states the
    /// factor is exp(-n (mean_log_lambda_1 - mean_log_lambda_2)).
    double mean_log_lambda = 0;
    int nonzero = 0;  ///< modes in mean_log_lambda

    /// Mechanically stable (jammed): a force-bearing backbone exists, and its Hessian has no
    /// negative mode and no zero mode besides the 3 translations (no floppy mode). States with
    /// F = 0 that fail this (no contact at all, or an underconstrained backbone) are balanced but
    /// not jammed; the flat T_aux -> 0 measure counts them, the Edwards ensemble should not.
    bool rigid() const { return dof > 0 && negative == 0 && zero == 3; }
};

}  // namespace edwards
