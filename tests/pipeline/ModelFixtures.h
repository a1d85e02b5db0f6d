// The model folders the slow pipeline tests share (one process, made once): the 12-week
// ultrasound unit placed into the built-in body, and that model stood up.
#pragma once

#include "CliRun.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace gravida
{
namespace testing
{
namespace fs = std::filesystem;

// The 12 WA unit (its exact surfaces) placed into the built-in body, made once.
inline const fs::path& model12()
{
  static const fs::path dir = []
  {
    const fs::path ufu = gravida::testing::scratchPath("simulate", "us12"), model = gravida::testing::scratchPath("simulate", "model12");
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
    const fs::path out = gravida::testing::scratchPath("simulate", "standing12");
    const auto r = gravidaRun("simulate " + model12().string() + " --frames 4 -o " + out.string());
    EXPECT_EQ(r.code, 0) << r.err << r.out;
    return out;
  }();
  return dir;
}
} // namespace testing
} // namespace gravida
