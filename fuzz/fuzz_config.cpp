// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Arbitrary bytes as the command-line tools' YAML configuration (examples/common/config.hpp, loadConfig).
// Checks: a bad file is a UsageError whose one-line message names the file; nothing else is thrown; a
// configuration that loads gives valid map and robot parameters and can be written as JSON.
#include <cstdint>
#include <string>

#include "cli.hpp"
#include "config.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surfel_nav;
  static const std::string path = fuzz::scratchPath(".yaml");
  fuzz::writeBytes(path, data, size);
  tools::ToolConfig cfg;
  try {
    cfg = tools::loadConfig(path);
  } catch (const tools::UsageError& e) {
    const std::string msg = e.what();
    if (msg.find(path) == std::string::npos) fuzz::fail("a UsageError that does not name the file: " + msg);
    return 0;
  } catch (const std::exception& e) {
    fuzz::fail(std::string("loadConfig threw something other than a UsageError: ") + e.what());
  }
  try {
    cfg.mapParams().validate();
    cfg.robot.validate();
    (void)tools::configJson(cfg, false).dump();
  } catch (const std::exception& e) {
    fuzz::fail(std::string("a configuration that loaded is not valid: ") + e.what());
  }
  return 0;
}
