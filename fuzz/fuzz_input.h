// The input layout every document fuzz target shares: a kHeaderBytes control header (how the
// UriReader answers, the op's options) followed by the bytes of a .glb or .gltf; plus the helpers
// that turn header bytes into option values and check that written output reads back.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "libanim/gltf/document.h"

namespace anim::fuzz {

inline constexpr std::size_t kHeaderBytes = 16;

// A cursor over the header: each call consumes one byte (zero once the header is used up), so the
// same input always gives the same options.
class Params {
 public:
  explicit Params(std::span<const std::uint8_t> header) : header_(header) {}
  std::uint8_t byte() { return next_ < header_.size() ? header_[next_++] : 0; }
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : byte() % n; }
  bool flag() { return (byte() & 1) != 0; }
  // A number for a time, factor or angle: mostly ordinary values (so the op does real work), a
  // quarter of the byte range for the edges (0, negatives, tiny, huge, inf, nan).
  double number(double typical) {
    static constexpr double kOrdinary[] = {1, 0.5, 2, 0.25, 1.5, 3, 0.1, 10, 0.75, 4};
    static constexpr double kEdge[] = {0,
                                       -1,
                                       1e-9,
                                       1e9,
                                       1e38,
                                       3e38,
                                       1e308,
                                       -1e308,
                                       std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::quiet_NaN(),
                                       -0.0,
                                       5e-324,
                                       std::numeric_limits<double>::max(),
                                       1e10,
                                       65536,
                                       1e-300};
    const std::uint8_t b = byte();
    if (b < 192) return typical * kOrdinary[b % std::size(kOrdinary)];
    return kEdge[b % std::size(kEdge)];
  }

 private:
  std::span<const std::uint8_t> header_;
  std::size_t next_ = 0;
};

struct Input {
  std::vector<std::uint8_t> header;  // always kHeaderBytes (zero-padded)
  std::span<const std::uint8_t> document;
};

inline Input split_input(const std::uint8_t* data, std::size_t size) {
  Input in;
  in.header.assign(kHeaderBytes, 0);
  const std::size_t n = size < kHeaderBytes ? size : kHeaderBytes;
  for (std::size_t i = 0; i < n; ++i) in.header[i] = data[i];
  in.document = std::span<const std::uint8_t>(data + n, size - n);
  return in;
}

// The reader's answer to every uri, chosen by header byte 0: a small fixed buffer, an empty one, a
// larger one, or an I/O error (the fuzzers never touch the file system).
inline UriReader uri_reader(std::uint8_t mode) {
  return [mode](const std::string&) -> Result<Bytes> {
    switch (mode % 4) {
      case 0: {
        Bytes b(64);
        for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(i * 37 + 11);
        return b;
      }
      case 1:
        return make_error(ErrorCode::kIo, "fuzz: no files");
      case 2:
        return Bytes{};
      default: {
        Bytes b(4096);
        for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(i * 13 + 5);
        return b;
      }
    }
  };
}

// A finding that is not a sanitizer report: print why and abort, so libFuzzer saves the input.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// Writes the document in `format` and parses the result again (side files served from the output):
// a tool must never write a file that it cannot read back.
inline void write_and_reread(Document&& doc, FileFormat format, const char* stage) {
  WriteOptions options;
  options.format = format;
  auto files = write_document(std::move(doc), options);
  if (!files) return;  // refusing to write is allowed; writing garbage is not
  std::vector<OutputFile> out = std::move(*files);
  if (out.empty() || !out[0].relative_path.empty()) fail(std::string(stage) + ": no main output file");
  const UriReader side = [&out](const std::string& path) -> Result<Bytes> {
    for (const OutputFile& f : out)
      if (!f.relative_path.empty() && f.relative_path == path) return f.bytes;
    return make_error(ErrorCode::kIo, "no side file '" + path + "'");
  };
  auto again = parse_document(std::span<const std::uint8_t>(out[0].bytes), side);
  if (!again)
    fail(std::string(stage) + ": written output does not read back: " + again.error().pointer + ": " +
         again.error().message);
}

}  // namespace anim::fuzz
