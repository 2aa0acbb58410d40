// glTF 2.0 numeric constants used across the glTF layer.
#pragma once

namespace anim {

// accessor.componentType values.
inline constexpr int kComponentByte = 5120;
inline constexpr int kComponentUnsignedByte = 5121;
inline constexpr int kComponentShort = 5122;
inline constexpr int kComponentUnsignedShort = 5123;
inline constexpr int kComponentUnsignedInt = 5125;
inline constexpr int kComponentFloat = 5126;

}  // namespace anim
