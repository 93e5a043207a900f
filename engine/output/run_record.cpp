#include "engine/output/run_record.h"

#include <ctime>
#include <filesystem>

#include "engine/output/output.h"
#include "engine/loading/parameters.h"

#include "engine/output/run_record_version.h"  // generated at configure time (engine/CMakeLists.txt)

namespace engine {

const char* blocksim_version() { return BLOCKSIM_VERSION; }
const char* blocksim_source_commit() { return BLOCKSIM_SOURCE_COMMIT; }

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string relative_to_top(const std::string& file, const std::string& top) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(top).parent_path();
  const fs::path rel = fs::path(file).lexically_relative(dir.empty() ? fs::path(".") : dir);
  return rel.empty() ? file : rel.generic_string();
}

std::vector<std::pair<std::string, std::string>> record_fields(const Diagram& top,
                                                               const RecordInfo& info) {
  std::vector<std::pair<std::string, std::string>> f;
  f.emplace_back("blocksim_version", json_string(blocksim_version()));
  f.emplace_back("source_commit", json_string(blocksim_source_commit()));
  f.emplace_back("start_time", json_string(info.start_time));
  f.emplace_back("run_name", json_string(info.run_name));
  std::error_code ec;  // relative paths in "diagram" and "argv" are relative to it
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  f.emplace_back("cwd", json_string(ec ? "" : cwd.string()));
  std::string argv = "[";
  for (std::size_t i = 0; i < info.argv.size(); ++i)
    argv += (i ? ", " : "") + json_string(info.argv[i]);
  f.emplace_back("argv", argv + "]");
  std::string ov = "{";
  for (std::size_t i = 0; i < info.overrides.size(); ++i)
    ov += (i ? ", " : "") + json_string(info.overrides[i].first) + ": " +
          json_string(info.overrides[i].second);
  f.emplace_back("overrides", ov + "}");
  std::string files = "[";
  std::string resolved = "{";
  if (top.parameters) {
    const auto& t = *top.parameters;
    for (std::size_t i = 0; i < t.files.size(); ++i)
      files += std::string(i ? "," : "") + "\n    {\"path\": " +
               json_string(relative_to_top(t.files[i].path, top.file())) +
               ", \"sha256\": " + json_string(t.files[i].sha256) + "}";
    if (!t.files.empty())
      files += "\n  ";
    for (std::size_t i = 0; i < t.entries().size(); ++i)
      resolved += std::string(i ? "," : "") + "\n    " + json_string(t.entries()[i].path) +
                  ": " + json_string(t.entries()[i].value);
    if (!t.entries().empty())
      resolved += "\n  ";
  }
  f.emplace_back("files", files + "]");
  std::string plugins = "[";
  if (top.parameters) {
    const auto& ps = top.parameters->plugins;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      std::error_code pec;
      const std::filesystem::path canon = std::filesystem::canonical(ps[i].path, pec);
      plugins += std::string(i ? "," : "") + "\n    {\"file\": " + json_string(ps[i].file) +
                 ", \"path\": " + json_string(pec ? ps[i].path : canon.string()) +
                 ", \"sha256\": " + json_string(ps[i].sha256) + "}";
    }
    if (!ps.empty()) plugins += "\n  ";
  }
  f.emplace_back("plugins", plugins + "]");
  if (!info.initial.empty()) {
    std::error_code iec;
    const std::filesystem::path canon = std::filesystem::canonical(info.initial, iec);
    f.emplace_back("initial", "{\"file\": " + json_string(info.initial) + ", \"path\": " +
                                  json_string(iec ? info.initial : canon.string()) +
                                  ", \"sha256\": " + json_string(info.initial_sha256) + "}");
  }
  std::string dirs = "[";
  if (top.parameters)
    for (std::size_t i = 0; i < top.parameters->include_dirs.size(); ++i)
      dirs += (i ? ", " : "") + json_string(top.parameters->include_dirs[i]);
  f.emplace_back("include_paths", dirs + "]");
  f.emplace_back("resolved", resolved + "}");
  return f;
}

}  // namespace engine
