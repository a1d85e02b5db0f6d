// The parallel evaluation of a finite-element force field (the hexahedral lattice, the fat
// layer's tetrahedra): the elements are coloured so that no two of one colour share a node, and
// each colour runs in parallel (vtkSMPTools) writing straight into the forces and the matrix.
#pragma once

#include <vtkSMPTools.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gravida
{

/// Greedy colouring: no two cells of a colour share a node. Returns the cells ordered by colour
/// (`order`) and where each colour starts (`start`, one more than the colours). Throws
/// std::invalid_argument when more than 256 colours would be needed.
template<std::size_t N>
void colourCells(const std::vector<std::array<int, N>>& cells,
  std::size_t nodes,
  std::vector<int>& order,
  std::vector<int>& start)
{
  // The colours already taken around each node, as bits (up to 64 Words).
  constexpr int Words = 4;
  std::vector<std::array<std::uint64_t, Words>> used(nodes, std::array<std::uint64_t, Words>{});
  std::vector<int> colour(cells.size(), 0);
  int colours = 0;
  for (std::size_t e = 0; e < cells.size(); ++e)
  {
    std::array<std::uint64_t, Words> taken{};
    for (int n : cells[e])
    {
      for (int w = 0; w < Words; ++w)
      {
        taken[std::size_t(w)] |= used[std::size_t(n)][std::size_t(w)];
      }
    }
    int c = 0;
    while (c < 64 * Words && (taken[std::size_t(c / 64)] >> (c % 64) & 1))
    {
      ++c;
    }
    if (c == 64 * Words)
    {
      throw std::invalid_argument("finite-element mesh: a node is shared by more cells than " +
                                  std::to_string(64 * Words) + " colours can separate");
    }
    colour[e] = c;
    colours = std::max(colours, c + 1);
    for (int n : cells[e])
    {
      used[std::size_t(n)][std::size_t(c / 64)] |= std::uint64_t(1) << (c % 64);
    }
  }
  start.assign(std::size_t(colours) + 1, 0);
  for (int c : colour)
  {
    ++start[std::size_t(c) + 1];
  }
  for (int c = 0; c < colours; ++c)
  {
    start[std::size_t(c) + 1] += start[std::size_t(c)];
  }
  order.resize(cells.size());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t e = 0; e < cells.size(); ++e)
  {
    order[std::size_t(fill[std::size_t(colour[e])]++)] = int(e);
  }
}

/// f(cell) for every cell, colour after colour, each colour in parallel.
template<typename F>
void forEachColour(const std::vector<int>& order, const std::vector<int>& start, const F& f)
{
  for (std::size_t c = 0; c + 1 < start.size(); ++c)
  {
    vtkSMPTools::For(start[c],
      start[c + 1],
      [&](int b, int e)
      {
        for (int i = b; i < e; ++i)
        {
          f(std::size_t(order[std::size_t(i)]));
        }
      });
  }
}

} // namespace gravida
