// `gravida convert IN OUT`: between the formats of one kind (images and label maps, meshes,
// landmarks, label tables), keeping geometry, orientation and label names.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace gravida
{

/// Label maps (integer voxels) stay label maps; a .seg.nrrd output carries segment names and
/// colours from the table reconstruct would name the map's labels by (labelTableForMap:
/// `labelTable`, the input's own segments, the table beside it, Gravida's, or "label N" in a
/// distinct colour). Returns a warning for the user when the names are not the map's own (empty
/// otherwise).
std::string convertFile(const std::filesystem::path& input, const std::filesystem::path& output,
  const std::optional<std::filesystem::path>& labelTable = std::nullopt);

} // namespace gravida
