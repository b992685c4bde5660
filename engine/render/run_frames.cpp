#include "render/run_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.hpp"
#include "render/text_overlay.hpp"

namespace quakerail::render {

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------- reading a run

namespace {

std::string read_text(const fs::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in)
    throw InputError({path.string(), 0}, "run directory incomplete: expected " + what + ", found no such file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_json(const fs::path& path, const std::string& what) {
  const std::string text = read_text(path, what);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError({path.string(), 0}, "expected " + what + " as JSON, found invalid JSON: " + e.what());
  }
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream s(line);
  while (std::getline(s, field, separator)) fields.push_back(field);
  if (!line.empty() && line.back() == separator) fields.emplace_back();
  return fields;
}

}  // namespace

int RunRecording::column(const std::string& name) const {
  const auto it = std::find(channels.begin(), channels.end(), name);
  return it == channels.end() ? -1 : static_cast<int>(it - channels.begin());
}

std::size_t RunRecording::row_at(double time) const {
  // Rows are in time order; the small tolerance keeps t = k·Δt on row k.
  const auto it = std::upper_bound(rows.begin(), rows.end(), time + 1e-9,
                                   [](double t, const std::vector<double>& row) { return t < row[0]; });
  return it == rows.begin() ? 0 : static_cast<std::size_t>(it - rows.begin()) - 1;
}

RunRecording read_run(const std::string& directory) {
  RunRecording run;
  run.directory = directory;
  const fs::path dir(directory);
  if (!fs::is_directory(dir))
    throw InputError({directory, 0}, "run directory: expected a directory written by `quakerail run`, found " +
                                         std::string(fs::exists(dir) ? "a file" : "nothing at this path"));

  const json summary = read_json(dir / "summary.json", "summary.json (written last by `quakerail run`)");
  run.status = summary.value("status", "");
  if (summary.contains("scene")) run.scene_name = summary["scene"].value("name", "");
  if (summary.contains("train")) run.speed = summary["train"].value("speed_m_per_s", 0.0);

  const fs::path render_path = dir / "render.json";
  const json render = read_json(render_path, "render.json (body positions and meshes; rerun the scene with this "
                                             "version of quakerail)");
  if (!render.contains("bodies") || !render["bodies"].is_array() || render["bodies"].empty())
    throw InputError({render_path.string(), 0}, "expected a non-empty \"bodies\" list, found none");

  // timeseries.csv: header "name [unit]" per column, then one row per output time.
  const fs::path series_path = dir / "timeseries.csv";
  std::ifstream series(series_path);
  if (!series)
    throw InputError({series_path.string(), 0}, "run directory incomplete: expected timeseries.csv, found no such file");
  std::string line;
  if (!std::getline(series, line) || line.empty())
    throw InputError({series_path.string(), 1}, "expected a header line \"time [s],...\", found an empty file");
  for (std::string name : split(line, ',')) {
    const auto bracket = name.find(" [");
    if (bracket != std::string::npos) name.resize(bracket);
    run.channels.push_back(name);
  }
  if (run.channels.empty() || run.channels[0] != "time")
    throw InputError({series_path.string(), 1}, "expected the first column \"time [s]\", found \"" + line.substr(0, 20) + "\"");
  int line_number = 1;
  while (std::getline(series, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::vector<double> row;
    row.reserve(run.channels.size());
    const char* p = line.c_str();
    char* end = nullptr;
    while (*p != '\0') {
      row.push_back(std::strtod(p, &end));
      if (end == p) break;
      p = *end == ',' ? end + 1 : end;
    }
    if (row.size() != run.channels.size())
      throw InputError({series_path.string(), line_number},
                       "expected " + std::to_string(run.channels.size()) + " numbers, found " + std::to_string(row.size()));
    run.rows.push_back(std::move(row));
  }
  if (run.rows.empty())
    throw InputError({series_path.string(), 0}, "expected at least one row of results, found only the header");

  run.ground_lateral_acceleration = run.column("ground.lateral-acceleration");
  run.ground_vertical_acceleration = run.column("ground.vertical-acceleration");

  auto required = [&](const std::string& name) {
    const int c = run.column(name);
    if (c < 0)
      throw InputError({series_path.string(), 1}, "expected a column \"" + name +
                                                      "\" (the run must record body motions), found none");
    return c;
  };
  for (const json& b : render["bodies"]) {
    RecordedBody body;
    body.name = b.value("name", "");
    body.kind = b.value("kind", "");
    body.mesh = b.value("mesh", "");
    body.x0 = b.value("x_m", 0.0);
    body.z0 = b.value("z_m", 0.0);
    if (body.name.empty() || body.mesh.empty())
      throw InputError({render_path.string(), 0}, "expected every body to have a \"name\" and a \"mesh\", found one without");
    body.y = required(body.name + ".y");
    body.z = required(body.name + ".z");
    body.roll = required(body.name + ".roll");
    body.yaw = required(body.name + ".yaw");
    body.pitch = run.column(body.name + ".pitch");  // wheelsets have no pitch DOF
    run.bodies.push_back(body);
    const int index = static_cast<int>(run.bodies.size()) - 1;
    if (body.kind == "wheelset")
      for (const char* side : {"left", "right"})
        run.wheels.push_back({body.name + "." + side, index, side[0] == 'l' ? +1 : -1,
                              run.column(body.name + "." + side + ".state")});
  }

  // Censor points: channels "<body>.<point>.delta"; positions from render.json if given.
  std::map<std::string, Eigen::Vector3d> positions;
  if (render.contains("censor_points"))
    for (const json& c : render["censor_points"]) {
      const auto p = c.value("position_m", std::vector<double>{});
      if (p.size() == 3) positions[c.value("name", "")] = Eigen::Vector3d(p[0], p[1], p[2]);
    }
  for (std::size_t b = 0; b < run.bodies.size(); ++b)
    for (std::size_t c = 0; c < run.channels.size(); ++c) {
      const std::string& name = run.channels[c];
      const std::string prefix = run.bodies[b].name + ".", suffix = ".delta";
      if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
        continue;
      const std::string point = name.substr(0, name.size() - suffix.size());
      if (point.find('.', prefix.size()) != std::string::npos) continue;  // e.g. a wheel's channels
      RecordedCensorPoint cp;
      cp.name = point;
      cp.body = static_cast<int>(b);
      cp.delta = static_cast<int>(c);
      cp.force = run.column(point + ".contact-force");
      if (cp.force < 0) cp.force = run.column(point + ".force");
      const auto it = positions.find(point);
      if (it == positions.end()) continue;  // plotted, but not drawn without a position
      cp.p_body = it->second;
      run.censor_points.push_back(cp);
    }

  if (render.contains("structure")) {
    const json& s = render["structure"];
    run.structure_meshes = s.value("meshes", std::vector<std::string>{});
    run.deck_mesh = s.value("deck", "");
    run.walls = s.value("walls", false);
    run.segment_length = s.value("segment_length_m", 50.0);
    if (!(run.segment_length > 0.0))
      throw InputError({render_path.string(), 0}, "structure segment_length_m: expected a positive length, found " +
                                                      std::to_string(run.segment_length));
  }

  // events.csv: time [s],kind,car,wheelset,wheel,side,value,unit
  std::ifstream events(dir / "events.csv");
  if (events && std::getline(events, line))
    while (std::getline(events, line)) {
      const auto f = split(line, ',');
      if (f.size() < 6) continue;
      run.events.push_back({std::strtod(f[0].c_str(), nullptr), f[1], f[2], f[3], f[4], f[5]});
    }
  return run;
}

Eigen::Isometry3d body_pose(const RunRecording& run, const RecordedBody& body, std::size_t row) {
  const std::vector<double>& r = run.rows[row];
  const double t = r[0];
  auto value = [&](int column) { return column >= 0 ? r[column] : 0.0; };
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(body.x0 + run.speed * t, value(body.y), body.z0 + value(body.z));
  // Small rotations (MODEL.md §2): the order does not matter to first order;
  // yaw·pitch·roll keeps the matrix orthonormal for any angle.
  X.linear() = (Eigen::AngleAxisd(value(body.yaw), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(value(body.pitch), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(value(body.roll), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

CameraPreset parse_camera(const std::string& name) {
  if (name == "cross-section") return CameraPreset::CrossSection;
  if (name == "side") return CameraPreset::Side;
  if (name == "orbit") return CameraPreset::Orbit;
  throw InputError({"--camera", 0}, "expected one of cross-section, side, orbit, found \"" + name + "\"");
}

// ---------------------------------------------------------------- drawing

namespace {

const Colour kCarBody{0.92f, 0.93f, 0.96f}, kBogie{0.36f, 0.38f, 0.44f}, kAxle{0.30f, 0.30f, 0.33f},
    kWheel{0.58f, 0.58f, 0.62f}, kWheelLifted{0.96f, 0.66f, 0.10f}, kWheelDerailed{0.90f, 0.08f, 0.08f},
    kDeck{0.62f, 0.62f, 0.60f}, kRails{0.42f, 0.40f, 0.38f}, kCensorIdle{0.20f, 0.45f, 0.85f};

/// The triangles of `mesh` whose vertices all satisfy `keep`.
geometry::TriangleMesh select(const geometry::TriangleMesh& mesh, const auto& keep) {
  geometry::TriangleMesh out;
  out.vertices = mesh.vertices;
  out.normals = mesh.normals;
  for (const auto& t : mesh.triangles)
    if (keep(mesh.vertices[t[0]]) && keep(mesh.vertices[t[1]]) && keep(mesh.vertices[t[2]])) out.triangles.push_back(t);
  return out;
}

geometry::TriangleMesh make_cube(double half) {
  geometry::TriangleMesh box;
  for (int i = 0; i < 8; ++i) box.vertices.emplace_back((i & 1) ? half : -half, (i & 2) ? half : -half, (i & 4) ? half : -half);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    box.triangles.emplace_back(q[0], q[1], q[2]);
    box.triangles.emplace_back(q[0], q[2], q[3]);
  }
  geometry::compute_vertex_normals(box);
  return box;
}

std::string format(const char* pattern, double a, double b = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

}  // namespace

struct RunFrameRenderer::Impl {
  const RunRecording& run;
  CameraPreset preset;
  OffscreenRenderer renderer;
  std::unique_ptr<TextOverlay> text;
  std::map<std::string, geometry::TriangleMesh> meshes;  // by file name
  geometry::TriangleMesh deck, wheel_left, wheel_right, axle, censor_marker;
  std::vector<const geometry::TriangleMesh*> structure;
  std::vector<Colour> structure_colours;
  int first_car_body = 0;
  double max_censor_force = 0.0;
  Image image;

  Impl(const RunRecording& r, const RenderSettings& settings, CameraPreset p) : run(r), preset(p), renderer(settings) {}
};

RunFrameRenderer::RunFrameRenderer(const RunRecording& run, const std::string& mesh_directory,
                                   const RenderSettings& settings, CameraPreset camera, bool overlay)
    : impl_(std::make_unique<Impl>(run, settings, camera)) {
  Impl& m = *impl_;
  auto mesh = [&](const std::string& name) -> const geometry::TriangleMesh& {
    auto it = m.meshes.find(name);
    if (it == m.meshes.end()) it = m.meshes.emplace(name, geometry::load_mesh((fs::path(mesh_directory) / name).string())).first;
    return it->second;
  };
  for (const RecordedBody& b : run.bodies) mesh(b.mesh);
  for (std::size_t b = 0; b < run.bodies.size(); ++b)
    if (run.bodies[b].kind == "carbody") {
      m.first_car_body = static_cast<int>(b);
      break;
    }
  // The wheelset mesh split into its two wheels and the axle, so that each
  // wheel can show its own state.
  for (const RecordedBody& b : run.bodies)
    if (b.kind == "wheelset" && m.axle.empty()) {
      const auto& w = mesh(b.mesh);
      m.wheel_left = select(w, [](const Eigen::Vector3d& v) { return v.y() > 0.3; });
      m.wheel_right = select(w, [](const Eigen::Vector3d& v) { return v.y() < -0.3; });
      m.axle = select(w, [](const Eigen::Vector3d& v) { return std::abs(v.y()) <= 1.2; });
      m.axle.triangles.erase(std::remove_if(m.axle.triangles.begin(), m.axle.triangles.end(),
                                            [&](const Eigen::Vector3i& t) {
                                              auto side = [&](int i) { return w.vertices[t[i]].y(); };
                                              return (side(0) > 0.3 && side(1) > 0.3 && side(2) > 0.3) ||
                                                     (side(0) < -0.3 && side(1) < -0.3 && side(2) < -0.3);
                                            }),
                             m.axle.triangles.end());
    }
  if (!run.deck_mesh.empty()) {
    const auto& d = mesh(run.deck_mesh);
    // Without walls, the deck is its triangles at or below rail-top level (the slab).
    m.deck = run.walls ? d : select(d, [](const Eigen::Vector3d& v) { return v.z() <= 1e-6; });
    m.structure.push_back(&m.deck);
    m.structure_colours.push_back(kDeck);
  }
  for (const std::string& name : run.structure_meshes) {
    m.structure.push_back(&mesh(name));
    m.structure_colours.push_back(name.find("rail") != std::string::npos ? kRails : kDeck);
  }
  m.censor_marker = make_cube(0.12);
  for (const auto& cp : run.censor_points)
    if (cp.force >= 0)
      for (const auto& row : run.rows) m.max_censor_force = std::max(m.max_censor_force, std::abs(row[cp.force]));
  if (overlay) m.text = std::make_unique<TextOverlay>(std::max(12, settings.height / 40));
}

RunFrameRenderer::~RunFrameRenderer() = default;

Eigen::Isometry3d RunFrameRenderer::pose_at(std::size_t body_index, double time) const {
  return body_pose(impl_->run, impl_->run.bodies.at(body_index), impl_->run.row_at(time));
}

Camera RunFrameRenderer::camera_at(double time) const {
  const RunRecording& run = impl_->run;
  const double t = run.rows[run.row_at(time)][0];
  // The camera follows the car along the track but not sideways, so that the
  // car's motion relative to the structure shows.
  const Eigen::Vector3d target(run.bodies[impl_->first_car_body].x0 + run.speed * t, 0.0, 1.3);
  switch (impl_->preset) {
    case CameraPreset::CrossSection: return cross_section_camera(target, 7.0);
    case CameraPreset::Side: return side_camera(target, 40.0);
    case CameraPreset::Orbit: break;
  }
  return orbit_camera(target, 32.0, -50.0 + 12.0 * (t - run.start_time()), 18.0);
}

const Image& RunFrameRenderer::frame(double time) {
  Impl& m = *impl_;
  const RunRecording& run = m.run;
  const std::size_t row = run.row_at(time);
  const std::vector<double>& r = run.rows[row];
  const double t = r[0];
  const Camera camera = camera_at(t);

  std::vector<DrawItem> items;
  items.reserve(64);
  // The structure at rest in the ground frame, one copy per segment around the car.
  const double car_x = run.bodies[m.first_car_body].x0 + run.speed * t;
  const double length = run.segment_length;
  const double first = std::floor((car_x - 90.0) / length), last = std::ceil((car_x + 60.0) / length);
  for (double k = first; k <= last; ++k) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation().x() = k * length;
    for (std::size_t s = 0; s < m.structure.size(); ++s) items.push_back({m.structure[s], X, m.structure_colours[s]});
  }
  std::vector<Eigen::Isometry3d> poses(run.bodies.size());
  for (std::size_t b = 0; b < run.bodies.size(); ++b) {
    const RecordedBody& body = run.bodies[b];
    poses[b] = body_pose(run, body, row);
    if (body.kind == "wheelset") {
      items.push_back({&m.axle, poses[b], kAxle});
      continue;
    }
    items.push_back({&m.meshes.at(body.mesh), poses[b], body.kind == "carbody" ? kCarBody : kBogie});
  }
  for (const RecordedWheel& w : run.wheels) {
    const int state = w.state >= 0 ? static_cast<int>(std::lround(r[w.state])) : 0;
    const Colour colour = state >= 3 ? kWheelDerailed : state == 2 ? kWheelLifted : kWheel;
    items.push_back({w.side > 0 ? &m.wheel_left : &m.wheel_right, poses[w.body], colour});
  }
  for (const RecordedCensorPoint& cp : run.censor_points) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = poses[cp.body] * cp.p_body;
    const double force = cp.force >= 0 ? std::abs(r[cp.force]) : 0.0;
    Colour colour = kCensorIdle;
    if (force > 0.0 && m.max_censor_force > 0.0) {
      const float s = static_cast<float>(std::sqrt(force / m.max_censor_force));  // red with force
      colour = {0.95f, 0.75f * (1.0f - s), 0.1f};
      X.linear() *= 1.0 + 2.0 * s;  // and larger
    }
    items.push_back({&m.censor_marker, X, colour});
  }

  m.image = m.renderer.render(camera, items);
  if (m.text) {
    std::vector<std::string> lines;
    lines.push_back(format("t = %.3f s    V = %.0f km/h", t, run.speed * 3.6));
    if (run.ground_lateral_acceleration >= 0)
      lines.push_back(format("ground acceleration: lateral %+.2f m/s^2, vertical %+.2f m/s^2",
                             r[run.ground_lateral_acceleration],
                             run.ground_vertical_acceleration >= 0 ? r[run.ground_vertical_acceleration] : 0.0));
    const RunEvent* latest = nullptr;
    for (const RunEvent& e : run.events)
      if (e.time <= t + 1e-9 && e.kind != "flange-contact" && e.kind != "flange-contact-end") latest = &e;
    if (latest != nullptr) {
      // Wheel events name a wheelset (1-based) and a field/gauge side; car-body
      // contact events a censor point and the surface (wheelset 0).
      std::string where = " car " + latest->car;
      if (latest->wheelset != "0") where += " wheelset " + latest->wheelset;
      where += " " + latest->wheel;
      if (latest->side == "field" || latest->side == "gauge") where += " (" + latest->side + " side)";
      else if (!latest->side.empty()) where += " on " + latest->side;
      lines.push_back(format("latest event: t = %.3f s  ", latest->time) + latest->kind + where);
    } else {
      lines.push_back("latest event: none");
    }
    const int h = m.text->line_height(), pad = h / 3;
    int width = 0;
    for (const auto& l : lines) width = std::max(width, m.text->measure(l));
    TextOverlay::fill_rectangle(m.image, pad, pad, width + 2 * pad, static_cast<int>(lines.size()) * h + 2 * pad,
                                {0.05f, 0.07f, 0.10f}, 0.65f);
    for (std::size_t i = 0; i < lines.size(); ++i)
      m.text->draw(m.image, 2 * pad, 2 * pad + static_cast<int>(i) * h, lines[i], {1.0f, 1.0f, 1.0f});
  }
  return m.image;
}

}  // namespace quakerail::render
