#pragma once
/// Whether a file may be given to dlopen: the check made before loading a plugin (the .mat
/// writer, engine/output/mat_output.cpp; a block plugin, engine/loading/plugins.h).

#include <filesystem>
#include <string>

namespace engine {

/// Why `file` must not be given to dlopen, or "" when it may: dlopen maps the segments its
/// program headers name, and a segment beyond the end of the file (a truncated copy, a file
/// cut short while being installed) is a SIGBUS when touched, not an error. So the file must be
/// a regular file of at most engine::kMaxPluginFileBytes holding a whole ELF image of this
/// host's class and byte order: its program and section header tables, and every segment's
/// bytes, inside the file.
std::string shared_object_problem(const std::filesystem::path& file);

}  // namespace engine
