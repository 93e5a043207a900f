#include "cli/mat_output.h"

#include <cctype>
#include <cstdio>
#include <stdexcept>

#ifdef BLOCKSIM_HAVE_MATIO
#include <filesystem>

#include "cli/mat/mat_plugin.h"
#include "engine/output.h"
#include <dlfcn.h>
#include <link.h>
#endif

namespace cli {

namespace {

std::string variable_name(const std::string& name) {
  std::string v;
  for (char c : name) v += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  if (v.empty() || !std::isalpha(static_cast<unsigned char>(v[0]))) v = "s_" + v;
  return v.substr(0, 63);  // MATLAB's limit on variable names
}

}  // namespace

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
  void* mat = mat_api->create(part.c_str());
  if (!mat) throw std::runtime_error("cannot write '" + part + "'");
  bool ok = true;
  auto write_matrix = [&](const std::string& name, int first_col, int ncols) {
    const int rows = log.rows();
    std::vector<double> data(static_cast<std::size_t>(rows) * ncols);  // column-major
    for (int c = 0; c < ncols; ++c)
      for (int r = 0; r < rows; ++r) data[static_cast<std::size_t>(c) * rows + r] = log.at(r, first_col + c);
    ok = ok && mat_api->write_matrix(mat, name.c_str(), static_cast<std::size_t>(rows),
                                     static_cast<std::size_t>(ncols), data.data()) == 0;
  };
  if (log.cols() > 0) write_matrix("t", 0, 1);
  int col = 1;
  for (const engine::LoggedSignal& ls : cd.logs) {
    const int n = static_cast<int>(ls.columns.size());
    if (col + n > log.cols()) break;
    write_matrix(variable_name(ls.name), col, n);
    col += n;
  }
  std::vector<std::string> names;
  std::vector<const char*> fields, texts;
  std::vector<std::size_t> lengths;
  for (const auto& [k, v] : record) names.push_back(variable_name(k));
  for (std::size_t i = 0; i < record.size(); ++i) {
    fields.push_back(names[i].c_str());
    texts.push_back(record[i].second.data());
    lengths.push_back(record[i].second.size());
  }
  ok = ok && mat_api->write_text_struct(mat, "run", record.size(), fields.data(), texts.data(),
                                        lengths.data()) == 0;
  mat_api->close(mat);
  if (!ok || std::rename(part.c_str(), path.c_str()) != 0) {
    std::remove(part.c_str());
    throw std::runtime_error("cannot write '" + path + "' (matio)");
  }
}

#else

bool mat_supported() { return false; }

std::string mat_unavailable() {
  return "this blocksim was built without matio (Debian: libmatio-dev)";
}

void write_mat(const std::string& path, const engine::CompiledDiagram&, const engine::Log&,
               const std::vector<std::pair<std::string, std::string>>&) {
  throw std::runtime_error("cannot write '" + path +
                           "': this blocksim was built without matio (Debian: libmatio-dev)");
}

#endif

}  // namespace cli
