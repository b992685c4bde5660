// Unit tests of the offscreen renderer: where things appear, background,
// different poses, anti-aliasing, PNG files; with no X display.
#include "render/renderer.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/error.hpp"

using namespace quakerail;
using namespace quakerail::render;
using geometry::TriangleMesh;

namespace {

/// A closed box with the given half sizes centred at the mesh origin.
TriangleMesh make_box(double hx, double hy, double hz) {
  TriangleMesh box;
  for (int i = 0; i < 8; ++i)
    box.vertices.emplace_back((i & 1) ? hx : -hx, (i & 2) ? hy : -hy, (i & 4) ? hz : -hz);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    box.triangles.emplace_back(q[0], q[1], q[2]);
    box.triangles.emplace_back(q[0], q[2], q[3]);
  }
  geometry::compute_vertex_normals(box);
  return box;
}

bool is_background(const Image& image, int x, int y, const Colour& bg) {
  const std::uint8_t* p = image.pixel(x, y);
  auto same = [](std::uint8_t value, float reference) { return std::abs(value - reference * 255.0f) <= 1.0f; };
  return same(p[0], bg.red) && same(p[1], bg.green) && same(p[2], bg.blue);
}

struct Silhouette {
  int pixels = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};

Silhouette silhouette(const Image& image, const Colour& bg) {
  Silhouette s;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!is_background(image, x, y, bg)) {
        ++s.pixels;
        s.centroid += Eigen::Vector2d(x + 0.5, y + 0.5);
      }
  if (s.pixels > 0) s.centroid /= s.pixels;
  return s;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("DISPLAY"); }  // the renderer must not need one
};

}  // namespace

TEST_F(RenderTest, CrossSectionShowsTheBodyWhereItsPoseSays) {
  const TriangleMesh box = make_box(12.5, 1.69, 1.8);
  RenderSettings settings;
  settings.width = 320;
  settings.height = 240;
  OffscreenRenderer renderer(settings);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.0, 1.2, 2.0);  // moved left and up
  const DrawItem items[] = {{&box, pose, {0.9f, 0.9f, 0.95f}}};
  const Camera camera = cross_section_camera(Eigen::Vector3d(0.0, 0.0, 1.5), 8.0);
  const Image& image = renderer.render(camera, items);

  const Silhouette s = silhouette(image, settings.background);
  const Eigen::Vector2d expected = camera.project(pose.translation(), image.width, image.height);
  ASSERT_GT(s.pixels, 0);
  EXPECT_NEAR(s.centroid.x(), expected.x(), 2.0);
  EXPECT_NEAR(s.centroid.y(), expected.y(), 2.0);
  // Orthographic: 30 px per m (240 px over 8 m); the box shows 3.38 × 3.6 m.
  EXPECT_NEAR(s.pixels, (3.38 * 30.0) * (3.6 * 30.0), 0.03 * (3.38 * 30.0) * (3.6 * 30.0));
  // Left of the track (+y) is on the image's left.
  EXPECT_LT(expected.x(), image.width / 2.0);
  EXPECT_TRUE(is_background(image, 0, 0, settings.background));
  EXPECT_TRUE(is_background(image, image.width - 1, image.height - 1, settings.background));
}

TEST_F(RenderTest, PerspectiveSideAndOrbitViewsCentreTheTarget) {
  const TriangleMesh cube = make_box(1.0, 1.0, 1.0);
  RenderSettings settings;
  settings.width = 400;
  settings.height = 300;
  OffscreenRenderer renderer(settings);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(3.0, 0.0, 1.0);
  const DrawItem items[] = {{&cube, pose, {0.8f, 0.3f, 0.2f}}};
  for (const Camera& camera : {side_camera(Eigen::Vector3d(0, 0, 1), 30.0),
                               orbit_camera(Eigen::Vector3d(1, 0, 1), 25.0, 30.0, 20.0)}) {
    const Image& image = renderer.render(camera, items);
    const Silhouette s = silhouette(image, settings.background);
    const Eigen::Vector2d expected = camera.project(pose.translation(), image.width, image.height);
    ASSERT_GT(s.pixels, 100);
    // Perspective makes the silhouette slightly asymmetric about the projected
    // centre; for a 2 m cube 25–30 m away that is well under a pixel or two.
    EXPECT_NEAR(s.centroid.x(), expected.x(), 3.0);
    EXPECT_NEAR(s.centroid.y(), expected.y(), 3.0);
  }
}

TEST_F(RenderTest, DifferentPosesGiveDifferentImagesAndTheSamePoseTheSame) {
  const TriangleMesh box = make_box(2.0, 1.0, 1.0);
  RenderSettings settings;
  settings.width = 160;
  settings.height = 120;
  OffscreenRenderer renderer(settings);
  const Camera camera = orbit_camera(Eigen::Vector3d::Zero(), 15.0, 20.0, 25.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  DrawItem item{&box, pose, {0.5f, 0.6f, 0.8f}};
  const Image first = renderer.render(camera, std::span<const DrawItem>(&item, 1));
  const Image again = renderer.render(camera, std::span<const DrawItem>(&item, 1));
  EXPECT_EQ(first.rgb, again.rgb);
  item.pose.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));  // roll
  const Image rolled = renderer.render(camera, std::span<const DrawItem>(&item, 1));
  EXPECT_NE(first.rgb, rolled.rgb);
}

TEST_F(RenderTest, LightingShadesFacesDifferently) {
  const TriangleMesh cube = make_box(1.0, 1.0, 1.0);
  RenderSettings settings;
  settings.width = 200;
  settings.height = 200;
  settings.supersampling = 1;
  OffscreenRenderer renderer(settings);
  // From behind-left-above: the rear (−x), left (+y) and top faces are visible.
  const Camera camera = orbit_camera(Eigen::Vector3d::Zero(), 12.0, 45.0, 35.0);
  const DrawItem items[] = {{&cube, Eigen::Isometry3d::Identity(), {0.8f, 0.8f, 0.8f}}};
  const Image& image = renderer.render(camera, items);
  auto shade_at = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d px = camera.project(p, image.width, image.height);
    return static_cast<int>(image.pixel(static_cast<int>(px.x()), static_cast<int>(px.y()))[0]);
  };
  const int top = shade_at({0, 0, 1}), rear = shade_at({-1, 0, 0}), left = shade_at({0, 1, 0});
  EXPECT_GT(std::abs(top - rear), 10);
  EXPECT_GT(std::abs(top - left), 10);
  EXPECT_GT(std::abs(rear - left), 5);
}

TEST_F(RenderTest, SupersamplingSmoothsEdges) {
  const TriangleMesh box = make_box(1.0, 1.0, 1.0);
  auto edge_pixels = [&](int supersampling) {
    RenderSettings settings;
    settings.width = 120;
    settings.height = 120;
    settings.supersampling = supersampling;
    settings.background = {0.0f, 0.0f, 0.0f};
    OffscreenRenderer renderer(settings);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
    const DrawItem items[] = {{&box, pose, {1.0f, 1.0f, 1.0f}}};
    const Image& image = renderer.render(cross_section_camera(Eigen::Vector3d::Zero(), 4.0), items);
    // Count distinct grey levels: aliased edges have only background and face shades.
    std::vector<bool> seen(256, false);
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) seen[image.rgb[i]] = true;
    return std::count(seen.begin(), seen.end(), true);
  };
  EXPECT_GT(edge_pixels(4), edge_pixels(1) + 5);
}

TEST_F(RenderTest, WritesAndReadsPng) {
  const TriangleMesh box = make_box(1.0, 1.0, 1.0);
  RenderSettings settings;
  settings.width = 64;
  settings.height = 48;
  OffscreenRenderer renderer(settings);
  const DrawItem items[] = {{&box, Eigen::Isometry3d::Identity(), {0.2f, 0.7f, 0.3f}}};
  const Image& image = renderer.render(orbit_camera(Eigen::Vector3d::Zero(), 8.0, 30.0, 20.0), items);
  const std::string path = (std::filesystem::temp_directory_path() / "quakerail_render_test.png").string();
  write_png(image, path);
  const Image back = read_png(path);
  EXPECT_EQ(back.width, 64);
  EXPECT_EQ(back.height, 48);
  EXPECT_EQ(back.rgb, image.rgb);

  try {
    write_png(image, "no/such/directory/frame.png");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where().file, "no/such/directory/frame.png");
    EXPECT_NE(error.message().find("cannot write PNG"), std::string::npos);
  }
}

TEST_F(RenderTest, RejectsBadSettings) {
  RenderSettings zero;
  zero.width = 0;
  try {
    OffscreenRenderer renderer(zero);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.message(), "size: expected positive width and height, found 0x720");
  }
  RenderSettings supersampling;
  supersampling.supersampling = 0;
  EXPECT_THROW(OffscreenRenderer{supersampling}, InputError);
}
