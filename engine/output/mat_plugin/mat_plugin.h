#pragma once
// The interface between blocksim and its .mat writer, blocksim_mat.so (blocksim_mat.cpp beside
// this file): a plugin so that only `--format mat|both` (and Python's Result.to_mat) load matio
// and what it drags in (HDF5, curl, TLS, Kerberos, LDAP: ~40 shared objects whose loading and
// relocation cost every other run of the command ~20 ms of CPU). engine/output/mat_output.cpp
// finds and dlopens it. The plugin also reads a matrix from a .mat file (the FromFile block).
// Plain C so that the two sides share no C++ type; the version is checked on load.

#include <stddef.h>

#define BLOCKSIM_MAT_PLUGIN_VERSION 4
#define BLOCKSIM_MAT_PLUGIN_ENTRY "blocksim_mat_plugin"

extern "C" {

/// Every call that can fail takes `why`, `why_size`: on failure it writes there (NUL-terminated,
/// cut to fit) why: the system's error (strerror) or matio's own message.
struct blocksim_mat_api {
  int version;  // BLOCKSIM_MAT_PLUGIN_VERSION
  /// A new MATLAB v5 file at `path`; nullptr when it cannot be created.
  void* (*create)(const char* path, char* why, size_t why_size);
  /// One rows x cols double matrix (zlib-compressed), data column-major; 0 on success.
  int (*write_matrix)(void* file, const char* name, size_t rows, size_t cols, const double* data,
                      char* why, size_t why_size);
  /// A 1x1 struct of n char fields (uncompressed): fields[i] = texts[i] (lengths[i] bytes).
  int (*write_text_struct)(void* file, const char* name, size_t n, const char* const* fields,
                           const char* const* texts, const size_t* lengths, char* why,
                           size_t why_size);
  /// Finish and close the file; 0 on success.
  int (*close)(void* file, char* why, size_t why_size);
  /// Read the real double matrix `name` of the .mat file at `path` (any version matio reads):
  /// 0 on success with *rows, *cols and *data (column-major, rows * cols values, allocated by
  /// the plugin: release it with free_data). 1 on failure, with `why`; 2 when the file has no
  /// variable `name`: `why` then lists the variables it has, comma-separated.
  int (*read_matrix)(const char* path, const char* name, size_t* rows, size_t* cols,
                     double** data, char* why, size_t why_size);
  void (*free_data)(double* data);
  /// An n x 1 cell array of char row vectors (uncompressed): texts[i] (lengths[i] bytes).
  int (*write_text_cell)(void* file, const char* name, size_t n, const char* const* texts,
                         const size_t* lengths, char* why, size_t why_size);
};

/// The plugin's one exported symbol.
const blocksim_mat_api* blocksim_mat_plugin();
}
