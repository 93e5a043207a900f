// Parsing of <animation> elements (anim/animation_spec.h) and their resolution against the
// columns of a run.
#include "anim/animation_spec.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "blocks/arm/dh_chain.h"
#include "engine/infra/suggest.h"
#include "engine/infra/text.h"
#include "engine/loading/expression.h"

namespace anim {

namespace {

using engine::Diagnostic;
using engine::DiagramError;
using engine::SourceLoc;
using engine::text::quote;
using engine::text::trim;

const std::vector<std::string> kCommonAttrs = {"id", "kind", "fps", "speed", "trail", "size"};
const std::vector<std::string> kCobotAttrs = {"X",         "Y",     "theta", "l",  "alpha", "phi",
                                              "s",         "reference", "l_ref", "l_u", "phi_frame"};
const std::vector<std::string> kArmAttrs = {"chain", "q", "planned", "tcp", "cuboid", "cuboid_after"};
const std::vector<std::string> kKinds = {"cobot", "arm"};
// The prototype's module angles (SPEC 5.1): wheel i at alpha_i in the body frame.
const char* const kPrototypeAlpha[3] = {"-pi/6", "pi/2", "7*pi/6"};

Diagnostic problem(const AnimationSpec& s, const std::string& message, const std::string& hint = "") {
  Diagnostic d;
  d.loc = s.loc;
  d.message = "animation " + quote(s.id.empty() ? "?" : s.id) +
              (s.kind.empty() ? "" : " (" + s.kind + ")") + ": " + message;
  d.hint = hint;
  return d;
}

[[noreturn]] void fail(const AnimationSpec& s, const std::string& message,
                       const std::string& hint = "") {
  throw DiagramError(problem(s, message, hint));
}

std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!cur.empty()) out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

std::optional<double> to_double(const std::string& text) {
  const std::string t = trim(text);
  double v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

std::optional<int> to_int(const std::string& text) {
  const std::string t = trim(text);
  int v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

// A constant expression ("0.2", "-pi/6") of the expression language (engine/loading/expression.h).
std::optional<double> constant(const std::string& text) {
  if (auto v = to_double(text)) return v;
  try {
    const double v = engine::ExpressionScope().evaluate_scalar(text);
    if (std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

bool valid_id(const std::string& id) {
  return !id.empty() && std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// Resolution of the quantities of one animation against the run's columns; every problem is
// collected, so one message lists them all.
class Resolver {
 public:
  Resolver(const AnimationSpec& s, const std::vector<std::string>& columns)
      : s_(s), columns_(columns) {}

  bool logged(const std::string& name) const { return index(name) >= 0; }

  int index(const std::string& name) const {
    const auto it = std::find(columns_.begin(), columns_.end(), name);
    return it == columns_.end() ? -1 : static_cast<int>(it - columns_.begin());
  }

  // One entry of attribute `attr`: a column, else a constant, else a problem.
  Value value(const std::string& attr, const std::string& text) {
    Value v;
    v.text = text;
    v.column = index(text);
    if (v.column >= 0) return v;
    if (auto c = constant(text)) {
      v.constant = *c;
      return v;
    }
    unknown_column(attr, text);
    return v;
  }

  void unknown_column(const std::string& attr, const std::string& name) {
    const auto close = engine::closest_names(name, columns_, 3);
    std::string msg = "attribute '" + attr + "': the run logs no column " + quote(name);
    if (!close.empty()) msg += "; " + engine::did_you_mean(close);
    Diagnostic d = problem(s_, msg, "logged columns: " + engine::text::list(columns_));
    for (const auto& p : problems)
      if (p.message == d.message) return;  // one default for three wheels: said once
    problems.push_back(std::move(d));
  }

  // A list attribute of `n` entries (or one for all); absent: `fallback(i)` for entry i.
  std::vector<Value> list(const std::string& attr, int n,
                          const std::function<std::string(int)>& fallback) {
    std::vector<Value> out;
    const auto text = s_.entry(attr);
    if (!text) {
      for (int i = 0; i < n; ++i) out.push_back(value(attr, fallback(i)));
      return out;
    }
    const auto words = split_ws(*text);
    if (words.size() != 1 && static_cast<int>(words.size()) != n) {
      problems.push_back(problem(s_, "attribute '" + attr + "' has " +
                                         std::to_string(words.size()) + " entries, expected " +
                                         std::to_string(n) + " (or one for all)"));
      return std::vector<Value>(n);
    }
    for (int i = 0; i < n; ++i) out.push_back(value(attr, words[words.size() == 1 ? 0 : i]));
    return out;
  }

  // One entry; absent: `fallback`.
  Value single(const std::string& attr, const std::string& fallback) {
    const auto text = s_.entry(attr);
    const std::string t = text ? trim(*text) : fallback;
    if (text && split_ws(t).size() != 1) {
      problems.push_back(problem(s_, "attribute '" + attr + "' takes one entry, found " +
                                         quote(t)));
      return {};
    }
    return value(attr, t);
  }

  // A vector quantity of `n` components: a vector column's name ("p" for p[1] .. p[n]) or n
  // entries. Returns nullopt (and a problem) when not logged.
  std::optional<std::vector<Value>> vector(const std::string& attr, const std::string& text,
                                           int n) {
    const auto words = split_ws(text);
    if (words.size() == 1 && !logged(words[0]) && logged(words[0] + "[1]")) {
      std::vector<Value> out;
      for (int i = 1; i <= n; ++i) {
        const std::string c = words[0] + "[" + std::to_string(i) + "]";
        if (!logged(c)) {
          problems.push_back(problem(s_, "attribute '" + attr + "': " + quote(words[0]) +
                                             " has no column " + quote(c) + " (" +
                                             std::to_string(n) + " components expected)"));
          return std::nullopt;
        }
        out.push_back(value(attr, c));
      }
      return out;
    }
    if (static_cast<int>(words.size()) != n) {
      if (words.size() == 1)
        unknown_column(attr, words[0] + "[1]");
      else
        problems.push_back(problem(s_, "attribute '" + attr + "' has " +
                                           std::to_string(words.size()) + " entries, expected " +
                                           std::to_string(n) + " or a vector column's name"));
      return std::nullopt;
    }
    std::vector<Value> out;
    for (const auto& w : words) out.push_back(value(attr, w));
    return out;
  }

  // The corners of a cuboid: a logged matrix NAME[r][c], r = 1..3 (x, y, z), c = 1..8.
  // Returns nullopt (and a problem) when not logged.
  std::optional<std::vector<Value>> corners(const std::string& attr, const std::string& text) {
    const auto words = split_ws(text);
    if (words.size() != 1) {
      problems.push_back(problem(s_, "attribute '" + attr + "' takes the name of a logged 3 x 8 "
                                     "(or 4 x 8) matrix of corners, or none, found " + quote(text)));
      return std::nullopt;
    }
    const std::string& m = words[0];
    const auto cell = [&](int r, int c) {
      return m + "[" + std::to_string(r) + "][" + std::to_string(c) + "]";
    };
    if (!logged(cell(1, 1))) {
      unknown_column(attr, cell(1, 1));
      return std::nullopt;
    }
    std::vector<Value> out;
    for (int c = 1; c <= 8; ++c)
      for (int r = 1; r <= 3; ++r) {
        if (!logged(cell(r, c))) {
          problems.push_back(problem(s_, "attribute '" + attr + "': " + quote(m) +
                                             " has no column " + quote(cell(r, c)) +
                                             " (a 3 x 8 or 4 x 8 matrix of corners expected)"));
          return std::nullopt;
        }
        out.push_back(value(attr, cell(r, c)));
      }
    return out;
  }

  std::vector<Diagnostic> problems;

 private:
  const AnimationSpec& s_;
  const std::vector<std::string>& columns_;
};

std::string first_logged(const Resolver& r, const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (r.logged(n)) return n;
  return names.back();
}

CobotInputs resolve_cobot(const AnimationSpec& s, Resolver& r) {
  CobotInputs c;
  c.X = r.single("X", "X");
  c.Y = r.single("Y", "Y");
  c.theta = r.single("theta", "theta");
  const auto wheel = [](const char* f, int i) {
    return std::string(f) + std::to_string(i + 1);
  };
  const auto l = r.list("l", 3, [&](int i) {
    return first_logged(r, {"E" + std::to_string(i + 1) + "[1]", wheel("l", i), "l"});
  });
  const auto alpha = r.list("alpha", 3, [&](int i) {
    const std::string e = "E" + std::to_string(i + 1) + "[2]";
    return r.logged(e) ? e : std::string(kPrototypeAlpha[i]);
  });
  c.wheels = trim(s.entry("phi").value_or("")) != "none";
  if (c.wheels) {
    const auto phi = r.list("phi", 3, [&](int i) {
      return first_logged(r, {wheel("phi", i) + "_world", wheel("phi", i)});
    });
    for (int i = 0; i < 3; ++i) c.phi[i] = phi[i];
  }
  for (int i = 0; i < 3; ++i) {
    c.l[i] = l[i];
    c.alpha[i] = alpha[i];
  }
  if (const auto f = s.entry("phi_frame")) {
    const std::string frame = trim(*f);
    if (frame == "body")
      c.phi_body = true;
    else if (frame != "world")
      r.problems.push_back(problem(s, "attribute 'phi_frame' is world or body, found " + quote(frame)));
  }
  if (const auto t = s.entry("s"))
    c.s = r.single("s", *t);
  else if (r.logged("s") || r.logged("s_hat"))
    c.s = r.single("s", r.logged("s") ? "s" : "s_hat");
  const bool logged_ref = r.logged("X_ref") && r.logged("Y_ref") && r.logged("theta_ref");
  const std::string ref =
      trim(s.entry("reference").value_or(logged_ref ? "X_ref Y_ref theta_ref" : "X Y theta"));
  if (ref != "none") {
    const auto words = split_ws(ref);
    if (words.size() != 3) {
      r.problems.push_back(problem(s, "attribute 'reference' is \"X Y theta\" of the reference "
                                      "pose or none, found " + quote(ref)));
    } else {
      c.reference = true;
      c.X_ref = r.value("reference", words[0]);
      c.Y_ref = r.value("reference", words[1]);
      c.theta_ref = r.value("reference", words[2]);
      const bool own_l = r.logged("l_ref");
      const auto lr = r.list("l_ref", 3, [&](int i) { return own_l ? "l_ref" : l[i].text; });
      for (int i = 0; i < 3; ++i) c.l_ref[i] = lr[i];
    }
  }
  if (const auto t = s.entry("l_u")) {
    const auto v = constant(*t);
    if (!v || *v <= 0)
      r.problems.push_back(problem(s, "attribute 'l_u' must be a number > 0, found " + quote(*t)));
    else
      c.l_u = *v;
  }
  return c;
}

// Every DhChain of the diagram tree, with its qualified id, in file order.
void find_chains(const engine::Diagram& d, const std::string& prefix,
                 std::vector<std::pair<std::string, const blocks::arm::DhChain*>>& out) {
  for (const auto& b : d.blocks())
    if (const auto* c = dynamic_cast<const blocks::arm::DhChain*>(b.block.get()))
      out.emplace_back(prefix + c->id(), c);
  for (const auto& sub : d.subsystems())
    if (sub.diagram) find_chains(*sub.diagram, prefix + sub.id + ".", out);
}

ArmInputs resolve_arm(const AnimationSpec& s, Resolver& r, const engine::Diagram* d) {
  ArmInputs a;
  const auto cuboid = [&](const std::string& attr, const std::string& fallback) {
    const auto text = s.entry(attr);
    if (text && trim(*text) == "none") return std::optional<std::vector<Value>>();
    if (!text && !r.logged(fallback + "[1][1]")) return std::optional<std::vector<Value>>();
    return r.corners(attr, text ? trim(*text) : fallback);
  };
  a.cuboid = cuboid("cuboid", "P_s");
  a.cuboid_after = cuboid("cuboid_after", "P_n");
  // A cuboid on its own (no DhChain in the diagram, none asked for): no arm is drawn.
  const bool cuboid_only = (a.cuboid || a.cuboid_after) && !s.entry("chain") && !s.entry("q");
  std::vector<std::pair<std::string, const blocks::arm::DhChain*>> chains;
  if (d) find_chains(*d, "", chains);
  std::vector<std::string> ids;
  for (const auto& c : chains) ids.push_back(c.first);
  const blocks::arm::DhChain* chain = nullptr;
  if (const auto want = s.entry("chain")) {
    for (const auto& c : chains)
      if (c.first == trim(*want)) chain = c.second, a.chain = c.first;
    if (!chain) {
      const auto close = engine::closest_names(trim(*want), ids, 3);
      r.problems.push_back(problem(
          s, "attribute 'chain': no DhChain " + quote(trim(*want)) + " in the diagram" +
                 (close.empty() ? "" : "; " + engine::did_you_mean(close)),
          ids.empty() ? "" : "DhChain blocks: " + engine::text::list(ids)));
      return a;
    }
  } else {
    for (const auto& c : chains) {
      const std::string& id = c.first;
      if (id == "fk" || (id.size() > 3 && id.compare(id.size() - 3, 3, ".fk") == 0)) {
        chain = c.second, a.chain = id;
        break;
      }
    }
    if (!chain && !chains.empty()) chain = chains.front().second, a.chain = chains.front().first;
    if (!chain && cuboid_only) return a;
    if (!chain) {
      r.problems.push_back(problem(s, "the diagram has no DhChain block to draw the arm with",
                                   "an arm animation draws the DH table of a DhChain block"));
      return a;
    }
  }
  a.table = chain->table();
  const int n = static_cast<int>(a.table.size());
  const std::string q = trim(s.entry("q").value_or("q"));
  if (!s.entry("q") && !r.logged("q[1]")) {
    r.problems.push_back(problem(s, "the run logs no joint angles (no column " + quote("q[1]") + ")",
                                 "log the joint values as q, or name them with q=\"...\""));
  } else if (auto v = r.vector("q", q, n)) {
    a.q = std::move(*v);
  }
  const auto optional_vector = [&](const std::string& attr, const std::string& fallback) {
    const auto text = s.entry(attr);
    if (text && trim(*text) == "none") return std::optional<std::vector<Value>>();
    if (!text && !r.logged(fallback + "[1]")) return std::optional<std::vector<Value>>();
    return r.vector(attr, text ? trim(*text) : fallback, 3);
  };
  a.planned = optional_vector("planned", "p_ref");
  a.tcp = optional_vector("tcp", "p");
  return a;
}

}  // namespace

std::optional<std::string> AnimationSpec::entry(const std::string& name) const {
  for (const auto& [k, v] : entries)
    if (k == name) return v;
  return std::nullopt;
}

AnimationSpec parse_animation(const engine::ExtraElement& e) {
  AnimationSpec s;
  s.loc = e.loc;
  s.id = e.get("id");
  s.kind = e.get("kind");
  if (!e.has("id")) fail(s, "attribute 'id' is required");
  if (!valid_id(s.id))
    fail(s, "id " + quote(s.id) + " may hold only letters, digits, '_', '-' and '.'",
         "the id is the stem of the output files");
  if (!e.has("kind")) fail(s, "attribute 'kind' is required", "kind is cobot or arm");
  if (std::find(kKinds.begin(), kKinds.end(), s.kind) == kKinds.end()) {
    const std::string k = s.kind;
    s.kind.clear();
    fail(s, "kind " + quote(k) + " is not one of cobot, arm");
  }
  std::vector<std::string> known = kCommonAttrs;
  const auto& own = s.kind == "cobot" ? kCobotAttrs : kArmAttrs;
  known.insert(known.end(), own.begin(), own.end());
  for (const auto& [k, v] : e.attributes) {
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      const auto close = engine::closest_names(k, known, 2);
      fail(s, "unknown attribute '" + k + "'" +
                  (close.empty() ? "" : "; " + engine::did_you_mean(close)),
           "attributes of a " + s.kind + " animation: " + engine::text::join(known));
    }
    if (std::find(own.begin(), own.end(), k) != own.end()) s.entries.emplace_back(k, v);
  }
  if (!e.children.empty())
    fail(s, "<animation> has no child elements, found <" + e.children.front().tag + ">");
  const auto positive = [&](const char* name, double& out) {
    if (!e.has(name)) return;
    const std::string t = e.get(name);
    const auto v = to_double(t);
    if (!v || !std::isfinite(*v) || *v <= 0)
      fail(s, std::string(name) + " must be a number > 0, found " + quote(t));
    out = *v;
  };
  positive("fps", s.fps);
  positive("speed", s.speed);
  if (e.has("trail")) {
    double tr = 0;
    positive("trail", tr);
    s.trail = tr;
  }
  if (e.has("size")) {
    const std::string t = trim(e.get("size"));
    const auto x = t.find_first_of("xX");
    const auto w = x == std::string::npos ? std::nullopt : to_int(t.substr(0, x));
    const auto h = x == std::string::npos ? std::nullopt : to_int(t.substr(x + 1));
    if (!w || !h || *w < 16 || *w > 7680 || *h < 16 || *h > 4320)
      fail(s, "size must be \"WxH\" with 16 <= W <= 7680 and 16 <= H <= 4320, found " + quote(t));
    s.width = *w;
    s.height = *h;
  }
  return s;
}

std::vector<AnimationSpec> parse_animations(const engine::Diagram& d) {
  std::vector<AnimationSpec> out;
  std::set<std::string> ids;
  for (const auto& e : d.extras) {
    if (e.tag != "animation") continue;
    AnimationSpec s = parse_animation(e);
    if (!ids.insert(s.id).second) fail(s, "the id is used by an earlier <animation>");
    out.push_back(std::move(s));
  }
  return out;
}

ResolvedAnimation resolve(const AnimationSpec& spec, const std::vector<std::string>& columns,
                          const engine::Diagram* d) {
  ResolvedAnimation out;
  out.spec = spec;
  Resolver r(spec, columns);
  if (spec.kind == "cobot")
    out.cobot = resolve_cobot(spec, r);
  else
    out.arm = resolve_arm(spec, r, d);
  if (!r.problems.empty()) throw DiagramError(r.problems);
  return out;
}

std::vector<ResolvedAnimation> check_animations(const engine::Diagram& d,
                                                const std::vector<std::string>& columns) {
  return check_animations(d, columns, std::nullopt);
}

std::vector<ResolvedAnimation> check_animations(const engine::Diagram& d,
                                                const std::vector<std::string>& columns,
                                                std::optional<double> duration) {
  std::vector<ResolvedAnimation> out;
  std::vector<Diagnostic> problems;
  for (const auto& s : parse_animations(d)) {
    try {
      out.push_back(resolve(s, columns, &d));
    } catch (const DiagramError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
    if (duration)
      if (auto p = frame_count_problem(s, 0.0, *duration)) problems.push_back(std::move(*p));
  }
  if (!problems.empty()) throw DiagramError(problems);
  return out;
}

namespace {

// floor((t1 - t0) fps / speed), as frame_times counts (nullopt: not a count).
std::optional<double> last_frame(double t0, double t1, double fps, double speed) {
  const double n = std::floor((t1 - t0) / (speed / fps) + 1e-9);
  if (!(n >= 0) || !std::isfinite(n)) return std::nullopt;
  return n;
}

// The smallest speed of 3 significant digits at which `duration` at `fps` has at most
// kMaxFrames frames.
double fitting_speed(double duration, double fps) {
  const double want = duration * fps / static_cast<double>(kMaxFrames - 1);
  const int e = static_cast<int>(std::floor(std::log10(want))) - 2;
  const auto round_up = [&](double v, int bump) {
    // v rounded up to 3 digits, plus `bump` units of the last digit; powers of ten that are
    // integers scale without rounding error
    if (e >= 0) {
      const double u = std::pow(10.0, e);
      return (std::ceil(v / u * (1 - 1e-12)) + bump) * u;
    }
    const double p = std::pow(10.0, -e);
    return (std::ceil(v * p * (1 - 1e-12)) + bump) / p;
  };
  double s = round_up(want, 0);
  for (int bump = 1; frame_count(0.0, duration, fps, s) > kMaxFrames && bump < 10; ++bump)
    s = round_up(want, bump);
  return s;
}

}  // namespace

Animation animation_header(const AnimationSpec& spec, ViewKind view) {
  Animation h;
  h.id = spec.id;
  h.kind = spec.kind;
  h.fps = spec.fps;
  h.speed = spec.speed;
  h.width = spec.width;
  h.height = spec.height;
  h.view.kind = view;
  return h;
}

FrameSpan frame_span(const AnimationSpec& spec, const engine::Log& log) {
  if (log.rows() == 0 || !log.kept())
    throw std::invalid_argument("animation '" + spec.id + "': the run has no rows in memory");
  FrameSpan f;
  f.t0 = log.at(0, 0);
  f.t1 = log.at(log.rows() - 1, 0);
  if (const auto p = frame_count_problem(spec, f.t0, f.t1)) throw std::invalid_argument(p->str());
  f.frames = static_cast<std::size_t>(frame_count(f.t0, f.t1, spec.fps, spec.speed));
  return f;
}

long long frame_count(double t0, double t1, double fps, double speed) {
  const auto n = last_frame(t0, t1, fps, speed);
  if (!n) return 1;
  if (*n >= 9e18) return std::numeric_limits<long long>::max();
  return static_cast<long long>(*n) + 1;
}

std::optional<Diagnostic> frame_count_problem(const AnimationSpec& spec, double t0, double t1) {
  const long long n = frame_count(t0, t1, spec.fps, spec.speed);
  if (n <= kMaxFrames) return std::nullopt;
  const double duration = t1 - t0;
  const std::string count = n == std::numeric_limits<long long>::max()
                                ? std::string("more than 9e18")
                                : std::to_string(n);
  return problem(spec,
                 count + " frames (duration " + engine::text::format_number(duration) +
                     " s x fps " + engine::text::format_number(spec.fps) + " / speed " +
                     engine::text::format_number(spec.speed) + ", + 1) are more than the limit of " +
                     std::to_string(kMaxFrames) + " (20 minutes of video at 30 fps); speed=\"" +
                     engine::text::format_number(fitting_speed(duration, spec.fps)) + "\" fits",
                 "the frames number duration x fps / speed + 1: raise speed or lower fps");
}

std::vector<double> frame_times(double t0, double t1, double fps, double speed) {
  const auto n = last_frame(t0, t1, fps, speed);
  if (!n) return {t0};
  const double step = speed / fps;
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(*n) + 1);
  for (long long k = 0; k <= static_cast<long long>(*n); ++k) out.push_back(t0 + k * step);
  return out;
}

Sampler::Sampler(const engine::Log& log) : log_(log) {}

void Sampler::seek(double t) {
  const long long n = log_.kept() ? log_.rows() : 0;
  if (n == 0) {
    row_ = 0;
    w_ = 0;
    return;
  }
  if (row_ >= n) row_ = n - 1;
  while (row_ > 0 && log_.at(row_, 0) > t) --row_;
  while (row_ + 1 < n && log_.at(row_ + 1, 0) <= t) ++row_;
  if (row_ + 1 >= n || log_.at(row_, 0) >= t) {
    w_ = 0;
    return;
  }
  const double t0 = log_.at(row_, 0), t1 = log_.at(row_ + 1, 0);
  w_ = t1 > t0 ? (t - t0) / (t1 - t0) : 0;
}

double Sampler::operator()(const Value& v) const {
  if (v.column < 0) return v.constant;
  const double a = log_.at(row_, v.column);
  if (w_ == 0) return a;
  return a + w_ * (log_.at(row_ + 1, v.column) - a);
}

}  // namespace anim
