#include "kernels/layout.hpp"

#include <array>

namespace rotbench {

namespace {
constexpr std::array kLayouts3{Layout::padded, Layout::packed, Layout::soa};
constexpr std::array kLayouts2{Layout::padded, Layout::soa};
}  // namespace

std::string_view to_string(Layout layout) {
  switch (layout) {
    case Layout::padded:
      return "padded";
    case Layout::packed:
      return "packed";
    case Layout::soa:
      return "soa";
  }
  return "?";
}

std::optional<Layout> parse_layout(std::string_view name) {
  for (Layout layout : kLayouts3) {
    if (to_string(layout) == name) return layout;
  }
  return std::nullopt;
}

std::string_view to_string(StorageFormat format) {
  return format == StorageFormat::float16 ? "float16" : "float32";
}

std::optional<StorageFormat> parse_storage_format(std::string_view name) {
  for (StorageFormat f : kStorageFormats) {
    if (to_string(f) == name) return f;
  }
  return std::nullopt;
}

std::span<const Layout> layouts_for(int dim) {
  if (dim == 3) return kLayouts3;
  return kLayouts2;
}

LayoutShape shape_of(Layout layout, int dim) {
  const auto d = static_cast<std::uint32_t>(dim);
  switch (layout) {
    case Layout::padded:
      return {d == 3 ? 4u : d, false, d == 3 ? 4u : d};
    case Layout::packed:
      return {d, false, d};
    case Layout::soa:
      return {1u, true, d};
  }
  return {d, false, d};
}

namespace {
struct Addressing {
  LayoutShape shape;
  std::size_t plane;
  std::size_t at(std::size_t i, int c) const {
    return i * shape.stride + static_cast<std::size_t>(c) * plane;
  }
};
Addressing addressing(Layout layout, int dim, std::size_t count) {
  const LayoutShape shape = shape_of(layout, dim);
  return {shape, shape.planar ? count : 1};
}
}  // namespace

std::vector<float> encode_points(Layout layout, int dim, std::span<const glm::vec3> points) {
  const Addressing a = addressing(layout, dim, points.size());
  std::vector<float> data(points.size() * a.shape.floats_per_point);
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int c = 0; c < dim; ++c) data[a.at(i, c)] = points[i][c];
    if (a.shape.floats_per_point == 4) data[a.at(i, 3)] = 1.0F;
  }
  return data;
}

glm::vec3 decode_point(Layout layout, int dim, std::span<const float> data, std::size_t count,
                       std::size_t i) {
  const Addressing a = addressing(layout, dim, count);
  glm::vec3 p{0.0F};
  for (int c = 0; c < dim; ++c) p[c] = data[a.at(i, c)];
  return p;
}

}  // namespace rotbench
