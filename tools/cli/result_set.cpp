#include "result_set.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace gaitid::cli {

namespace fs = std::filesystem;

void check_output_target(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // does not exist yet
  if (S_ISLNK(st.st_mode))
    throw std::runtime_error(path + ": expected a regular file or a new name, found a symbolic link (not replaced: give the link's target)");
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": expected a regular file or a new name, found " + (S_ISDIR(st.st_mode) ? "a folder" : "a device, FIFO or socket") +
                             " (not replaced)");
}

void check_not_input(const std::string& out, const std::vector<std::string>& inputs, const std::vector<std::string>& names) {
  std::vector<fs::path> outs{fs::path(out)};
  for (const auto& n : names) outs.push_back(fs::path(out) / n);
  for (const auto& in : inputs) {
    std::error_code ec;
    if (!fs::exists(in, ec)) continue;
    for (const auto& o : outs)
      if (fs::exists(o, ec) && fs::equivalent(o, in, ec))
        throw std::runtime_error(o.string() + ": the output would overwrite an input file (" + in + "): choose another --out");
  }
}

ResultSet::~ResultSet() {
  for (const auto& [target, tmp] : staged_) std::remove(tmp.c_str());
}

void ResultSet::add(const std::string& name, const std::string& text) {
  const fs::path target = fs::path(dir_) / name;
  check_output_target(target.string());
  const std::string tmp = (fs::path(dir_) / ("." + name + ".tmp." + std::to_string(::getpid()))).string();
  staged_.emplace_back(target.string(), tmp);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) throw std::runtime_error(target.string() + ": cannot write (" + std::strerror(errno) + ")");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw std::runtime_error(target.string() + ": write failed (" + why + ")");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw std::runtime_error(target.string() + ": write failed (" + std::strerror(errno) + ")");
}

void ResultSet::retire(const std::string& name) {
  const fs::path target = fs::path(dir_) / name;
  check_output_target(target.string());
  retired_.push_back(target.string());
}

void ResultSet::commit(const std::string& main) {
  std::stable_partition(staged_.begin(), staged_.end(),
                        [&](const auto& s) { return fs::path(s.first).filename().string() != main; });
  for (const auto& [target, tmp] : staged_) check_output_target(target);
  for (const auto& target : retired_) check_output_target(target);
  while (!staged_.empty()) {
    const auto [target, tmp] = staged_.front();
    if (staged_.size() == 1)  // before the main file: the retired ones go
      for (const auto& r : retired_)
        if (std::remove(r.c_str()) != 0 && errno != ENOENT) throw std::runtime_error(r + ": cannot remove an earlier run's file (" + std::strerror(errno) + ")");
    if (std::rename(tmp.c_str(), target.c_str()) != 0) throw std::runtime_error(target + ": cannot rename the temporary file into place (" + std::strerror(errno) + ")");
    staged_.erase(staged_.begin());
  }
  // The renames themselves durable: the folder's entries.
  const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace gaitid::cli
