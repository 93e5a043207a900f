#include "cli/mat_output.h"

#include <cctype>
#include <cstdio>
#include <stdexcept>

#ifdef BLOCKSIM_HAVE_MATIO
#include <matio.h>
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

bool mat_supported() { return true; }

void write_mat(const std::string& path, const engine::CompiledDiagram& cd, const engine::Log& log,
               const std::vector<std::pair<std::string, std::string>>& record) {
  const std::string part = path + ".part";
  mat_t* mat = Mat_CreateVer(part.c_str(), nullptr, MAT_FT_MAT5);
  if (!mat) throw std::runtime_error("cannot write '" + part + "'");
  bool ok = true;
  auto write_matrix = [&](const std::string& name, int first_col, int ncols) {
    const int rows = log.rows();
    std::vector<double> data(static_cast<std::size_t>(rows) * ncols);  // column-major
    for (int c = 0; c < ncols; ++c)
      for (int r = 0; r < rows; ++r) data[static_cast<std::size_t>(c) * rows + r] = log.at(r, first_col + c);
    size_t dims[2] = {static_cast<size_t>(rows), static_cast<size_t>(ncols)};
    matvar_t* v = Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0);
    ok = ok && v && Mat_VarWrite(mat, v, MAT_COMPRESSION_ZLIB) == 0;
    if (v) Mat_VarFree(v);
  };
  if (log.cols() > 0) write_matrix("t", 0, 1);
  int col = 1;
  for (const engine::LoggedSignal& ls : cd.logs) {
    const int n = static_cast<int>(ls.columns.size());
    if (col + n > log.cols()) break;
    write_matrix(variable_name(ls.name), col, n);
    col += n;
  }
  std::vector<const char*> fields;
  std::vector<std::string> names;
  for (const auto& [k, v] : record) names.push_back(variable_name(k));
  for (const auto& n : names) fields.push_back(n.c_str());
  size_t one[2] = {1, 1};
  matvar_t* st = Mat_VarCreateStruct("run", 2, one, fields.data(), static_cast<unsigned>(fields.size()));
  for (std::size_t i = 0; i < record.size(); ++i) {
    const std::string& text = record[i].second;
    size_t dims[2] = {1, text.size()};
    matvar_t* f = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims,
                                const_cast<char*>(text.data()), 0);
    Mat_VarSetStructFieldByName(st, names[i].c_str(), 0, f);
  }
  ok = ok && st && Mat_VarWrite(mat, st, MAT_COMPRESSION_NONE) == 0;
  if (st) Mat_VarFree(st);
  Mat_Close(mat);
  if (!ok || std::rename(part.c_str(), path.c_str()) != 0) {
    std::remove(part.c_str());
    throw std::runtime_error("cannot write '" + path + "' (matio)");
  }
}

#else

bool mat_supported() { return false; }

void write_mat(const std::string& path, const engine::CompiledDiagram&, const engine::Log&,
               const std::vector<std::pair<std::string, std::string>>&) {
  throw std::runtime_error("cannot write '" + path +
                           "': this blocksim was built without matio (Debian: libmatio-dev)");
}

#endif

}  // namespace cli
