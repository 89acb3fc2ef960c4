#include "server/notify/transport.h"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace cobot::notify {
namespace {

std::string failure(const std::string& what, const std::filesystem::path& path) {
  return what + " " + path.string() + ": " + std::strerror(errno);
}

// Writes all of `data` and fsyncs, so that the rename below publishes a complete file.
std::string writeFileSynced(const std::filesystem::path& path, const std::string& data) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return failure("cannot create", path);
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string error = failure("cannot write", path);
      ::close(fd);
      return error;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string error = failure("cannot sync", path);
    ::close(fd);
    return error;
  }
  if (::close(fd) != 0) return failure("cannot close", path);
  return {};
}

}  // namespace

DeliveryResult SpoolTransport::deliver(const OutgoingMail& mail) {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec) return {DeliveryStatus::Rejected, "cannot create " + folder_.string() + ": " + ec.message()};
  // The temporary name starts with a dot so that readers of *.eml never pick it up.
  const auto temporary = folder_ / ("." + mail.name + ".eml.tmp");
  const auto final_path = folder_ / (mail.name + ".eml");
  if (auto error = writeFileSynced(temporary, mail.message); !error.empty()) {
    std::filesystem::remove(temporary, ec);
    return {DeliveryStatus::Rejected, error};
  }
  if (::rename(temporary.c_str(), final_path.c_str()) != 0) {
    const std::string error = failure("cannot rename to", final_path);
    std::filesystem::remove(temporary, ec);
    return {DeliveryStatus::Rejected, error};
  }
  // The rename itself is durable only once the folder is synced.
  if (const int dir = ::open(folder_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return {};
}

}  // namespace cobot::notify
