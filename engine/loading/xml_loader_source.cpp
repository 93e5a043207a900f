// The source reading: a diagram file's bounded read, the directories includes may read and
// where a subsystem file is found, the XML parse and the line of every element, the
// attributes of an element.

#include <cstdlib>
#include <cstring>

#include <dlfcn.h>
#include <link.h>

#include "engine/infra/file_read.h"
#include "engine/infra/sha256.h"
#include "engine/loading/xml_loader_internal.h"

namespace engine::loader_detail {

[[noreturn]] void fail(SourceLoc loc, std::string message, std::string hint,
                       std::string block, std::string block_type) {
  Diagnostic d;
  d.loc = std::move(loc);
  d.message = std::move(message);
  d.hint = std::move(hint);
  d.block = std::move(block);
  d.block_type = std::move(block_type);
  throw DiagramError(std::move(d));
}

namespace {

std::string mib(long long bytes) {
  return std::to_string(bytes / (1024 * 1024)) + " MiB";
}

}  // namespace

// The text of a diagram file: a regular file of at most kMaxFileBytes. `from` is where it is
// included (the subsystem element; unknown for the top file). Checked before opening, so a
// FIFO or device is never opened; then read by read_regular_file (engine/infra/file_read.h),
// which checks again what it opened and reads with the bound, so a file replaced or growing
// meanwhile cannot block the load or exceed the limit.
std::string read_diagram_file(const std::string& path, const SourceLoc& from) {
  auto refuse = [&](std::string msg, std::string hint = "") {
    fail(from, std::move(msg), std::move(hint));
  };
  if (path.empty())
    refuse("empty file name");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    refuse("cannot open " + quote(path) + ": no such file");
  if (fs::is_directory(st))
    refuse(quote(path) + " is a directory, not a diagram file");
  if (!fs::is_regular_file(st))
    refuse(quote(path) + " is not a regular file", "a diagram is read from a regular XML file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > static_cast<std::uintmax_t>(kMaxFileBytes))
    refuse(quote(path) + " is larger than the " + mib(kMaxFileBytes) +
           " a diagram file may have (" + std::to_string(size) + " bytes)");
  try {
    return read_regular_file(path, static_cast<std::uint64_t>(kMaxFileBytes), "diagram file");
  } catch (const FileReadError& e) {
    refuse(e.what());
  }
  return {};  // not reached: refuse() throws
}

// Attributes of a node in document order; a repeated name is an error.
Raw raw_attributes(const Source& src, const pugi::xml_node& node) {
  Raw raw;
  std::size_t n = 0;
  for (pugi::xml_attribute a = node.first_attribute(); a; a = a.next_attribute()) ++n;
  raw.reserve(n);
  for (const pugi::xml_attribute& a : node.attributes()) {
    for (const auto& kv : raw)
      if (kv.first == a.name())
        fail(src.at(node), "duplicate attribute " + quote(a.name()) + " of " + tag_of(node));
    raw.emplace_back(a.name(), a.value());
  }
  return raw;
}

// Leaf elements (param, block, connect, ...) take attributes only.
void expect_empty(const Source& src, const pugi::xml_node& node) {
  for (const pugi::xml_node& c : node.children()) {
    if (c.type() == pugi::node_element)
      fail(src.at(c), "unexpected element " + tag_of(c) + " inside " + tag_of(node),
           tag_of(node) + " takes attributes only");
    if ((c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) && !blank(c.value()))
      fail(src.at(node), "unexpected text inside " + tag_of(node),
           tag_of(node) + " takes attributes only");
  }
}

std::string Loader::canonical(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::path(path.empty() ? "." : path), ec);
  return ec ? fs::absolute(path).lexically_normal().string() : p.string();
}

}  // namespace engine::loader_detail

namespace engine {

namespace {

namespace fs = std::filesystem;

// The directory of the file this code is in: libblocksim.so (the blocksim command and the
// Python module use it), or the program the engine is linked into.
fs::path diagrams_host_dir() {
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&diagrams_host_dir), &info, reinterpret_cast<void**>(&map),
              RTLD_DL_LINKMAP) != 0 &&
      map && map->l_name && map->l_name[0] != '\0')
    return fs::path(map->l_name).parent_path();
  std::error_code ec;  // the main program: its link map has no name
  return fs::read_symlink("/proc/self/exe", ec).parent_path();
}

std::string canonical_search_dir(const fs::path& dir) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(dir, ec);
  return ec ? fs::absolute(dir).lexically_normal().string() : c.string();
}

}  // namespace

std::string installed_diagrams_dir() {
  const fs::path dir = diagrams_host_dir();
  if (dir.empty())
    return "";
  const fs::path p = dir / BLOCKSIM_DIAGRAMS_RELDIR;
  std::error_code ec;
  return fs::is_directory(p, ec) ? canonical_search_dir(p) : "";
}

std::vector<std::string> diagram_search_dirs(const LoadOptions& options) {
  std::vector<std::string> dirs;
  std::error_code ec;
  for (const auto& dir : options.include_paths)
    if (!dir.empty() && fs::is_directory(dir, ec))
      dirs.push_back(canonical_search_dir(dir));
  if (options.use_blocksim_path) {
    if (const char* env = std::getenv("BLOCKSIM_PATH")) {
      const std::string all = env;
      std::size_t b = 0;
      while (b <= all.size()) {
        std::size_t e = all.find(':', b);
        if (e == std::string::npos)
          e = all.size();
        const std::string dir = all.substr(b, e - b);
        if (!dir.empty() && fs::is_directory(dir, ec))
          dirs.push_back(canonical_search_dir(dir));
        b = e + 1;
      }
    }
    const std::string installed = installed_diagrams_dir();
    if (!installed.empty() && std::find(dirs.begin(), dirs.end(), installed) == dirs.end())
      dirs.push_back(installed);
  }
  return dirs;
}

std::string find_diagram_file(const std::string& path, const LoadOptions& options) {
  const fs::path f(path);
  std::error_code ec;
  if (path.empty() || f.is_absolute() || fs::exists(f, ec))
    return path;
  for (const auto& dir : diagram_search_dirs(options)) {
    const fs::path p = (fs::path(dir) / f).lexically_normal();
    if (fs::is_regular_file(p, ec))
      return p.string();
  }
  return path;
}

}  // namespace engine

namespace engine::loader_detail {

// The directories includes may read: the top file's directory tree, then
// LoadOptions::include_paths, then BLOCKSIM_PATH, then the installed diagrams (all canonical;
// engine::diagram_search_dirs).
void Loader::set_roots(const std::string& top_path) {
  const fs::path parent = fs::path(top_path).parent_path();
  roots_.push_back(canonical(parent.empty() ? "." : parent.string()));
  for (const auto& dir : options_.include_paths) {
    std::error_code ec;
    if (dir.empty() || !fs::is_directory(dir, ec))
      fail(SourceLoc{}, "include path " + quote(dir) + " is not a directory");
  }
  search_ = diagram_search_dirs(options_);
  roots_.insert(roots_.end(), search_.begin(), search_.end());
}

bool Loader::allowed(const fs::path& canon) const {
  for (const auto& root : roots_) {
    const fs::path r(root);
    auto [ri, ci] = std::mismatch(r.begin(), r.end(), canon.begin(), canon.end());
    if (ri == r.end() || (std::next(ri) == r.end() && ri->empty()))
      return true;  // `canon` is `root` or below it
  }
  return false;
}

const Source& Loader::parse(std::string text, const std::string& path) {
  hash_.add(text);
  table_->files.push_back({path, sha256_hex(text)});
  sources_.push_back(std::make_unique<Source>(path, std::move(text)));
  Source& src = *sources_.back();
  // In place: the text is not needed after parsing (line_starts holds what messages need).
  const pugi::xml_parse_result r = src.doc.load_buffer_inplace(
      src.text.data(), src.text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!r)
    fail(src.at_offset(r.offset, true), std::string("malformed XML: ") + r.description());
  int roots = 0;
  for (const pugi::xml_node& n : src.doc.children()) {
    if (n.type() != pugi::node_element)
      continue;
    if (++roots > 1)
      fail(src.at(n), "more than one root element (" + tag_of(n) + ")");
    if (std::string(n.name()) != "diagram")
      fail(src.at(n), "root element must be <diagram>, got " + tag_of(n));
  }
  if (roots == 0)
    fail(SourceLoc{path, 0, 0}, "no <diagram> element");
  reserve_table(src.doc.document_element());
  return src;
}

// Room in the ParameterTable for what `root` adds: an entry per <param> and per block
// attribute, a record per <block> (counted first, so 100k entries are not copied as the
// table grows). Linear in the elements of the file.
void Loader::reserve_table(const pugi::xml_node& root) {
  std::size_t entries = 0, blocks = 0;
  for (pugi::xml_node n = root.first_child(); n && n != root;) {
    if (n.type() == pugi::node_element) {
      const char* name = n.name();
      if (std::strcmp(name, "block") == 0) {
        ++blocks;
        for (pugi::xml_attribute a = n.first_attribute(); a; a = a.next_attribute())
          entries += std::strcmp(a.name(), "id") != 0 && std::strcmp(a.name(), "type") != 0;
      } else if (std::strcmp(name, "param") == 0) {
        ++entries;
      }
    }
    if (n.first_child()) {
      n = n.first_child();
      continue;
    }
    while (n != root && !n.next_sibling()) n = n.parent();
    if (n != root)
      n = n.next_sibling();
  }
  table_->reserve(entries, blocks);
}

// Where `file` (as written in a subsystem of `including`) is: beside the including file,
// else in the first include directory that has it. "" when nowhere.
std::string Loader::locate(const Source& including, const std::string& file) const {
  const fs::path f(file);
  const fs::path beside = (fs::path(including.path).parent_path() / f).lexically_normal();
  std::error_code ec;
  if (f.is_absolute() || fs::exists(beside, ec))
    return beside.string();
  for (const auto& dir : search_) {
    const fs::path p = (fs::path(dir) / f).lexically_normal();
    if (fs::exists(p, ec))
      return p.string();
  }
  return "";
}

DataFiles::File Loader::read_data_file(const Source& including, const std::string& attribute,
                                       const std::string& file) {
  auto refuse = [&](const std::string& message) { throw ParameterError(attribute, message); };
  if (blank(file))
    refuse("expected the name of a data file, got an empty text");
  const std::string path = locate(including, file);
  if (path.empty()) {
    const std::string beside =
        (fs::path(including.path).parent_path() / fs::path(file)).lexically_normal().string();
    refuse("cannot open " + quote(beside) + ": no such file" +
           (search_.empty() ? "" : "; not in the include directories either (" +
                                       listed(search_) + ")"));
  }
  std::error_code ec;
  const fs::path real = fs::canonical(path, ec);
  const std::string canon = ec ? canonical(path) : real.string();
  if (!allowed(fs::path(canon)))
    refuse("data file " + quote(file) + " (" + quote(canon) +
           ") is outside the directories a diagram may include from: " + listed(roots_) +
           "; allow another directory with --include-path DIR or BLOCKSIM_PATH");
  DataFiles::File f;
  f.path = path;
  try {
    f.text = read_regular_file(path, kMaxDataFileBytes, "data file");
  } catch (const FileReadError& e) {
    refuse(e.what());
  }
  hash_.add(f.text);
  table_->files.push_back({path, sha256_hex(f.text)});
  return f;
}

}  // namespace engine::loader_detail
