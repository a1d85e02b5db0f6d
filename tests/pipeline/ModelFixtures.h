// The model folders the slow pipeline tests share (one process, made once): the 12-week
// ultrasound unit placed into the built-in body, and that model stood up.
#pragma once

#include "CliRun.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace gravida
{
namespace testing
{
namespace fs = std::filesystem;

/// A path in the slow pipeline tests' scratch folder.
inline fs::path scratch(const std::string& name)
{
  return scratchPath("simulate", name);
}

inline nlohmann::json readJson(const fs::path& file)
{
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// The 12 WA unit (its exact surfaces) placed into the built-in body, made once.
inline const fs::path& model12()
{
  static const fs::path dir = []
  {
    const fs::path ufu = scratch("us12"), model = scratch("model12");
    auto r = gravidaRun("phantom --ga 12 --modality us -o " + ufu.string());
    EXPECT_EQ(r.code, 0) << r.err;
    r = gravidaRun("embed --no-render --ufu " + ufu.string() + " -o " + model.string());
    EXPECT_EQ(r.code, 0) << r.err << r.out;
    return model;
  }();
  return dir;
}

inline const fs::path& standing12()
{
  static const fs::path dir = []
  {
    const fs::path out = scratch("standing12");
    const auto r = gravidaRun("simulate " + model12().string() + " --frames 4 -o " + out.string());
    EXPECT_EQ(r.code, 0) << r.err << r.out;
    return out;
  }();
  return dir;
}
} // namespace testing
} // namespace gravida
