// Mesh files: round trips and readers' error messages (file:line: what).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <fstream>

#include "mesh/mesh_io.h"
#include "util/error.h"

using namespace rbc;

namespace {

// Per process: ctest runs each case in its own process, in parallel.
std::string temp(const std::string& name) {
  return ::testing::TempDir() + std::to_string(::getpid()) + "_rbc_" + name;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string refusal(const std::string& path) {
  try {
    mesh::read_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshIo, RoundTripsEveryFormatExactly) {
  const auto s = mesh::stress_free_spheroid(2, 140, 0.94);
  for (const char* ext : {"off", "ply", "obj"}) {
    const std::string p = temp(std::string("round.") + ext);
    mesh::write_mesh(p, s.mesh, s.x);
    const auto r = mesh::read_mesh(p);
    EXPECT_EQ(r.mesh.faces(), s.mesh.faces()) << ext;
    EXPECT_EQ(r.x, s.x) << ext;  // %.17g: bit-exact
  }
}

TEST(MeshIo, ReadsBinaryLittleEndianPly) {
  const std::string p = temp("bin.ply");
  {
    std::ofstream f(p, std::ios::binary);
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nproperty uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& q : v) {
      f.write(reinterpret_cast<const char*>(q), sizeof q);
      const unsigned char red = 7;
      f.write(reinterpret_cast<const char*>(&red), 1);
    }
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& t : faces) {
      const unsigned char three = 3;
      f.write(reinterpret_cast<const char*>(&three), 1);
      f.write(reinterpret_cast<const char*>(t), sizeof t);
    }
  }
  const auto r = mesh::read_mesh(p);
  EXPECT_EQ(r.mesh.num_vertices(), 4);
  EXPECT_EQ(r.mesh.num_faces(), 4);
  EXPECT_EQ(r.x[9 + 2], 1.0);
}

TEST(MeshIo, ErrorsNameFileAndLine) {
  const std::string p = temp("bad.off");
  write_text(p, "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n4 0 1 3 2\n");
  EXPECT_NE(refusal(p).find(p + ":8: face with 4 vertices"), std::string::npos) << refusal(p);
  write_text(p, "OFF\n4 4 6\n0 0 0\n1 0 0\n");
  EXPECT_NE(refusal(p).find("file ends after 2 of 4 vertices"), std::string::npos) << refusal(p);
  write_text(p, "OFF\n4 4 6\n0 0 0\n1 zero 0\n");
  EXPECT_NE(refusal(p).find(p + ":4: bad vertex coordinate 'zero'"), std::string::npos) << refusal(p);
  const std::string o = temp("bad.obj");
  write_text(o, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  EXPECT_NE(refusal(o).find(o + ":4: vertex index '7' out of range"), std::string::npos) << refusal(o);
  EXPECT_NE(refusal(temp("none.off")).find("cannot open"), std::string::npos);
  EXPECT_NE(refusal(temp("x.stl")).find("unknown mesh format"), std::string::npos);
}

TEST(MeshIo, VtpHoldsPointsPolysAndNamedArrays) {
  const auto s = mesh::unit_icosphere(1);
  const std::string p = temp("out.vtp");
  mesh::write_vtp(p, s.mesh, s.x, {{"curvature", 1, std::vector<double>(s.mesh.num_vertices(), 0.5)}},
                  {{"area", 1, std::vector<double>(s.mesh.num_faces(), 1.0)}});
  std::ifstream f(p);
  const std::string text((std::istreambuf_iterator<char>(f)), {});
  EXPECT_NE(text.find("NumberOfPoints=\"42\" NumberOfPolys=\"80\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"curvature\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"area\""), std::string::npos);
  EXPECT_EQ(std::ifstream(p + ".tmp").good(), false);  // no temporary left behind
}

}  // namespace
