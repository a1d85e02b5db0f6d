#include "LabelTable.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace gravida
{
namespace
{
std::string normalizedName(const std::string& s)
{
  std::string out;
  for (char c : s)
  {
    if (c == '_' || c == ' ' || c == '-' || c == '/') // '/' too: file stems have '_' for it
    {
      out.push_back(' ');
    }
    else
    {
      out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    }
  }
  return out;
}
} // namespace

LabelTable::LabelTable(std::vector<LabelEntry> entries)
{
  for (const auto& e : entries)
  {
    set(e);
  }
}

void LabelTable::set(const LabelEntry& entry)
{
  auto it = std::lower_bound(Entries.begin(), Entries.end(), entry.value,
    [](const LabelEntry& e, LabelValue v) { return e.value < v; });
  if (it != Entries.end() && it->value == entry.value)
  {
    *it = entry;
  }
  else
  {
    Entries.insert(it, entry);
  }
}

const LabelEntry* LabelTable::find(LabelValue value) const
{
  auto it = std::lower_bound(Entries.begin(), Entries.end(), value,
    [](const LabelEntry& e, LabelValue v) { return e.value < v; });
  return it != Entries.end() && it->value == value ? &*it : nullptr;
}

std::vector<const LabelEntry*> LabelTable::findByWords(const std::string& words) const
{
  // Words: runs of letters and digits, lower case ("(cres)" is "cres").
  auto split = [](const std::string& text)
  {
    std::vector<std::string> out(1);
    for (const char c : text)
    {
      if (std::isalnum(static_cast<unsigned char>(c)))
      {
        out.back().push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
      }
      else if (!out.back().empty())
      {
        out.emplace_back();
      }
    }
    if (out.back().empty())
    {
      out.pop_back();
    }
    return out;
  };
  const std::vector<std::string> asked = split(words);
  std::vector<const LabelEntry*> found;
  if (asked.empty())
  {
    return found;
  }
  for (const auto& e : Entries)
  {
    const std::vector<std::string> has = split(e.name);
    // Each word asked begins a word of the name; a single letter ("R", "L") is a whole word.
    const bool all = std::all_of(asked.begin(), asked.end(), [&has](const std::string& w) {
      return std::any_of(has.begin(), has.end(), [&w](const std::string& h) {
        return w.size() == 1 ? h == w : h.compare(0, w.size(), w) == 0;
      });
    });
    if (all)
    {
      found.push_back(&e);
    }
  }
  return found;
}

const LabelEntry* LabelTable::findByName(const std::string& name) const
{
  const std::string key = normalizedName(name);
  for (const auto& e : Entries)
  {
    if (normalizedName(e.name) == key)
    {
      return &e;
    }
  }
  return nullptr;
}

std::array<int, 3> LabelTable::colourOf(LabelValue value) const
{
  const LabelEntry* e = find(value);
  return e ? e->rgb : distinctColour(value);
}

std::string LabelTable::nameOf(LabelValue value) const
{
  const LabelEntry* e = find(value);
  return e ? e->name : "label " + std::to_string(value);
}

std::optional<std::array<int, 3>> LabelTable::colourForName(const std::string& name) const
{
  if (const LabelEntry* e = findByName(name))
  {
    return e->rgb;
  }
  const std::string key = normalizedName(name);
  const std::string prefix = "label ";
  if (key.size() > prefix.size() && key.size() <= prefix.size() + 5 && key.compare(0, prefix.size(), prefix) == 0 &&
      std::all_of(key.begin() + static_cast<std::ptrdiff_t>(prefix.size()), key.end(), [](unsigned char c) { return std::isdigit(c); }))
  {
    const unsigned long v = std::stoul(key.substr(prefix.size()));
    if (v <= 65535)
    {
      return distinctColour(static_cast<LabelValue>(v));
    }
  }
  return std::nullopt;
}

std::array<int, 3> distinctColour(LabelValue value)
{
  const double h = std::fmod(value * 137.508, 360.0) / 60.0;
  const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  const std::array<double, 3> rgb = h < 1   ? std::array<double, 3>{ 1, x, 0 }
                                    : h < 2 ? std::array<double, 3>{ x, 1, 0 }
                                    : h < 3 ? std::array<double, 3>{ 0, 1, x }
                                    : h < 4 ? std::array<double, 3>{ 0, x, 1 }
                                    : h < 5 ? std::array<double, 3>{ x, 0, 1 }
                                            : std::array<double, 3>{ 1, 0, x };
  return { int(55 + 200 * rgb[0]), int(55 + 200 * rgb[1]), int(55 + 200 * rgb[2]) };
}

} // namespace gravida
