// glTF animations <-> Clips: accessors decoded and validated on the way in, reused or appended on the
// way out.
#include "libanim/gltf/animation_io.h"

#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <tuple>

#include "libanim/gltf/accessor.h"
#include "libanim/track/validate.h"

namespace anim {
namespace {

Error bad(std::string message, std::string pointer) {
  return make_error(ErrorCode::kBadInput, std::move(message), std::move(pointer));
}

TrackPath parse_path(const std::string& path) {
  if (path == "translation") return TrackPath::kTranslation;
  if (path == "rotation") return TrackPath::kRotation;
  if (path == "scale") return TrackPath::kScale;
  if (path == "weights") return TrackPath::kWeights;
  if (path == "pointer") return TrackPath::kPointer;
  return TrackPath::kOther;
}

Result<Interpolation> parse_interpolation(const Json& sampler, const std::string& where) {
  const std::string s = sampler.value("interpolation", "LINEAR");
  if (s == "LINEAR") return Interpolation::kLinear;
  if (s == "STEP") return Interpolation::kStep;
  if (s == "CUBICSPLINE") return Interpolation::kCubicSpline;
  return bad("unknown interpolation '" + s + "'", where + "/interpolation");
}

Result<int> get_accessor_ref(const Json& object, const char* key, const std::string& where, std::size_t count) {
  auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) return bad(std::string("missing '") + key + "'", where);
  const auto v = it->get<long long>();
  if (v < 0 || static_cast<std::size_t>(v) >= count)
    return bad(std::string("'") + key + "' " + std::to_string(v) + " is not an accessor", where + "/" + key);
  return static_cast<int>(v);
}

bool same_floats(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

const char* vector_type(int components) {
  switch (components) {
    case 1:
      return "SCALAR";
    case 2:
      return "VEC2";
    case 3:
      return "VEC3";
    case 4:
      return "VEC4";
    case 16:
      return "MAT4";
    default:
      return "SCALAR";
  }
}

Quantization quantization_of(OutputStorage storage) {
  switch (storage) {
    case OutputStorage::kSigned16:
      return Quantization::kSigned16;
    case OutputStorage::kUnsigned16:
      return Quantization::kUnsigned16;
    case OutputStorage::kUnsigned8:
      return Quantization::kUnsigned8;
    case OutputStorage::kSigned8:
      return Quantization::kSigned8;
    case OutputStorage::kFloat:
      break;
  }
  return Quantization::kNone;
}

// Bytes of one component stored so.
std::size_t bytes_of(OutputStorage storage) { return quantization_bytes(quantization_of(storage)); }

// An accessor for `values` in the given element type: the source accessor when its floats are the
// same and its components no wider than the storage asked for, an identical accessor written earlier in this call, or a
// new one.
class AccessorWriter {
 public:
  // share_equal: a track whose values equal an accessor already used in this write takes that one,
  // even when its own source is another accessor of the same values.
  AccessorWriter(Document& doc, bool share_equal) : doc_(doc), share_equal_(share_equal) {}

  int put(const std::vector<float>& values, int source, const char* type, bool with_min_max,
          OutputStorage storage = OutputStorage::kFloat) {
    auto key = std::make_tuple(std::string(type), storage, values);
    if (share_equal_)
      if (auto it = written_.find(key); it != written_.end()) return it->second;
    if (source >= 0 && static_cast<std::size_t>(source) < count_of(doc_.json, "accessors")) {
      // Samplers often share one input accessor: decode each original once per write.
      auto cached = originals_.find(source);
      if (cached == originals_.end()) {
        auto original = read_accessor_floats(doc_, source);
        cached = originals_.emplace(source, original ? std::move(*original) : std::vector<float>{}).first;
      }
      const Json& accessor = doc_.json["accessors"][source];
      if (same_floats(cached->second, values) && accessor.value("type", "") == type &&
          static_cast<std::size_t>(component_size(accessor.value("componentType", 0))) <= bytes_of(storage)) {
        if (share_equal_) written_.emplace(std::move(key), source);
        return source;
      }
    }
    auto it = written_.find(key);
    if (it != written_.end()) return it->second;
    const int index = storage == OutputStorage::kFloat
                          ? add_float_accessor(doc_, values, type, with_min_max)
                          : add_normalized_accessor(doc_, values, type, quantization_of(storage));
    written_.emplace(std::move(key), index);
    return index;
  }

 private:
  Document& doc_;
  bool share_equal_;
  std::map<std::tuple<std::string, OutputStorage, std::vector<float>>, int> written_;
  std::map<int, std::vector<float>> originals_;
};

Json build_animation_json(Document& doc, Json animation, const Clip& clip, const std::vector<OutputStorage>& storage) {
  const Json old_samplers = animation.contains("samplers") ? animation["samplers"] : Json::array();
  const Json old_channels = animation.contains("channels") ? animation["channels"] : Json::array();
  // The storage overload (anim-compress's writer) also stores equal accessors of the input once.
  AccessorWriter writer(doc, !storage.empty());
  std::vector<bool> drives_weights(clip.tracks.size(), false);
  for (const Channel& c : clip.channels)
    if (c.path == TrackPath::kWeights && c.track >= 0 && static_cast<std::size_t>(c.track) < clip.tracks.size())
      drives_weights[c.track] = true;
  Json samplers = Json::array();
  for (std::size_t t = 0; t < clip.tracks.size(); ++t) {
    const Track& track = clip.tracks[t];
    Json sampler = Json::object();
    int old_input = -1, old_output = -1;
    if (track.source >= 0 && static_cast<std::size_t>(track.source) < old_samplers.size()) {
      sampler = old_samplers[track.source];
      old_input = sampler.value("input", -1);
      old_output = sampler.value("output", -1);
    }
    // Morph weights are stored as SCALARs, one per target; other paths as one element per value.
    const bool scalar_elements = drives_weights[t] || track.width == 1 ||
                                 (old_output >= 0 && doc.json["accessors"][old_output].value("type", "") == "SCALAR");
    sampler["input"] = writer.put(track.times, old_input, "SCALAR", true);
    sampler["output"] = writer.put(track.values, old_output, scalar_elements ? "SCALAR" : vector_type(track.width),
                                   false, t < storage.size() ? storage[t] : OutputStorage::kFloat);
    // LINEAR is the default: leave the property absent where the input had it absent.
    if (track.interpolation != Interpolation::kLinear || sampler.contains("interpolation"))
      sampler["interpolation"] = interpolation_name(track.interpolation);
    samplers.push_back(std::move(sampler));
  }
  Json channels = Json::array();
  for (const Channel& channel : clip.channels) {
    Json c = Json::object();
    if (channel.source >= 0 && static_cast<std::size_t>(channel.source) < old_channels.size())
      c = old_channels[channel.source];
    c["sampler"] = channel.track;
    if (!c.contains("target") || !c["target"].is_object()) c["target"] = Json::object();
    if (channel.node >= 0) c["target"]["node"] = channel.node;
    if (channel.path != TrackPath::kOther) c["target"]["path"] = path_name(channel.path);
    channels.push_back(std::move(c));
  }
  // Keep the property order of the input: replace in place.
  animation["channels"] = std::move(channels);
  animation["samplers"] = std::move(samplers);
  if (!clip.name.empty()) animation["name"] = clip.name;
  return animation;
}

}  // namespace

const char* interpolation_name(Interpolation i) {
  switch (i) {
    case Interpolation::kStep:
      return "STEP";
    case Interpolation::kCubicSpline:
      return "CUBICSPLINE";
    case Interpolation::kLinear:
      break;
  }
  return "LINEAR";
}

const char* path_name(TrackPath p) {
  switch (p) {
    case TrackPath::kTranslation:
      return "translation";
    case TrackPath::kRotation:
      return "rotation";
    case TrackPath::kScale:
      return "scale";
    case TrackPath::kWeights:
      return "weights";
    case TrackPath::kPointer:
      return "pointer";
    case TrackPath::kOther:
      break;
  }
  return "other";
}

namespace {

// Channel c of an animation (at `where`) with `sampler_count` samplers, checked.
Result<Channel> read_channel(const Json& channel, std::size_t c, std::size_t sampler_count, std::size_t nodes,
                             const std::string& where) {
  const std::string cw = where + "/channels/" + std::to_string(c);
  if (!channel.is_object()) return bad("a channel must be an object", cw);
  Channel out;
  out.source = static_cast<int>(c);
  auto s = channel.find("sampler");
  if (s == channel.end() || !s->is_number_integer() || s->get<long long>() < 0 ||
      s->get<std::size_t>() >= sampler_count)
    return bad("'sampler' does not name a sampler of this animation", cw + "/sampler");
  out.track = s->get<int>();
  auto target = channel.find("target");
  if (target == channel.end() || !target->is_object()) return bad("missing 'target'", cw);
  out.path = parse_path(target->value("path", ""));
  if (auto node = target->find("node"); node != target->end()) {
    if (!node->is_number_integer() || node->get<long long>() < 0 || node->get<std::size_t>() >= nodes)
      return bad("'node' is not a node of this file", cw + "/target/node");
    out.node = node->get<int>();
  } else if (out.path != TrackPath::kPointer && out.path != TrackPath::kOther) {
    // Valid glTF (an extension may name what it animates), but nothing libanim can edit.
    return make_error(ErrorCode::kUnsupported, "channel target has no 'node' (and no KHR_animation_pointer)",
                      cw + "/target");
  }
  return out;
}

// Sampler i (at `where`), driving `path` (which decides how its values blend and how wide an
// element is), as a checked Track.
Result<Track> read_sampler(const Document& doc, const Json& sampler, std::size_t i, TrackPath path,
                           const std::string& where) {
  const std::string sw = where + "/samplers/" + std::to_string(i);
  if (!sampler.is_object()) return bad("a sampler must be an object", sw);
  const std::size_t accessors = count_of(doc.json, "accessors");
  Track track;
  track.source = static_cast<int>(i);
  ANIM_TRY_ASSIGN(track.interpolation, parse_interpolation(sampler, sw));
  ANIM_TRY_ASSIGN(const int input, get_accessor_ref(sampler, "input", sw, accessors));
  ANIM_TRY_ASSIGN(const int output, get_accessor_ref(sampler, "output", sw, accessors));
  const Json& in_acc = doc.json["accessors"][input];
  if (in_acc.value("type", "") != "SCALAR" || in_acc.value("componentType", 0) != kComponentFloat)
    return bad("sampler input must be a SCALAR FLOAT accessor", pointer_to("accessors", input));
  ANIM_TRY_ASSIGN(track.times, read_accessor_floats(doc, input));
  ANIM_TRY_ASSIGN(track.values, read_accessor_floats(doc, output));
  const std::size_t keys = track.times.size();
  const std::size_t per_key = track.interpolation == Interpolation::kCubicSpline ? 3 : 1;
  const int components = type_components(doc.json["accessors"][output].value("type", ""));
  if (components == 1 && track.values.size() % (keys * per_key) == 0)
    track.width = static_cast<int>(track.values.size() / (keys * per_key));
  else
    track.width = components;
  track.kind = path == TrackPath::kRotation ? ValueKind::kQuaternion : ValueKind::kVector;
  if (track.values.size() != keys * per_key * track.width)
    return bad("output accessor has " + std::to_string(track.values.size() / std::max(1, track.width)) +
                   " elements, expected " + std::to_string(keys * per_key) + " for " + std::to_string(keys) + " keys",
               sw + "/output");
  if (path == TrackPath::kRotation && track.width != 4) return bad("rotation output must be VEC4", sw + "/output");
  if (auto valid = validate_track(track); !valid) {
    const bool about_times = valid.error().message.find("time ") != std::string::npos;
    return bad(sw + ": " + valid.error().message, pointer_to("accessors", about_times ? input : output));
  }
  return track;
}

}  // namespace

Result<Clip> read_clip(const Document& doc, int index) {
  const std::string where = pointer_to("animations", index);
  const Json& animation = doc.json["animations"][index];
  if (!animation.is_object()) return bad("an animation must be an object", where);
  Clip clip;
  clip.name = animation.value("name", "");
  const std::size_t nodes = count_of(doc.json, "nodes");
  const Json empty = Json::array();
  const Json& samplers = animation.contains("samplers") ? animation["samplers"] : empty;
  const Json& channels = animation.contains("channels") ? animation["channels"] : empty;
  if (!samplers.is_array() || !channels.is_array()) return bad("samplers and channels must be arrays", where);
  // The path a sampler drives: a rotation channel wins over any other that shares the sampler.
  std::vector<TrackPath> sampler_path(samplers.size(), TrackPath::kOther);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    ANIM_TRY_ASSIGN(const Channel out, read_channel(channels[c], c, samplers.size(), nodes, where));
    if (sampler_path[out.track] == TrackPath::kOther || out.path == TrackPath::kRotation)
      sampler_path[out.track] = out.path;
    clip.channels.push_back(out);
  }
  for (std::size_t i = 0; i < samplers.size(); ++i) {
    ANIM_TRY_ASSIGN(Track track, read_sampler(doc, samplers[i], i, sampler_path[i], where));
    clip.tracks.push_back(std::move(track));
  }
  return clip;
}

void write_clip(Document& doc, int index, const Clip& clip) { write_clip(doc, index, clip, {}); }

void write_clip(Document& doc, int index, const Clip& clip, const std::vector<OutputStorage>& storage) {
  Json& animation = doc.json["animations"][index];
  animation = build_animation_json(doc, std::move(animation), clip, storage);
}

std::size_t animation_data_bytes(const Document& doc, int index) {
  std::set<int> accessors;
  if (index < 0 || static_cast<std::size_t>(index) >= count_of(doc.json, "animations")) return 0;
  const Json& animation = doc.json["animations"][index];
  const auto found = animation.is_object() ? animation.find("samplers") : animation.end();
  if (!animation.is_object() || found == animation.end() || !found->is_array()) return 0;
  for (const Json& sampler : *found)
    for (const char* key : {"input", "output"})
      if (sampler.is_object() && sampler.contains(key) && sampler[key].is_number_integer())
        accessors.insert(sampler[key].get<int>());
  std::size_t bytes = 0;
  for (const int a : accessors) {
    if (a < 0) continue;
    auto layout = accessor_layout(doc.json, static_cast<std::size_t>(a));
    if (layout) bytes += layout->count * layout->element_size;
  }
  return bytes;
}

int append_clip(Document& doc, const Clip& clip) {
  Json animation = build_animation_json(doc, Json::object(), clip, {});
  Json& animations = doc.json["animations"];
  if (!animations.is_array()) animations = Json::array();
  animations.push_back(std::move(animation));
  return static_cast<int>(animations.size() - 1);
}

std::string node_name(const Document& doc, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= count_of(doc.json, "nodes")) return {};
  const Json& node = doc.json["nodes"][index];
  // Read defensively: a "name" that is not a string counts as none rather than throwing.
  if (!node.is_object()) return {};
  const auto it = node.find("name");
  return it != node.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace anim
