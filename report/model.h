#pragma once
// What a conformance report covers (`blocksim report`), read from a report file
// (diagrams/report.json; docs/dissertation.md, "The report file"): the page's title and introduction, the
// documents it checks and, for each, the folder of its facts files (report/facts.h) and
// experiments. The report file documents its own format in its "format" member:
//
//   { "format": ["lines of text saying what each member means"],
//     "title": "blocksim conformance report",
//     "intro": "The simulations of {Doc A} and {Doc B} against the facts ... each figure.",
//     "spec": "SPEC",
//     "other_figures": "Figures the experiments render that no figure section above shows.",
//     "documents": [ {
//         "id": "Doc A", "title": "A Resizable Collaborative Robot", "italic": true,
//         "cite": "{title} ({id})",
//         "folder": "cobot",
//         "facts": ["facts_ch5.json"],      // default: every facts_*.json of the folder
//         "experiments": ["exp_5_3.xml"]    // default: every exp_*.xml of the folder
//     } ],
//     "analyses": [ {                        // optional: control analyses (report/analysis.h)
//         "kind": "steering_loop",           // steering_loop | error_dynamics
//         "id": "analysis_7_5", "title": "...", "after": "fig_7_5",   // placed after that figure
//         "diagram": "cobot/analysis_7_5_steering_loop.xml",
//         "experiment": "cobot/exp_7_3_line_steering_loop.xml",      // whose gains are used
//         "variant": "cobot/exp_7_3_line_resize_damping.xml",        // error_dynamics, optional
//         "sampled": "cobot/analysis_7_5_steering_loop_sampled.xml", // steering_loop, optional
//         "sweep": [0.5, 1, 2]                                       // error_dynamics: G3 values
//     } ] }
//
// Paths are relative to the report file; an unknown member is an error.

#include <string>
#include <vector>

namespace report {

/// The report file `blocksim report` reads when given none (relative to the current directory,
/// the repository root).
inline constexpr const char* kDefaultModelFile = "diagrams/report.json";

struct Document {
  std::string id;     ///< "Doc A": how the introduction refers to it ({Doc A})
  std::string title;  ///< "A Resizable Collaborative Robot"
  bool italic = false;                  ///< the title is set in italics (a book's)
  std::string cite = "{title} ({id})";  ///< how the introduction names it
  std::string folder;                   ///< resolved against the report file's folder
  std::vector<std::string> facts;        ///< facts files, in order (resolved paths)
  std::vector<std::string> experiments;  ///< run even when no fact names them (resolved paths)
};

/// One analysis of the report file: what it computes, from which files, where it is shown.
struct AnalysisEntry {
  std::string kind;        ///< "steering_loop" | "error_dynamics"
  std::string id;          ///< HTML id of the section and stem of its files
  std::string title;       ///< section heading
  std::string after;       ///< figure id whose section it follows ("fig_7_5")
  std::string diagram;     ///< the analysis diagram (resolved path)
  std::string experiment;  ///< the experiment whose gains are used (resolved path)
  std::string variant;     ///< error_dynamics: a second experiment with a resize damping G4
                           ///< (resolved path; "" = none)
  std::string sampled;     ///< steering_loop: the loop as the experiment runs it, sampled
                           ///< (a discrete analysis diagram; resolved path; "" = none)
  std::vector<double> sweep;  ///< error_dynamics: the G3 values linearized
  std::string where;          ///< "report.json: analyses[0] (id)" for messages
};

struct Model {
  std::string path;  ///< the report file ("" for builtin_model())
  std::string title = "blocksim conformance report";
  std::string intro;  ///< text; {ID} cites the document ID
  std::string spec = "SPEC";  ///< the name the page gives the source of the facts
  std::string other_figures;  ///< the note above the figures no figure section shows
  std::vector<Document> documents;
  std::vector<AnalysisEntry> analyses;  ///< report/analysis.h, each after its figure
};

/// Read and check a report file: the members' types, every {ID} of the introduction a document,
/// every document's folder and facts files present. Throws std::runtime_error naming the file
/// and the member ("diagrams/report.json: documents[1] (Doc B): missing \"folder\"").
Model load_model(const std::string& path);

/// The model of a report on `--facts` files alone when there is no report file: a neutral title
/// and introduction, no documents.
Model builtin_model();

/// Every facts file of the model's documents, in order.
std::vector<std::string> facts_files(const Model& m);

/// The introduction as HTML: its text escaped, each {ID} replaced by that document's cite.
std::string intro_html(const Model& m);

}  // namespace report
