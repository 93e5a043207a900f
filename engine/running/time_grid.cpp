#include "engine/running/time_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace engine {

namespace {

/// Best rational approximation p/q of x with q <= max_den (continued fractions). Every
/// product is checked; a convergent that would overflow ends the expansion.
bool to_rational(double x, long long max_den, long long& p, long long& q) {
  if (!(x > 0.0) || !std::isfinite(x) || x > 1e15) return false;
  long long h0 = 0, h1 = 1, k0 = 1, k1 = 0;
  double v = x;
  for (int i = 0; i < 64; ++i) {
    const double a_d = std::floor(v);
    if (a_d > 1e15) break;
    const long long a = static_cast<long long>(a_d);
    long long h2, k2;
    if (__builtin_mul_overflow(a, h1, &h2) || __builtin_add_overflow(h2, h0, &h2) ||
        __builtin_mul_overflow(a, k1, &k2) || __builtin_add_overflow(k2, k0, &k2))
      break;
    if (k2 > max_den) break;
    h0 = h1;
    h1 = h2;
    k0 = k1;
    k1 = k2;
    if (std::abs(static_cast<double>(h1) / static_cast<double>(k1) - x) <= 1e-12 * x) break;
    const double frac = v - a_d;
    if (frac < 1e-15) break;
    v = 1.0 / frac;
  }
  p = h1;
  q = k1;
  return q > 0 && std::abs(static_cast<double>(p) / static_cast<double>(q) - x) <= 1e-12 * x;
}

/// Largest tick count the engine counts to: tick k's time is (k * num) / den in 64 bits.
constexpr long long kMaxTicks = 4000000000000000000LL;  // 4e18 < 2^63 ~ 9.22e18, with margin

DiagramError grid_error(const SourceLoc& loc, std::string message, std::string hint) {
  Diagnostic dg;
  dg.loc = loc;
  dg.message = std::move(message);
  dg.hint = std::move(hint);
  return DiagramError(dg);
}

}  // namespace

Tick common_tick(const std::vector<double>& durations, const std::string& where) {
  const SourceLoc loc{where, 0, 0};
  const std::string hint =
      "use sample times, output_step and step that are simple multiples of one another "
      "(e.g. 0.001, 0.01, 0.05)";
  long long num = 0, den = 1;  // running gcd as num/den
  double first = 0.0;
  for (double d : durations) {
    if (!(d > 0.0)) continue;
    long long p, q;
    if (!to_rational(d, 1000000000LL, p, q))
      throw grid_error(loc,
                       "time " + format_double(d) +
                           " s is not a ratio of integers with a denominator <= 1e9 (and a "
                           "value <= 1e15 s); sample times, output_step and step must be "
                           "commensurate",
                       hint);
    if (num == 0) {
      num = p;
      den = q;
      first = d;
      continue;
    }
    // gcd(num/den, p/q) = gcd(num * (l/den), p * (l/q)) / l with l = lcm(den, q); every
    // product checked (std::lcm itself would wrap silently).
    const long long g0 = std::gcd(den, q);
    long long l = 0, a = 0, b = 0;
    const bool overflow = __builtin_mul_overflow(den / g0, q, &l) ||
                          __builtin_mul_overflow(num, l / den, &a) ||
                          __builtin_mul_overflow(p, l / q, &b) || l > kMaxTicks ||
                          a > kMaxTicks || b > kMaxTicks;
    if (overflow)
      throw grid_error(loc,
                       "sample times are not commensurate: " + format_double(first) + " s and " +
                           format_double(d) + " s (with the times before) have a common tick "
                           "finer than 64-bit tick counting can represent (1/" +
                           std::to_string(den) + " s and 1/" + std::to_string(q) + " s)",
                       hint);
    num = std::gcd(a, b);
    den = l;
    const long long g = std::gcd(num, den);
    num /= g;
    den /= g;
  }
  if (num == 0) return {1, 1};
  return {num, den};
}

TimeGrid plan_time_grid(const CompiledDiagram& cd, const RunSettings& s) {
  const SourceLoc loc = s.loc.known() ? s.loc : SourceLoc{cd.file.empty() ? cd.name : cd.file, 0, 0};
  TimeGrid g;
  std::vector<double> durations{s.output_step};
  for (const Rate& r : cd.rates) {
    durations.push_back(r.period);
    if (r.offset > 0.0) durations.push_back(r.offset);
  }
  const solvers::SolverInfo* info = solvers::find_solver(s.solver.method);
  if (info && info->fixed_step()) durations.push_back(s.solver.fixed_step);
  try {
    g.tick = common_tick(durations, loc.file);
  } catch (const DiagramError& e) {
    std::vector<Diagnostic> ds = e.diagnostics();
    for (Diagnostic& dg : ds) dg.loc = loc;
    throw DiagramError(ds);
  }
  const double tick_s = static_cast<double>(g.tick.num) / static_cast<double>(g.tick.den);
  // Ticks of a duration (exact for the durations above: each is a multiple of the tick, and
  // common_tick bounded their counts).
  auto ticks_of = [&](double d) {
    return std::llround(d * static_cast<double>(g.tick.den) / static_cast<double>(g.tick.num));
  };
  g.out_ticks = ticks_of(s.output_step);
  long long max_period = g.out_ticks;
  for (const Rate& r : cd.rates) {
    g.rate_period.push_back(ticks_of(r.period));
    g.rate_offset.push_back(ticks_of(r.offset));
    max_period = std::max(max_period, g.rate_period.back());
  }
  // Every tick the run counts is below end + one period (the next hit after t_end); its time
  // is computed as (k * num) / den. All of it must fit in 64 bits.
  const double limit = static_cast<double>(kMaxTicks / g.tick.num - max_period);
  const double end_ticks = std::ceil(s.t_end / tick_s);
  if (!(end_ticks < limit)) {
    const double t_max = limit * tick_s;
    throw grid_error(
        loc,
        "the time grid of this run cannot be represented: t_end = " + format_double(s.t_end) +
            " s is " + format_double(end_ticks) + " ticks of " + format_double(tick_s) +
            " s (the common tick of output_step = " + format_double(s.output_step) +
            " s and the sample times), more than the " + format_double(limit) +
            " that 64-bit tick counting represents; with this grid t_end can be at most " +
            format_double(t_max) + " s",
        "shorten t_end, or use a coarser output_step / sample times");
  }
  g.end_ticks = static_cast<long long>(end_ticks);
  // Output rows: k * out_ticks <= end_ticks, and out_time(k) <= t_end.
  g.out_k_max = g.end_ticks / g.out_ticks;
  while (g.out_k_max > 0 && g.tick.time(g.out_k_max * g.out_ticks) > s.t_end) --g.out_k_max;
  return g;
}

}  // namespace engine
