#include "ContentHash.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

#ifndef GRAVIDA_VERSION
#define GRAVIDA_VERSION "0"
#endif

namespace gravida
{
namespace fs = std::filesystem;

ContentHash& ContentHash::add(std::string_view bytes)
{
  std::uint64_t h = State;
  for (unsigned char c : bytes)
  {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  State = h;
  return *this;
}

ContentHash& ContentHash::addFile(const fs::path& file)
{
  std::error_code ec;
  if (fs::is_directory(file, ec))
  {
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(file))
    {
      if (e.is_regular_file())
      {
        files.push_back(e.path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
    {
      add(fs::relative(f, file).generic_string()).add(std::string_view("\0", 1));
      addFile(f);
    }
    return *this;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in)
  {
    throw std::runtime_error(file.string() + ": cannot be read");
  }
  std::vector<char> buffer(1 << 20);
  while (in)
  {
    in.read(buffer.data(), std::streamsize(buffer.size()));
    add(std::string_view(buffer.data(), std::size_t(in.gcount())));
  }
  return *this;
}

std::string ContentHash::hex() const
{
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(State));
  return s;
}

const std::string& programIdentity()
{
  static const std::string identity = []
  {
    ContentHash h;
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec)
    {
      try
      {
        h.addFile(self);
      }
      catch (const std::exception&)
      {
      }
    }
    return std::string("gravida ") + GRAVIDA_VERSION + " (" + h.hex() + ")";
  }();
  return identity;
}

} // namespace gravida
