// The analysis sections of the report page (report/analysis.h): CSVs, figures, HTML.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <variant>
#include <stdexcept>

#include "engine/output/output.h"
#include "plot/figure.h"
#include "plot/gnuplot.h"
#include "report/analysis.h"
#include "report/html.h"

namespace report {
namespace {

namespace fs = std::filesystem;
using cd = std::complex<double>;

std::string cnum(cd z) {
  z += cd(0.0, 0.0);  // no "-0"
  if (z.imag() == 0.0) return num(z.real());
  return num(z.real()) + (z.imag() < 0 ? " − " : " + ") + num(std::abs(z.imag())) + "j";
}

std::string db(double gain) { return std::isinf(gain) ? "∞" : num(20.0 * std::log10(gain)) + " dB"; }
std::string freq(double w) { return std::isnan(w) ? "—" : num(w) + " rad/s"; }
std::string deg(double pm) { return std::isinf(pm) ? "∞" : num(pm) + "°"; }

plot::Series series(const std::string& x, const std::string& y, plot::Style st, const std::string& color,
                    const std::string& title, int every = 1) {
  plot::Series s;
  s.x = x;
  s.y = y;
  s.pen.style = st;
  s.pen.color = color;
  s.pen.title = title;
  s.pen.every = every;
  return s;
}

/// Write the log as CSV at DIR/<stem>.csv and render `fig` from it into DIR; returns the PNG's
/// path relative to the report folder.
std::string draw(const plot::Figure& fig, const engine::Log& log, const fs::path& dir,
                 const std::string& rel_dir) {
  fs::create_directories(dir);
  const std::string csv = (dir / (fig.id + ".csv")).string();
  engine::write_file_atomic(csv, engine::csv_text(log));
  plot::render(fig, log, csv, dir.string());
  return rel_dir + "/" + fig.id;
}

std::string picture(const std::string& rel, const std::string& caption) {
  return "<figure><a href=\"" + url(rel + ".svg") + "\"><img class=\"plot\" src=\"" + url(rel + ".png") +
         "\" alt=\"" + esc(caption) + "\"></a><figcaption class=\"meta\">" + esc(caption) + " (<a href=\"" +
         url(rel + ".svg") + "\">SVG</a>, <a href=\"" + url(rel + ".csv") + "\">CSV</a>)</figcaption></figure>\n";
}

/// A parameter's value as the page shows it: each element as num() does.
std::string shown(const Eigen::MatrixXd& v) {
  if (v.size() == 1) return num(v(0, 0));
  std::string t = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) t += (i ? " " : "") + num(v.data()[i]);
  return t + "]";
}

/// A value text as the page shows numbers ("6.324555320336759" -> "6.324555"); other text as is.
std::string tidy(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return !text.empty() && end && *end == '\0' ? num(v) : text;
}

std::string used_table(const std::vector<UsedParam>& used, const std::string& file) {
  std::string h = "<table class=\"facts\">\n<tr><th>gain</th><th>read from <code>" + esc(file) +
                  "</code></th><th>value</th></tr>\n";
  for (const auto& u : used)
    h += "<tr><td>" + esc(u.name) + "</td><td><code>" + esc(u.path) + "</code></td><td class=\"num\">" +
         esc(shown(u.value)) + "</td></tr>\n";
  return h + "</table>\n";
}

std::string check_row(const std::string& what, const std::string& measured, const std::string& bound,
                      bool pass) {
  return "<tr class=\"check " + std::string(pass ? "pass" : "fail") + "\"><td>" + what +
         "</td><td class=\"num\">" + measured + "</td><td class=\"tol\">" + bound +
         "</td><td class=\"result\">" + (pass ? "pass" : "FAIL") + "</td></tr>\n";
}

std::string head(const AnalysisEntry& e, bool ok) {
  return "<section class=\"figure analysis\" id=\"" + esc(e.id) + "\">\n<h3>Analysis — " + esc(e.title) + " " +
         (ok ? "<span class=\"badge pass\">PASS</span>" : "<span class=\"badge fail\">FAIL</span>") +
         "</h3>\n<p class=\"meta\">Diagram <code>" + esc(e.diagram) + "</code>, linearized (engine::linearize) " +
         "at the gains of <code>" + esc(e.experiment) + "</code>" +
         (e.variant.empty() ? "" : " and <code>" + esc(e.variant) + "</code>") +
         (e.sampled.empty() ? "" : " and <code>" + esc(e.sampled) + "</code>") + ".</p>\n";
}

// ---- Fig 7.5 -------------------------------------------------------------------------------------

AnalysisSection steering_section(const AnalysisEntry& e, const std::string& out) {
  const SteeringLoopResult r = analyse_steering_loop(e.diagram, e.experiment, true, e.variant, e.sampled);
  const SteeringGains& g = r.gains;
  const fs::path dir = fs::path(out) / "analysis" / e.id;
  const std::string rel = "analysis/" + e.id;

  // Bode data: the linearized L and the hand-written one, the phase unwrapped along w.
  engine::Log log;
  log.columns = {"w", "log10_w", "mag_db", "phase_deg", "mag_db_hand", "phase_deg_hand"};
  if (r.has_lowpass)
    for (const char* c : {"mag_db_f", "phase_deg_f", "mag_db_f_hand", "phase_deg_f_hand"}) log.columns.push_back(c);
  std::vector<double> prev(4, 0.0);
  for (std::size_t k = 0; k < r.w.size(); ++k) {
    std::vector<cd> z = {r.L_lin[k], r.L_hand[k]};
    if (r.has_lowpass) z.insert(z.end(), {r.Lf_lin[k], r.Lf_hand[k]});
    std::vector<double> row = {r.w[k], std::log10(r.w[k])};
    for (std::size_t j = 0; j < z.size(); ++j) {
      double ph = std::arg(z[j]) * 180.0 / std::numbers::pi;  // unwrapped along w
      if (k) ph += 360.0 * std::round((prev[j] - ph) / 360.0);
      prev[j] = ph;
      row.push_back(20.0 * std::log10(std::abs(z[j])));
      row.push_back(ph);
    }
    log.data.insert(log.data.end(), row.begin(), row.end());
  }
  plot::Figure fig;
  fig.id = e.id + "_bode";
  fig.number = "7.5 (analysis)";
  fig.caption = "Steering loop L(jω), opened at the command";
  fig.note = "L: GM " + db(r.margins.gain_margin) + ", PM " + deg(r.margins.phase_margin) + " at " +
             freq(r.margins.gain_crossover) +
             (r.has_lowpass ? "; L_f: GM " + db(r.margins_f.gain_margin) + ", PM " + deg(r.margins_f.phase_margin) +
                                  " at " + freq(r.margins_f.gain_crossover)
                            : std::string()) +
             "; gains of " + fs::path(e.experiment).stem().string();
  fig.width = 900;
  fig.height = 800;
  fig.rows = 2;
  plot::Panel mag, pha;
  mag.xlabel = pha.xlabel = "log10(ω / (rad/s))";
  mag.ylabel = "|L| [dB]";
  pha.ylabel = "arg L [deg]";
  mag.items = {series("log10_w", "mag_db", plot::Style::kLine, "#1f77b4", "L: linearized diagram"),
               series("log10_w", "mag_db_hand", plot::Style::kCross, "#d62728", "L(s) by hand", 10)};
  pha.items = {series("log10_w", "phase_deg", plot::Style::kLine, "#1f77b4", "L: linearized diagram"),
               series("log10_w", "phase_deg_hand", plot::Style::kCross, "#d62728", "L(s) by hand", 10)};
  if (r.has_lowpass) {
    mag.items.push_back(series("log10_w", "mag_db_f", plot::Style::kLine, "#2ca02c", "L_f: with the low-pass"));
    mag.items.push_back(series("log10_w", "mag_db_f_hand", plot::Style::kCircle, "#9467bd", "L_f(s) by hand", 10));
    pha.items.push_back(series("log10_w", "phase_deg_f", plot::Style::kLine, "#2ca02c", "L_f: with the low-pass"));
    pha.items.push_back(series("log10_w", "phase_deg_f_hand", plot::Style::kCircle, "#9467bd", "L_f(s) by hand", 10));
  }
  mag.items.push_back(series("log10_w", "0*w", plot::Style::kDashed, "gray40", "0 dB"));
  pha.items.push_back(series("log10_w", "0*w - 180", plot::Style::kDashed, "gray40", "-180°"));
  fig.panels = {mag, pha};
  const std::string png = draw(fig, log, dir, rel);

  // The sampled loop's Bode plot, up to the Nyquist frequency pi/h, beside the continuous L_f.
  std::string png_d;
  if (r.has_sampled) {
    engine::Log ld;
    ld.columns = {"w", "log10_w", "mag_db_d", "phase_deg_d", "mag_db_d_hand", "phase_deg_d_hand", "mag_db_f",
                  "phase_deg_f"};
    std::vector<double> pv(3, 0.0);
    for (std::size_t k = 0; k < r.w_d.size(); ++k) {
      const cd z[3] = {r.Ld_lin[k], r.Ld_hand[k], r.Lf_on_wd[k]};
      std::vector<double> row = {r.w_d[k], std::log10(r.w_d[k])};
      for (std::size_t j = 0; j < 3; ++j) {
        double ph = std::arg(z[j]) * 180.0 / std::numbers::pi;  // unwrapped along w
        if (k) ph += 360.0 * std::round((pv[j] - ph) / 360.0);
        pv[j] = ph;
        row.push_back(20.0 * std::log10(std::abs(z[j])));
        row.push_back(ph);
      }
      ld.data.insert(ld.data.end(), row.begin(), row.end());
    }
    plot::Figure fd;
    fd.id = e.id + "_bode_sampled";
    fd.number = "7.5 (sampled)";
    fd.caption = "Steering loop as run, sampled at h = " + num(r.period) + " s, up to π/h";
    fd.note = "L_d: GM " + db(r.margins_d.gain_margin) + " at " + freq(r.margins_d.phase_crossover) + ", PM " +
              deg(r.margins_d.phase_margin) + " at " + freq(r.margins_d.gain_crossover) + "; L_f: PM " +
              deg(r.margins_f.phase_margin);
    fd.width = 900;
    fd.height = 800;
    fd.rows = 2;
    plot::Panel m2, p2;
    m2.xlabel = p2.xlabel = "log10(ω / (rad/s))";
    m2.ylabel = "|L| [dB]";
    p2.ylabel = "arg L [deg]";
    m2.items = {series("log10_w", "mag_db_d", plot::Style::kLine, "#ff7f0e", "L_d: linearized sampled diagram"),
                series("log10_w", "mag_db_d_hand", plot::Style::kCross, "#d62728", "L_d(z) by hand", 10),
                series("log10_w", "mag_db_f", plot::Style::kDashed, "#2ca02c", "L_f(s): continuous, with the low-pass"),
                series("log10_w", "0*w", plot::Style::kDashed, "gray40", "0 dB")};
    p2.items = {series("log10_w", "phase_deg_d", plot::Style::kLine, "#ff7f0e", "L_d: linearized sampled diagram"),
                series("log10_w", "phase_deg_d_hand", plot::Style::kCross, "#d62728", "L_d(z) by hand", 10),
                series("log10_w", "phase_deg_f", plot::Style::kDashed, "#2ca02c", "L_f(s): continuous, with the low-pass"),
                series("log10_w", "0*w - 180", plot::Style::kDashed, "gray40", "-180°")};
    fd.panels = {m2, p2};
    png_d = draw(fd, ld, dir, rel);
  }

  // The hand margins on the same grid, for the table.
  const auto hand_margins = engine::lti::margins(
      [&](double w) { return steering_loop_hand(g, w); }, engine::lti::default_grid(r.L.A));

  AnalysisSection s;
  s.ok = r.pass();
  std::ostringstream h;
  h << head(e, s.ok) << "<div class=\"pictures\">\n" << picture(png, fig.id)
    << (r.has_sampled ? picture(png_d, e.id + "_bode_sampled") : std::string()) << "</div>\n";
  h << "<p>The loop of Fig. 7.5 (S-77) closed around the steering drive <code>SteeringMotor</code> "
       "(first-order lag τ ω′ = K cmd − ω, φ′ = ω), measured ideally (the encoder chain of Fig. 7.2 "
       "is left out). Opened at the command, with the references held:</p>\n"
    << "<p class=\"meta\"><code>L(s) = C(s) K (s + K_ff) / (s (τ s + 1)),  C(s) = kp + ki/s + kd n s/(s + n)"
    << "</code><br><code>= (" << num(g.kp) << " + " << num(g.ki) << "/s + " << num(g.kd) << "·" << num(g.n)
    << " s/(s + " << num(g.n) << ")) · " << num(g.K) << " (s + " << num(g.K_ff) << ") / (s (" << num(g.tau)
    << " s + 1))</code></p>\n"
    << "<p>The diagram is linearized with the command <code>loop.limiter.out</code> as both input and "
       "output point: the perturbation added to the command and the command read give T = 1/(1 + L), "
       "and L = 1/T − 1 (report/analysis.h, loop_from_sensitivity). Operating point: the wheel at rest on "
       "its reference, where |cmd| = "
    << num(r.op_command) << ", inside the limiter's ±" << num(g.limit)
    << ": the linearization is that of the unsaturated loop (the Saturation, the PID's clamp and WrapAngle "
       "are linear there).</p>\n";
  h << used_table(r.used, r.experiment);
  engine::lti::Margins hand_f, hand_d;
  if (r.has_lowpass)
    hand_f = engine::lti::margins([&](double w) { return steering_loop_lowpass_hand(g, r.filter_tau, w); },
                                  engine::lti::default_grid(r.L_f.A));
  if (r.has_sampled)
    hand_d = engine::lti::margins(
        [&](double w) { return steering_loop_sampled_hand(g, r.filter_tau, r.period, r.pid_period, w); },
        engine::lti::default_grid(r.L_d.A, r.period));
  auto mrow = [&](const std::string& name, auto pick) {
    h << "<tr><td>" << name << "</td><td class=\"num\">" << pick(r.margins) << "</td><td class=\"num\">"
      << pick(hand_margins) << "</td>";
    if (r.has_lowpass)
      h << "<td class=\"num\">" << pick(r.margins_f) << "</td><td class=\"num\">" << pick(hand_f) << "</td>";
    if (r.has_sampled)
      h << "<td class=\"num\">" << pick(r.margins_d) << "</td><td class=\"num\">" << pick(hand_d) << "</td>";
    h << "</tr>\n";
  };
  h << "<table class=\"facts\">\n<tr><th>margin</th><th>L: linearized diagram</th><th>L(s) by hand</th>"
    << (r.has_lowpass ? "<th>L_f: linearized, with the low-pass</th><th>L_f(s) by hand</th>" : "")
    << (r.has_sampled ? "<th>L_d: linearized, sampled as run</th><th>L_d(z) by hand</th>" : "") << "</tr>\n";
  mrow("gain margin", [](const engine::lti::Margins& m) { return db(m.gain_margin); });
  mrow("phase crossover", [](const engine::lti::Margins& m) { return freq(m.phase_crossover); });
  mrow("phase margin", [](const engine::lti::Margins& m) { return deg(m.phase_margin); });
  mrow("gain crossover", [](const engine::lti::Margins& m) { return freq(m.gain_crossover); });
  h << "</table>\n";
  if (std::isinf(r.margins.gain_margin))
    h << "<p class=\"note\">The phase of L never reaches −180°: the integrator (−90°) and the drive's lag "
         "(down to −90°) are offset by the zero at −K_ff, so the gain margin is infinite.</p>\n";
  if (r.has_lowpass)
    h << "<p>L_f is the same loop measured through the Fig. 7.2 low-pass (P-6, τ_f = " << num(r.filter_tau)
      << " s from <code>loop.enc_1.tau</code>), made continuous (<code>" << esc(e.variant)
      << "</code>: filtered angle f, τ_f f′ = φ − f, and its rate f′): L_f(s) = L(s) / (τ_f s + 1). The filter "
         "costs phase margin; "
      << (r.has_sampled ? "the sampling and backward difference of the experiment are not in it (they are in "
                          "L_d, below; the encoder's quantisation is in neither)"
                        : "the encoder's quantisation and the 1 ms sampling and backward difference of the "
                          "experiment (about another ω·1.5 ms of delay) are not in it")
      << ".</p>\n";
  if (r.has_sampled) {
    const auto& b = r.budget;
    const double wh2 = b.w * r.period / 2.0 * 180.0 / std::numbers::pi;  // ω h/2 in degrees
    h << "<p>L_d is the loop as <code>" << esc(r.experiment) << "</code> runs it (<code>" << esc(e.sampled)
      << "</code>), a discrete model of period h = " << num(r.period)
      << " s (<code>loop.period</code>) linearized by engine::linearize: the drive's angle is sampled every h, "
         "filtered by the discrete low-pass (exact for a held input, g = 1 − e<sup>−h/τ_f</sup>) and "
         "differentiated by the backward difference (f[k] − f[k−1])/h; the PID "
      << (r.pid_period == 0.0 ? "is continuous as in the experiment (<code>loop.loop_1.period</code> = 0) and "
                                "reads the held samples"
                              : "runs at h (forward Euler)")
      << ", and the continuous part (PID and drive) is discretised exactly by the zero-order hold. The loop is "
         "opened at the PID's input e (<code>loop.e.out</code>), which is held over the period:</p>\n"
      << "<p class=\"meta\"><code>L_d(z) = G(z) F(z) (K_ff + (z − 1)/(h z)),  F(z) = g/(z − 1 + g),  "
         "G(z) = ZOH[C(s) K/(s (τ s + 1))]</code>"
      << (g.ki == 0.0 && g.kd == 0.0 && r.pid_period == 0.0
              ? "<br><code>= kp K (h/(z − 1) − τ + τ (z − 1)/(z − a)),  a = e<sup>−h/τ</sup></code>"
              : "")
      << " (report/analysis.h, steering_loop_sampled_hand).";
    if (g.ki == 0.0 && g.kd == 0.0 && r.pid_period == 0.0) {
      // The zero of G(z): the sampling zero of the drive's ZOH discretisation, near z = -1.
      const double a = std::exp(-r.period / g.tau), t1a = -g.tau * std::expm1(-r.period / g.tau);
      h << " The zero of G(z), z = " << num(-(t1a - a * r.period) / (r.period - t1a))
        << ", is the sampling zero of the zero-order hold: it makes the dip of |L_d| at π/h.";
    }
    h << "</p>\n"
      << "<p>The encoder's quantisation (a step of 2π/(N·ratio) = " << num(r.quant_step)
      << " rad, from <code>loop.enc_1</code>) is taken as the identity: its slope is 0 "
         "between its steps, which would cut the measurement out of the loop (L = 0, a loop that does not "
         "exist), while for angles large against the step it is the identity plus a bounded error, a "
         "measurement noise that does not change the loop's gain (it is the noise of the measured rates of "
         "Fig. 7.10: one step over h = "
      << num(r.quant_step / r.period) << " rad/s).</p>\n"
      << "<p>Where the phase margin goes: at L_d's gain crossover ω = " << freq(b.w)
      << " (ω h/2 = " << num(wh2) << "°), each factor of L_d against its continuous counterpart in L_f:</p>\n"
      << "<table class=\"facts\">\n<tr><th>factor</th><th>phase change at ω</th><th>estimate</th></tr>\n"
      << "<tr><td>zero-order hold of the command: G(z) against C(s) K/(s (τ s + 1))</td><td class=\"num\">"
      << deg(b.hold) << "</td><td class=\"num\">−ω h/2 = " << deg(-wh2) << "</td></tr>\n"
      << "<tr><td>discrete low-pass F(z) against 1/(τ_f s + 1) (it filters the held sample)</td><td class=\"num\">"
      << deg(b.filter) << "</td><td class=\"num\">−ω h/2 = " << deg(-wh2) << "</td></tr>\n"
      << "<tr><td>backward difference: K_ff + (z − 1)/(h z) against K_ff + s (the rate lags by h/2)</td>"
         "<td class=\"num\">"
      << deg(b.difference) << "</td><td class=\"num\">arg(K_ff + jω e<sup>−jωh/2</sup>) − arg(K_ff + jω) = "
      << deg((std::arg(g.K_ff + cd(0.0, b.w) * std::polar(1.0, -b.w * r.period / 2.0)) -
              std::arg(cd(g.K_ff, b.w))) * 180.0 / std::numbers::pi)
      << "</td></tr>\n"
      << "<tr><td>the sampling, in all</td><td class=\"num\">" << deg(b.total()) << "</td><td></td></tr>\n"
      << "<tr><td>L_f's phase from its own crossover " << freq(r.margins_f.gain_crossover)
      << " to ω (the crossover moves)</td><td class=\"num\">" << deg(b.shift) << "</td><td></td></tr>\n"
      << "<tr><td>PM of L_f − PM of L_d</td><td class=\"num\">"
      << deg(r.margins_f.phase_margin - r.margins_d.phase_margin) << "</td><td class=\"num\">"
      << deg(b.shift - b.total()) << " (the two rows above)</td></tr>\n</table>\n";
  }
  auto poles_table = [&](const std::vector<LoopPole>& poles, const std::string& label, bool discrete = false) {
    h << "<table class=\"facts\">\n<tr><th>closed-loop pole (" << label << ")</th>"
      << (discrete ? "<th>|z|</th>" : "") << "<th>damping ζ</th><th>ωn [rad/s]</th><th>mode</th></tr>\n";
    for (const auto& p : poles)
      h << "<tr><td class=\"num\">" << cnum(p.pole.value) << "</td>"
        << (discrete ? "<td class=\"num\">" + num(std::abs(p.pole.value)) + "</td>" : std::string())
        << "<td class=\"num\">"
        << (std::isnan(p.pole.damping) ? std::string("— (at 0)") : num(p.pole.damping))
        << "</td><td class=\"num\">" << num(p.pole.natural_frequency) << "</td><td>"
        << (p.reached ? "a pole of T = 1/(1 + L)"
                      : "not reached from the command (state <code>" + esc(p.state) +
                            "</code>): not a pole of T")
        << "</td></tr>\n";
    h << "</table>\n";
  };
  poles_table(r.poles, "L");
  if (r.has_lowpass) poles_table(r.poles_f, "L_f, with the low-pass");
  if (r.has_sampled) {
    h << "<p class=\"meta\">The sampled loop's poles are z, the eigenvalues of T's A at h = " << num(r.period)
      << " s; ζ and ωn are those of s = ln(z)/h (a pole at z = 0 has ωn = ∞).</p>\n";
    poles_table(r.poles_d, "L_d, sampled: z", true);
  }
  // Which gains the report's experiments use, and the margins of their steering loops.
  h << "<p>The gains of every closed loop of the report's experiments (<code>"
    << esc(fs::path(e.experiment).parent_path().string())
    << "/exp_*.xml</code>, read from their parameter tables); the margins are those of the loop as each "
       "experiment runs it, sampled at its period with its low-pass and backward difference (L_d(z) by hand), "
       "and of its continuous copies L(s) and L_f(s) by hand (the forms checked above against the linearized "
       "diagrams):</p>\n"
    << "<table class=\"facts\">\n<tr><th>experiment</th><th>loop</th><th>G1</th><th>G2</th><th>G3</th>"
       "<th>G4</th><th>L</th><th>steering</th><th>gain margin as run (sampled)</th>"
       "<th>phase margin as run (sampled)</th><th>continuous copy: phase margin</th>"
       "<th>continuous copy: phase margin with its low-pass</th></tr>\n";
  for (const auto& x : experiment_gains(fs::path(e.experiment).parent_path().string())) {
    h << "<tr><td><code>" << esc(fs::path(x.experiment).filename().string()) << "</code></td><td><code>"
      << esc(x.instance) << "</code></td><td class=\"num\">" << esc(x.G1) << "</td><td class=\"num\">"
      << esc(x.G2) << "</td><td class=\"num\">" << esc(x.G3) << "</td><td class=\"num\">" << esc(tidy(x.G4))
      << "</td><td class=\"num\">" << esc(x.L) << "</td>";
    if (x.steering_loop)
      h << "<td>Fig. 7.5 loop: K_ff " << num(x.steering.K_ff) << ", kp " << num(x.steering.kp) << ", ki "
        << num(x.steering.ki) << ", kd " << num(x.steering.kd) << ", limit ±" << num(x.steering.limit)
        << "; drive τ " << num(x.steering.tau) << " s</td><td class=\"num\">"
        << (x.sampled ? db(x.margins_d.gain_margin) + " at " + freq(x.margins_d.phase_crossover)
                      : std::string("—"))
        << "</td><td class=\"num\">"
        << (x.sampled ? deg(x.margins_d.phase_margin) + " at " + freq(x.margins_d.gain_crossover) + " (h " +
                            num(x.period) + " s)"
                      : std::string("—"))
        << "</td><td class=\"num\">" << deg(x.margins.phase_margin) << " at " << freq(x.margins.gain_crossover)
        << "</td><td class=\"num\">"
        << (x.filter_tau > 0 ? deg(x.margins_f.phase_margin) + " at " + freq(x.margins_f.gain_crossover) +
                                   " (τ_f " + num(x.filter_tau) + " s)"
                             : std::string("—"))
        << "</td></tr>\n";
    else
      h << "<td>ideal (Appendix B, P-7)</td><td>—</td><td>—</td><td>—</td><td>—</td></tr>\n";
  }
  h << "</table>\n<table class=\"facts\">\n<tr><th>check</th><th>measured</th><th>bound</th><th>result</th></tr>\n"
    << check_row("max |L<sub>lin</sub>(jω) − L<sub>hand</sub>(jω)| / |L<sub>hand</sub>(jω)| over " +
                     std::to_string(r.w.size()) + " frequencies 0.1…10<sup>4</sup> rad/s",
                 num(r.max_rel_diff), "≤ " + num(r.tol), r.max_rel_diff <= r.tol);
  if (r.has_lowpass)
    h << check_row("max |L<sub>f,lin</sub>(jω) − L<sub>f,hand</sub>(jω)| / |L<sub>f,hand</sub>(jω)|, the same "
                   "frequencies", num(r.max_rel_diff_f), "≤ " + num(r.tol), r.max_rel_diff_f <= r.tol);
  if (r.has_sampled)
    h << check_row("max |L<sub>d,lin</sub>(e<sup>jωh</sup>) − L<sub>d,hand</sub>(e<sup>jωh</sup>)| / "
                   "|L<sub>d,hand</sub>(e<sup>jωh</sup>)| over " +
                       std::to_string(r.w_d.size()) + " frequencies 0.1 rad/s…π/h",
                   num(r.max_rel_diff_d), "≤ " + num(r.tol), r.max_rel_diff_d <= r.tol);
  h
    << check_row("|cmd| at the operating point", num(r.op_command), "&lt; " + num(g.limit),
                 r.op_command < g.limit);
  if (r.run_max_command >= 0)
    h << check_row("max |PID output| of the three wheels over <code>" + esc(r.experiment) + "</code>, every " +
                       num(r.run_step) + " s",
                   num(r.run_max_command), "&lt; " + num(g.limit) + " (the limiter is never reached)",
                   r.run_max_command < g.limit);
  h << "</table>\n</section>\n";
  s.html = h.str();
  if (!s.ok) s.failure = e.where + ": a check of the steering-loop analysis failed (see the section)";
  return s;
}

// ---- error dynamics ------------------------------------------------------------------------------

/// Whether `root` is one of the two size roots U mu, mu^2 + (G4/L) mu + G3/L^2 = 0, of `g`.
bool is_size_root(const LineGains& g, cd root) {
  const cd sq = std::sqrt(cd(g.G4 * g.G4 / (g.L * g.L) - 4.0 * g.G3 / (g.L * g.L), 0.0));
  for (const cd mu : {(-g.G4 / g.L + sq) / 2.0, (-g.G4 / g.L - sq) / 2.0})
    if (std::abs(g.U * mu - root) <= 1e-9 * std::max(1.0, std::abs(root))) return true;
  return false;
}

AnalysisSection error_section(const AnalysisEntry& e, const std::string& out) {
  const ErrorDynamicsResult r = analyse_error_dynamics(e.diagram, e.experiment, e.variant, e.sweep);
  const fs::path dir = fs::path(out) / "analysis" / e.id;
  const std::string rel = "analysis/" + e.id;
  const LineGains& g = r.gains;

  engine::Log log;
  log.columns = {"G3", "law", "re", "im", "re_hand", "im_hand"};
  for (int law = 0; law < 2; ++law)
    for (const auto& p : law == 0 ? r.printed : r.damped)
      for (std::size_t k = 0; k < p.numeric.size(); ++k)
        for (double v : {p.G3, double(law), p.numeric[k].real(), p.numeric[k].imag(), p.analytic[k].real(),
                         p.analytic[k].imag()})
          log.data.push_back(v);
  plot::Figure fig;
  fig.id = e.id + "_locus";
  fig.caption = "Chapter 7, straight line: poles of the linearized closed loop against G3";
  fig.note = "circles: eigenvalues of the linearized diagram; crosses: roots of the linearized laws (6.2), (6.5); U = " +
             num(g.U) + " m/s";
  fig.width = 1100;
  fig.height = 950;
  fig.rows = 2;
  fig.cols = 2;
  plot::Panel plane, re, im;
  plane.xlabel = "Re λ [1/s]";
  plane.ylabel = "Im λ [1/s]";
  re.xlabel = im.xlabel = "G3";
  re.ylabel = "Re λ [1/s]";
  im.ylabel = "Im λ [1/s]";
  const std::string printed = "printed law G4 = " + num(g.G4);
  const std::string damped = "damped G4 = " + num(r.damped_G4);
  auto add = [&](plot::Panel& p, const std::string& x, const std::string& y, const std::string& yh) {
    p.items.push_back(series(x, "law == 0 ? " + y + " : NaN", plot::Style::kCircle, "#1f77b4", printed));
    if (!r.damped.empty())
      p.items.push_back(series(x, "law == 1 ? " + y + " : NaN", plot::Style::kCircle, "#2ca02c", damped));
    p.items.push_back(series(x, yh, plot::Style::kCross, "#d62728", "analytic roots"));
  };
  add(plane, "re", "im", "im_hand");
  std::get<plot::Series>(plane.items.back()).x = "re_hand";
  add(re, "G3", "re", "re_hand");
  add(im, "G3", "im", "im_hand");
  re.legend = im.legend = "off";  // the first panel's legend names them
  fig.panels = {plane, re, im};
  const std::string png = draw(fig, log, dir, rel);

  AnalysisSection s;
  s.ok = r.pass();
  std::ostringstream h;
  h << head(e, s.ok) << "<div class=\"pictures\">\n" << picture(png, fig.id) << "</div>\n";
  h << "<p>The closed loop of E-7.3L (<code>closed_loop_7_3.xml</code>: Appendix B plant, Fig. 6.5 feedback, "
       "ideal steering) made continuous: sensing is not sampled, and the estimator (6.1) is at its fixed "
       "point, which on the line is ŝ = Y (one step of S-61 gives it exactly). The robot is on the reference "
       "(zero error) and pushed at U = "
    << num(g.U)
    << " m/s; the line is the same at every s, so the linearized error dynamics do not depend on the time "
       "(linearized at t = 0). States X, Y, l<sub>u</sub>θ, l and the three steering angles.</p>\n"
    << "<p>Linearizing the laws by hand (S-62, S-65; SPEC 2.12): with e the error of a component "
       "(derivatives in s, d/dt = U d/ds), e″ + (G2/L) e′ + (G1/L²) e = 0 for X and θ, e″ + (G4/L) e′ + "
       "(G3/L²) e = 0 for the size, and Y is free (the motion itself). The characteristic polynomial in time is</p>\n"
    << "<p class=\"meta\"><code>λ (λ² + U (G2<sub>X</sub>/L) λ + U² G1<sub>X</sub>/L²) (λ² + U (G2<sub>θ</sub>/L) λ + "
       "U² G1<sub>θ</sub>/L²) (λ² + U (G4/L) λ + U² G3/L²)</code><br><code>= λ (λ² + "
    << num(g.U * g.G2[0] / g.L) << " λ + " << num(g.U * g.U * g.G1[0] / (g.L * g.L)) << ") (λ² + "
    << num(g.U * g.G2[2] / g.L) << " λ + " << num(g.U * g.U * g.G1[2] / (g.L * g.L)) << ") (λ² + "
    << num(g.U * g.G4 / g.L) << " λ + " << num(g.U * g.U / (g.L * g.L)) << " G3)</code></p>\n"
    << "<p>With the printed law (6.5) (G4 = " << num(g.G4)
    << ") the size poles ±j U √G3 / L lie on the imaginary axis for every G3 &gt; 0: the resize error "
       "oscillates undamped (SPEC 2.12, A.5), at "
    << num(g.U * std::sqrt(g.G3) / g.L) << " rad/s for the experiments' G3 = " << num(g.G3)
    << ". The workspace poles do not move with G3.";
  if (!r.damped.empty())
    h << " With the damping term of <code>" << esc(r.variant) << "</code> (G4 = " << num(r.damped_G4)
      << ", not in the dissertation) the size poles are real up to G3 = G4²/4 = " << num(r.damped_G4 * r.damped_G4 / 4)
      << " and a damped pair above it.";
  h << "</p>\n" << used_table(r.used, r.experiment);
  if (!r.used_variant.empty()) h << used_table(r.used_variant, r.variant);
  h << "<p>Each pole of the linearized diagram is paired with the nearest analytic root; the tolerance is the "
       "Bauer–Fike bound cond(V) · n · ε on the eigenvalues' error, with V the eigenvectors of A, n = 7 and "
       "ε the linearization's error_estimate (plus rounding, 64 eps ‖A‖) as the error of each entry.</p>\n";
  h << "<table class=\"facts\">\n<tr><th>G3</th><th>G4</th><th>size poles (linearized)</th><th>size roots (by hand)"
       "</th><th>max |λ − root| (all 7)</th><th>tolerance</th><th>result</th></tr>\n";
  for (int law = 0; law < 2; ++law)
    for (const auto& p : law == 0 ? r.printed : r.damped) {
      LineGains x = g;
      x.G3 = p.G3;
      x.G4 = law == 0 ? g.G4 : r.damped_G4;
      std::string num_s, ana_s;
      for (std::size_t k = 0; k < p.analytic.size(); ++k)
        if (is_size_root(x, p.analytic[k])) {
          num_s += (num_s.empty() ? "" : ", ") + cnum(p.numeric[k]);
          ana_s += (ana_s.empty() ? "" : ", ") + cnum(p.analytic[k]);
        }
      const bool pass = p.max_diff <= p.tol;
      h << "<tr class=\"check " << (pass ? "pass" : "fail") << "\"><td class=\"num\">" << num(p.G3)
        << (law == 0 && p.G3 == g.G3 ? " (experiments)" : "") << "</td><td class=\"num\">" << num(x.G4)
        << "</td><td class=\"num\">" << num_s << "</td><td class=\"num\">" << ana_s << "</td><td class=\"num\">"
        << num(p.max_diff) << "</td><td class=\"num\">" << num(p.tol) << "<div class=\"why\">cond(V) "
        << num(p.cond) << ", error_estimate " << num(p.error_estimate) << "</div>"
        << (p.cond > 1e6 ? "<div class=\"why\">a double root (G3 = G4²/4): A is defective there, "
                           "cond(V) = " + num(p.cond) + ", and the bound is wide; the pair splits by about √ε</div>"
                         : std::string())
        << "</td><td class=\"result\">"
        << (pass ? "pass" : "FAIL") << "</td></tr>\n";
    }
  h << "</table>\n";
  if (!r.printed.empty()) {
    const auto& p0 = r.printed.front();
    LineGains x = g;
    x.G3 = p0.G3;
    std::string list;
    for (std::size_t k = 0; k < p0.analytic.size(); ++k)
      if (!is_size_root(x, p0.analytic[k]))
        list += (list.empty() ? "" : ", ") + cnum(p0.numeric[k]) + " (by hand " + cnum(p0.analytic[k]) + ")";
    h << "<p class=\"meta\">Poles that do not move with G3 (the X and θ channels, and the motion along the "
         "line), linearized: "
      << list << " 1/s (in s: divide by U).</p>\n";
    // The experiments' own point: every pole with its damping.
    for (const auto& p : r.printed)
      if (p.G3 == g.G3) {
        h << "<table class=\"facts\">\n<tr><th>pole at the experiments' gains (G3 = " << num(g.G3) << ", G4 = "
          << num(g.G4) << "), linearized</th><th>damping ζ</th><th>ωn [1/s]</th><th>ωn / U [1/m]</th></tr>\n";
        std::vector<cd> sorted = p.numeric;
        std::sort(sorted.begin(), sorted.end(), [](cd a, cd b) {
          return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b) : a.imag() < b.imag();
        });
        for (const cd z : sorted) {
          const double wn = std::abs(z);
          h << "<tr><td class=\"num\">" << cnum(z) << "</td><td class=\"num\">"
            << (wn < 1e-12 ? std::string("— (at 0: the motion along the line)") : num(-z.real() / wn))
            << "</td><td class=\"num\">" << num(wn) << "</td><td class=\"num\">" << num(wn / g.U) << "</td></tr>\n";
        }
        h << "</table>\n";
      }
  }
  h << "</section>\n";
  s.html = h.str();
  if (!s.ok) s.failure = e.where + ": a linearized pole is farther from its analytic root than the tolerance";
  return s;
}

}  // namespace

AnalysisSection build_analysis(const AnalysisEntry& e, const std::string& out) {
  try {
    return e.kind == "steering_loop" ? steering_section(e, out) : error_section(e, out);
  } catch (const std::exception& ex) {
    AnalysisSection s;
    s.ok = false;
    s.failure = e.where + ": " + ex.what();
    s.html = head(e, false) + "<p class=\"missing\">The analysis could not be computed: " + esc(ex.what()) +
             "</p>\n</section>\n";
    return s;
  }
}

}  // namespace report
