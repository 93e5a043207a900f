#include "engine/infra/errors.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "engine/infra/text.h"

namespace engine {

std::string SourceLoc::str() const {
  if (file.empty()) return "";
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && column > 0) s += ":" + std::to_string(column);
  return s;
}

std::string Diagnostic::str() const {
  // Quoted user text (ids, addresses, expressions) is clipped here as well as where it is
  // quoted: a 1 MB id pasted into a compile message still prints as 200 characters.
  std::string s;
  if (loc.known()) s += text::clip(loc.str()) + ": ";
  if (!block.empty()) {
    s += "block " + text::quote(block);
    if (!block_type.empty()) s += " (" + block_type + ")";
    s += ": ";
  }
  s += text::clip_quoted(message);
  if (!hint.empty()) s += "\n  hint: " + text::clip_quoted(hint);
  return s;
}

namespace {
std::string join(const std::vector<Diagnostic>& ds) {
  std::string s;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    if (i) s += "\n";
    s += ds[i].str();
  }
  if (ds.size() > 1) s += "\n" + std::to_string(ds.size()) + " problems";
  return s;
}

std::string format_sim(const SimulationError::Info& i) {
  std::ostringstream os;
  os.precision(10);
  if (!i.diagram.empty()) os << i.diagram << ": ";
  os << "simulation failed at t = " << i.t << " s";
  if (!i.flag_name.empty()) os << ": " << i.flag_name << " (" << i.flag << ")";
  if (!i.block.empty()) {
    os << ";\n  block '" << i.block << "'";
    if (!i.block_type.empty()) os << " (" << i.block_type << ")";
    if (!i.signal.empty()) os << " " << i.signal;
  }
  if (!i.detail.empty()) os << (i.block.empty() ? ": " : " ") << i.detail;
  return os.str();
}
}  // namespace

DiagramError::DiagramError(Diagnostic d) : DiagramError(std::vector<Diagnostic>{std::move(d)}) {}

DiagramError::DiagramError(std::vector<Diagnostic> ds)
    : std::runtime_error(join(ds)), diagnostics_(std::move(ds)) {}

SimulationError::SimulationError(Info info)
    : std::runtime_error(format_sim(info)), info_(std::move(info)) {}

void demand_failed(const char* cond, const char* file, int line) {
  std::fprintf(stderr, "blocksim: internal invariant violated: %s at %s:%d\n", cond, file, line);
  std::abort();
}

}  // namespace engine
