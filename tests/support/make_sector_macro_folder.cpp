// bf_sector_macro_folder: writes the analytic macro-elements folder of
// analytic_macro_folder.h (test::SectorMacroFolder: a spherical shell sector
// of meU x meV macro elements, bicubic white and pial patches of `spans`
// knot spans, (theta, phi) grid surfaces) to OUT_DIR, for the element stage's
// benchmark (tools/bench/elements.py) and by-hand runs of `brainforest
// elements`.  Writes OUT_DIR/macro_elements.json, {white,pial}.surf.gii,
// {white,pial}.macro_elements.label.gii, {white,pial}.uv.func.gii; prints one
// JSON line (the sizes) to stdout.
// Usage: bf_sector_macro_folder OUT_DIR [--me-u N] [--me-v N] [--spans N] [--grid-per-me N]
//                               [--rw MM] [--rp MM] [--theta0 RAD] [--theta1 RAD] [--phi0 RAD] [--phi1 RAD]
// Defaults: those of SectorMacroFolder and ShellSector (2 x 2 MEs of 8 spans, 12 grid cells per ME, rw 40,
// rp 43, theta 0.6..1.4, phi 0.2..1.1).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../support/analytic_macro_folder.h"
#include "core/json.h"

namespace {

const char* kUsage =
    "usage: bf_sector_macro_folder OUT_DIR [--me-u N] [--me-v N] [--spans N] [--grid-per-me N]\n"
    "                              [--rw MM] [--rp MM] [--theta0 RAD] [--theta1 RAD] [--phi0 RAD] [--phi1 RAD]";

int fail(const std::string& message) {
  std::fprintf(stderr, "bf_sector_macro_folder: %s\n", message.c_str());
  return 1;
}

bool integer(double value, int lo, int hi, int& out) {
  if (!(value >= lo && value <= hi) || value != std::floor(value)) return false;
  out = static_cast<int>(value);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  bf::test::SectorMacroFolder folder;
  bf::test::ShellSector& s = folder.sector;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0) {
      if (!dir.empty()) return fail("unexpected argument " + a + "\n" + kUsage);
      dir = a;
      continue;
    }
    if (i + 1 >= argc) return fail(a + " needs a value");
    char* end = nullptr;
    const double value = std::strtod(argv[++i], &end);
    if (!end || *end || !std::isfinite(value)) return fail(a + ": not a number: " + argv[i]);
    bool ok = true;
    if (a == "--me-u")
      ok = integer(value, 1, 10000, s.meU);
    else if (a == "--me-v")
      ok = integer(value, 1, 10000, s.meV);
    else if (a == "--spans")
      ok = integer(value, 1, 1000, folder.spans);
    else if (a == "--grid-per-me")
      ok = integer(value, 1, 10000, folder.gridPerMe);
    else if (a == "--rw")
      s.rw = value;
    else if (a == "--rp")
      s.rp = value;
    else if (a == "--theta0")
      s.theta0 = value;
    else if (a == "--theta1")
      s.theta1 = value;
    else if (a == "--phi0")
      s.phi0 = value;
    else if (a == "--phi1")
      s.phi1 = value;
    else
      return fail("unknown option " + a + "\n" + kUsage);
    if (!ok) return fail(a + ": expected a positive integer, got " + argv[i]);
  }
  if (dir.empty()) return fail(kUsage);
  if (!(s.rw > 0 && s.rp > s.rw)) return fail("expected 0 < rw < rp");
  // u x v points outward (e_theta x e_phi = e_r) only for theta0 < theta1 inside (0, pi) and phi0 < phi1.
  if (!(0 < s.theta0 && s.theta0 < s.theta1 && s.theta1 < M_PI)) return fail("expected 0 < theta0 < theta1 < pi");
  if (!(s.phi0 < s.phi1 && s.phi1 - s.phi0 < 2 * M_PI)) return fail("expected phi0 < phi1 < phi0 + 2 pi");
  const long long side = static_cast<long long>(folder.gridPerMe);
  const long long vertices = (side * s.meU + 1) * (side * s.meV + 1);
  if (vertices > 2000000000LL) return fail("surface grid too large: " + std::to_string(vertices) + " vertices");
  if (!folder.write(dir)) return fail(dir + ": cannot write the folder");
  bf::Json summary = bf::Json::object();
  summary.set("out", dir)
      .set("macro_elements", s.meU * s.meV)
      .set("me_u", s.meU)
      .set("me_v", s.meV)
      .set("spans", folder.spans)
      .set("grid_per_me", folder.gridPerMe)
      .set("surface_vertices", static_cast<double>(vertices))
      .set("volume_mm3", s.volume());
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}
