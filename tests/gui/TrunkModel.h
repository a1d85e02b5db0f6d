// The model folder the physics and fat tools' GUI tests open: an ellipsoidal trunk with a
// spherical unit (PhysicsSupport.h's sphereInTrunkModel), written once per test program.
#pragma once

#include "PhysicsSupport.h"
#include "TestSupport.h"

#include "ModelFolder.h"

#include <filesystem>
#include <string>

namespace gravida
{
namespace testing
{

inline const std::filesystem::path& trunkModelFolder(const std::string& suite)
{
  static const std::filesystem::path dir = [&]
  {
    const std::filesystem::path d = scratchPath(suite, "trunk");
    writeModelFolder(d, sphereInTrunkModel());
    return d;
  }();
  return dir;
}

} // namespace testing
} // namespace gravida
