#include "render/text_overlay.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdlib>

#include "common/error.hpp"

#ifndef QUAKERAIL_DEFAULT_FONT
#define QUAKERAIL_DEFAULT_FONT ""
#endif

namespace quakerail::render {

struct TextOverlay::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  int pixel_height = 0;
  ~Face() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

std::string TextOverlay::default_font_file() { return QUAKERAIL_DEFAULT_FONT; }

TextOverlay::TextOverlay(int pixel_height, const std::string& font_file) : face_(std::make_unique<Face>()) {
  std::string file = font_file;
  if (file.empty()) {
    const char* from_environment = std::getenv("QUAKERAIL_FONT");
    file = from_environment != nullptr && *from_environment != '\0' ? from_environment : default_font_file();
  }
  if (file.empty())
    throw InputError({"font", 0},
                     "text overlay: expected a TrueType font (install fonts-dejavu-core or set QUAKERAIL_FONT), "
                     "found none");
  if (pixel_height <= 0)
    throw InputError({file, 0}, "text overlay: expected a positive text height, found " + std::to_string(pixel_height));
  if (FT_Init_FreeType(&face_->library) != 0) throw InputError({file, 0}, "text overlay: cannot start FreeType");
  if (FT_New_Face(face_->library, file.c_str(), 0, &face_->face) != 0)
    throw InputError({file, 0}, "text overlay: expected a font file FreeType can read, found an unreadable file");
  FT_Set_Pixel_Sizes(face_->face, 0, static_cast<FT_UInt>(pixel_height));
  face_->pixel_height = pixel_height;
}

TextOverlay::~TextOverlay() = default;

int TextOverlay::line_height() const { return static_cast<int>(face_->face->size->metrics.height >> 6); }

int TextOverlay::measure(const std::string& text) const {
  int width = 0;
  for (unsigned char ch : text) {
    if (FT_Load_Char(face_->face, ch, FT_LOAD_DEFAULT) != 0) continue;
    width += static_cast<int>(face_->face->glyph->advance.x >> 6);
  }
  return width;
}

int TextOverlay::draw(Image& image, int x, int y, const std::string& text, Colour colour) const {
  FT_Face face = face_->face;
  const int ascender = static_cast<int>(face->size->metrics.ascender >> 6);
  const float rgb[3] = {colour.red * 255.0f, colour.green * 255.0f, colour.blue * 255.0f};
  int pen = x;
  // Text is ASCII (numbers, units, event names): one byte per glyph.
  for (unsigned char ch : text) {
    if (FT_Load_Char(face, ch, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot glyph = face->glyph;
    const FT_Bitmap& bitmap = glyph->bitmap;
    const int left = pen + glyph->bitmap_left, top = y + ascender - glyph->bitmap_top;
    for (unsigned row = 0; row < bitmap.rows; ++row) {
      const int py = top + static_cast<int>(row);
      if (py < 0 || py >= image.height) continue;
      for (unsigned column = 0; column < bitmap.width; ++column) {
        const int px = left + static_cast<int>(column);
        if (px < 0 || px >= image.width) continue;
        const float alpha = bitmap.buffer[row * bitmap.pitch + column] / 255.0f;
        if (alpha <= 0.0f) continue;
        std::uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(py) * image.width + px)];
        for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(p[c] + alpha * (rgb[c] - p[c]) + 0.5f);
      }
    }
    pen += static_cast<int>(glyph->advance.x >> 6);
  }
  return pen - x;
}

void TextOverlay::fill_rectangle(Image& image, int x, int y, int width, int height, Colour colour, float opacity) {
  const float rgb[3] = {colour.red * 255.0f, colour.green * 255.0f, colour.blue * 255.0f};
  for (int py = std::max(0, y); py < std::min(image.height, y + height); ++py)
    for (int px = std::max(0, x); px < std::min(image.width, x + width); ++px) {
      std::uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(py) * image.width + px)];
      for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(p[c] + opacity * (rgb[c] - p[c]) + 0.5f);
    }
}

}  // namespace quakerail::render
