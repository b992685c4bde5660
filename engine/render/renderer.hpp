#pragma once
// Offscreen rendering of a scene's bodies to images, on OSMesa (software
// OpenGL: no display and no GPU needed), with PNG output through libpng.
// Rendering is done after a run, from recorded poses, never inside the time loop.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace quakerail::render {

/// sRGB-encoded colour, components in [0, 1].
struct Colour {
  float red = 0.0f, green = 0.0f, blue = 0.0f;
};

/// One mesh drawn at a pose (mesh frame → world frame W) in a colour.
/// The mesh must outlive the render call.
struct DrawItem {
  const geometry::TriangleMesh* mesh = nullptr;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Colour colour{0.8f, 0.8f, 0.8f};
  bool clipped = false;  ///< cut by the clip planes given to render(), if any
  /// When set, only these triangles (of the mesh's vertices) are drawn: a part
  /// of a large mesh, e.g. what lies in view along the track.
  std::optional<std::span<const Eigen::Vector3i>> triangles;
};

/// A pinhole (perspective) or orthographic camera in the world frame.
struct Camera {
  Eigen::Vector3d eye{-20.0, 0.0, 2.0};    ///< m, position
  Eigen::Vector3d target{0.0, 0.0, 1.0};   ///< m, point looked at (image centre)
  Eigen::Vector3d up{0.0, 0.0, 1.0};       ///< world direction shown upwards
  bool orthographic = false;
  double vertical_fov_deg = 40.0;          ///< perspective: full vertical field of view
  double view_height = 8.0;                ///< orthographic: m of world shown from bottom to top
  double near_distance = 0.1;              ///< m
  double far_distance = 500.0;             ///< m

  /// World → camera (OpenGL eye coordinates: looking along −z, y up).
  Eigen::Matrix4d view_matrix() const;
  /// Camera → clip coordinates for an image of the given aspect (width/height).
  Eigen::Matrix4d projection_matrix(double aspect) const;
  /// Pixel position of a world point in a width × height image, x to the right
  /// and y down from the top-left corner (pixel centres at i + 0.5).
  Eigen::Vector2d project(const Eigen::Vector3d& p_W, int width, int height) const;
};

/// The DIASTARS paper's cross-section view (its Figs. 8 and 12): looking forward
/// along the track (+x) at `target`, from behind, orthographic, showing
/// `view_height` m; the left of the track (+y) appears on the image's left.
Camera cross_section_camera(const Eigen::Vector3d& target, double view_height = 7.0);
/// Side view from the right of the track (−y side), perspective, forward (+x) to the right.
Camera side_camera(const Eigen::Vector3d& target, double distance = 40.0);
/// Orbit or chase view: from `distance` m away at `azimuth_deg` (0 = from behind,
/// 90 = from the left side, −90 = from the right) and `elevation_deg` above the
/// horizon, looking at the target. Call each frame with the followed body's position.
Camera orbit_camera(const Eigen::Vector3d& target, double distance, double azimuth_deg, double elevation_deg);

/// An 8-bit RGB image, rows from the top.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width·height·3 bytes
  const std::uint8_t* pixel(int x, int y) const { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
};

/// Writes a PNG through libpng; a file that cannot be written throws InputError.
void write_png(const Image& image, const std::string& path);
/// Reads a PNG (8-bit RGB or RGBA) through libpng, for tests and tools.
Image read_png(const std::string& path);

struct RenderSettings {
  int width = 1280;   ///< pixels
  int height = 720;   ///< pixels
  /// Anti-aliasing by supersampling: render at this factor per axis and average
  /// down with a box filter (OSMesa has no multisample buffers). 1 = off.
  int supersampling = 2;
  Colour background{0.86f, 0.90f, 0.95f};
};

/// Draws lists of items into images. Owns one OSMesa context: use one renderer
/// per thread. Lighting: a key light from behind-left-above, a weaker fill from
/// behind-right and ambient, fixed in the world so that shading reads depth.
class OffscreenRenderer {
 public:
  /// Throws InputError for a size or supersampling that is not positive or
  /// beyond what OSMesa supports.
  explicit OffscreenRenderer(const RenderSettings& settings = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders the items seen by `camera`. The returned image is owned by the
  /// renderer and overwritten by the next call. `clip_planes` (at most 4,
  /// world coefficients (a, b, c, d): a point is kept where a·x + b·y + c·z + d ≥ 0)
  /// cut the items marked `clipped`.
  const Image& render(const Camera& camera, std::span<const DrawItem> items,
                      std::span<const Eigen::Vector4d> clip_planes = {});
  const RenderSettings& settings() const { return settings_; }

 private:
  struct Context;
  RenderSettings settings_;
  std::unique_ptr<Context> context_;
  Image image_;
};

}  // namespace quakerail::render
