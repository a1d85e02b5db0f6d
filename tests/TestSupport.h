// Small helpers shared by the test programs.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <unistd.h>

namespace gravida
{
namespace testing
{
/// The scratch folders a test process made, removed with everything in them when the process
/// ends normally (a test suite writes gigabytes of models: left behind, they filled the CI
/// machine's disk). Set GRAVIDA_KEEP_SCRATCH=1 to keep them for a look after a failure. Each
/// folder is removed only by the process that made it (a forked child inherits the list).
class ScratchFolders
{
public:
  static ScratchFolders& instance()
  {
    static ScratchFolders folders;
    return folders;
  }

  void add(const std::filesystem::path& dir)
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [d, pid] : dirs_)
    {
      if (d == dir && pid == ::getpid())
      {
        return;
      }
    }
    dirs_.emplace_back(dir, ::getpid());
  }

  ScratchFolders(const ScratchFolders&) = delete;
  ScratchFolders& operator=(const ScratchFolders&) = delete;

  ~ScratchFolders()
  {
    const char* keep = std::getenv("GRAVIDA_KEEP_SCRATCH");
    if (keep && *keep && std::string(keep) != "0")
    {
      return;
    }
    for (const auto& [dir, pid] : dirs_)
    {
      if (pid == ::getpid())
      {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
      }
    }
  }

private:
  ScratchFolders() = default;
  std::mutex mutex_;
  std::vector<std::pair<std::filesystem::path, pid_t>> dirs_;
};

/// A folder of its own under the system temporary folder for this process, removed when the
/// process ends (ScratchFolders).
inline std::filesystem::path scratchFolder(const std::string& prefix)
{
  const auto dir = std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ScratchFolders::instance().add(dir);
  return dir;
}

/// A path in a per-process scratch folder under the system temporary folder.
inline std::filesystem::path scratchPath(const std::string& suite, const std::string& name)
{
  return scratchFolder("gravida-" + suite) / name;
}

/// n nearly evenly spread unit directions (a Fibonacci spiral from +z to -z).
inline std::vector<Eigen::Vector3d> fibonacciSphere(int n)
{
  std::vector<Eigen::Vector3d> u;
  u.reserve(n);
  for (int i = 0; i < n; ++i)
  {
    const double z = 1 - 2 * (i + 0.5) / n, phi = i * 2.39996322972865332;
    u.emplace_back(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
  }
  return u;
}
} // namespace testing
} // namespace gravida
