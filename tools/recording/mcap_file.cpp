#include "mcap_file.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mcap_error.hpp"

namespace delta::recording {

McapFile::McapFile(std::string path) : path_(std::move(path)) {
  const int fd = open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw McapError("cannot read '" + path_ + "': " + std::strerror(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    const int e = errno;
    close(fd);
    throw McapError("cannot read '" + path_ + "': " + std::strerror(e));
  }
  size_ = static_cast<size_t>(st.st_size);
  // An empty file cannot be mapped; it is read as zero bytes (and is then not MCAP).
  if (size_ > 0) {
    void* m = mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    const int e = errno;
    close(fd);
    if (m == MAP_FAILED) throw McapError("cannot map '" + path_ + "': " + std::strerror(e));
    data_ = static_cast<const uint8_t*>(m);
    // Read front to back once: the kernel may read ahead and drop pages behind.
    madvise(m, size_, MADV_SEQUENTIAL);
  } else {
    close(fd);
  }
}

McapFile::~McapFile() {
  if (data_) munmap(const_cast<uint8_t*>(data_), size_);
}

}  // namespace delta::recording
