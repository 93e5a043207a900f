// blocksim_mat.so: the .mat writer plugin (cli/mat/mat_plugin.h), the only code that links matio.
#include <vector>

#include "cli/mat/mat_plugin.h"
#include <matio.h>

namespace {

void* create(const char* path) {
  return Mat_CreateVer(path, nullptr, MAT_FT_MAT5);
}

int write_matrix(void* file, const char* name, size_t rows, size_t cols, const double* data) {
  size_t dims[2] = {rows, cols};
  matvar_t* v =
      Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data), 0);
  const bool ok = v && Mat_VarWrite(static_cast<mat_t*>(file), v, MAT_COMPRESSION_ZLIB) == 0;
  if (v)
    Mat_VarFree(v);
  return ok ? 0 : 1;
}

int write_text_struct(void* file, const char* name, size_t n, const char* const* fields,
                      const char* const* texts, const size_t* lengths) {
  std::vector<const char*> names(fields, fields + n);
  size_t one[2] = {1, 1};
  matvar_t* st = Mat_VarCreateStruct(name, 2, one, names.data(), static_cast<unsigned>(n));
  if (!st)
    return 1;
  for (size_t i = 0; i < n; ++i) {
    size_t dims[2] = {1, lengths[i]};
    matvar_t* f =
        Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(texts[i]), 0);
    Mat_VarSetStructFieldByName(st, fields[i], 0, f);
  }
  const bool ok = Mat_VarWrite(static_cast<mat_t*>(file), st, MAT_COMPRESSION_NONE) == 0;
  Mat_VarFree(st);
  return ok ? 0 : 1;
}

void close(void* file) {
  Mat_Close(static_cast<mat_t*>(file));
}

const blocksim_mat_api kApi = {BLOCKSIM_MAT_PLUGIN_VERSION, create, write_matrix, write_text_struct,
                               close};

}  // namespace

extern "C" __attribute__((visibility("default"))) const blocksim_mat_api* blocksim_mat_plugin() {
  return &kApi;
}
