#include "adaptarm/recorder/mcap_sink.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace adaptarm::recorder {

FileSink::FileSink(const std::string& path, bool overwrite) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (overwrite ? O_TRUNC : O_EXCL), 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot create MCAP file '" + path + "': " + std::strerror(errno));
  }
}

FileSink::~FileSink() {
  if (fd_ >= 0) ::close(fd_);
}

Status FileSink::write(const uint8_t* data, size_t size) {
  if (fd_ < 0) return Status::error("write to closed file '" + path_ + "'");
  while (size > 0) {
    const ssize_t written = ::write(fd_, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return Status::error("write to '" + path_ + "' failed: " + std::strerror(errno));
    }
    data += written;
    size -= static_cast<size_t>(written);
  }
  return Status::ok();
}

Status FileSink::close() {
  if (fd_ < 0) return Status::ok();
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 && errno != EINVAL) {  // EINVAL: the file (a pipe...) cannot be synced
    const std::string problem = std::strerror(errno);
    ::close(fd);
    return Status::error("fsync of '" + path_ + "' failed: " + problem);
  }
  if (::close(fd) != 0) {
    return Status::error("close of '" + path_ + "' failed: " + std::strerror(errno));
  }
  return Status::ok();
}

Status MemorySink::write(const uint8_t* data, size_t size) {
  if (closed_) return Status::error("write to closed memory sink");
  bytes_.insert(bytes_.end(), data, data + size);
  return Status::ok();
}

Status MemorySink::close() {
  closed_ = true;
  return Status::ok();
}

}  // namespace adaptarm::recorder
