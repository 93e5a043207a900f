// blocksim_mat.so: the .mat writer (and matrix reader) plugin (engine/output/mat_plugin/mat_plugin.h), the only code that links matio.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "engine/output/mat_plugin/mat_plugin.h"
#include <matio.h>

namespace {

// matio reports what went wrong through its log function (by default printed to stderr); the
// plugin keeps the last message of this thread, to return it as the reason of a failed call.
thread_local std::string t_matio_message;

void on_matio_log(int, char* message) {
  if (message) t_matio_message = message;
}

/// Start of every call: matio's log goes to on_matio_log (set once, thread-safe), no message
/// and no errno left from before.
void begin_call() {
  static const bool logging = (Mat_LogInitFunc("blocksim", on_matio_log), true);
  (void)logging;
  t_matio_message.clear();
  errno = 0;
}

/// Why the call failed: matio's message, else the system's error, else `fallback`.
int fail(char* why, size_t why_size, const char* fallback) {
  const int err = errno;
  std::string text = !t_matio_message.empty() ? t_matio_message
                     : err != 0                ? std::string(std::strerror(err))
                                               : std::string(fallback);
  if (!t_matio_message.empty() && err != 0) text += std::string(" (") + std::strerror(err) + ")";
  if (why && why_size > 0) std::snprintf(why, why_size, "%s", text.c_str());
  return 1;
}

void* create(const char* path, char* why, size_t why_size) {
  begin_call();
  mat_t* m = Mat_CreateVer(path, nullptr, MAT_FT_MAT5);
  if (!m) fail(why, why_size, "matio could not create the file");
  return m;
}

int write_matrix(void* file, const char* name, size_t rows, size_t cols, const double* data,
                 char* why, size_t why_size) {
  begin_call();
  size_t dims[2] = {rows, cols};
  matvar_t* v =
      Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data), 0);
  if (!v) return fail(why, why_size, "matio could not create the variable");
  const bool ok = Mat_VarWrite(static_cast<mat_t*>(file), v, MAT_COMPRESSION_ZLIB) == 0;
  Mat_VarFree(v);
  return ok ? 0 : fail(why, why_size, "matio could not write the variable");
}

int write_text_struct(void* file, const char* name, size_t n, const char* const* fields,
                      const char* const* texts, const size_t* lengths, char* why,
                      size_t why_size) {
  begin_call();
  std::vector<const char*> names(fields, fields + n);
  size_t one[2] = {1, 1};
  matvar_t* st = Mat_VarCreateStruct(name, 2, one, names.data(), static_cast<unsigned>(n));
  if (!st) return fail(why, why_size, "matio could not create the struct");
  for (size_t i = 0; i < n; ++i) {
    size_t dims[2] = {1, lengths[i]};
    matvar_t* f =
        Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(texts[i]), 0);
    if (!f) {
      Mat_VarFree(st);
      return fail(why, why_size, "matio could not create a field of the struct");
    }
    Mat_VarSetStructFieldByName(st, fields[i], 0, f);  // returns the previous field: none
  }
  const bool ok = Mat_VarWrite(static_cast<mat_t*>(file), st, MAT_COMPRESSION_NONE) == 0;
  Mat_VarFree(st);
  return ok ? 0 : fail(why, why_size, "matio could not write the struct");
}

int close(void* file, char* why, size_t why_size) {
  begin_call();
  return Mat_Close(static_cast<mat_t*>(file)) == 0 ? 0
                                                   : fail(why, why_size, "matio could not close the file");
}

int read_matrix(const char* path, const char* name, size_t* rows, size_t* cols, double** data,
                char* why, size_t why_size) {
  begin_call();
  *rows = *cols = 0;
  *data = nullptr;
  mat_t* m = Mat_Open(path, MAT_ACC_RDONLY);
  if (!m) return fail(why, why_size, "matio could not open the file as a .mat file");
  struct Closer {
    mat_t* m;
    ~Closer() { Mat_Close(m); }
  } closer{m};
  matvar_t* info = Mat_VarReadInfo(m, name);
  if (!info) {
    std::string names;  // the variables the file has, for the message
    Mat_Rewind(m);
    while (matvar_t* v = Mat_VarReadNextInfo(m)) {
      if (v->name) names += (names.empty() ? "" : ", ") + std::string(v->name);
      Mat_VarFree(v);
    }
    if (why && why_size > 0) std::snprintf(why, why_size, "%s", names.c_str());
    return 2;
  }
  const bool real_double = info->class_type == MAT_C_DOUBLE && !info->isComplex &&
                           info->rank == 2 && !info->isLogical;
  const size_t r = info->rank == 2 ? info->dims[0] : 0, c = info->rank == 2 ? info->dims[1] : 0;
  Mat_VarFree(info);
  if (!real_double) {
    if (why && why_size > 0)
      std::snprintf(why, why_size, "variable '%s' is not a real double matrix", name);
    return 1;
  }
  matvar_t* v = Mat_VarRead(m, name);
  if (!v || !v->data || v->data_type != MAT_T_DOUBLE) {
    if (v) Mat_VarFree(v);
    return fail(why, why_size, "matio could not read the variable");
  }
  double* out = static_cast<double*>(std::malloc((r * c > 0 ? r * c : 1) * sizeof(double)));
  if (!out) {
    Mat_VarFree(v);
    return fail(why, why_size, "out of memory");
  }
  std::memcpy(out, v->data, r * c * sizeof(double));
  Mat_VarFree(v);
  *rows = r;
  *cols = c;
  *data = out;
  return 0;
}

void free_data(double* data) { std::free(data); }

int write_text_cell(void* file, const char* name, size_t n, const char* const* texts,
                    const size_t* lengths, char* why, size_t why_size) {
  begin_call();
  std::vector<matvar_t*> cells(n + 1, nullptr);  // matio's cell data: n variables, then NULL
  const auto free_cells = [&] {
    for (matvar_t* c : cells)
      if (c) Mat_VarFree(c);
  };
  for (size_t i = 0; i < n; ++i) {
    size_t dims[2] = {1, lengths[i]};
    cells[i] = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(texts[i]), 0);
    if (!cells[i]) {
      free_cells();
      return fail(why, why_size, "matio could not create a cell of the cell array");
    }
  }
  size_t dims[2] = {n, 1};
  matvar_t* cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, n ? cells.data() : nullptr, 0);
  if (!cell) {
    free_cells();
    return fail(why, why_size, "matio could not create the cell array");
  }
  const bool ok = Mat_VarWrite(static_cast<mat_t*>(file), cell, MAT_COMPRESSION_NONE) == 0;
  Mat_VarFree(cell);  // frees the cells too (copied pointers, not data: MAT_F_DONT_COPY_DATA off)
  return ok ? 0 : fail(why, why_size, "matio could not write the cell array");
}

const blocksim_mat_api kApi = {BLOCKSIM_MAT_PLUGIN_VERSION, create, write_matrix, write_text_struct,
                               close, read_matrix, free_data, write_text_cell};

}  // namespace

extern "C" __attribute__((visibility("default"))) const blocksim_mat_api* blocksim_mat_plugin() {
  return &kApi;
}
