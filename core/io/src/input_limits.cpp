#include "afford/io/input_limits.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <iostream>

namespace afford {
namespace {

template <class T>
void fromEnvironment(const char* variable, T& value) {
  const char* text = std::getenv(variable);
  if (!text || !*text) return;
  std::uint64_t v = 0;
  const char* end = text + std::strlen(text);
  const auto [ptr, ec] = std::from_chars(text, end, v);
  if (ec != std::errc() || ptr != end || v == 0 || v > std::numeric_limits<T>::max()) {
    std::cerr << "afford: warning: " << variable << "='" << text
              << "' is not a positive integer; the default " << value << " is used\n";
    return;
  }
  value = static_cast<T>(v);
}

InputLimits readLimits() {
  InputLimits l;
  fromEnvironment("AFFORD_MAX_FILE_BYTES", l.maxFileBytes);
  fromEnvironment("AFFORD_MAX_LINKS", l.maxLinks);
  fromEnvironment("AFFORD_MAX_SRDF_ELEMENTS", l.maxSrdfElements);
  fromEnvironment("AFFORD_MAX_MESH_VERTICES", l.maxMeshVertices);
  fromEnvironment("AFFORD_MAX_MESH_DEPTH", l.maxMeshDepth);
  fromEnvironment("AFFORD_MAX_PATTERN_LENGTH", l.maxPatternLength);
  fromEnvironment("AFFORD_MAX_PATTERN_NESTING", l.maxPatternNesting);
  return l;
}

const char* fileTypeName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every path out of readInputFile.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

const InputLimits& inputLimits() {
  static const InputLimits limits = readLimits();
  return limits;
}

std::string limitText(std::uint64_t limit, const char* variable) {
  return std::to_string(limit) + " (set " + variable + " to raise it)";
}

std::string readInputFile(const std::filesystem::path& file, const std::string& kind,
                          const SourceLocation& where) {
  SourceLocation at = where;
  if (at.file.empty()) at.file = file.string();
  const std::string named = kind + " file '" + file.string() + "'";
  auto fail = [&](const std::string& message) { return ImportError(at, named + " " + message); };

  // O_NONBLOCK: opening a FIFO without a writer must not wait; fstat then refuses it.
  Descriptor d{::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (d.fd < 0) {
    const int error = errno;
    throw fail(error == ENOENT ? std::string("does not exist; check the path")
                               : "cannot be opened (" + std::string(std::strerror(error)) +
                                     "); check that it is readable");
  }
  struct stat st {};
  if (::fstat(d.fd, &st) != 0)
    throw fail("cannot be read (" + std::string(std::strerror(errno)) + ")");
  if (!S_ISREG(st.st_mode))
    throw fail(std::string("is ") + fileTypeName(st.st_mode) +
               "; only regular files are read: give the path of a file");
  const std::uint64_t cap = inputLimits().maxFileBytes;
  const auto tooLarge = [&](const std::string& size) {
    return fail("is " + size + " bytes, above the limit of " +
                limitText(cap, "AFFORD_MAX_FILE_BYTES"));
  };
  if (static_cast<std::uint64_t>(st.st_size) > cap) throw tooLarge(std::to_string(st.st_size));
  // Back to blocking reads: a regular file never blocks, and O_NONBLOCK has no use past open.
  ::fcntl(d.fd, F_SETFL, ::fcntl(d.fd, F_GETFL) & ~O_NONBLOCK);

  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(d.fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw fail("cannot be read (" + std::string(std::strerror(errno)) + ")");
    }
    if (bytes.size() + static_cast<std::size_t>(n) > cap)
      throw tooLarge("more than " + std::to_string(cap));
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  return bytes;
}

}  // namespace afford
