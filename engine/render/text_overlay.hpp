#pragma once
// Text drawn onto rendered images (OSMesa's OpenGL has no text): glyphs
// rasterised by FreeType from a TrueType font, alpha-blended onto the image.
// The default font is DejaVu Sans (Debian's fonts-dejavu-core), located when
// the project is configured; the environment variable QUAKERAIL_FONT names
// another font file.
#include <memory>
#include <string>

#include "render/renderer.hpp"

namespace quakerail::render {

class TextOverlay {
 public:
  /// Loads `font_file` (empty: $QUAKERAIL_FONT, else the configured default)
  /// at `pixel_height` px. Throws InputError when the font cannot be loaded.
  explicit TextOverlay(int pixel_height = 18, const std::string& font_file = "");
  ~TextOverlay();
  TextOverlay(const TextOverlay&) = delete;
  TextOverlay& operator=(const TextOverlay&) = delete;

  /// The font file found at configuration time ("" when none was found).
  static std::string default_font_file();

  /// Draws one line with its top-left corner at (x, y) px; returns the advance width (px).
  int draw(Image& image, int x, int y, const std::string& text, Colour colour) const;
  /// Width in pixels of `text`, without drawing.
  int measure(const std::string& text) const;
  /// Line height (px).
  int line_height() const;
  /// Darkens a rectangle (panel behind text) by blending it towards `colour` with `opacity`.
  static void fill_rectangle(Image& image, int x, int y, int width, int height, Colour colour, float opacity);

 private:
  struct Face;
  std::unique_ptr<Face> face_;
};

}  // namespace quakerail::render
