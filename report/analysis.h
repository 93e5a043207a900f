#pragma once
// The control analysis sections of the conformance report (`blocksim report`): linear models of
// the dissertation's loops computed from its diagrams, shown next to the figures they belong to.
//
//   steering_loop    the Fig 7.5 steering loop closed around the steering drive
//                    (diagrams/cobot/analysis_7_5_steering_loop.xml) at the gains of an
//                    experiment: linearized with the loop opened at the command, its Bode plot,
//                    gain and phase margins with their frequencies, the closed-loop poles with
//                    damping, and the loop transfer function written by hand beside it; also
//                    through the Fig 7.2 low-pass (continuous), and sampled as the experiment
//                    runs it (analysis_7_5_steering_loop_sampled.xml: a discrete model of its
//                    period, Bode plot up to pi/h, margins, poles in z, L(z) by hand).
//   error_dynamics   the chapter-7 path-following error dynamics on the straight line
//                    (diagrams/cobot/analysis_7_3_line_error_dynamics.xml) linearized at several
//                    G3: the poles against G3 (a root locus from the sweep of linearizations),
//                    with the roots of the characteristic polynomials of the linearized
//                    chapter-6 laws as markers.
//
// The gains, speed and geometry are read from the experiment files the report runs (their
// parameter tables), never typed here: the analysis diagram is loaded with them as --set values.
// The report file (report/model.h) lists the analyses under "analyses"; each section is placed
// after the figure section it names.

#include <complex>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/analysis/linearize.h"
#include "blocksim/blocksim.h"
#include "engine/infra/lti.h"
#include "report/model.h"

namespace report {

/// A parameter of an experiment, read from its parameter table: the path, its value as the run
/// uses it (full precision), and the text passed on as a --set.
struct UsedParam {
  std::string name;  ///< the analysis diagram's parameter it sets
  std::string path;  ///< the experiment's dotted path ("loop.loop_1.kp")
  Eigen::MatrixXd value;
  std::string text;  ///< "20", "[50 50 50]" (17 significant digits)
};

/// Read `paths` (analysis name, experiment path) from `experiment`'s parameter table. Throws
/// std::runtime_error naming the file and the path that is missing or not a number.
std::vector<UsedParam> read_params(const std::string& experiment,
                                   const std::vector<std::pair<std::string, std::string>>& paths);

// ---- Fig 7.5 steering loop ---------------------------------------------------------------------

/// The gains of the loop: PID, angle-error gain, limiter, steering drive.
struct SteeringGains {
  double K_ff = 0, kp = 0, ki = 0, kd = 0, n = 0, limit = 0, tau = 0, K = 0;
};

/// L(jw) written by hand (analysis_7_5_steering_loop.xml, SPEC 4.13, S-77):
///   L(s) = C(s) K (s + K_ff) / (s (tau s + 1)),   C(s) = kp + ki/s + kd n s/(s + n).
std::complex<double> steering_loop_hand(const SteeringGains& g, double w);

/// A state-space SISO model.
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
};

/// L = 1/T - 1 from T = 1/(1 + L), the closed loop seen from a point where the loop's signal
/// is both perturbed and read (T's D must be nonzero): T^-1 = (A - B C/D, B/D, -C/D, 1/D).
StateSpace loop_from_sensitivity(const StateSpace& T);

/// A pole of the closed loop and whether the loop signal reaches it (PBH test: a mode that the
/// command neither excites nor sees is not a pole of T, e.g. the integrator of a PID with ki = 0).
struct LoopPole {
  engine::lti::Pole pole;
  bool reached = true;
  std::string state;  ///< the state most involved in the mode (its largest eigenvector entry)
};

struct SteeringLoopResult {
  std::string experiment;
  std::vector<UsedParam> used;
  SteeringGains gains;
  engine::LinearModel T;             ///< cmd -> cmd, the loop closed
  StateSpace L;                      ///< the loop transfer function, opened at cmd
  engine::lti::Margins margins;
  std::vector<LoopPole> poles;       ///< eigenvalues of T's A
  std::vector<double> w;             ///< Bode grid (rad/s)
  std::vector<std::complex<double>> L_lin, L_hand;
  double max_rel_diff = 0.0;         ///< max |L_lin - L_hand| / |L_hand| over w
  double tol = 1e-8;
  double op_command = 0.0;           ///< |cmd| at the operating point
  double run_max_command = -1.0;     ///< max |PID output| over the experiment (-1: not run)
  double run_step = 0.0;             ///< the output step of that run (s)
  /// The same loop measured through the Fig 7.2 low-pass (analyse_steering_loop's `lowpass`
  /// diagram; absent when not given): tau_f, T, L_f, margins, poles, responses on `w`.
  bool has_lowpass = false;
  double filter_tau = 0.0;
  engine::LinearModel T_f;
  StateSpace L_f;
  engine::lti::Margins margins_f;
  std::vector<LoopPole> poles_f;
  std::vector<std::complex<double>> Lf_lin, Lf_hand;
  double max_rel_diff_f = 0.0;
  /// The loop as the experiment runs it (analyse_steering_loop's `sampled` diagram; absent when
  /// not given): a discrete model of period h = the experiment's loop.period, opened at the
  /// PID's input e (held over the period), its margins and poles, and L_d(e^{jwh}) on w_d
  /// (0.1 rad/s up to pi/h), with L_f(jw) on the same grid for comparison.
  bool has_sampled = false;
  double period = 0.0;      ///< h (s)
  double pid_period = 0.0;  ///< the PID's own period (0: continuous, as the experiment's)
  double quant_step = 0.0;  ///< the encoder's step 2 pi/(N ratio) (rad), taken as the identity
  engine::LinearModel T_d;  ///< e -> e, the loop closed
  StateSpace L_d;
  engine::lti::Margins margins_d;
  std::vector<LoopPole> poles_d;
  std::vector<double> w_d;
  std::vector<std::complex<double>> Ld_lin, Ld_hand, Lf_on_wd;
  double max_rel_diff_d = 0.0;
  /// Where the sampled loop's phase goes, at its gain crossover w (the factors of
  /// steering_loop_sampled_hand against their continuous counterparts in L_f, in degrees):
  /// `hold`: ZOH of the drive (and PID) against C(s) P(s), about -w h/2; `filter`: the discrete
  /// low-pass against 1/(tau_f s + 1), about -w h/2 (it sees the held sample); `difference`: the
  /// measurement K_ff + (z - 1)/(h z) against K_ff + s (the backward difference lags the rate by
  /// h/2); `shift`: arg L_f(j w_cf) - arg L_f(j w), the crossover moved from L_f's w_cf.
  /// PM_f - PM_d = shift - (hold + filter + difference).
  struct PhaseBudget {
    double w = 0, hold = 0, filter = 0, difference = 0, shift = 0;
    double total() const { return hold + filter + difference; }
  } budget;
  bool pass() const;
};

/// L_d(e^{jwh}) written by hand (analysis_7_5_steering_loop_sampled.xml): the loop sampled at h
/// as the experiment runs it, opened at the PID's input e,
///   L_d(z) = G(z) F(z) M(z),  F(z) = g / (z - 1 + g), g = 1 - e^(-h/tau_f) (the discrete
///   low-pass), M(z) = K_ff + (z - 1)/(h z) (angle error and backward difference),
/// G(z) the drive K/(s (tau s + 1)) behind the PID: with a continuous PID (pid_period = 0) the
/// ZOH discretisation of C(s) K/(s (tau s + 1)) term by term (a = e^(-h/tau), b = 1/tau,
/// p = e^(-n h)):
///   kp: K (h/(z-1) - tau + tau (z-1)/(z-a))
///   ki: K (h^2 (z+1)/(2 (z-1)^2) - tau h/(z-1) + tau^2 - tau^2 (z-1)/(z-a))
///   kd: K kd n/tau (1/(n b) + (z-1)/(n (n-b) (z-p)) - (z-1)/(b (n-b) (z-a)))   (n != 1/tau)
/// with a discrete PID at h (forward Euler), C(z) = kp + ki h/(z-1) + kd n (z-1)/(z-1+n h) times
/// the kp line with kp = 1. Throws std::invalid_argument for a PID period other than 0 or h,
/// and for kd != 0 with n = 1/tau (continuous PID).
std::complex<double> steering_loop_sampled_hand(const SteeringGains& g, double tau_f, double h,
                                                double pid_period, double w);

/// L_f(jw) = L(jw) / (tau_f jw + 1): the loop measured through the first-order low-pass of
/// Fig 7.2 (analysis_7_5_steering_loop_lowpass.xml).
std::complex<double> steering_loop_lowpass_hand(const SteeringGains& g, double tau_f, double w);

/// Linearize `diagram` at the gains of `experiment` (exp_7_3_line_steering_loop.xml) with the
/// loop opened at the command; `run_experiment`: also run the experiment with every PID output
/// logged at its sample time, to check that the limiter is never reached; `lowpass`: also the
/// loop measured through the low-pass (its tau_f from the experiment's encoder chain).
/// `sampled`: also the loop as the experiment runs it, sampled (its period from the
/// experiment's loop.period, its PID's from loop.loop_1.period, tau_f as for `lowpass`).
SteeringLoopResult analyse_steering_loop(const std::string& diagram, const std::string& experiment,
                                         bool run_experiment = true,
                                         const std::string& lowpass = "",
                                         const std::string& sampled = "");

/// The steering loop of `m` opened at the signal `point`, where it is both perturbed and read:
/// T = 1/(1 + L) from linearize (a discrete model of period `sample_time` when > 0), L, its
/// margins (searched on lti::default_grid) and the closed-loop poles (T's A).
struct OpenLoop {
  engine::LinearModel T;
  StateSpace L;
  engine::lti::Margins margins;
  std::vector<LoopPole> poles;
};
OpenLoop open_loop_at(const blocksim::Model& m, const std::string& point, double sample_time = 0.0);

/// The feedback gains of one closed loop of an experiment (a subsystem instance with G1..G3, as
/// closed_loop_7_3*.xml), read from the experiment's parameter table, and, when the instance
/// closes the Fig 7.5 loop (it has kp), the margins of that loop at its gains (steering_loop_hand).
struct ExperimentGains {
  std::string experiment;  ///< path
  std::string instance;    ///< "loop", "printed", ...
  std::string G1, G2, G3, G4, L;  ///< values as the table formats them
  bool steering_loop = false;
  SteeringGains steering;
  engine::lti::Margins margins;
  double filter_tau = 0.0;          ///< its Fig 7.2 low-pass (INSTANCE.enc_1.tau; 0: none)
  engine::lti::Margins margins_f;   ///< steering_loop_lowpass_hand's, when filter_tau > 0
  /// The loop as the experiment runs it: sampled at INSTANCE.period with its low-pass and
  /// backward difference (steering_loop_sampled_hand's margins, searched up to pi/h), when it
  /// has a low-pass and a period.
  bool sampled = false;
  double period = 0.0, pid_period = 0.0;
  engine::lti::Margins margins_d;
};

/// Every closed loop of the exp_*.xml files of `folder`, in name order.
std::vector<ExperimentGains> experiment_gains(const std::string& folder);

// ---- chapter-7 error dynamics on the line ------------------------------------------------------

/// The gains of the error dynamics (diagonal G1, G2 on X, Y, theta; G3, G4 on the size).
struct LineGains {
  Eigen::Vector3d G1 = Eigen::Vector3d::Zero(), G2 = Eigen::Vector3d::Zero();
  double G3 = 0, G4 = 0, L = 1, U = 0;
};

/// Roots in time of the characteristic polynomial of the linearized laws (6.2), (6.5) on the
/// line (analysis_7_3_line_error_dynamics.xml): U mu with
///   mu^2 + (G2_X/L) mu + G1_X/L^2 = 0,  mu^2 + (G2_th/L) mu + G1_th/L^2 = 0,
///   mu^2 + (G4/L) mu + G3/L^2 = 0,      mu = 0 (along the line);
/// seven roots, sorted as lti::poles sorts.
std::vector<std::complex<double>> line_error_roots(const LineGains& g);

/// One linearization of the sweep.
struct LocusPoint {
  double G3 = 0;
  std::vector<std::complex<double>> numeric;   ///< eigenvalues of A
  std::vector<std::complex<double>> analytic;  ///< line_error_roots, paired with `numeric`
  double error_estimate = 0;                   ///< of the linearization
  double cond = 0;                             ///< cond2 of the eigenvectors of A
  double tol = 0;                              ///< Bauer-Fike bound on the eigenvalues' error
  double max_diff = 0;                         ///< max |numeric - analytic| of the pairs
};

struct ErrorDynamicsResult {
  std::string experiment, variant;
  std::vector<UsedParam> used, used_variant;
  LineGains gains;                  ///< the experiment's
  std::vector<LocusPoint> printed;  ///< the sweep at the experiment's G4
  std::vector<LocusPoint> damped;   ///< the sweep at the variant's G4 (empty without one)
  double damped_G4 = 0;
  bool pass() const;
};

/// Linearize `diagram` at each G3 of `sweep` and at the experiment's own G3, with the other
/// gains of `experiment` (exp_7_3_line.xml); with `variant`, also at its G4
/// (exp_7_3_line_resize_damping.xml, parameter damped.G4).
ErrorDynamicsResult analyse_error_dynamics(const std::string& diagram,
                                           const std::string& experiment,
                                           const std::string& variant,
                                           const std::vector<double>& sweep);

// ---- the page ----------------------------------------------------------------------------------

/// The section of one analysis, computed and drawn: its HTML, and whether its checks passed.
struct AnalysisSection {
  std::string html;
  bool ok = false;
  std::string failure;  ///< one line for stderr when !ok
};

/// Compute `e`, write its CSVs and figures under OUT/analysis/<id>/ (the plot layer, gnuplot)
/// and return its section. Errors (a diagram that does not load, gnuplot missing) are reported
/// in the section (ok = false), not thrown.
AnalysisSection build_analysis(const AnalysisEntry& e, const std::string& out);

}  // namespace report
