#pragma once
// The facts of the conformance report (`blocksim report`): one JSON file per chapter (the report
// file diagrams/report.json names their folders: diagrams/cobot/facts_ch5.json, ...,
// diagrams/arm/facts_ch2.json), read by the report and, through it, by the test suite (ctest
// `report.facts`), so that each check of a SPEC number is written once, as data. Schema (docs/dissertation.md,
// "Facts files"):
//
//   { "chapter": "5", "title": "...", "source": "SPEC.md ...",
//     "errata": { "ER-11": "units of beta(s): ...", "P-1": "...", ... },   ids -> one line each
//     "figures": [ {
//         "id": "fig_5_9", "number": "5.9", "title": "straight line: paths",
//         "experiments": ["exp_5_3_line_free_resize.xml"],  // paths relative to this file;
//                                    // the first is the one facts are evaluated on by default
//         "figure_files": ["fig_5_9"],  // <figure> ids those experiments render (default [id])
//         "diagram": "fig_5_1_kinematics.xml", "depth": 1,  // the block picture (default: the
//                                    // first experiment; depth as `blocksim draw --depth`)
//         "spec": { "section": "6, Fig 5.9", "text": "SPEC's description, condensed" },
//         "errata": ["ER-11"], "proposals": ["P-2"],
//         "note": "...",             // optional remark; a figure with neither experiments nor
//                                    // diagram (an illustration, the hardware) needs one
//         "facts": [ {
//             "statement": "max |r_1,s - r_1,r| (integrated = reference wheel path)",
//             "tag": "[V]",
//             "spec_value": 0, "metric": "max(sqrt((x1-x1_ref)^2 + (y1-y1_ref)^2))",
//             "compare": "near",            // near (default) | "<=" | ">="
//             "tol": { "abs": 1e-9 },       // and/or "rel"; pass: |m - v| <= abs + rel |v|
//             "why": "SPEC A.4: engine tolerance for RK4 at 1 ms",
//             "experiment": "..."           // optional: another of the figure's experiments
//         } ] } ] }
//
// "<=" passes when measured <= spec_value + tolerance, ">=" when measured >= spec_value -
// tolerance (a bound SPEC states, e.g. "stays within [0.403, 0.520]"). A metric is an
// engine::Metric (engine/output/metrics.h) over the experiment's logged columns.

#include <optional>
#include <string>
#include <vector>

#include "engine/running/simulation.h"

namespace report {

struct FactTolerance {
  double abs = 0.0;
  double rel = 0.0;
};

struct Fact {
  std::string statement;
  std::string tag;           ///< "[D]", "[V]", "[P-2][V]", ... ("" if not given)
  double spec_value = 0.0;
  std::string metric;        ///< engine::Metric text
  std::string compare = "near";  ///< near | <= | >=
  FactTolerance tol;
  std::string why;           ///< why this tolerance
  std::string experiment;    ///< path of the experiment it is evaluated on (resolved)
  std::string where;         ///< "facts_ch5.json: figures[3].facts[1]" for messages
};

struct FigureEntry {
  std::string id, number, title;
  std::vector<std::string> experiments;   ///< resolved paths (may be empty: a block diagram)
  std::vector<std::string> figure_files;  ///< <figure> ids rendered by the experiments
  std::string diagram;                    ///< resolved path of the diagram pictured
  std::optional<int> depth;
  std::string spec_section, spec_text;
  std::vector<std::string> errata, proposals;
  std::string note;  ///< "note": what the project does with a figure it does not simulate
  std::vector<Fact> facts;
};

struct FactsFile {
  std::string path, chapter, title, source;
  std::vector<std::pair<std::string, std::string>> notes;  ///< "errata": ER-n / P-n -> text
  std::vector<FigureEntry> figures;
};

/// Read and check one facts file: every figure has id and number, every fact a statement,
/// spec_value, metric (parsed with engine::Metric), a tolerance with its reason; experiment and
/// diagram paths are resolved against the file's folder and must exist. Throws
/// std::runtime_error naming the file and the element ("facts_ch5.json: figures[3] (fig_5_9)
/// .facts[1]: missing \"why\" (the reason for the tolerance)").
FactsFile load_facts(const std::string& path);

/// The outcome of one fact.
struct FactResult {
  double measured = 0.0;
  bool evaluated = false;  ///< false: the metric could not be evaluated (see error)
  bool pass = false;
  std::string error;       ///< MetricError text, or why there is no log
};

/// Whether `measured` satisfies the fact (NaN never does).
bool fact_holds(const Fact& f, double measured);

/// Evaluate `f` on `log` (nullptr: the experiment has no results; `why_missing` says why).
FactResult evaluate_fact(const Fact& f, const engine::Log* log, const std::string& why_missing);

/// A run's CSV (`blocksim run` output: header row, then numbers) as a Log with every row kept.
/// Throws std::runtime_error naming the file and line of a malformed row.
engine::Log read_csv_log(const std::string& path);

/// "±1e-3", "±1e-10 rel", "±(1e-12 + 1e-10 rel)", with "≤ v +" / "≥ v −" for bounds.
std::string describe_tolerance(const Fact& f);

}  // namespace report
