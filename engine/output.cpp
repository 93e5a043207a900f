#include "engine/output.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace engine {

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string part = path + ".part";
  {
    std::ofstream f(part, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write '" + part + "': " + std::strerror(errno));
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.flush();
    if (!f) {
      std::remove(part.c_str());
      throw std::runtime_error("cannot write '" + part + "': " + std::strerror(errno));
    }
  }
  if (std::rename(part.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(part.c_str());
    throw std::runtime_error("cannot rename '" + part + "' to '" + path + "': " + why);
  }
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string csv_text(const Log& log) {
  std::string s;
  s.reserve(static_cast<std::size_t>(log.rows() + 1) * static_cast<std::size_t>(log.cols()) * 12);
  for (int c = 0; c < log.cols(); ++c) {
    if (c) s += ',';
    s += log.columns[c];
  }
  s += '\n';
  char buf[32];
  for (int r = 0; r < log.rows(); ++r) {
    for (int c = 0; c < log.cols(); ++c) {
      if (c) s += ',';
      const double v = log.at(r, c);
      if (std::isfinite(v)) {
        const auto res = std::to_chars(buf, buf + sizeof buf, v);
        s.append(buf, res.ptr);
      } else {
        s += format_double(v);
      }
    }
    s += '\n';
  }
  return s;
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

namespace {
std::string num(double v) {
  return std::isfinite(v) ? format_double(v) : json_string(format_double(v));
}
}  // namespace

std::string metadata_json(const CompiledDiagram& cd, const RunResult& r,
                          const MetadataExtras& extras, const MetadataExtras& json_fields) {
  std::ostringstream o;
  const auto& s = r.settings;
  const auto& st = r.stats;
  const Diagram& d = *cd.source;
  o << "{\n";
  o << "  \"diagram\": " << json_string(cd.file) << ",\n";
  o << "  \"name\": " << json_string(cd.name) << ",\n";
  o << "  \"content_hash\": " << json_string(d.source_hash) << ",\n";
  o << "  \"completed\": " << (r.completed ? "true" : "false") << ",\n";
  o << "  \"interrupted\": " << (r.interrupted ? "true" : "false") << ",\n";
  o << "  \"t_end\": " << num(s.t_end) << ",\n";
  o << "  \"t_reached\": " << num(r.t_reached) << ",\n";
  o << "  \"error\": " << (r.error ? json_string(r.error->what()) : "null") << ",\n";
  o << "  \"solver\": {\n";
  o << "    \"method\": " << json_string(s.solver.method) << ",\n";
  o << "    \"integrator\": " << json_string(r.integrator) << ",\n";
  const bool adaptive = s.solver.method.rfind("cvode", 0) == 0;
  o << "    \"rtol\": " << (adaptive ? num(s.solver.rtol) : "null") << ",\n";
  o << "    \"atol\": " << (adaptive ? num(s.solver.atol) : "null") << ",\n";
  o << "    \"max_step\": "
    << (adaptive ? (s.solver.max_step > 0 ? num(s.solver.max_step) : "\"unlimited\"") : "null")
    << ",\n";
  o << "    \"step\": " << (adaptive ? "null" : num(s.solver.fixed_step)) << ",\n";
  o << "    \"output_step\": " << num(s.output_step) << "\n";
  o << "  },\n";
  o << "  \"statistics\": {\n";
  o << "    \"steps\": " << st.solver.steps << ",\n";
  o << "    \"rhs_evals\": " << st.solver.rhs_evals << ",\n";
  o << "    \"jac_evals\": " << st.solver.jac_evals << ",\n";
  o << "    \"error_test_failures\": " << st.solver.error_test_failures << ",\n";
  o << "    \"nonlinear_iterations\": " << st.solver.nonlinear_iterations << ",\n";
  o << "    \"nonlinear_conv_failures\": " << st.solver.nonlinear_conv_failures << ",\n";
  o << "    \"root_evals\": " << st.solver.root_evals << ",\n";
  o << "    \"solver_reinits\": " << st.solver.reinits << ",\n";
  o << "    \"major_steps\": " << st.major_steps << ",\n";
  o << "    \"zero_crossing_events\": " << st.zero_crossing_events << ",\n";
  o << "    \"discrete_hits\": " << st.discrete_hits << ",\n";
  o << "    \"engine_rhs_calls\": " << st.rhs_calls << ",\n";
  o << "    \"output_rows\": " << st.output_rows << "\n";
  o << "  },\n";
  o << "  \"wall_seconds\": " << num(st.wall_seconds) << ",\n";
  o << "  \"blocks\": " << cd.num_blocks() << ",\n";
  o << "  \"states\": " << cd.tables.num_x << ",\n";
  o << "  \"columns\": [";
  for (int c = 0; c < r.log.cols(); ++c) o << (c ? ", " : "") << json_string(r.log.columns[c]);
  o << "],\n";
  o << "  \"parameters\": {";
  for (std::size_t i = 0; i < d.params.size(); ++i)
    o << (i ? ", " : "") << json_string(d.params[i].name) << ": " << json_string(d.params[i].value);
  o << "}";
  for (const auto& [k, v] : extras) o << ",\n  " << json_string(k) << ": " << json_string(v);
  for (const auto& [k, v] : json_fields) o << ",\n  " << json_string(k) << ": " << v;
  o << "\n}\n";
  return o.str();
}

}  // namespace engine
