#include "io/vtk_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <variant>

#include "dem/contacts.hpp"
#include "io/output_dir.hpp"

namespace io {

namespace {

// VTK's name for a C++ element type.
template <class T>
constexpr const char* vtk_type_name() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
  if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
}

// One array of a piece: its XML attributes and its bytes, in host byte order (the file's
// byte_order attribute says which).
struct DataArray {
  std::string name;
  const char* type;
  int components;
  std::vector<unsigned char> bytes;
};

template <class T>
DataArray make_array(std::string name, int components, const std::vector<T>& values) {
  DataArray a{std::move(name), vtk_type_name<T>(), components, {}};
  a.bytes.resize(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  return a;
}

std::vector<double> flatten(const std::vector<dem::Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const dem::Vec3& x : v) {
    out.push_back(x.x);
    out.push_back(x.y);
    out.push_back(x.z);
  }
  return out;
}

// A cell block (Verts, Lines or Polys): VTK stores the concatenated point indices and, per cell,
// the end offset into them.
struct CellBlock {
  std::vector<std::int64_t> connectivity;
  std::vector<std::int64_t> offsets;
  void add(std::initializer_list<std::int64_t> points) {
    connectivity.insert(connectivity.end(), points);
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  std::size_t size() const { return offsets.size(); }
};

// A PolyData piece assembled in memory and written in one go. Appended raw data: after the XML
// the byte `_`, then per array a UInt64 byte count followed by the bytes; each DataArray's
// `offset` counts from the first byte after `_`.
struct PolyPiece {
  std::vector<double> points;  // 3 per point
  std::vector<DataArray> point_data, cell_data;
  CellBlock verts, lines, polys;

  std::size_t point_count() const { return points.size() / 3; }
};

void write_piece(const std::string& path, const PolyPiece& piece, const SnapshotFields& fields) {
  // Every appended block in file order, each tagged with the XML element that refers to it.
  std::vector<DataArray> field_arrays;
  for (const auto& [name, value] : fields) {
    field_arrays.push_back(make_array(name, 1, std::vector<double>{value}));
  }
  const DataArray points = make_array("Points", 3, piece.points);
  const CellBlock* blocks[3] = {&piece.verts, &piece.lines, &piece.polys};
  const char* block_names[3] = {"Verts", "Lines", "Polys"};
  std::vector<DataArray> cell_arrays;
  for (const CellBlock* b : blocks) {
    cell_arrays.push_back(make_array("connectivity", 1, b->connectivity));
    cell_arrays.push_back(make_array("offsets", 1, b->offsets));
  }

  std::string xml;
  std::uint64_t offset = 0;
  auto array_xml = [&](const DataArray& a, const char* extra) {
    std::string s = fmt::format("      <DataArray type=\"{}\" Name=\"{}\"", a.type, a.name);
    if (a.components != 1) s += fmt::format(" NumberOfComponents=\"{}\"", a.components);
    s += fmt::format("{} format=\"appended\" offset=\"{}\"/>\n", extra, offset);
    offset += sizeof(std::uint64_t) + a.bytes.size();
    return s;
  };
  const bool little = std::endian::native == std::endian::little;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += fmt::format(
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\">\n",
      little ? "LittleEndian" : "BigEndian");
  xml += "  <PolyData>\n";
  if (!field_arrays.empty()) {
    xml += "    <FieldData>\n";
    for (const DataArray& a : field_arrays) xml += array_xml(a, " NumberOfTuples=\"1\"");
    xml += "    </FieldData>\n";
  }
  xml += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
      piece.point_count(), piece.verts.size(), piece.lines.size(), piece.polys.size());
  xml += "    <PointData>\n";
  for (const DataArray& a : piece.point_data) xml += array_xml(a, "");
  xml += "    </PointData>\n    <CellData>\n";
  for (const DataArray& a : piece.cell_data) xml += array_xml(a, "");
  xml += "    </CellData>\n    <Points>\n";
  xml += array_xml(points, "");
  xml += "    </Points>\n";
  for (int b = 0; b < 3; ++b) {
    xml += fmt::format("    <{}>\n", block_names[b]);
    xml += array_xml(cell_arrays[2 * b], "");
    xml += array_xml(cell_arrays[2 * b + 1], "");
    xml += fmt::format("    </{}>\n", block_names[b]);
  }
  xml += "    <Strips>\n";
  const DataArray empty_conn = make_array("connectivity", 1, std::vector<std::int64_t>{});
  const DataArray empty_off = make_array("offsets", 1, std::vector<std::int64_t>{});
  xml += array_xml(empty_conn, "");
  xml += array_xml(empty_off, "");
  xml += "    </Strips>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";

  std::unique_ptr<std::FILE, FileCloser> f(open_for_writing(path, "wb"));
  std::fwrite(xml.data(), 1, xml.size(), f.get());
  // Same order as the offsets were handed out above.
  auto put = [&](const DataArray& a) {
    const std::uint64_t n = a.bytes.size();
    std::fwrite(&n, sizeof n, 1, f.get());
    if (n) std::fwrite(a.bytes.data(), 1, n, f.get());
  };
  for (const DataArray& a : field_arrays) put(a);
  for (const DataArray& a : piece.point_data) put(a);
  for (const DataArray& a : piece.cell_data) put(a);
  put(points);
  for (const DataArray& a : cell_arrays) put(a);
  put(empty_conn);
  put(empty_off);
  const char tail[] = "\n  </AppendedData>\n</VTKFile>\n";
  std::fwrite(tail, 1, sizeof tail - 1, f.get());
  if (std::ferror(f.get()) || std::fclose(f.release()) != 0) {
    throw std::runtime_error(path + ": write failed (disk full?)");
  }
}

// The balls a snapshot holds, in tag order (the current index of each), and each ball's point
// index in the files (kNotWritten for a ball outside the slab), by current index.
constexpr std::int64_t kNotWritten = -1;
struct WrittenBalls {
  std::vector<std::uint32_t> by_tag;
  std::vector<std::int64_t> point_of;
};

WrittenBalls written_balls(const dem::Particles& p, const SnapshotSlab& slab) {
  std::vector<std::uint32_t> all(p.size());
  for (std::uint32_t i = 0; i < p.size(); ++i) all[p.tag[i]] = i;
  WrittenBalls w;
  w.point_of.assign(p.size(), kNotWritten);
  w.by_tag.reserve(p.size());
  for (std::uint32_t i : all) {
    if (!slab.holds(p.position_m[i])) continue;
    w.point_of[i] = static_cast<std::int64_t>(w.by_tag.size());
    w.by_tag.push_back(i);
  }
  return w;
}

template <class T, class Get>
std::vector<T> gather(const std::vector<std::uint32_t>& by_tag, Get get) {
  std::vector<T> out;
  out.reserve(by_tag.size());
  for (std::uint32_t i : by_tag) out.push_back(get(i));
  return out;
}

std::vector<dem::Vec3> gather_vec(const std::vector<std::uint32_t>& by_tag,
                                  const std::vector<dem::Vec3>& v) {
  return gather<dem::Vec3>(by_tag, [&](std::uint32_t i) { return v[i]; });
}

// Axis-aligned box of the spheres (centre +- radius) and the largest radius.
struct Box {
  dem::Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
               std::numeric_limits<double>::max()};
  dem::Vec3 hi{-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
               -std::numeric_limits<double>::max()};
  double r_max = 0.0;
  bool empty = true;
};

Box sphere_box(const dem::Particles& p) {
  Box b;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dem::Vec3& x = p.position_m[i];
    const double r = p.radius_m[i];
    b.lo = {std::min(b.lo.x, x.x - r), std::min(b.lo.y, x.y - r), std::min(b.lo.z, x.z - r)};
    b.hi = {std::max(b.hi.x, x.x + r), std::max(b.hi.y, x.y + r), std::max(b.hi.z, x.z + r)};
    b.r_max = std::max(b.r_max, r);
    b.empty = false;
  }
  return b;
}

// Two unit vectors completing `n` to a right-handed frame.
void tangent_frame(const dem::Vec3& n, dem::Vec3& u, dem::Vec3& v) {
  // Start from the world axis least aligned with n, so the cross product is well conditioned.
  const dem::Vec3 a =
      std::abs(n.x) <= std::abs(n.y) && std::abs(n.x) <= std::abs(n.z)
          ? dem::Vec3{1, 0, 0}
          : (std::abs(n.y) <= std::abs(n.z) ? dem::Vec3{0, 1, 0} : dem::Vec3{0, 0, 1});
  u = dem::normalized(dem::cross(n, a));
  v = dem::cross(n, u);
}

// Range of the box's corners projected on `dir` relative to `origin`.
std::pair<double, double> projected_range(const Box& b, const dem::Vec3& origin,
                                          const dem::Vec3& dir) {
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (int k = 0; k < 8; ++k) {
    const dem::Vec3 c{(k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y,
                      (k & 4) ? b.hi.z : b.lo.z};
    const double s = dem::dot(c - origin, dir);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return {lo, hi};
}

constexpr int kCylinderSegments = 72;  // 5 degrees per facet: smooth enough at specimen scale

// Appends a cylindrical band of kCylinderSegments facets (two triangles each) of radius
// `radius_m` between the circles about `bottom` and `top`, whose planes (e1, e2) span.
void add_cylinder_band(PolyPiece& piece, const dem::Vec3& bottom, const dem::Vec3& top,
                       const dem::Vec3& e1, const dem::Vec3& e2, double radius_m) {
  const std::int64_t first = static_cast<std::int64_t>(piece.point_count());
  for (int k = 0; k < kCylinderSegments; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / kCylinderSegments;
    const dem::Vec3 radial = (e1 * std::cos(phi) + e2 * std::sin(phi)) * radius_m;
    for (const dem::Vec3& x : {bottom + radial, top + radial}) {
      piece.points.insert(piece.points.end(), {x.x, x.y, x.z});
    }
  }
  for (int k = 0; k < kCylinderSegments; ++k) {
    const std::int64_t lo0 = first + 2 * k, hi0 = lo0 + 1;
    const std::int64_t lo1 = first + 2 * ((k + 1) % kCylinderSegments), hi1 = lo1 + 1;
    piece.polys.add({lo0, lo1, hi1});
    piece.polys.add({lo0, hi1, hi0});
  }
}

// Appends one wall's surface to `piece`; returns the number of cells added.
std::size_t add_wall_surface(PolyPiece& piece, const dem::Wall& wall, const Box& box) {
  auto add_point = [&](const dem::Vec3& x) {
    piece.points.insert(piece.points.end(), {x.x, x.y, x.z});
    return static_cast<std::int64_t>(piece.point_count() - 1);
  };
  if (const auto* plane = std::get_if<dem::PlaneWall>(&wall.shape)) {
    dem::Vec3 u, v;
    tangent_frame(plane->normal, u, v);
    // The quad is centred on the box centre projected into the plane and covers the box's
    // footprint plus one ball diameter each side, so a cap is seen overhanging the specimen.
    dem::Vec3 centre = plane->point_m;
    double half_u = 0.05, half_v = 0.05;  // no balls: a 0.1 m square
    if (!box.empty) {
      const dem::Vec3 mid = (box.lo + box.hi) * 0.5;
      centre = mid - plane->normal * dem::dot(mid - plane->point_m, plane->normal);
      const auto [ulo, uhi] = projected_range(box, centre, u);
      const auto [vlo, vhi] = projected_range(box, centre, v);
      half_u = std::max(-ulo, uhi) + 2.0 * box.r_max;
      half_v = std::max(-vlo, vhi) + 2.0 * box.r_max;
    }
    const std::int64_t a = add_point(centre - u * half_u - v * half_v);
    const std::int64_t b = add_point(centre + u * half_u - v * half_v);
    const std::int64_t c = add_point(centre + u * half_u + v * half_v);
    const std::int64_t d = add_point(centre - u * half_u + v * half_v);
    piece.polys.add({a, b, c, d});
    return 1;
  }
  if (const auto* stack = std::get_if<dem::RingStackWall>(&wall.shape)) {
    // One band of facets per ring, each at its own x offset.
    for (int ring = 0; ring < stack->count; ++ring) {
      const double z_lo = stack->z_bottom_m + ring * stack->ring_height_m();
      const double z_hi = z_lo + stack->ring_height_m();
      const dem::Vec3 c{stack->center_m.x + stack->ring_offset_x_m(ring), stack->center_m.y, 0.0};
      add_cylinder_band(piece, c + dem::Vec3{0.0, 0.0, z_lo}, c + dem::Vec3{0.0, 0.0, z_hi},
                        dem::Vec3{1.0, 0.0, 0.0}, dem::Vec3{0.0, 1.0, 0.0}, stack->radius_m);
    }
    return 2 * kCylinderSegments * static_cast<std::size_t>(stack->count);
  }
  const auto& cyl = std::get<dem::CylinderWall>(wall.shape);
  // The band spans the balls' extent along the axis (clipped to a ring's own length).
  double s_lo = -cyl.radius_m, s_hi = cyl.radius_m;
  if (!box.empty) std::tie(s_lo, s_hi) = projected_range(box, cyl.center_m, cyl.axis);
  if (std::isfinite(cyl.half_length_m)) {
    s_lo = std::max(s_lo, -cyl.half_length_m);
    s_hi = std::min(s_hi, cyl.half_length_m);
  }
  dem::Vec3 e1, e2;
  tangent_frame(cyl.axis, e1, e2);
  add_cylinder_band(piece, cyl.center_m + cyl.axis * s_lo, cyl.center_m + cyl.axis * s_hi, e1, e2,
                    cyl.radius_m);
  return 2 * kCylinderSegments;
}

}  // namespace

void write_vtk_snapshot(const dem::Simulation& sim, const std::string& vtk_dir,
                        const std::string& stem, const SnapshotFields& fields,
                        const SnapshotSlab& slab) {
  const dem::Particles& p = sim.particles();
  SnapshotFields all_fields = {{"TIME", sim.time_s()},
                               {"step", static_cast<double>(sim.step_count())}};
  all_fields.insert(all_fields.end(), fields.begin(), fields.end());

  const WrittenBalls written = written_balls(p, slab);
  const std::vector<std::uint32_t>& by_tag = written.by_tag;
  // By current index: gathered into tag order below.
  std::vector<std::int32_t> coordination(p.size(), 0), wall_contacts(p.size(), 0);
  PolyPiece contacts;
  std::vector<double> normal_force, overlap;
  std::vector<dem::Vec3> shear_force, normal;
  dem::for_each_ball_contact(sim, [&](const dem::BallContactView& c) {
    ++coordination[c.i];
    ++coordination[c.j];
    const std::int64_t a = written.point_of[c.i], b = written.point_of[c.j];
    if (a == kNotWritten || b == kNotWritten) return;
    contacts.lines.add({a, b});
    normal_force.push_back(c.normal_force_N);
    shear_force.push_back(dem::elastic_shear_force(c));
    normal.push_back(c.normal);
    overlap.push_back(c.overlap_m);
  });
  dem::for_each_wall_contact(sim, [&](const dem::WallContactView& c) { ++wall_contacts[c.ball]; });

  const std::vector<double> centres = flatten(gather_vec(by_tag, p.position_m));
  const std::vector<std::int64_t> ids =
      gather<std::int64_t>(by_tag, [&](std::uint32_t i) { return p.id[i]; });

  PolyPiece balls;
  balls.points = centres;
  for (std::size_t k = 0; k < by_tag.size(); ++k) balls.verts.add({static_cast<std::int64_t>(k)});
  balls.point_data.push_back(make_array("id", 1, ids));
  balls.point_data.push_back(make_array(
      "radius_m", 1, gather<double>(by_tag, [&](std::uint32_t i) { return p.radius_m[i]; })));
  balls.point_data.push_back(
      make_array("velocity_m_s", 3, flatten(gather_vec(by_tag, p.velocity_m_s))));
  balls.point_data.push_back(make_array("force_N", 3, flatten(gather_vec(by_tag, p.force_N))));
  balls.point_data.push_back(
      make_array("coordination", 1,
                 gather<std::int32_t>(by_tag, [&](std::uint32_t i) { return coordination[i]; })));
  balls.point_data.push_back(
      make_array("wall_contacts", 1,
                 gather<std::int32_t>(by_tag, [&](std::uint32_t i) { return wall_contacts[i]; })));
  write_piece(fmt::format("{}/{}_balls.vtp", vtk_dir, stem), balls, all_fields);

  contacts.points = centres;
  contacts.point_data.push_back(make_array("id", 1, ids));
  contacts.cell_data.push_back(make_array("normal_force_N", 1, normal_force));
  contacts.cell_data.push_back(make_array("shear_force_N", 3, flatten(shear_force)));
  contacts.cell_data.push_back(make_array("normal", 3, flatten(normal)));
  contacts.cell_data.push_back(make_array("overlap_m", 1, overlap));
  write_piece(fmt::format("{}/{}_contacts.vtp", vtk_dir, stem), contacts, all_fields);

  PolyPiece walls;
  const Box box = sphere_box(p);
  std::vector<std::int32_t> wall_index, wall_contact_count;
  std::vector<dem::Vec3> wall_force;
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    const dem::Wall& wall = sim.walls()[w];
    const std::size_t cells = add_wall_surface(walls, wall, box);
    wall_index.insert(wall_index.end(), cells, static_cast<std::int32_t>(w));
    wall_force.insert(wall_force.end(), cells, wall.load.force_N);
    wall_contact_count.insert(wall_contact_count.end(), cells, wall.load.contacts);
  }
  walls.cell_data.push_back(make_array("wall_index", 1, wall_index));
  walls.cell_data.push_back(make_array("wall_force_N", 3, flatten(wall_force)));
  walls.cell_data.push_back(make_array("wall_contacts", 1, wall_contact_count));
  write_piece(fmt::format("{}/{}_walls.vtp", vtk_dir, stem), walls, all_fields);
}

}  // namespace io
