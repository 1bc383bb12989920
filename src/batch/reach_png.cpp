// Pictures of a reachability map: slices coloured by the fraction reached, written with libpng
// (Debian's, private to this library).

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "cyclik/batch/reach_map.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::batch {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

constexpr Rgb kOutOfBound = {238, 238, 238};  // beyond the reach bound
constexpr Rgb kNone = {190, 190, 190};        // inside it, no orientation reached
constexpr Rgb kMarker = {220, 20, 20};        // the reach centre (first joint)

class Image {
 public:
  Image(int width, int height)
      : width_(width), height_(height), pixels_(static_cast<size_t>(width) * height * 3, 255) {}
  int width() const { return width_; }
  int height() const { return height_; }
  void set(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    std::copy(c.begin(), c.end(), pixels_.begin() + (static_cast<size_t>(y) * width_ + x) * 3);
  }
  std::uint8_t* row(int y) { return pixels_.data() + static_cast<size_t>(y) * width_ * 3; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> pixels_;
};

/// A panel: the voxels of one plane, `u` to the right and `v` up.
struct Panel {
  int u_axis, v_axis;  // axes of the grid (0 x, 1 y, 2 z)
  std::int64_t fixed;  // index along the third axis
  int x0, y0;          // top-left pixel
};

std::int64_t nearestIndex(const ReachMap& map, int axis) {
  const double t = (map.info.reach_centre[axis] - map.grid.origin[axis]) / map.grid.resolution;
  return std::clamp<std::int64_t>(std::llround(t), 0, map.grid.size[static_cast<size_t>(axis)] - 1);
}

void drawPanel(const ReachMap& map, const Panel& p, int scale, Image& image) {
  const ReachGrid& g = map.grid;
  const int third = 3 - p.u_axis - p.v_axis;
  const std::int64_t nu = g.size[static_cast<size_t>(p.u_axis)];
  const std::int64_t nv = g.size[static_cast<size_t>(p.v_axis)];
  for (std::int64_t u = 0; u < nu; ++u) {
    for (std::int64_t v = 0; v < nv; ++v) {
      std::array<std::int64_t, 3> ijk{};
      ijk[static_cast<size_t>(p.u_axis)] = u;
      ijk[static_cast<size_t>(p.v_axis)] = v;
      ijk[static_cast<size_t>(third)] = p.fixed;
      const std::int64_t voxel = g.index(ijk[0], ijk[1], ijk[2]);
      const double f = map.fraction[static_cast<size_t>(voxel)];
      Rgb c = reachColour(f);
      if (!(f > 0)) {
        const double d = (g.centre(ijk[0], ijk[1], ijk[2]) - map.info.reach_centre).norm();
        c = d > map.info.reach_radius ? kOutOfBound : kNone;
      }
      const int px = p.x0 + static_cast<int>(u) * scale;
      const int py = p.y0 + static_cast<int>(nv - 1 - v) * scale;
      for (int a = 0; a < scale; ++a) {
        for (int b = 0; b < scale; ++b) image.set(px + a, py + b, c);
      }
    }
  }
  // The reach centre's voxel, as a cross.
  const std::int64_t cu = nearestIndex(map, p.u_axis);
  const std::int64_t cv = nearestIndex(map, p.v_axis);
  const int mx = p.x0 + static_cast<int>(cu) * scale + scale / 2;
  const int my = p.y0 + static_cast<int>(nv - 1 - cv) * scale + scale / 2;
  const int arm = std::max(3, 2 * scale);
  for (int d = -arm; d <= arm; ++d) {
    for (int w = -(scale > 2 ? 1 : 0); w <= (scale > 2 ? 1 : 0); ++w) {
      image.set(mx + d, my + w, kMarker);
      image.set(mx + w, my + d, kMarker);
    }
  }
}

void writePng(Image& image, const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) throw Error(path, {}, "cannot create the file");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    throw Error(path, {}, "cannot write the PNG file");
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width()),
               static_cast<png_uint_32>(image.height()), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height(); ++y) png_write_row(png, image.row(y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(file) != 0) throw Error(path, {}, "cannot write the PNG file");
}

}  // namespace

Rgb reachColour(double f) {  // viridis at five stops, linearly between them
  static const double stops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const double t = std::clamp(f, 0.0, 1.0) * 4.0;
  const int a = std::min(3, static_cast<int>(t));
  const double u = t - a;
  Rgb c{};
  for (int i = 0; i < 3; ++i) {
    c[static_cast<size_t>(i)] =
        static_cast<std::uint8_t>(std::lround(stops[a][i] * (1 - u) + stops[a + 1][i] * u));
  }
  return c;
}

void writeReachSlicesPng(const ReachMap& map, const std::string& path,
                         const ReachPictureOptions& options) {
  if (options.scale < 1 || options.z_step < 1) {
    throw std::invalid_argument("writeReachSlicesPng: scale = " + std::to_string(options.scale) +
                                ", z_step = " + std::to_string(options.z_step) +
                                ": both must be at least 1");
  }
  const ReachGrid& g = map.grid;
  if (map.fraction.size() != static_cast<size_t>(g.voxelCount())) {
    throw Error(path, "fraction", "the map's arrays do not have the grid's size");
  }
  const int s = options.scale;
  const int gap = 8;
  const auto nx = static_cast<int>(g.size[0]);
  const auto ny = static_cast<int>(g.size[1]);
  const auto nz = static_cast<int>(g.size[2]);
  std::vector<Panel> panels;
  int width = 0, height = 0;
  if (!options.z_montage) {
    // XY at the centre's height, XZ and YZ through it.
    panels.push_back({0, 1, nearestIndex(map, 2), gap, gap});
    panels.push_back({0, 2, nearestIndex(map, 1), 2 * gap + nx * s, gap});
    panels.push_back({1, 2, nearestIndex(map, 0), 3 * gap + 2 * nx * s, gap});
    width = 4 * gap + 2 * nx * s + ny * s;
    height = 2 * gap + std::max(ny, nz) * s;
  } else {
    const int slices = (nz + options.z_step - 1) / options.z_step;
    const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(slices))));
    const int rows = (slices + columns - 1) / columns;
    width = gap + columns * (nx * s + gap);
    height = gap + rows * (ny * s + gap);
    for (int n = 0; n < slices; ++n) {
      const int row = n / columns, column = n % columns;
      panels.push_back({0, 1, static_cast<std::int64_t>(n) * options.z_step,
                        gap + column * (nx * s + gap), gap + row * (ny * s + gap)});
    }
  }
  Image image(width, height);  // white between the panels
  for (const Panel& p : panels) drawPanel(map, p, s, image);
  writePng(image, path);
}

}  // namespace cyclik::batch
