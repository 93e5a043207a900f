#pragma once
/// Error types of the engine, one per phase, carrying where/which/expected/got as data.
///
///   DiagramError     load and compile: XML file:line, block id and type, port, message, hint
///   SimulationError  run: time reached, solver flag, block and signal that went wrong
///   ParameterError   thrown by block constructors for a rejected parameter; the loader wraps
///                    it into a DiagramError with the XML location
///
/// User mistakes throw; broken invariants hit ENGINE_DEMAND (always on, never compiled out).

#include <source_location>
#include <stdexcept>
#include <string>
#include <vector>

namespace engine {

/// Where something was written: an XML file and line (column when known), or a C++ call site.
struct SourceLoc {
  std::string file;  ///< XML path or C++ source file; empty when unknown
  int line = 0;      ///< 1-based; 0 when unknown
  int column = 0;    ///< 1-based; 0 when unknown

  static SourceLoc here(const std::source_location& sl = std::source_location::current()) {
    return {sl.file_name(), static_cast<int>(sl.line()), 0};
  }
  bool known() const { return !file.empty(); }
  /// "file:line" or "file:line:column" or "" when unknown.
  std::string str() const;
};

/// One problem found while loading or compiling a diagram.
struct Diagnostic {
  SourceLoc loc;
  std::string block;       ///< block id (qualified), may be empty
  std::string block_type;  ///< block type, may be empty
  std::string port;        ///< port name, may be empty
  std::string message;     ///< what was expected and what was found
  std::string hint;        ///< how to fix it, may be empty
  /// "file:line: block 'id' (Type): message\n  hint: ..."
  std::string str() const;
};

/// Load or compile failure; holds every problem found (compile collects them all).
class DiagramError : public std::runtime_error {
 public:
  explicit DiagramError(Diagnostic d);
  explicit DiagramError(std::vector<Diagnostic> ds);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// Run-time failure (solver failure, non-finite signal, callback error).
class SimulationError : public std::runtime_error {
 public:
  struct Info {
    std::string diagram;     ///< diagram file or name
    double t = 0.0;          ///< time reached
    std::string flag_name;   ///< solver flag, e.g. CV_CONV_FAILURE; empty if not a solver failure
    int flag = 0;
    std::string block;       ///< block blamed, may be empty
    std::string block_type;
    std::string signal;      ///< output or state that went wrong, may be empty
    std::string detail;      ///< e.g. "is NaN", "has the largest weighted local error"
  };
  explicit SimulationError(Info info);
  const Info& info() const { return info_; }

 private:
  Info info_;
};

/// A rejected block parameter (thrown by block constructors, wrapped by the loader).
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string parameter, const std::string& message)
      : std::invalid_argument(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

/// Shortest decimal form of a double that reads back to the same value ("0.1", "1e-10",
/// "-0", "nan", "inf"), for every number printed in a message (defined in output.cpp).
std::string format_double(double v);

[[noreturn]] void demand_failed(const char* cond, const char* file, int line);

}  // namespace engine

/// Invariant check, always on (unlike assert). For broken invariants, never for user input.
#define ENGINE_DEMAND(cond) \
  ((cond) ? static_cast<void>(0) : ::engine::demand_failed(#cond, __FILE__, __LINE__))
