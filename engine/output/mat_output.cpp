#include "engine/output/mat_output.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "engine/output/output.h"

#ifdef BLOCKSIM_HAVE_MATIO
#include <filesystem>

#include "engine/output/mat_plugin/mat_plugin.h"
#include "engine/output/output.h"
#include "engine/infra/file_read.h"
#include "engine/infra/shared_object.h"
#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#endif

namespace engine {

namespace {

/// MATLAB's keywords (iskeyword): not usable as variable or field names.
bool matlab_keyword(const std::string& v) {
  static const char* const kKeywords[] = {
      "break",    "case",      "catch",  "classdef", "continue", "else",     "elseif",
      "end",      "for",       "function", "global", "if",       "otherwise", "parfor",
      "persistent", "return",  "spmd",   "switch",   "try",      "while"};
  for (const char* k : kKeywords)
    if (v == k) return true;
  return false;
}

constexpr std::size_t kMaxName = 63;  // MATLAB's namelengthmax

/// `name` as a MATLAB identifier: a letter, then letters, digits and '_' (every other byte
/// '_'), not a keyword, at most 63 characters.
std::string variable_name(const std::string& name) {
  std::string v;
  for (const char ch : name) {
    const unsigned char c = static_cast<unsigned char>(ch);
    v += (c < 0x80 && (std::isalnum(c) || c == '_')) ? ch : '_';
  }
  if (v.empty() || !std::isalpha(static_cast<unsigned char>(v[0]))) v = "s_" + v;
  if (matlab_keyword(v)) v += '_';
  if (v.size() > kMaxName) v.resize(kMaxName);
  return v;
}

/// variable_name(`name`), made different from every name in `taken` by a suffix _2, _3, ...
/// (the name cut to keep 63 characters); added to `taken`.
std::string unique_variable_name(const std::string& name, std::vector<std::string>& taken) {
  const std::string base = variable_name(name);
  std::string v = base;
  for (int k = 2; std::find(taken.begin(), taken.end(), v) != taken.end(); ++k) {
    const std::string suffix = "_" + std::to_string(k);
    v = base.substr(0, kMaxName - suffix.size()) + suffix;
  }
  taken.push_back(v);
  return v;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> mat_variables(
    const std::vector<std::string>& signals) {
  std::vector<std::string> taken{"t", "run"};
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : signals) out.emplace_back(unique_variable_name(s, taken), s);
  return out;
}

#ifdef BLOCKSIM_HAVE_MATIO

namespace {

/// The loaded plugin, or why it could not be loaded.
struct MatPlugin {
  const blocksim_mat_api* api = nullptr;
  std::string error;
};

/// The directory of the file this code is in: the blocksim executable, or the Python module.
std::filesystem::path mat_host_dir() {
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&mat_host_dir), &info, reinterpret_cast<void**>(&map),
              RTLD_DL_LINKMAP) != 0 &&
      map && map->l_name && map->l_name[0] != '\0')
    return std::filesystem::path(map->l_name).parent_path();
  std::error_code ec;  // the main program: its link map has no name
  return std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
}

/// BLOCKSIM_MAT_PLUGIN_NAME next to the host (the build tree; the Python package, which
/// installs a copy), then in BLOCKSIM_MAT_PLUGIN_RELDIR from it (the install tree: bin/ ->
/// lib/blocksim/). Loaded once per process and never unloaded; it holds no state of a run.
MatPlugin load_mat_plugin() {
  const std::filesystem::path dir = mat_host_dir();
  MatPlugin p;
  p.error = "the .mat writer plugin could not be loaded (tried";
  for (const std::filesystem::path& file :
       {dir / BLOCKSIM_MAT_PLUGIN_NAME,
        dir / BLOCKSIM_MAT_PLUGIN_RELDIR / BLOCKSIM_MAT_PLUGIN_NAME}) {
    if (const std::string why = engine::shared_object_problem(file); !why.empty()) {
      p.error += " " + why + ";";
      continue;
    }
    void* h = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    const char* err = h ? nullptr : dlerror();
    std::string reason = err ? err : "unknown error";  // dlopen's message names the file
    if (h) {
      auto* entry =
          reinterpret_cast<const blocksim_mat_api* (*)()>(dlsym(h, BLOCKSIM_MAT_PLUGIN_ENTRY));
      const blocksim_mat_api* api = entry ? entry() : nullptr;
      if (api && api->version == BLOCKSIM_MAT_PLUGIN_VERSION) {
        p.api = api;
        p.error.clear();
        return p;
      }
      err = entry ? nullptr : dlerror();
      reason = err ? err : "plugin interface version differs from this blocksim's";
      dlclose(h);  // after dlerror's text is copied
    }
    p.error +=
        " " + (reason.rfind(file.string(), 0) == 0 ? reason : file.string() + ": " + reason) + ";";
  }
  p.error.back() = ')';
  p.error += "; it is built and installed with blocksim when matio is found (Debian: libmatio-dev)";
  return p;
}

const MatPlugin& mat_plugin() {
  static const MatPlugin p = load_mat_plugin();  // thread-safe initialisation (sweep threads)
  return p;
}

}  // namespace

bool mat_supported() { return true; }

std::string mat_unavailable() {
  return mat_plugin().error;
}

void write_mat(const std::string& path, const engine::CompiledDiagram& cd, const engine::Log& log,
               const std::vector<std::pair<std::string, std::string>>& record) {
  const blocksim_mat_api* mat_api = mat_plugin().api;
  if (!mat_api)
    throw std::runtime_error("cannot write '" + path + "': " + mat_plugin().error);
  const std::string part = engine::part_path(path);  // unique per process: no shared .part
  char why[512] = "";
  void* mat = mat_api->create(part.c_str(), why, sizeof why);
  if (!mat) throw std::runtime_error("cannot write '" + part + "': " + why);
  std::string failed;  // the first failure: what and why
  auto check = [&](int rc, const std::string& what) {
    if (rc != 0 && failed.empty()) failed = what + ": " + why;
  };
  auto write_matrix = [&](const std::string& name, int first_col, int ncols) {
    if (!failed.empty()) return;
    const int rows = log.rows();
    std::vector<double> data(static_cast<std::size_t>(rows) * ncols);  // column-major
    for (int c = 0; c < ncols; ++c)
      for (int r = 0; r < rows; ++r) data[static_cast<std::size_t>(c) * rows + r] = log.at(r, first_col + c);
    check(mat_api->write_matrix(mat, name.c_str(), static_cast<std::size_t>(rows),
                                static_cast<std::size_t>(ncols), data.data(), why, sizeof why),
          "variable " + name);
  };
  if (log.cols() > 0) write_matrix("t", 0, 1);
  std::vector<std::string> signals;
  for (const engine::LoggedSignal& ls : cd.logs) signals.push_back(ls.name);
  const auto vars = mat_variables(signals);
  std::string mapping = "{\"t\": \"t\"";
  int col = 1;
  for (std::size_t i = 0; i < cd.logs.size(); ++i) {
    const int n = static_cast<int>(cd.logs[i].columns.size());
    if (col + n > log.cols()) break;
    write_matrix(vars[i].first, col, n);
    mapping += ", " + engine::json_string(vars[i].first) + ": " + engine::json_string(vars[i].second);
    col += n;
  }
  mapping += "}";
  std::vector<std::pair<std::string, std::string>> fields_text = record;
  fields_text.emplace_back("variables", mapping);
  std::vector<std::string> names, taken{"variables"};
  for (std::size_t i = 0; i + 1 < fields_text.size(); ++i)
    names.push_back(unique_variable_name(fields_text[i].first, taken));
  names.push_back("variables");
  std::vector<const char*> fields, texts;
  std::vector<std::size_t> lengths;
  for (std::size_t i = 0; i < fields_text.size(); ++i) {
    fields.push_back(names[i].c_str());
    texts.push_back(fields_text[i].second.data());
    lengths.push_back(fields_text[i].second.size());
  }
  if (failed.empty())
    check(mat_api->write_text_struct(mat, "run", fields.size(), fields.data(), texts.data(),
                                     lengths.data(), why, sizeof why),
          "variable run");
  const int closed = mat_api->close(mat, why, sizeof why);
  check(closed, "closing the file");
  if (failed.empty() && std::rename(part.c_str(), path.c_str()) != 0)
    failed = std::string("cannot rename it: ") + std::strerror(errno);
  if (!failed.empty()) {
    std::remove(part.c_str());
    throw std::runtime_error("cannot write '" + path + "' (matio): " + failed);
  }
}

void write_mat_variables(const std::string& path, const std::vector<MatVariable>& variables) {
  const blocksim_mat_api* mat_api = mat_plugin().api;
  if (!mat_api)
    throw std::runtime_error("cannot write '" + path + "': " + mat_plugin().error);
  const std::string part = engine::part_path(path);
  char why[512] = "";
  void* mat = mat_api->create(part.c_str(), why, sizeof why);
  if (!mat) throw std::runtime_error("cannot write '" + part + "': " + why);
  std::string failed;  // the first failure: what and why
  for (const MatVariable& v : variables) {
    int rc = 0;
    if (v.is_cell) {
      std::vector<const char*> texts;
      std::vector<std::size_t> lengths;
      for (const std::string& t : v.texts) {
        texts.push_back(t.data());
        lengths.push_back(t.size());
      }
      rc = mat_api->write_text_cell(mat, v.name.c_str(), texts.size(), texts.data(), lengths.data(),
                                    why, sizeof why);
    } else {
      rc = mat_api->write_matrix(mat, v.name.c_str(), v.rows, v.cols, v.data.data(), why, sizeof why);
    }
    if (rc != 0) {
      failed = "variable " + v.name + ": " + why;
      break;
    }
  }
  if (mat_api->close(mat, why, sizeof why) != 0 && failed.empty())
    failed = std::string("closing the file: ") + why;
  if (failed.empty() && std::rename(part.c_str(), path.c_str()) != 0)
    failed = std::string("cannot rename it: ") + std::strerror(errno);
  if (!failed.empty()) {
    std::remove(part.c_str());
    throw std::runtime_error("cannot write '" + path + "' (matio): " + failed);
  }
}

MatMatrix read_mat_matrix(const std::string& path, const std::string& variable) {
  const blocksim_mat_api* mat_api = mat_plugin().api;
  if (!mat_api) throw MatReadError("cannot read '" + path + "': " + mat_plugin().error, false, {});
  char why[4096] = "";
  std::size_t rows = 0, cols = 0;
  double* data = nullptr;
  const int rc = mat_api->read_matrix(path.c_str(), variable.c_str(), &rows, &cols, &data, why,
                                      sizeof why);
  if (rc == 2) {
    std::vector<std::string> names;
    std::string all = why;
    for (std::size_t b = 0; b < all.size();) {
      std::size_t e = all.find(", ", b);
      if (e == std::string::npos) e = all.size();
      names.push_back(all.substr(b, e - b));
      b = e + 2;
    }
    throw MatReadError("'" + path + "' has no variable '" + variable + "'", true, std::move(names));
  }
  if (rc != 0) throw MatReadError("cannot read '" + path + "' (matio): " + why, false, {});
  MatMatrix m;
  m.rows = rows;
  m.cols = cols;
  m.data.assign(data, data + rows * cols);
  mat_api->free_data(data);
  return m;
}

#else

MatMatrix read_mat_matrix(const std::string& path, const std::string&) {
  throw MatReadError("cannot read '" + path +
                         "': this blocksim was built without matio (Debian: libmatio-dev)",
                     false, {});
}

bool mat_supported() { return false; }

std::string mat_unavailable() {
  return "this blocksim was built without matio (Debian: libmatio-dev)";
}

void write_mat(const std::string& path, const engine::CompiledDiagram&, const engine::Log&,
               const std::vector<std::pair<std::string, std::string>>&) {
  throw std::runtime_error("cannot write '" + path +
                           "': this blocksim was built without matio (Debian: libmatio-dev)");
}

void write_mat_variables(const std::string& path, const std::vector<MatVariable>&) {
  throw std::runtime_error("cannot write '" + path +
                           "': this blocksim was built without matio (Debian: libmatio-dev)");
}

#endif

}  // namespace engine
