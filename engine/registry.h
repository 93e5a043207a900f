#pragma once
/// Block registry: XML type names -> factories and documentation.
///
/// Each block library has a register function (blocks/<category>/register.cpp) that adds its
/// types with a BlockDoc, the block's datasheet. `blocksim blocks [TYPE]` prints the docs.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/attributes.h"
#include "engine/block.h"

namespace engine {

struct PortDoc {
  std::string name;
  std::string dir;          ///< "in" or "out"
  std::string size;         ///< "1", "3", "2x3", "n", "inherited", ...
  std::string unit;         ///< SI unit or "-"
  std::string description;
};

struct ParamDoc {
  std::string name;
  std::string type;           ///< "double", "int", "vector", "matrix", "string", "bool", "expr"
  std::string default_value;  ///< "" when required
  std::string unit;
  std::string description;
  std::string example;        ///< a valid value used by the documentation self-test when required
};

struct BlockDoc {
  std::string type;       ///< XML type name == C++ class name
  std::string category;   ///< sources, math, continuous, discrete, nonlinear, control, cobot, arm
  std::string summary;    ///< one line
  std::vector<PortDoc> ports;
  std::vector<ParamDoc> params;
  std::string equation;   ///< what it computes, plain text
  std::string reference;  ///< equation numbers (dissertation / SPEC), "" for generic blocks
  std::string notes;      ///< states, feedthrough, sample time, events
};

using BlockFactory = std::function<std::unique_ptr<Block>(const std::string& id, Attributes&)>;

class Registry {
 public:
  struct Entry {
    BlockDoc doc;
    BlockFactory factory;
  };

  /// Register a type; a duplicate type name is a programming error (ENGINE_DEMAND).
  void add(BlockDoc doc, BlockFactory factory);
  const Entry* find(const std::string& type) const;
  std::vector<std::string> types() const;
  /// Registered types closest to `type` (edit distance), best first, for "did you mean".
  std::vector<std::string> suggestions(const std::string& type, int max = 3) const;

  /// Build a block; throws ParameterError (bad attribute) or DiagramError-free exceptions from
  /// the factory; unknown types throw std::out_of_range.
  std::unique_ptr<Block> create(const std::string& type, const std::string& id,
                                Attributes& attrs) const;

 private:
  std::map<std::string, Entry> entries_;
};

/// Print one block's documentation (the `blocksim blocks TYPE` format).
std::string format_doc(const BlockDoc& doc);

/// Levenshtein distance, used for suggestions.
int edit_distance(const std::string& a, const std::string& b);

/// Names longer than this get no "did you mean" (the work of closest_names stays bounded).
inline constexpr std::size_t kSuggestMaxLength = 256;

/// Candidates within `max_distance` edits of `name` (case-insensitive), best first (ties keep
/// the candidates' order), at most `max_count`. Used for every "did you mean" in the engine.
/// Bounded work: nothing for a `name` longer than kSuggestMaxLength; candidates whose length
/// differs by more than `max_distance` are skipped; the distance is computed in a band of
/// width 2 * max_distance + 1, so a call costs O(candidates * |name| * max_distance).
std::vector<std::string> closest_names(const std::string& name,
                                       const std::vector<std::string>& candidates,
                                       int max_distance, int max_count = 3);

/// "did you mean 'a'?", "did you mean 'a' or 'b'?", "did you mean 'a', 'b' or 'c'?"; "" when
/// `names` is empty.
std::string did_you_mean(const std::vector<std::string>& names);

}  // namespace engine
