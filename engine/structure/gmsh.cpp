#include "structure/gmsh.hpp"

#include <fstream>
#include <sstream>
#include <vector>

namespace quakerail::structure {
namespace {

class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw InputError(SourceLocation{path, 0}, "cannot open the Gmsh mesh: expected a readable .msh file");
  }
  /// Next non-empty line; false at the end of the file.
  bool next(std::string& line) {
    while (std::getline(in_, line)) {
      ++number_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") != std::string::npos) return true;
    }
    return false;
  }
  std::string expect_line(const char* what) {
    std::string line;
    if (!next(line)) throw error(std::string("unexpected end of file: expected ") + what);
    return line;
  }
  InputError error(const std::string& message) const { return InputError(here(), message); }
  SourceLocation here() const { return SourceLocation{path_, number_}; }
  /// Integers and reals of a line, with the line's number in any error.
  template <typename T>
  std::vector<T> numbers(const std::string& line, std::size_t at_least, const char* what) const {
    std::istringstream s(line);
    std::vector<T> out;
    T v;
    while (s >> v) out.push_back(v);
    if (!s.eof() || out.size() < at_least)
      throw error(std::string("expected ") + what + ", found '" + line.substr(0, 80) + "'");
    return out;
  }

 private:
  std::string path_;
  std::ifstream in_;
  int number_ = 0;
};

int node_count_of(int type) {
  switch (type) {
    case 1: return 2;   // line
    case 2: return 3;   // triangle
    case 3: return 4;   // quadrangle
    case 4: return 4;   // tetrahedron
    case 5: return 8;   // hexahedron
    case 15: return 1;  // point
    default: return -1;
  }
}

void add_element(LineReader& r, int type, const std::vector<long>& nodes, const GmshOptions& o, StructureModel& m,
                 const SourceLocation& where) {
  std::vector<int> ids;
  for (long n : nodes) ids.push_back(static_cast<int>(n + o.id_offset));
  switch (type) {
    case 15: return;  // points carry no stiffness
    case 1:
      if (o.beam_section.empty())
        throw r.error("line element in the mesh, but no beam-section given: expected <gmsh beam-section=...>");
      m.add_beam({{ids[0], ids[1]}, o.material, o.beam_section, std::nullopt, where});
      return;
    case 3:
      if (o.shell_section.empty())
        throw r.error("quadrangle in the mesh, but no shell-section given: expected <gmsh shell-section=...>");
      m.add_shell({{ids[0], ids[1], ids[2], ids[3]}, o.material, o.shell_section, where});
      return;
    case 4: m.add_solid({SolidShape::tet4, ids, o.material, where}); return;
    case 5: m.add_solid({SolidShape::hex8, ids, o.material, where}); return;
    case 2:
      throw r.error("triangle elements are not supported (no triangular shell): expected quadrangles "
                    "(e.g. Gmsh's Recombine)");
    default: throw r.error("unsupported Gmsh element type " + std::to_string(type));
  }
}

void read_v2(LineReader& r, const GmshOptions& o, StructureModel& m) {
  std::string line;
  while (r.next(line)) {
    if (line == "$Nodes") {
      const long count = r.numbers<long>(r.expect_line("the node count"), 1, "the node count")[0];
      for (long i = 0; i < count; ++i) {
        const auto v = r.numbers<double>(r.expect_line("a node"), 4, "'id x y z'");
        m.add_node(static_cast<int>(v[0]) + o.id_offset, Eigen::Vector3d(v[1], v[2], v[3]) + o.translation,
                   r.here());
      }
    } else if (line == "$Elements") {
      const long count = r.numbers<long>(r.expect_line("the element count"), 1, "the element count")[0];
      for (long i = 0; i < count; ++i) {
        const auto v = r.numbers<long>(r.expect_line("an element"), 3, "'id type tags... nodes...'");
        const int type = static_cast<int>(v[1]);
        const int nodes = node_count_of(type);
        if (nodes < 0) throw r.error("unsupported Gmsh element type " + std::to_string(type));
        const std::size_t first = 3 + static_cast<std::size_t>(v[2]);
        if (v.size() != first + static_cast<std::size_t>(nodes))
          throw r.error("element with " + std::to_string(v.size() - std::min(v.size(), first)) + " nodes; expected " +
                        std::to_string(nodes) + " for type " + std::to_string(type));
        add_element(r, type, std::vector<long>(v.begin() + static_cast<long>(first), v.end()), o, m,
                    r.here());
      }
    }
  }
}

void read_v4(LineReader& r, const GmshOptions& o, StructureModel& m) {
  std::string line;
  while (r.next(line)) {
    if (line == "$Nodes") {
      const auto head = r.numbers<long>(r.expect_line("the node header"), 4, "'blocks nodes min max'");
      for (long b = 0; b < head[0]; ++b) {
        const auto block = r.numbers<long>(r.expect_line("a node block"), 4, "'dim tag parametric count'");
        if (block[2] != 0) throw r.error("parametric node coordinates are not supported: expected parametric 0");
        std::vector<long> ids;
        for (long i = 0; i < block[3]; ++i) ids.push_back(r.numbers<long>(r.expect_line("a node tag"), 1, "a node tag")[0]);
        for (long i = 0; i < block[3]; ++i) {
          const auto v = r.numbers<double>(r.expect_line("node coordinates"), 3, "'x y z'");
          m.add_node(static_cast<int>(ids[static_cast<std::size_t>(i)]) + o.id_offset,
                     Eigen::Vector3d(v[0], v[1], v[2]) + o.translation, r.here());
        }
      }
    } else if (line == "$Elements") {
      const auto head = r.numbers<long>(r.expect_line("the element header"), 4, "'blocks elements min max'");
      for (long b = 0; b < head[0]; ++b) {
        const auto block = r.numbers<long>(r.expect_line("an element block"), 4, "'dim tag type count'");
        const int type = static_cast<int>(block[2]);
        const int nodes = node_count_of(type);
        if (nodes < 0) throw r.error("unsupported Gmsh element type " + std::to_string(type));
        for (long i = 0; i < block[3]; ++i) {
          const auto v = r.numbers<long>(r.expect_line("an element"), 1, "'tag nodes...'");
          if (v.size() != 1 + static_cast<std::size_t>(nodes))
            throw r.error("element with " + std::to_string(v.size() - 1) + " nodes; expected " +
                          std::to_string(nodes) + " for type " + std::to_string(type));
          add_element(r, type, std::vector<long>(v.begin() + 1, v.end()), o, m, r.here());
        }
      }
    }
  }
}

}  // namespace

void read_gmsh(const std::string& path, const GmshOptions& options, StructureModel& model) {
  if (options.material.empty()) throw InputError(options.where, "a Gmsh mesh needs a material");
  LineReader r(path);
  std::string line;
  if (!r.next(line) || line != "$MeshFormat") throw r.error("expected '$MeshFormat' (a Gmsh ASCII .msh file)");
  const std::string format = r.expect_line("the format line");
  std::istringstream f(format);
  double version = 0;
  int binary = -1;
  f >> version >> binary;
  if (!f || binary != 0) throw r.error("expected an ASCII mesh ('<version> 0 8'), found '" + format + "'");
  const std::size_t before = model.nodes.size();
  if (version >= 2.0 && version < 3.0) read_v2(r, options, model);
  else if (version >= 4.0 && version < 5.0) read_v4(r, options, model);
  else throw r.error("unsupported Gmsh format version " + format.substr(0, format.find(' ')) + ": expected 2.2 or 4.1");
  if (model.nodes.size() == before) throw r.error("the mesh has no nodes");
}

}  // namespace quakerail::structure
