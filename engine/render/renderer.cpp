#include "render/renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/constants.hpp"
#include "common/error.hpp"

namespace quakerail::render {

// ---------------------------------------------------------------- cameras

Eigen::Matrix4d Camera::view_matrix() const {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(up).normalized();
  const Eigen::Vector3d true_up = right.cross(forward);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = true_up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view(0, 3) = -right.dot(eye);
  view(1, 3) = -true_up.dot(eye);
  view(2, 3) = forward.dot(eye);
  return view;
}

Eigen::Matrix4d Camera::projection_matrix(double aspect) const {
  // The matrices of gluPerspective and glOrtho.
  const double n = near_distance, f = far_distance;
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  if (orthographic) {
    const double top = view_height / 2.0, right = top * aspect;
    projection(0, 0) = 1.0 / right;
    projection(1, 1) = 1.0 / top;
    projection(2, 2) = -2.0 / (f - n);
    projection(2, 3) = -(f + n) / (f - n);
    projection(3, 3) = 1.0;
  } else {
    const double cot = 1.0 / std::tan(vertical_fov_deg * kPi / 360.0);
    projection(0, 0) = cot / aspect;
    projection(1, 1) = cot;
    projection(2, 2) = (f + n) / (n - f);
    projection(2, 3) = 2.0 * f * n / (n - f);
    projection(3, 2) = -1.0;
  }
  return projection;
}

Eigen::Vector2d Camera::project(const Eigen::Vector3d& p_W, int width, int height) const {
  const Eigen::Vector4d clip =
      projection_matrix(static_cast<double>(width) / height) * view_matrix() * p_W.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return {(ndc.x() + 1.0) / 2.0 * width, (1.0 - ndc.y()) / 2.0 * height};
}

Camera cross_section_camera(const Eigen::Vector3d& target, double view_height) {
  Camera camera;
  camera.orthographic = true;
  camera.view_height = view_height;
  camera.target = target;
  camera.eye = target - Eigen::Vector3d(60.0, 0.0, 0.0);  // behind the train, looking forward
  camera.far_distance = 200.0;
  camera.near_distance = 0.5;
  return camera;
}

Camera side_camera(const Eigen::Vector3d& target, double distance) {
  Camera camera;
  camera.target = target;
  camera.eye = target - Eigen::Vector3d(0.0, distance, 0.0);
  camera.vertical_fov_deg = 30.0;
  return camera;
}

Camera orbit_camera(const Eigen::Vector3d& target, double distance, double azimuth_deg, double elevation_deg) {
  const double azimuth = azimuth_deg * kPi / 180.0, elevation = elevation_deg * kPi / 180.0;
  // azimuth 0: from behind (−x); 90: from the left (+y).
  const Eigen::Vector3d direction(-std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                  std::sin(elevation));
  Camera camera;
  camera.target = target;
  camera.eye = target + distance * direction;
  camera.vertical_fov_deg = 40.0;
  return camera;
}

// ---------------------------------------------------------------- PNG

void write_png(const Image& image, const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != 3u * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw InputError({path, 0}, "PNG image: expected width·height·3 bytes, found an inconsistent image");
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), 3 * image.width, nullptr)) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw InputError({path, 0}, "cannot write PNG: expected a writable path, found: " + reason);
  }
}

Image read_png(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw InputError({path, 0}, std::string("cannot read PNG: ") + png.message);
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw InputError({path, 0}, "cannot read PNG: " + reason);
  }
  return image;
}

// ---------------------------------------------------------------- renderer

struct OffscreenRenderer::Context {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;  // RGBA, rows from the bottom (OSMesa's default)
  int width = 0, height = 0;         // of the supersampled buffer
  ~Context() {
    if (context != nullptr) OSMesaDestroyContext(context);
  }
};

OffscreenRenderer::OffscreenRenderer(const RenderSettings& settings)
    : settings_(settings), context_(std::make_unique<Context>()) {
  const SourceLocation where{"render settings", 0};
  if (settings.width <= 0 || settings.height <= 0)
    throw InputError(where, "size: expected positive width and height, found " + std::to_string(settings.width) +
                                "x" + std::to_string(settings.height));
  if (settings.supersampling < 1 || settings.supersampling > 8)
    throw InputError(where, "supersampling: expected a factor from 1 to 8, found " +
                                std::to_string(settings.supersampling));
  context_->width = settings.width * settings.supersampling;
  context_->height = settings.height * settings.supersampling;
  context_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (context_->context == nullptr) throw std::runtime_error("OSMesa: cannot create an offscreen context");
  context_->buffer.assign(4u * static_cast<std::size_t>(context_->width) * static_cast<std::size_t>(context_->height),
                          0);
  if (!OSMesaMakeCurrent(context_->context, context_->buffer.data(), GL_UNSIGNED_BYTE, context_->width,
                         context_->height)) {
    GLint max_width = 0, max_height = 0;
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_width);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_height);
    throw InputError(where, "size: expected at most " + std::to_string(max_width) + "x" + std::to_string(max_height) +
                                " pixels after supersampling, found " + std::to_string(context_->width) + "x" +
                                std::to_string(context_->height));
  }
  image_.width = settings.width;
  image_.height = settings.height;
  image_.rgb.assign(3u * static_cast<std::size_t>(settings.width) * static_cast<std::size_t>(settings.height), 0);
}

OffscreenRenderer::~OffscreenRenderer() = default;

namespace {

void set_lights() {
  // Directions towards the lights, in the world frame (set after the view matrix).
  // The key's components differ along x, y and z so that the faces of a box
  // facing back, sideways and up get three distinct shades.
  const GLfloat key_direction[] = {-0.25f, 0.55f, 0.80f, 0.0f};
  const GLfloat key_colour[] = {0.80f, 0.80f, 0.78f, 1.0f};
  // The fill comes from behind-right, so that the rear ends seen in the
  // cross-section view are not left to the ambient term.
  const GLfloat fill_direction[] = {-0.60f, -0.50f, 0.30f, 0.0f};
  const GLfloat fill_colour[] = {0.30f, 0.32f, 0.36f, 1.0f};
  const GLfloat ambient[] = {0.22f, 0.22f, 0.24f, 1.0f};
  const GLfloat black[] = {0.0f, 0.0f, 0.0f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, key_direction);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key_colour);
  glLightfv(GL_LIGHT0, GL_SPECULAR, black);
  glLightfv(GL_LIGHT0, GL_AMBIENT, black);
  glLightfv(GL_LIGHT1, GL_POSITION, fill_direction);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_colour);
  glLightfv(GL_LIGHT1, GL_SPECULAR, black);
  glLightfv(GL_LIGHT1, GL_AMBIENT, black);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  // Meshes from users may be wound either way: light both sides.
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
}

}  // namespace

const Image& OffscreenRenderer::render(const Camera& camera, std::span<const DrawItem> items,
                                       std::span<const Eigen::Vector4d> clip_planes) {
  Context& c = *context_;
  if (!OSMesaMakeCurrent(c.context, c.buffer.data(), GL_UNSIGNED_BYTE, c.width, c.height))
    throw std::runtime_error("OSMesa: cannot make the offscreen context current");

  glViewport(0, 0, c.width, c.height);
  const Colour& bg = settings_.background;
  glClearColor(bg.red, bg.green, bg.blue, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);

  const Eigen::Matrix4d projection = camera.projection_matrix(static_cast<double>(c.width) / c.height);
  const Eigen::Matrix4d view = camera.view_matrix();
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection.data());  // Eigen is column-major, as OpenGL expects
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());
  set_lights();
  if (clip_planes.size() > 4) throw std::invalid_argument("render: at most 4 clip planes");
  // Given with the view matrix loaded, so that they are fixed in the world.
  for (std::size_t p = 0; p < clip_planes.size(); ++p)
    glClipPlane(GL_CLIP_PLANE0 + static_cast<GLenum>(p), clip_planes[p].data());
  auto clip = [&](bool on) {
    for (std::size_t p = 0; p < clip_planes.size(); ++p)
      on ? glEnable(GL_CLIP_PLANE0 + static_cast<GLenum>(p)) : glDisable(GL_CLIP_PLANE0 + static_cast<GLenum>(p));
  };

  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  for (const DrawItem& item : items) {
    if (item.mesh == nullptr || item.mesh->empty()) continue;
    const geometry::TriangleMesh& mesh = *item.mesh;
    const Eigen::Matrix4d model_view = view * item.pose.matrix();
    glLoadMatrixd(model_view.data());
    if (!clip_planes.empty()) clip(item.clipped);
    glColor3f(item.colour.red, item.colour.green, item.colour.blue);
    glVertexPointer(3, GL_DOUBLE, sizeof(Eigen::Vector3d), mesh.vertices.data());
    glNormalPointer(GL_DOUBLE, sizeof(Eigen::Vector3d), mesh.normals.data());
    // Vector3i holds non-negative ints: the same bytes as GL_UNSIGNED_INT.
    const std::span<const Eigen::Vector3i> triangles = item.triangles ? *item.triangles : std::span(mesh.triangles);
    if (triangles.empty()) continue;
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * triangles.size()), GL_UNSIGNED_INT, triangles.data());
  }
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  clip(false);
  glFinish();

  // Box-filter the supersampled buffer down, flipping rows to top-first.
  const int k = settings_.supersampling;
  const int divisor = k * k;
  for (int y = 0; y < image_.height; ++y) {
    std::uint8_t* out = &image_.rgb[3u * static_cast<std::size_t>(y) * image_.width];
    const int source_row0 = (image_.height - 1 - y) * k;  // buffer rows run from the bottom
    for (int x = 0; x < image_.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < k; ++dy) {
        const std::uint8_t* in = &c.buffer[4u * (static_cast<std::size_t>(source_row0 + dy) * c.width + x * k)];
        for (int dx = 0; dx < k; ++dx, in += 4) {
          sum[0] += in[0];
          sum[1] += in[1];
          sum[2] += in[2];
        }
      }
      for (int ch = 0; ch < 3; ++ch) out[3 * x + ch] = static_cast<std::uint8_t>((sum[ch] + divisor / 2) / divisor);
    }
  }
  return image_;
}

}  // namespace quakerail::render
