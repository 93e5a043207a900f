#pragma once
/// The error an analysis of a compiled diagram (linearize, trim) throws for what it cannot do
/// with it: a DiagramError located at the diagram's file.

#include <string>

#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"

namespace engine {

[[noreturn]] inline void refuse_diagram(const CompiledDiagram& cd, const std::string& message,
                                        const std::string& hint = "") {
  Diagnostic d;
  d.loc.file = cd.file.empty() ? cd.name : cd.file;
  d.message = message;
  d.hint = hint;
  throw DiagramError(d);
}

}  // namespace engine
