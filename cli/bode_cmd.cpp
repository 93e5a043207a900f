#include "cli/bode_cmd.h"
#include "cli/linearize_cmd.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "blocksim/blocksim.h"
#include "blocksim/sweep.h"
#include "cli/model_options.h"
#include "engine/analysis/linearize.h"
#include "engine/infra/errors.h"
#include "engine/infra/lti.h"
#include "engine/output/output.h"
#include "plot/bode.h"

namespace cli {

namespace {

using cd = std::complex<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void refuse(const blocksim::Model& m, const std::string& message,
                         const std::string& hint = "") {
  engine::Diagnostic d;
  d.loc.file = m.compiled()->file.empty() ? m.compiled()->name : m.compiled()->file;
  d.message = message;
  d.hint = hint;
  throw engine::DiagramError(d);
}

blocksim::Model load(const Options& o) {
  blocksim::Options mo = model_options(o);
  mo.free_inputs = false;  // as run: the diagram as it runs
  return blocksim::Model::load(o.file, mo);
}

engine::LinearModel linearize(const blocksim::Model& m, const Options& o,
                              const std::vector<std::string>& inputs,
                              const std::vector<std::string>& outputs) {
  engine::LinearModel lm = linearize_point(m, o, inputs, outputs);
  for (const std::string& w : lm.warnings) std::cerr << "warning: " << w << "\n";
  return lm;
}

engine::lti::StateSpace dense(const engine::LinearModel& lm) {
  // Dense copies whatever the model's storage (dense or sparse).
  const Eigen::MatrixXd A(lm.A), B(lm.B), C(lm.C), D(lm.D);
  return {A, B, C, D};
}

std::string g6(double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v == 0.0 ? 0.0 : v);  // no "-0"
  return buf;
}

std::string complex_text(cd p) {
  if (p.imag() == 0.0) return g6(p.real());
  return g6(p.real()) + (p.imag() < 0 ? " - " : " + ") + g6(std::abs(p.imag())) + "j";
}

std::string json_names(const std::vector<std::string>& names) {
  std::string s = "[";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + engine::json_string(names[i]);
  return s + "]";
}

// Rows of text in columns, each padded to its widest cell (two spaces between columns).
std::string table(const std::vector<std::vector<std::string>>& rows, const std::string& indent) {
  std::vector<std::size_t> w;
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) {
      if (w.size() <= c) w.push_back(0);
      w[c] = std::max(w[c], r[c].size());
    }
  std::string out;
  for (const auto& r : rows) {
    std::string line = indent;
    for (std::size_t c = 0; c < r.size(); ++c)
      line += r[c] + (c + 1 < r.size() ? std::string(w[c] - r[c].size() + 2, ' ') : "");
    out += line + "\n";
  }
  return out;
}

// The poles of A as an aligned table (value, damping, natural frequency; |z| when discrete).
std::string poles_table(const std::vector<engine::lti::Pole>& ps, double h,
                        const std::string& indent) {
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"pole", "damping", "wn [rad/s]"});
  if (h > 0) rows.back().push_back("|z|");
  for (const auto& p : ps) {
    rows.push_back({complex_text(p.value), g6(p.damping), g6(p.natural_frequency)});
    if (h > 0) rows.back().push_back(g6(std::abs(p.value)));
  }
  return table(rows, indent);
}

std::string poles_json(const std::vector<engine::lti::Pole>& ps, double h, const std::string& pad) {
  std::string s = "[";
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto& p = ps[i];
    s += (i ? ",\n" : "\n") + pad + "  {\"re\": " + engine::json_number(p.value.real()) +
         ", \"im\": " + engine::json_number(p.value.imag()) + ", \"damping\": " + engine::json_number(p.damping) +
         ", \"natural_frequency\": " + engine::json_number(p.natural_frequency);
    if (h > 0) s += ", \"magnitude\": " + engine::json_number(std::abs(p.value));
    s += "}";
  }
  return s + (ps.empty() ? "]" : "\n" + pad + "]");
}

// Continuous: every pole in the open left half-plane; discrete: inside the unit circle.
bool stable(const std::vector<engine::lti::Pole>& ps, double h) {
  return std::all_of(ps.begin(), ps.end(), [&](const engine::lti::Pole& p) {
    return h > 0 ? std::abs(p.value) < 1.0 : p.value.real() < 0.0;
  });
}

std::string stability_line(const std::vector<engine::lti::Pole>& ps, double h) {
  if (ps.empty()) return "";
  std::size_t bad = 0;
  for (const auto& p : ps) bad += h > 0 ? std::abs(p.value) >= 1.0 : p.value.real() >= 0.0;
  if (bad == 0)
    return h > 0 ? "stable: every pole inside the unit circle\n"
                 : "stable: every pole in the open left half-plane\n";
  return "not asymptotically stable: " + std::to_string(bad) + " pole" + (bad > 1 ? "s" : "") +
         (h > 0 ? " on or outside the unit circle\n" : " with Re >= 0\n");
}

// The default frequencies: whole decades from a decade below the slowest nonzero pole or zero
// to a decade above the fastest (continuous), or up to pi/h (discrete), 400 points.
std::vector<double> default_frequencies(const engine::lti::StateSpace& g, double h) {
  std::vector<double> wns;
  const auto add = [&](double wn) {
    if (wn > 0.0 && std::isfinite(wn)) wns.push_back(wn);
  };
  for (const auto& p : engine::lti::poles(g.A, h)) add(p.natural_frequency);
  for (Eigen::Index i = 0; i < g.C.rows(); ++i)
    for (Eigen::Index j = 0; j < g.B.cols(); ++j)
      for (const cd z : engine::lti::zeros(g.A, g.B.col(j), g.C.row(i), g.D.block(i, j, 1, 1)))
        add(h > 0 ? (z == cd(0.0, 0.0) ? 0.0 : std::abs(std::log(z) / h)) : std::abs(z));
  // A pole or zero at the origin (at z = 1 when discrete) comes out of the arithmetic
  // (L = 1/T - 1) as a rounding residue, ~1e-16 of the others: those below 1e-9 of the fastest
  // count as zero. A discrete model's frequencies are measured against pi/h as well: its
  // only poles may be such residues (an integrator, z = 1) and poles at z = 0 (wn infinite).
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const double wn : wns) hi = std::max(hi, wn);
  const double scale = h > 0 ? std::max(hi, std::numbers::pi / h) : hi;
  for (const double wn : wns)
    if (wn >= 1e-9 * scale) lo = std::min(lo, wn);
  if (!std::isfinite(lo)) lo = hi = 1.0;
  double a = std::floor(std::log10(lo)) - 1.0, b = std::ceil(std::log10(hi)) + 1.0;
  const double nyquist = h > 0 ? std::numbers::pi / h : 0.0;
  if (h > 0) {
    b = std::log10(nyquist);
    a = std::min(a, b - 2.0);
  }
  constexpr int n = 400;
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) w[i] = std::pow(10.0, a + (b - a) * i / (n - 1));
  if (h > 0) w.back() = nyquist;
  return w;
}

std::vector<double> frequencies(const Options& o, const blocksim::Model& m,
                                const engine::lti::StateSpace& g, double h) {
  if (!o.w_grid) return default_frequencies(g, h);
  const auto& [a, b, n] = *o.w_grid;
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) w[i] = std::pow(10.0, a + (b - a) * i / (n - 1));
  if (h > 0 && w.back() > std::numbers::pi / h * (1 + 1e-12))
    refuse(m, "--w " + engine::format_double(a) + ":" + engine::format_double(b) + ":" +
                  std::to_string(n) + ": 10^" + engine::format_double(b) + " rad/s is above " +
                  "the Nyquist frequency pi/h = " + g6(std::numbers::pi / h) +
                  " rad/s of this discrete model (h = " + g6(h) + " s)",
           "choose B <= log10(pi/h) = " + g6(std::log10(std::numbers::pi / h)));
  return w;
}

// The response at z = e^{jwh} (discrete) or s = jw, one matrix per frequency.
std::vector<Eigen::MatrixXcd> response(const engine::lti::StateSpace& g, const std::vector<double>& w,
                                       double h) {
  return engine::lti::freqresp(g.A, g.B, g.C, g.D, w, h);
}

// Phase in degrees, unwrapped along the frequencies: the principal angle at the first finite
// point, then each point within 180 deg of the one before.
std::vector<double> unwrapped_phase(const std::vector<cd>& values) {
  std::vector<double> out(values.size(), kNaN);
  double last = kNaN;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const cd v = values[k];
    if (!std::isfinite(v.real()) || !std::isfinite(v.imag()) || v == cd(0.0, 0.0)) continue;
    double p = std::arg(v) * 180.0 / std::numbers::pi;
    if (!std::isnan(last)) p -= 360.0 * std::round((p - last) / 360.0);
    out[k] = last = p;
  }
  return out;
}

double mag_db(cd v) { return 20.0 * std::log10(std::abs(v)); }

struct BodeData {
  std::vector<std::string> columns;
  std::vector<plot::BodeCurve> curves;
  std::vector<std::string> zero;  ///< channels whose response is zero at every frequency
  std::string csv;
};

// One transfer function of the CSV: its tag in the column names ("mag_db[<tag>]") and its
// legend entry.
struct Channel {
  std::string tag, legend;
  Eigen::Index out = 0, in = 0;
};

// Every (output, input) pair, outputs outer: "OUT<-IN".
std::vector<Channel> channels(const std::vector<std::string>& outputs,
                              const std::vector<std::string>& inputs) {
  std::vector<Channel> out;
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = 0; j < inputs.size(); ++j)
      out.push_back({outputs[i] + "<-" + inputs[j], outputs[i] + " \u2190 " + inputs[j],
                     static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)});
  return out;
}

// The CSV: w, then per channel its magnitude [dB] and unwrapped phase [deg].
BodeData bode_csv(const std::vector<double>& w, const std::vector<Eigen::MatrixXcd>& G,
                  const std::vector<Channel>& chans) {
  BodeData d;
  d.columns.push_back("w");
  std::vector<std::vector<double>> cols;
  for (const Channel& ch : chans) {
    std::vector<cd> v(w.size());
    for (std::size_t k = 0; k < w.size(); ++k) v[k] = G[k](ch.out, ch.in);
    std::vector<double> mag(w.size());
    for (std::size_t k = 0; k < w.size(); ++k) mag[k] = mag_db(v[k]);
    if (std::any_of(mag.begin(), mag.end(), [](double m) { return std::isfinite(m); }))
      d.curves.push_back({ch.legend, static_cast<int>(d.columns.size()) + 1,
                          static_cast<int>(d.columns.size()) + 2});
    else
      d.zero.push_back(ch.tag);
    d.columns.push_back("mag_db[" + ch.tag + "]");
    d.columns.push_back("phase_deg[" + ch.tag + "]");
    cols.push_back(std::move(mag));
    cols.push_back(unwrapped_phase(v));
  }
  std::string s;
  for (std::size_t c = 0; c < d.columns.size(); ++c) s += (c ? "," : "") + d.columns[c];
  s += "\n";
  for (std::size_t k = 0; k < w.size(); ++k) {
    s += engine::format_double(w[k]);
    for (const auto& c : cols) s += "," + engine::format_double(c[k]);
    s += "\n";
  }
  d.csv = std::move(s);
  return d;
}

std::string margin_text(const engine::lti::Margins& mg, std::string& gm_line, std::string& pm_line) {
  if (std::isinf(mg.gain_margin))
    gm_line = "gain margin   inf (no phase crossover: the phase of L never reaches -180 deg)";
  else
    gm_line = "gain margin   " + g6(mg.gain_margin) + " (" + g6(20 * std::log10(mg.gain_margin)) +
              " dB) at " + g6(mg.phase_crossover) + " rad/s";
  if (std::isinf(mg.phase_margin))
    pm_line = "phase margin  inf (no gain crossover: |L| never crosses 1, 0 dB)";
  else
    pm_line = "phase margin  " + g6(mg.phase_margin) + " deg at " + g6(mg.gain_crossover) + " rad/s";
  std::string note;
  note += std::isinf(mg.gain_margin)
              ? "GM inf"
              : "GM " + g6(20 * std::log10(mg.gain_margin)) + " dB at " + g6(mg.phase_crossover) + " rad/s";
  note += std::isinf(mg.phase_margin)
              ? ", PM inf"
              : ", PM " + g6(mg.phase_margin) + " deg at " + g6(mg.gain_crossover) + " rad/s";
  return note;
}

std::string margins_json(const std::string& loop, const engine::LinearModel& lm,
                         const engine::lti::Margins& mg, const std::vector<engine::lti::Pole>& cl,
                         double h) {
  std::string s = "{\n";
  s += "  \"loop\": " + engine::json_string(loop) + ",\n";
  s += "  \"convention\": \"L = -(return)/(injection), the loop opened at the signal; closed by negative unit feedback\",\n";
  s += "  \"t\": " + engine::json_number(lm.t) + ",\n";
  s += "  \"sample_time\": " + engine::json_number(h) + ",\n";
  const bool gm_inf = std::isinf(mg.gain_margin), pm_inf = std::isinf(mg.phase_margin);
  s += "  \"gain_margin\": " + (gm_inf ? std::string("null") : engine::json_number(mg.gain_margin)) + ",\n";
  s += "  \"gain_margin_db\": " + (gm_inf ? std::string("null") : engine::json_number(20 * std::log10(mg.gain_margin))) + ",\n";
  s += "  \"phase_crossover\": " + (gm_inf ? std::string("null") : engine::json_number(mg.phase_crossover)) + ",\n";
  if (gm_inf)
    s += "  \"gain_margin_reason\": \"infinite: no phase crossover (the phase of L never reaches -180 deg)\",\n";
  s += "  \"phase_margin_deg\": " + (pm_inf ? std::string("null") : engine::json_number(mg.phase_margin)) + ",\n";
  s += "  \"gain_crossover\": " + (pm_inf ? std::string("null") : engine::json_number(mg.gain_crossover)) + ",\n";
  if (pm_inf)
    s += "  \"phase_margin_reason\": \"infinite: no gain crossover (|L| never crosses 1)\",\n";
  s += "  \"phase_crossovers\": [";
  for (std::size_t i = 0; i < mg.phase_crossovers.size(); ++i)
    s += std::string(i ? ", " : "") + "{\"frequency\": " + engine::json_number(mg.phase_crossovers[i].frequency) +
         ", \"gain_margin\": " + engine::json_number(mg.phase_crossovers[i].margin) + "}";
  s += "],\n  \"gain_crossovers\": [";
  for (std::size_t i = 0; i < mg.gain_crossovers.size(); ++i)
    s += std::string(i ? ", " : "") + "{\"frequency\": " + engine::json_number(mg.gain_crossovers[i].frequency) +
         ", \"phase_margin_deg\": " + engine::json_number(mg.gain_crossovers[i].margin) + "}";
  s += "],\n";
  s += "  \"closed_loop_stable\": " + std::string(stable(cl, h) ? "true" : "false") + ",\n";
  s += "  \"closed_loop_poles\": " + poles_json(cl, h, "  ") + ",\n";
  s += "  \"states\": " + json_names(lm.state_names) + "\n";
  return s + "}\n";
}

std::string run_name(const Options& o) {
  return o.run_name.value_or(blocksim::default_run_name(o.file, o.sets));
}

}  // namespace

int cmd_bode(const Options& o) {
  const bool loop = o.loop.has_value();
  // Usage errors the option table cannot state (one of two ways to name the response).
  const auto usage = [](const std::string& message) {
    std::cerr << "blocksim: " << message << "\n\n" << short_usage("bode");
    return 2;
  };
  if (loop && (!o.lin_inputs.empty() || !o.lin_outputs.empty()))
    return usage("--loop ADDR replaces --input and --output: give either --loop, or --input "
                 "and --output");
  if (!loop && (o.lin_inputs.empty() || o.lin_outputs.empty()))
    return usage("bode needs --input ADDR and --output ADDR (repeatable), or --loop ADDR");
  const blocksim::Model m = load(o);
  if (loop) {
    try {
      (void)m.compiled()->find_output(*o.loop);
    } catch (const engine::DiagramError&) {
      refuse(m, "--loop '" + *o.loop + "': no such signal in the diagram",
             "a signal is 'block.port' with the block's qualified id, e.g. 'sub.gain.out'");
    }
  }
  const std::vector<std::string> inputs = loop ? std::vector<std::string>{*o.loop} : o.lin_inputs;
  const std::vector<std::string> outputs = loop ? std::vector<std::string>{*o.loop} : o.lin_outputs;
  const engine::LinearModel lm = linearize(m, o, inputs, outputs);
  const double h = lm.sample_time;
  engine::lti::StateSpace g = dense(lm);
  engine::lti::Margins mg;
  std::vector<engine::lti::Pole> closed;
  std::string note;
  if (loop) {
    if (lm.input_names.size() != 1)
      refuse(m, "--loop '" + *o.loop + "': a vector signal of " +
                    std::to_string(lm.input_names.size()) +
                    " elements; the margins are those of a single-input single-output loop",
             "open the loop at a scalar signal (one element of it, e.g. through a Selector "
             "block), or use --input and --output for the multivariable response");
    // Input point = output point = ADDR gives T = v/du = 1/(1 + L) (v = du + w, w = -L v):
    // L = 1/T - 1.
    try {
      g = engine::lti::inverse(g.A, g.B, g.C, g.D);
    } catch (const std::invalid_argument&) {
      refuse(m, "--loop '" + *o.loop + "': the loop through it is algebraic (1 + L has no "
                "inverse at infinite frequency: the loop's direct feedthrough is -1)");
    }
    g.D(0, 0) -= 1.0;
    closed = engine::lti::poles(Eigen::MatrixXd(lm.A), h);
    mg = engine::lti::margins(g.A, g.B, g.C, g.D, h);
  }
  const std::vector<double> w = frequencies(o, m, g, h);
  const auto G = response(g, w, h);
  const BodeData data = bode_csv(w, G, loop ? std::vector<Channel>{{"L", "", 0, 0}}
                                             : channels(lm.output_names, lm.input_names));

  const std::string dir = o.out.value_or("results");
  std::filesystem::create_directories(dir);
  const std::string name = run_name(o);
  const std::string base = (std::filesystem::path(dir) / name).string();
  std::vector<std::pair<std::string, std::string>> commit;
  commit.emplace_back(engine::write_part(base + ".bode.csv", data.csv), base + ".bode.csv");
  std::string gm_line, pm_line;
  if (loop) {
    note = margin_text(mg, gm_line, pm_line);
    try {
      commit.emplace_back(engine::write_part(base + ".margins.json", margins_json(*o.loop, lm, mg, closed, h)),
                          base + ".margins.json");
    } catch (...) {
      std::remove(commit.front().first.c_str());
      throw;
    }
  }
  engine::commit_parts(commit);
  if (loop) {
    std::cout << "loop at " << *o.loop << " (L = -return/injection, negative feedback)"
              << (h > 0 ? ", discrete, h = " + g6(h) + " s" : "") << "\n"
              << gm_line << "\n" << pm_line << "\n"
              << "closed-loop poles:\n" << poles_table(closed, h, "  ") << stability_line(closed, h);
  }

  plot::BodeFigure fig;
  fig.id = name + ".bode";
  fig.title = loop ? "Loop transfer function at " + *o.loop
                   : "Frequency response of " + m.compiled()->name;
  fig.note = note;
  fig.columns = data.columns;
  fig.curves = data.curves;
  if (loop) {
    fig.loop = true;
    if (std::isfinite(mg.gain_margin)) fig.phase_crossover = mg.phase_crossover;
    if (std::isfinite(mg.phase_margin)) fig.gain_crossover = mg.gain_crossover;
  }
  if (h > 0) fig.nyquist = std::numbers::pi / h;
  // A response that is zero everywhere (-inf dB: an input that reaches no output) has no
  // curve to draw; its columns are in the CSV all the same.
  for (const std::string& z : data.zero)
    std::cerr << "warning: the response " << z << " is zero at every frequency: not drawn\n";
  const std::string png =
      fig.curves.empty() ? "" : plot::render_bode(fig, base + ".bode.csv", dir, {name, o.sets}).png;
  if (!o.quiet) {
    std::cout << "wrote " << base << ".bode.csv (" << w.size() << " frequencies, "
              << g6(w.front()) << " to " << g6(w.back()) << " rad/s)"
              << (png.empty() ? " (no figure: every response is zero)" : ", " + png);
    if (loop) std::cout << " and " << base << ".margins.json";
    std::cout << "\n";
  }
  return 0;
}

int cmd_poles(const Options& o) {
  const blocksim::Model m = load(o);
  const engine::LinearModel lm = linearize(m, o, {}, {});
  const double h = lm.sample_time;
  const auto ps = engine::lti::poles(Eigen::MatrixXd(lm.A), h);
  if (ps.empty()) {
    std::cout << "no states: the diagram has no poles\n";
  } else {
    std::cout << ps.size() << " pole" << (ps.size() > 1 ? "s" : "") << " at t = " << g6(lm.t)
              << " s" << (h > 0 ? " (discrete, h = " + g6(h) + " s; damping and wn of log(z)/h)" : "")
              << ":\n"
              << poles_table(ps, h, "  ") << stability_line(ps, h);
  }
  if (o.out) {
    std::filesystem::create_directories(*o.out);
    const std::string path = (std::filesystem::path(*o.out) / (run_name(o) + ".poles.json")).string();
    std::string s = "{\n  \"t\": " + engine::json_number(lm.t) + ",\n  \"sample_time\": " + engine::json_number(h) +
                    ",\n  \"states\": " + json_names(lm.state_names) + ",\n  \"stable\": " +
                    (stable(ps, h) ? "true" : "false") + ",\n  \"poles\": " + poles_json(ps, h, "  ") +
                    "\n}\n";
    engine::write_file_atomic(path, s);
    if (!o.quiet) std::cout << "wrote " << path << "\n";
  }
  return 0;
}

}  // namespace cli
