#include "mcap/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "mcap/types.hpp"

namespace pf::mcap::detail {

RandomAccessFile::RandomAccessFile(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(path.string() + ": cannot open for reading: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    throw std::runtime_error(path.string() + ": not a regular file");
  }
  size_ = static_cast<uint64_t>(st.st_size);
}

RandomAccessFile::~RandomAccessFile() {
  if (fd_ >= 0) ::close(fd_);
}

Bytes RandomAccessFile::read(uint64_t offset, uint64_t count, const char* what) const {
  if (offset > size_ || count > size_ - offset) {
    throw FormatError(offset, std::string(what) + " of " + std::to_string(count) +
                                  " bytes runs past end of file (size " + std::to_string(size_) + ")");
  }
  Bytes out(static_cast<size_t>(count));
  size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::pread(fd_, out.data() + done, out.size() - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw std::runtime_error(path_.string() + ": read failed at offset " + std::to_string(offset + done) +
                               (n < 0 ? std::string(": ") + std::strerror(errno) : std::string(": file shrank")));
    }
    done += static_cast<size_t>(n);
  }
  return out;
}

}  // namespace pf::mcap::detail
