// The analytic shell-sector model (tests/support/analytic_hex_model.h) written
// once per test binary to a scratch folder as model.json + model.geometry.bin,
// for the tests of the commands that read a model (neurons, the demo
// population).  The sector has 2 element layers across the shell (ew 2).
#pragma once

#include <filesystem>
#include <string>

#include "../support/analytic_hex_model.h"
#include "cli_runner.h"
#include "elements/model_files.h"
#include "io/file_io.h"

namespace bf::test {

inline ShellSector neuronShell() {
  ShellSector s;
  s.ew = 2;
  return s;
}

struct SectorModelFolder {
  std::filesystem::path dir, json;
  HexModel model;
  bool ok = false;
};

// Written on the first call for each `name` (a scratch folder's name).
inline SectorModelFolder writeSectorModelFolder(const std::string& name) {
  SectorModelFolder m;
  m.dir = scratchDir(name);
  m.json = m.dir / "model.json";
  m.model = makeShellSectorModel(neuronShell());
  m.ok = io::writeFileAtomic(m.json.string(), modelJson(m.model, "model.geometry.bin").dump()).isOk() &&
         io::writeFileAtomic((m.dir / "model.geometry.bin").string(), modelGeometryBytes(m.model)).isOk();
  return m;
}

}  // namespace bf::test
