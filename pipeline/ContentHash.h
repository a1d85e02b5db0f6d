// Content hashes for the build cache's keys: 64-bit FNV-1a (Fowler, Noll, Vo) over bytes, files
// and folders, written as 16 hex digits. A key, not a signature: it tells apart inputs that
// differ, it does not defend against crafted collisions.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace gravida
{

class ContentHash
{
public:
  ContentHash& add(std::string_view bytes);
  /// The file's bytes (throws std::runtime_error naming it when it cannot be read); a folder: its
  /// files' relative names and bytes, in name order.
  ContentHash& addFile(const std::filesystem::path& file);
  std::uint64_t value() const { return State; }
  std::string hex() const;

private:
  std::uint64_t State = 0xcbf29ce484222325ull;
};

/// The program's identity for the cache: its version and a hash of its own executable, so that a
/// rebuilt program starts a fresh cache.
const std::string& programIdentity();

} // namespace gravida
