// The parallel evaluation of a finite-element force field (the hexahedral lattice, the fat
// layer's tetrahedra): the elements are coloured so that no two of one colour share a node, and
// each colour runs in parallel (vtkSMPTools) writing straight into the forces and the matrix.
#pragma once

#include <vtkSMPTools.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace gravida
{

/// Greedy colouring: no two cells of a colour share a node. Returns the cells ordered by colour
/// (`order`) and where each colour starts (`start`, one more than the colours). Throws
/// std::invalid_argument when a node is shared by more than 63 cells of distinct colours.
template<std::size_t N>
void colourCells(const std::vector<std::array<int, N>>& cells,
  std::size_t nodes,
  std::vector<int>& order,
  std::vector<int>& start)
{
  std::vector<std::uint64_t> used(nodes, 0); // colours already taken around each node
  std::vector<int> colour(cells.size(), 0);
  int colours = 0;
  for (std::size_t e = 0; e < cells.size(); ++e)
  {
    std::uint64_t taken = 0;
    for (int n : cells[e])
    {
      taken |= used[std::size_t(n)];
    }
    int c = 0;
    while (c < 64 && (taken >> c & 1))
    {
      ++c;
    }
    if (c == 64)
    {
      throw std::invalid_argument(
        "finite-element mesh: a node is shared by more cells than 64 colours can separate");
    }
    colour[e] = c;
    colours = std::max(colours, c + 1);
    for (int n : cells[e])
    {
      used[std::size_t(n)] |= std::uint64_t(1) << c;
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
