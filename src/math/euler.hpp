// The 24 named Euler-angle conventions: 6 Tait-Bryan and 6 proper Euler axis orders, each
// intrinsic (rotations about the moving axes; upper case, "XYZ": R = Rx(t1) Ry(t2) Rz(t3), the
// lecture's R = Rx Ry Rz) or extrinsic (about the fixed axes, in the order written; lower case,
// "xyz": R = Rz(t3) Ry(t2) Rx(t1)), as scipy names them. An extrinsic order is the reversed
// intrinsic order with the angles reversed, so the shaders implement intrinsic orders only.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include <glm/glm.hpp>

namespace rotbench::math {

struct EulerOrder {
  std::string_view name;
  std::array<int, 3> axes;  // as written: 0 = x, 1 = y, 2 = z
  bool intrinsic;

  bool proper() const { return axes[0] == axes[2]; }
  // The intrinsic axes (a, b, c) with R = R_a(t1) R_b(t2) R_c(t3) for this order's angles after
  // to_intrinsic().
  std::array<int, 3> intrinsic_axes() const {
    return intrinsic ? axes : std::array<int, 3>{axes[2], axes[1], axes[0]};
  }
  template <typename V>
  V to_intrinsic(const V& t) const {
    return intrinsic ? t : V(t.z, t.y, t.x);
  }
};

inline constexpr std::array<EulerOrder, 24> kEulerOrders = [] {
  constexpr std::array<std::string_view, 12> names{"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
                                                   "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"};
  constexpr std::array<std::string_view, 12> lower{"xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
                                                   "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"};
  std::array<EulerOrder, 24> out{};
  for (std::size_t i = 0; i < 12; ++i) {
    std::array<int, 3> axes{};
    for (std::size_t k = 0; k < 3; ++k) axes[k] = names[i][k] - 'X';
    out[i] = {names[i], axes, true};
    out[12 + i] = {lower[i], axes, false};
  }
  return out;
}();

inline std::optional<EulerOrder> parse_euler_order(std::string_view name) {
  for (const EulerOrder& o : kEulerOrders) {
    if (o.name == name) return o;
  }
  return std::nullopt;
}

}  // namespace rotbench::math
