// bf_anatomy_phantom: writes the folded anatomy phantom (anatomy_phantom.h)
// to files, for the CLI, browser and bench tests:
//   DIR/white.ply, DIR/pial.ply   the surfaces (binary PLY, same connectivity unless fused)
//   DIR/atlas.nii.gz, DIR/atlas.txt  the atlas and its table (aal.nii.txt layout)
//   DIR/truth.json                the parameters and the analytic lines
// Usage: bf_anatomy_phantom DIR [--edge MM] [--fundi N] [--thickness MM]
//          [--fused-fundus J [--fused-thickness MM] [--fused-half-width DEG] [--fused-gap MM]]
// Fused (anatomy_phantom_fused.h): fundus J's sulcus is fused; the
// pial then has its own mesh, and truth.json's "fused" holds the crease and,
// per white vertex, the truth heights (fused_height, pial_height, t).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../support/anatomy_phantom.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/mesh_writers.h"
#include "io/nifti_io.h"

namespace {

bf::Json circlesJson(const std::vector<bf::test::PhantomCircle>& circles) {
  bf::Json a = bf::Json::array();
  for (const auto& c : circles) {
    bf::Json j = bf::Json::object();
    j.set("theta", c.theta).set("rho", c.rho).set("z", c.z);
    a.push(std::move(j));
  }
  return a;
}

bf::Json truthJson(const bf::test::AnatomyPhantom& ph) {
  const auto& o = ph.options;
  bf::Json j = bf::Json::object();
  j.set("format", "brainforest-anatomy-phantom").set("version", 1).set("hemisphere", "right");
  bf::Json p = bf::Json::object();
  p.set("radius", o.radius).set("amplitude", o.amplitude).set("fundi", o.fundi).set("thickness", o.thickness);
  p.set("target_edge", o.targetEdge).set("atlas_shift", o.atlasShift).set("atlas_inside", o.atlasInside);
  p.set("atlas_outside", o.atlasOutside).set("voxel_size", o.voxelSize);
  p.set("centre", bf::Json::numbers(o.centre.data(), o.centre.data() + 3));
  j.set("parameters", std::move(p));
  j.set("profile",
        "white r(theta) = radius + amplitude cos(2 fundi theta) about the vertical axis through centre, "
        "theta from +z; pial = white + thickness * unit normal; circles: rho about that axis, world z");
  bf::Json wedge = bf::Json::object();
  wedge.set("azimuth_deg", 180).set("half_angle_deg", o.wedgeHalfAngleDeg);
  j.set("medial_wall", std::move(wedge));
  const char* names[2] = {"white", "pial"};
  for (int s = 0; s < 2; ++s) {
    bf::Json surf = bf::Json::object();
    surf.set("fundi", circlesJson(ph.fundi[s])).set("crests", circlesJson(ph.crests[s]));
    surf.set("atlas_borders", circlesJson(ph.atlasBorders[s]));
    j.set(names[s], std::move(surf));
  }
  bf::Json gyri = bf::Json::array();
  for (const auto& g : ph.gyri) {
    bf::Json e = bf::Json::object();
    e.set("id", g.id).set("name", g.name).set("atlas_index", g.atlasIndex).set("atlas_code", g.atlasCode);
    e.set("lobe", bf::lobeGroupName(g.group)).set("crest", g.id - 1);
    e.set("fundi", bf::Json::array());
    if (g.id > 1) e.find("fundi")->push(g.id - 2);
    if (g.id <= o.fundi) e.find("fundi")->push(g.id - 1);
    gyri.push(std::move(e));
  }
  j.set("gyri", std::move(gyri));
  bf::Json m = bf::Json::object();
  m.set("vertices", static_cast<double>(ph.white.vertices.size()))
      .set("triangles", static_cast<double>(ph.white.triangles.size()))
      .set("fold_depth", bf::Json::numbers(ph.foldDepth.begin(), ph.foldDepth.end()))
      .set("min_concave_radius", ph.minConcaveRadius);
  j.set("measures", std::move(m));
  if (ph.fused()) {
    bf::Json f = bf::Json::object();
    f.set("fundus", o.fusedFundus)
        .set("thickness", o.fusedThickness)
        .set("half_width_deg", o.fusedHalfWidthDeg);
    f.set("gap", o.fusedGap).set("fundus_concave_radius", ph.fusedFundusRadius);
    f.set("crease_theta", ph.fusedCreaseTheta);
    bf::Json crease = bf::Json::object();
    crease.set("theta", ph.fusedCrease.theta).set("rho", ph.fusedCrease.rho).set("z", ph.fusedCrease.z);
    f.set("crease", std::move(crease));
    f.set("thickness_law",
          "t(theta) = thickness + (fused.thickness - thickness) S(|theta - theta_j| / half_width), "
          "S(x) = 1 - (10 x^3 - 15 x^4 + 6 x^5) on [0, 1], 0 beyond; pial = each bank's white + t n trimmed "
          "at the "
          "cone theta = theta_j");
    // Per white vertex: the truth of anatomy_phantom.h's fusedHeight, pialHeight and thicknessAt.
    std::vector<double> fh, piH, th;
    for (double theta : ph.vertexTheta) {
      fh.push_back(ph.fusedHeight(theta));
      piH.push_back(ph.pialHeight(theta));
      th.push_back(ph.thicknessAt(theta));
    }
    f.set("white_fused_height", bf::Json::numbers(fh.data(), fh.data() + fh.size()));
    f.set("white_pial_height", bf::Json::numbers(piH.data(), piH.data() + piH.size()));
    f.set("white_thickness", bf::Json::numbers(th.data(), th.data() + th.size()));
    j.set("fused", std::move(f));
  }
  return j;
}

int fail(const std::string& message) {
  std::fprintf(stderr, "bf_anatomy_phantom: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage =
      "usage: bf_anatomy_phantom DIR [--edge MM] [--fundi N] [--thickness MM] [--fused-fundus J "
      "[--fused-thickness MM] [--fused-half-width DEG] [--fused-gap MM]]";
  // An option where DIR belongs (`--help`) is no folder to write into.
  if (argc < 2 || argv[1][0] == '-') return fail(usage);
  const std::string dir = argv[1];
  bf::test::PhantomOptions options;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return fail(a + " needs a value");
    char* end = nullptr;
    const double value = std::strtod(argv[++i], &end);
    if (!end || *end) return fail(a + ": not a number: " + argv[i]);
    if (a == "--edge")
      options.targetEdge = value;
    else if (a == "--fundi")
      options.fundi = static_cast<int>(value);
    else if (a == "--thickness")
      options.thickness = value;
    else if (a == "--fused-fundus")
      options.fusedFundus = static_cast<int>(value);
    else if (a == "--fused-thickness")
      options.fusedThickness = value;
    else if (a == "--fused-half-width")
      options.fusedHalfWidthDeg = value;
    else if (a == "--fused-gap")
      options.fusedGap = value;
    else
      return fail("unknown option " + a);
  }
  const bf::test::AnatomyPhantom ph = bf::test::makeAnatomyPhantom(options);
  if (!ph.status) return fail(ph.status.message());
  if (bf::Status s = bf::io::makeDirectories(dir); !s) return fail(s.message());
  const std::string base = dir + "/";
  if (bf::Status s = bf::io::writeSurfaceByExtension(base + "white.ply", ph.white); !s)
    return fail(s.message());
  if (bf::Status s = bf::io::writeSurfaceByExtension(base + "pial.ply", ph.pial); !s)
    return fail(s.message());
  if (bf::Status s = bf::io::writeLabelVolume(base + "atlas.nii.gz", ph.atlas); !s) return fail(s.message());
  if (bf::Status s = bf::io::writeFileAtomic(base + "atlas.txt", ph.tableText); !s) return fail(s.message());
  if (bf::Status s = bf::io::writeFileAtomic(base + "truth.json", truthJson(ph).dump(1) + "\n"); !s)
    return fail(s.message());
  return 0;
}
