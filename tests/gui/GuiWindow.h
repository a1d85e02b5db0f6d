// The workstation's window as the GUI tests open it: quiet (errors to stderr, no dialogs), 1300 x
// 850, the paths read and added, shown and exposed.
#pragma once

#include "DataLoader.h"
#include "MainWindow.h"

#include <QTest>

#include <filesystem>
#include <vector>

namespace gravida
{
namespace testing
{
inline bool showWindow(MainWindow& window, const std::vector<std::filesystem::path>& paths = {})
{
  window.setQuiet(true);
  window.resize(1300, 850);
  if (!paths.empty())
  {
    window.addLoaded(loadPaths(paths));
  }
  window.show();
  return QTest::qWaitForWindowExposed(&window);
}
} // namespace testing
} // namespace gravida
