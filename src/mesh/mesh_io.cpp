#include "mesh/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "util/atomic_file.h"
#include "util/error.h"

namespace rbc::mesh {
namespace {

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

// Line-oriented reader that keeps the line number and skips blank and comment lines.
class LineReader {
 public:
  LineReader(std::istream& in, std::string file, char comment) : in_(in), file_(std::move(file)), comment_(comment) {}
  bool next(std::istringstream& line) {
    std::string s;
    while (std::getline(in_, s)) {
      ++number_;
      const auto c = s.find(comment_);
      if (c != std::string::npos) s.erase(c);
      if (s.find_first_not_of(" \t\r") == std::string::npos) continue;
      line.clear();
      line.str(s);
      return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(located(file_, number_, what)); }
  long number() const { return number_; }

 private:
  std::istream& in_;
  std::string file_;
  char comment_;
  long number_ = 0;
};

Surface finish(const std::string& path, int nv, std::vector<Face> faces, std::vector<double> x) {
  TriMesh mesh(nv, std::move(faces), path);
  check_geometry(mesh, x, path);
  return {std::move(mesh), std::move(x)};
}

void read_vertex(LineReader& r, std::istringstream& line, std::vector<double>& x) {
  // strtod, unlike >>, reads "nan" and "inf", so they are reported as what they are.
  for (int k = 0; k < 3; ++k) {
    std::string tok;
    if (!(line >> tok)) r.fail("expected three vertex coordinates");
    char* end = nullptr;
    const double c = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') r.fail("bad vertex coordinate '" + tok + "'");
    if (!std::isfinite(c)) r.fail("non-finite vertex coordinate '" + tok + "'");
    x.push_back(c);
  }
}

Face read_triangle(LineReader& r, std::istringstream& line, int nv) {
  int count;
  if (!(line >> count)) r.fail("expected a face");
  if (count != 3) r.fail("face with " + std::to_string(count) + " vertices: only triangle meshes are supported");
  Face f;
  if (!(line >> f[0] >> f[1] >> f[2])) r.fail("expected three vertex indices");
  for (int v : f)
    if (v < 0 || v >= nv) r.fail("vertex index " + std::to_string(v) + " outside 0.." + std::to_string(nv - 1));
  return f;
}

Surface read_off(const std::string& path, std::istream& in) {
  LineReader r(in, path, '#');
  std::istringstream line;
  if (!r.next(line)) r.fail("empty file");
  std::string magic;
  line >> magic;
  if (magic != "OFF") r.fail("expected 'OFF' header, got '" + magic + "'");
  int nv = -1, nf = -1, ne = 0;
  if (!(line >> nv)) {
    if (!r.next(line)) r.fail("missing counts line");
    line >> nv;
  }
  if (!(line >> nf >> ne) || nv <= 0 || nf <= 0) r.fail("expected 'nvertices nfaces nedges' with positive counts");
  // The header's count is not trusted with memory: a corrupt header claiming 1e8 vertices would
  // reserve 2.7 GB before the first vertex line is read (fuzz finding, tests/data/fuzz/).
  constexpr int kTrustedReserve = 1 << 20;
  std::vector<double> x;
  x.reserve(3 * static_cast<std::size_t>(std::min(nv, kTrustedReserve)));
  for (int i = 0; i < nv; ++i) {
    if (!r.next(line)) r.fail("file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    read_vertex(r, line, x);
  }
  std::vector<Face> faces;
  for (int i = 0; i < nf; ++i) {
    if (!r.next(line)) r.fail("file ends after " + std::to_string(i) + " of " + std::to_string(nf) + " faces");
    faces.push_back(read_triangle(r, line, nv));
  }
  return finish(path, nv, std::move(faces), std::move(x));
}

Surface read_obj(const std::string& path, std::istream& in) {
  LineReader r(in, path, '#');
  std::istringstream line;
  std::vector<double> x;
  std::vector<std::pair<std::array<std::string, 3>, long>> raw;  // index tokens, line
  while (r.next(line)) {
    std::string tag;
    line >> tag;
    if (tag == "v") {
      read_vertex(r, line, x);
    } else if (tag == "f") {
      std::vector<std::string> tok;
      for (std::string t; line >> t;) tok.push_back(t);
      if (tok.size() != 3)
        r.fail("face with " + std::to_string(tok.size()) + " vertices: only triangle meshes are supported");
      raw.push_back({{tok[0], tok[1], tok[2]}, r.number()});
    }  // vn, vt, g, o, s, usemtl: not geometry we use
  }
  const int nv = static_cast<int>(x.size() / 3);
  if (nv == 0) throw InputError(located(path, r.number(), "no vertices"));
  std::vector<Face> faces;
  for (const auto& [tok, ln] : raw) {
    Face f;
    for (int k = 0; k < 3; ++k) {
      long v = 0;
      try {
        v = std::stol(tok[k].substr(0, tok[k].find('/')));
      } catch (const std::exception&) {
        throw InputError(located(path, ln, "bad vertex index '" + tok[k] + "'"));
      }
      v = v < 0 ? nv + v : v - 1;  // OBJ is 1-based; negative indices count from the end
      if (v < 0 || v >= nv) throw InputError(located(path, ln, "vertex index '" + tok[k] + "' out of range"));
      f[k] = static_cast<int>(v);
    }
    faces.push_back(f);
  }
  return finish(path, nv, std::move(faces), std::move(x));
}

// PLY: vertex x y z (float or double, other properties skipped) and face vertex_indices lists.
struct PlyProperty {
  std::string name, type, count_type;  // count_type non-empty for lists
};

int ply_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double ply_binary_value(std::istream& in, const std::string& t) {
  unsigned char b[8] = {};
  in.read(reinterpret_cast<char*>(b), ply_size(t));
  auto as = [&b](auto v) {
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  };
  if (t == "char" || t == "int8") return as(std::int8_t{});
  if (t == "uchar" || t == "uint8") return as(std::uint8_t{});
  if (t == "short" || t == "int16") return as(std::int16_t{});
  if (t == "ushort" || t == "uint16") return as(std::uint16_t{});
  if (t == "int" || t == "int32") return as(std::int32_t{});
  if (t == "uint" || t == "uint32") return as(std::uint32_t{});
  if (t == "float" || t == "float32") return as(float{});
  return as(double{});
}

Surface read_ply(const std::string& path, std::istream& in) {
  std::string s;
  long ln = 0;
  auto fail = [&](const std::string& what) -> void { throw InputError(located(path, ln, what)); };
  if (!std::getline(in, s) || s.rfind("ply", 0) != 0) fail("expected 'ply' magic");
  ++ln;
  std::string format;
  std::vector<std::pair<std::string, long>> elements;
  std::vector<std::vector<PlyProperty>> props;
  while (std::getline(in, s)) {
    ++ln;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    std::istringstream line(s);
    std::string tag;
    line >> tag;
    if (tag == "format")
      line >> format;
    else if (tag == "element") {
      std::string name;
      long count = -1;
      if (!(line >> name >> count) || count < 0) fail("bad element line");
      elements.push_back({name, count});
      props.emplace_back();
    } else if (tag == "property") {
      if (props.empty()) fail("property before any element");
      PlyProperty p;
      line >> p.type;
      if (p.type == "list") line >> p.count_type >> p.type;
      line >> p.name;
      if (ply_size(p.type) == 0 || (!p.count_type.empty() && ply_size(p.count_type) == 0))
        fail("unknown property type '" + p.type + "'");
      props.back().push_back(p);
    } else if (tag == "end_header")
      break;
  }
  const bool binary = format == "binary_little_endian";
  if (!binary && format != "ascii") fail("unsupported PLY format '" + format + "' (ascii or binary_little_endian)");
  std::vector<double> x;
  std::vector<Face> faces;
  int nv = 0;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    // Named copies rather than a structured binding: the lambdas below capture them, which
    // clang before 16 rejects.
    const std::string& name = elements[e].first;
    const long count = elements[e].second;
    for (long i = 0; i < count; ++i) {
      std::istringstream line;
      if (!binary) {
        do {
          if (!std::getline(in, s)) fail("file ends inside element '" + name + "'");
          ++ln;
        } while (s.find_first_not_of(" \t\r") == std::string::npos);
        line.str(s);
      }
      std::istream& src = binary ? in : static_cast<std::istream&>(line);
      auto scalar = [&](const std::string& t) {
        if (binary) return ply_binary_value(src, t);
        std::string tok;
        if (!(src >> tok)) fail("expected a number in element '" + name + "'");
        char* end = nullptr;
        const double v = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0') fail("bad number '" + tok + "' in element '" + name + "'");
        return v;
      };
      double xyz[3] = {0, 0, 0};
      for (const PlyProperty& p : props[e]) {
        if (!p.count_type.empty()) {
          const int n = static_cast<int>(scalar(p.count_type));
          std::vector<int> idx(n);
          for (int& v : idx) v = static_cast<int>(scalar(p.type));
          if (name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) {
            if (n != 3) fail("face with " + std::to_string(n) + " vertices: only triangle meshes are supported");
            for (int v : idx)
              if (v < 0 || v >= nv) fail("vertex index " + std::to_string(v) + " out of range");
            faces.push_back({idx[0], idx[1], idx[2]});
          }
          continue;
        }
        const double v = scalar(p.type);
        if (name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z")) xyz[p.name[0] - 'x'] = v;
      }
      if (!in && binary) fail("binary data ends inside element '" + name + "'");
      if (name == "vertex") {
        for (double c : xyz)
          if (!std::isfinite(c)) fail("non-finite vertex coordinate");
        x.insert(x.end(), xyz, xyz + 3);
        ++nv;
      }
    }
  }
  return finish(path, nv, std::move(faces), std::move(x));
}

// The shortest text that reads back as the same double (std::to_chars): exact like "%.17g", and
// the level-4 final.vtp took ~10 ms against ~18 ms with snprintf (perf).
std::string fmt_double(double v) {
  char b[32];
  const auto end = std::to_chars(b, b + sizeof b, v).ptr;
  return std::string(b, end);
}

}  // namespace

Surface read_mesh(const std::string& path) {
  const std::string e = extension(path);
  if (e != "off" && e != "obj" && e != "ply")
    throw InputError(located(path, 0, "unknown mesh format '." + e + "' (use .off, .ply or .obj)"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(located(path, 0, "cannot open mesh file"));
  if (e == "off") return read_off(path, in);
  if (e == "obj") return read_obj(path, in);
  return read_ply(path, in);
}

void write_mesh(const std::string& path, const TriMesh& mesh, const std::vector<double>& x) {
  const std::string e = extension(path);
  std::ostringstream out;
  const int nv = mesh.num_vertices();
  auto vertex = [&](int i) {
    return fmt_double(x[3 * i]) + " " + fmt_double(x[3 * i + 1]) + " " + fmt_double(x[3 * i + 2]);
  };
  if (e == "off") {
    out << "OFF\n" << nv << " " << mesh.num_faces() << " " << mesh.num_edges() << "\n";
    for (int i = 0; i < nv; ++i) out << vertex(i) << "\n";
    for (const Face& f : mesh.faces()) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  } else if (e == "obj") {
    for (int i = 0; i < nv; ++i) out << "v " << vertex(i) << "\n";
    for (const Face& f : mesh.faces()) out << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
  } else if (e == "ply") {
    out << "ply\nformat ascii 1.0\ncomment rbcshape; units: micrometre\nelement vertex " << nv
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << mesh.num_faces()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < nv; ++i) out << vertex(i) << "\n";
    for (const Face& f : mesh.faces()) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  } else {
    throw InputError(located(path, 0, "unknown mesh format '." + e + "' (use .off, .ply or .obj)"));
  }
  write_file_atomic(path, out.str());
}

void write_vtp(const std::string& path, const TriMesh& mesh, const std::vector<double>& x,
               const std::vector<DataArray>& point_data, const std::vector<DataArray>& cell_data) {
  std::ostringstream out;
  auto array = [&out](const DataArray& a) {
    out << "<DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\"" << a.components
        << "\" format=\"ascii\">\n";
    for (double v : a.values) out << fmt_double(v) << " ";
    out << "\n</DataArray>\n";
  };
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<PolyData>\n<Piece NumberOfPoints=\"" << mesh.num_vertices() << "\" NumberOfPolys=\"" << mesh.num_faces()
      << "\">\n<PointData>\n";
  for (const auto& a : point_data) array(a);
  out << "</PointData>\n<CellData>\n";
  for (const auto& a : cell_data) array(a);
  out << "</CellData>\n<Points>\n";
  array({"Points", 3, x});
  out << "</Points>\n<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Face& f : mesh.faces()) out << f[0] << " " << f[1] << " " << f[2] << " ";
  out << "\n</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (int t = 1; t <= mesh.num_faces(); ++t) out << 3 * t << " ";
  out << "\n</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_file_atomic(path, out.str());
}

}  // namespace rbc::mesh
