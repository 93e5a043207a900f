#pragma once
/// Load a diagram from XML (format: docs/xml-format.md).
///
///   <diagram name="..." t_end="20" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.01">
///     <param name="mu" value="1"/>
///     <block id="x1" type="Integrator" x0="2"/>
///     <subsystem id="k1" file="fig_5_4_steering_rate.xml" alpha="-pi/6"/>
///     <subsystem id="inner"> <inport name="u"/> ... <outport name="y" from="g.out"/> </subsystem>
///     <connect from="x2.out" to="x1.in"/>
///     <log signal="x1.out" name="x"/>
///   </diagram>
///
/// Parameters: `<param>` values are expressions over earlier parameters. A file subsystem sees
/// only its own parameters (its attributes override them, evaluated in the including scope); an
/// inline subsystem also sees the enclosing scope. `--set` overrides parameters and block
/// attributes by their dotted path in the flattened diagram ("mu", "loop.G3", "loop.plant.q0";
/// engine/loading/parameters.h says what each means); the table of every settable path is left on the
/// top Diagram (Diagram::parameters).
/// Every problem throws DiagramError with file:line[:column], block id/type and a hint.
///
/// Limits and include policy (docs/xml-format.md, "Limits and include policy"):
/// - subsystems (inline or file) nest at most kMaxNesting levels below the top diagram;
/// - a diagram file is a regular file of at most kMaxFileBytes (no directory, device, FIFO);
/// - `<plugin file=...>` (a block plugin, engine/loading/plugins.h) is found and allowed as a
///   subsystem file is; its types serve the whole load, wherever in the hierarchy it stands;
/// - `<subsystem file=...>` is found relative to the including file, else in the include
///   directories in order; after canonicalisation (symlinks, `..`) it must lie inside the top
///   diagram's directory tree or an include directory: LoadOptions::include_paths (the CLI's
///   `--include-path DIR`), then the colon-separated `BLOCKSIM_PATH` environment variable,
///   then the installed diagrams (installed_diagrams_dir());
/// - a relative top file that is not in the current directory is looked for in the same
///   directories, in that order (`blocksim run cobot/exp_7_3_line.xml` anywhere, once installed).

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "engine/model/diagram.h"
#include "engine/model/registry.h"

namespace engine {

/// Deepest nesting of subsystems below the top diagram ("subsystems nested deeper than 256").
inline constexpr int kMaxNesting = 256;
/// Largest diagram file read (64 MiB); a larger file is refused before it is read.
inline constexpr long long kMaxFileBytes = 64ll * 1024 * 1024;

struct LoadOptions {
  /// Overrides by path (`--set path=value`, engine/loading/parameters.h); an unknown path is an error
  /// with the closest paths as suggestions.
  std::vector<std::pair<std::string, std::string>> overrides;
  /// Element tags the engine does not use but keeps verbatim in Diagram::extras: set {"figure"}
  /// to load experiment files (their <figure> declarations, plot/figure.h). Any other unknown
  /// element is an error. blocksim::Model (engine/model.h) keeps figures by default.
  std::set<std::string> extra_tags;
  /// Directories `<subsystem file=...>` may read besides the top diagram's directory tree
  /// (searched, in order, for a relative file not found beside the including file). Each must
  /// be an existing directory.
  std::vector<std::string> include_paths;
  /// Also allow (and search) the directories of the `BLOCKSIM_PATH` environment variable
  /// (colon-separated; empty and non-existent entries are skipped), after include_paths, and
  /// after them the installed diagrams (installed_diagrams_dir()).
  bool use_blocksim_path = true;
  /// Block plugins to load before the diagram (engine/loading/plugins.h), as `--plugin FILE`:
  /// paths as given (relative to the current directory). Their types, and those of the
  /// diagram's <plugin file=...> elements, are added to a copy of the registry the load was
  /// given; that copy is left in the diagram's ParameterTable::registry.
  std::vector<std::string> plugins;
  /// The file name in the messages about an entry of `plugins` ("--plugin" on the command line).
  std::string plugin_origin = "plugins";
};

/// The diagrams installed with blocksim: `share/blocksim/diagrams` of the prefix the engine is
/// installed in, found relative to libblocksim.so (or the program the engine is linked into),
/// so an installed tree works wherever it is unpacked; in a pip-installed Python package the
/// same layout lies inside the package directory. Canonical; "" when there is no such directory
/// (a build tree).
std::string installed_diagrams_dir();

/// The directories a load with `options` searches, in order: the existing include_paths, then
/// (with use_blocksim_path) BLOCKSIM_PATH's existing entries and installed_diagrams_dir(), all
/// canonical.
std::vector<std::string> diagram_search_dirs(const LoadOptions& options);

/// `path` itself when it is empty, absolute or exists; else the first regular file
/// `dir/path` over diagram_search_dirs(options); else `path` (whose load then says it is missing).
std::string find_diagram_file(const std::string& path, const LoadOptions& options);

/// Load `path` and every subsystem file it includes (relative to the including file). A
/// relative `path` that does not exist is looked for with find_diagram_file().
std::unique_ptr<Diagram> load_diagram(const std::string& path, const Registry& registry,
                                      const LoadOptions& options = {});

/// Load from text; `path` names it in messages and anchors relative subsystem files: the
/// include root is the directory of `path` (the current directory when `path` has none).
std::unique_ptr<Diagram> load_diagram_text(const std::string& text, const std::string& path,
                                           const Registry& registry,
                                           const LoadOptions& options = {});

}  // namespace engine
