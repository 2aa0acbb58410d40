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

// The extension name of Draco-compressed primitives.
inline constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";

// glTF's name of a componentType ("UNSIGNED_SHORT"), nullptr for a value glTF does not define.
inline const char* component_type_name(int component_type) {
  switch (component_type) {
    case kComponentByte:
      return "BYTE";
    case kComponentUnsignedByte:
      return "UNSIGNED_BYTE";
    case kComponentShort:
      return "SHORT";
    case kComponentUnsignedShort:
      return "UNSIGNED_SHORT";
    case kComponentUnsignedInt:
      return "UNSIGNED_INT";
    case kComponentFloat:
      return "FLOAT";
    default:
      return nullptr;
  }
}

}  // namespace anim
