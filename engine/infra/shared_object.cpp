#include "engine/infra/shared_object.h"

#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>

#include "engine/infra/file_read.h"

namespace engine {

std::string shared_object_problem(const std::filesystem::path& file) {
  std::uint64_t size = 0;
  try {
    size = engine::check_regular_file(file.string(), engine::kMaxPluginFileBytes, "plugin");
  } catch (const engine::FileReadError& e) {
    return e.what();
  }
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) return "cannot open '" + file.string() + "' (the plugin): " + std::strerror(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  const std::string bad = "'" + file.string() + "': not a whole ELF shared object (" +
                          std::to_string(size) + " bytes): ";
  auto read_at = [&](void* buf, std::uint64_t len, std::uint64_t off) {
    if (off > size || len > size - off) return false;
    return ::pread(fd, buf, len, static_cast<off_t>(off)) == static_cast<ssize_t>(len);
  };
  ElfW(Ehdr) eh{};
  if (!read_at(&eh, sizeof eh, 0)) return bad + "shorter than an ELF header";
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) return bad + "no ELF magic number";
  if (eh.e_ident[EI_CLASS] != (sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32))
    return bad + "not of this host's ELF class";
  const unsigned char order = std::endian::native == std::endian::little ? ELFDATA2LSB : ELFDATA2MSB;
  if (eh.e_ident[EI_DATA] != order) return bad + "not of this host's byte order";
  if (eh.e_type != ET_DYN) return bad + "not a shared object (ELF type " + std::to_string(eh.e_type) + ")";
  // Each table must lie inside the file (products in 64 bits: counts are 16-bit, offsets are
  // checked against the size before adding).
  auto inside = [&](std::uint64_t off, std::uint64_t count, std::uint64_t entsize) {
    const std::uint64_t len = count * entsize;
    return off <= size && len <= size - off;
  };
  if (eh.e_phnum == 0 || eh.e_phentsize != sizeof(ElfW(Phdr)) ||
      !inside(eh.e_phoff, eh.e_phnum, eh.e_phentsize))
    return bad + "its program header table is missing or beyond the end of the file";
  if (eh.e_shoff != 0 && !inside(eh.e_shoff, eh.e_shnum, eh.e_shentsize))
    return bad + "its section header table (offset " + std::to_string(eh.e_shoff) + ", " +
           std::to_string(eh.e_shnum) + " entries) is beyond the end of the file";
  for (unsigned k = 0; k < eh.e_phnum; ++k) {
    ElfW(Phdr) ph{};
    if (!read_at(&ph, sizeof ph, eh.e_phoff + std::uint64_t{k} * eh.e_phentsize))
      return bad + "cannot read its program header " + std::to_string(k);
    if (ph.p_filesz != 0 && !inside(ph.p_offset, 1, ph.p_filesz))
      return bad + "segment " + std::to_string(k) + " (bytes " + std::to_string(ph.p_offset) +
             " to " + std::to_string(ph.p_offset + ph.p_filesz) + ") is beyond the end of the file";
  }
  return "";
}

}  // namespace engine
