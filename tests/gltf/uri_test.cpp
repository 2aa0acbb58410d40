// Tests for the glTF URI helpers: base64 (RFC 4648 vectors), data URIs, percent-decoding, relative URIs,
// the file path a uri names and its lexical containment, image MIME sniffing.
#include "libanim/gltf/uri.h"

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace anim {
namespace {

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

TEST(Base64, EncodesTheRfc4648Vectors) {
  EXPECT_EQ(base64_encode(bytes_of("")), "");
  EXPECT_EQ(base64_encode(bytes_of("f")), "Zg==");
  EXPECT_EQ(base64_encode(bytes_of("fo")), "Zm8=");
  EXPECT_EQ(base64_encode(bytes_of("foo")), "Zm9v");
  EXPECT_EQ(base64_encode(bytes_of("foob")), "Zm9vYg==");
  EXPECT_EQ(base64_encode(bytes_of("fooba")), "Zm9vYmE=");
  EXPECT_EQ(base64_encode(bytes_of("foobar")), "Zm9vYmFy");
}

TEST(Base64, EncodesHighBytesWithBothExtraAlphabetCharacters) {
  const std::vector<std::uint8_t> bytes = {0xFB, 0xFF, 0xBF, 0x00};
  EXPECT_EQ(base64_encode(bytes), "+/+/AA==");
}

TEST(Base64, DecodesTheRfc4648Vectors) {
  for (const std::string text : {"", "f", "fo", "foo", "foob", "fooba", "foobar"}) {
    const auto decoded = base64_decode(base64_encode(bytes_of(text)));
    ASSERT_TRUE(decoded.has_value()) << text;
    EXPECT_EQ(*decoded, bytes_of(text));
  }
  const auto decoded = base64_decode("Zm9vYmE=");
  ASSERT_TRUE(decoded.has_value());
  EXPECT_EQ(*decoded, bytes_of("fooba"));
}

TEST(Base64, RoundTripsEveryByteValue) {
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);
  for (std::size_t length : {std::size_t{254}, std::size_t{255}, std::size_t{256}}) {
    const std::vector<std::uint8_t> bytes(all.begin(), all.begin() + length);
    const std::string text = base64_encode(bytes);
    EXPECT_EQ(text.size(), (length + 2) / 3 * 4);
    const auto decoded = base64_decode(text);
    ASSERT_TRUE(decoded.has_value());
    EXPECT_EQ(*decoded, bytes);
  }
}

TEST(Base64, DecodesUnpaddedText) {
  const auto decoded = base64_decode("Zm8");
  ASSERT_TRUE(decoded.has_value());
  EXPECT_EQ(*decoded, bytes_of("fo"));
}

TEST(Base64, RejectsCharactersOutsideTheAlphabet) {
  EXPECT_FALSE(base64_decode("Zm9v!A==").has_value());
  EXPECT_FALSE(base64_decode("Zm 9v").has_value());
  EXPECT_FALSE(base64_decode("-_-_").has_value());      // the URL-safe alphabet is not glTF's
  EXPECT_FALSE(base64_decode("Zg==Zg==").has_value());  // padding in the middle
}

TEST(Base64, RejectsALengthThatCannotHoldWholeBytes) {
  EXPECT_FALSE(base64_decode("Zm9vY").has_value());  // 5 characters: 30 bits, not a whole byte more
  EXPECT_FALSE(base64_decode("Z").has_value());
}

TEST(DataUri, RecognisesTheScheme) {
  EXPECT_TRUE(is_data_uri("data:application/octet-stream;base64,AAAA"));
  EXPECT_TRUE(is_data_uri("data:,"));
  EXPECT_FALSE(is_data_uri("buffer.bin"));
  EXPECT_FALSE(is_data_uri("dat"));
}

TEST(DataUri, DecodesABase64Payload) {
  const auto bytes = decode_data_uri("data:application/octet-stream;base64,AAEC/w==");
  ASSERT_TRUE(bytes.has_value());
  EXPECT_EQ(*bytes, (std::vector<std::uint8_t>{0, 1, 2, 255}));
  const auto no_mime = decode_data_uri("data:;base64,Zm9v");
  ASSERT_TRUE(no_mime.has_value());
  EXPECT_EQ(*no_mime, bytes_of("foo"));
  const auto empty = decode_data_uri("data:application/gltf-buffer;base64,");
  ASSERT_TRUE(empty.has_value());
  EXPECT_TRUE(empty->empty());
}

TEST(DataUri, RejectsMalformedUris) {
  EXPECT_FALSE(decode_data_uri("buffer.bin").has_value());                            // not a data URI
  EXPECT_FALSE(decode_data_uri("data:application/octet-stream;base64").has_value());  // no comma
  EXPECT_FALSE(decode_data_uri("data:text/plain,hello").has_value());                 // not base64
  EXPECT_FALSE(decode_data_uri("data:text/plain;charset=utf-8,hello").has_value());
  EXPECT_FALSE(decode_data_uri("data:application/octet-stream;base64,@@@@").has_value());
}

TEST(DataUri, ReadsTheMimeType) {
  EXPECT_EQ(data_uri_mime("data:image/png;base64,AAAA"), "image/png");
  EXPECT_EQ(data_uri_mime("data:application/octet-stream,AAAA"), "application/octet-stream");
  EXPECT_EQ(data_uri_mime("data:;base64,AAAA"), "");
  EXPECT_EQ(data_uri_mime("data:image/png"), "");  // neither ';' nor ','
  EXPECT_EQ(data_uri_mime("image.png"), "");
}

TEST(DataUri, MakesUrisThatDecodeToTheirBytes) {
  const std::vector<std::uint8_t> bytes = {0x89, 'P', 'N', 'G', 0, 7};
  const std::string uri = make_data_uri("image/png", bytes);
  EXPECT_EQ(uri, "data:image/png;base64,iVBORwAH");
  EXPECT_EQ(data_uri_mime(uri), "image/png");
  const auto decoded = decode_data_uri(uri);
  ASSERT_TRUE(decoded.has_value());
  EXPECT_EQ(*decoded, bytes);
}

TEST(PercentDecode, DecodesEscapes) {
  EXPECT_EQ(percent_decode("my%20file.bin"), "my file.bin");
  EXPECT_EQ(percent_decode("%41%62%2f"), "Ab/");
  EXPECT_EQ(percent_decode("%E2%82%AC.png"), "\xE2\x82\xAC.png");
  EXPECT_EQ(percent_decode("end%20"), "end ");
  EXPECT_EQ(percent_decode("plain/path.bin"), "plain/path.bin");
}

TEST(PercentDecode, LeavesIncompleteOrInvalidEscapesAsTheyAre) {
  EXPECT_EQ(percent_decode("100%"), "100%");
  EXPECT_EQ(percent_decode("a%2"), "a%2");
  EXPECT_EQ(percent_decode("%zz.bin"), "%zz.bin");
  EXPECT_EQ(percent_decode("%%41"), "%A");
}

TEST(RelativeUri, AcceptsPathsWithoutAScheme) {
  EXPECT_TRUE(is_relative_uri("buffer.bin"));
  EXPECT_TRUE(is_relative_uri("textures/skin.png"));
  EXPECT_TRUE(is_relative_uri("../shared/skin.png"));
  EXPECT_TRUE(is_relative_uri("dir/a:b.png"));  // the colon comes after a slash: not a scheme
}

TEST(RelativeUri, RejectsSchemesAndAbsolutePaths) {
  EXPECT_FALSE(is_relative_uri(""));
  EXPECT_FALSE(is_relative_uri("/abs/buffer.bin"));
  EXPECT_FALSE(is_relative_uri("http://example.com/buffer.bin"));
  EXPECT_FALSE(is_relative_uri("file:///tmp/buffer.bin"));
  EXPECT_FALSE(is_relative_uri("data:application/octet-stream;base64,AAAA"));
  EXPECT_FALSE(is_relative_uri("C:/models/buffer.bin"));
}

// What uri_file_path hands the reader, and every way it refuses a uri.
std::string file_path_ok(std::string_view uri) {
  const auto path = uri_file_path(uri);
  EXPECT_TRUE(path.has_value()) << uri << ": " << (path ? "" : path.error().message);
  return path ? *path : std::string{};
}

void expect_file_path_refused(std::string_view uri, const std::string& fragment) {
  const auto path = uri_file_path(uri);
  ASSERT_FALSE(path.has_value()) << uri << " gave " << *path;
  EXPECT_EQ(path.error().code, ErrorCode::kBadInput) << uri;
  EXPECT_NE(path.error().message.find(fragment), std::string::npos) << uri << ": " << path.error().message;
  EXPECT_TRUE(path.error().pointer.empty()) << "the caller adds the pointer";
}

TEST(RemoteUri, IsAnySchemeButFileAndData) {
  EXPECT_TRUE(is_remote_uri("http://example.com/a.png"));
  EXPECT_TRUE(is_remote_uri("HTTPS://example.com/a.bin"));
  EXPECT_TRUE(is_remote_uri("urn:x-image:7"));
  EXPECT_FALSE(is_remote_uri("file:///etc/passwd"));  // a local file: the policy judges it
  EXPECT_FALSE(is_remote_uri("File:a.bin"));
  EXPECT_FALSE(is_remote_uri("data:application/octet-stream;base64,AAAA"));
  EXPECT_FALSE(is_remote_uri("a.bin"));
  EXPECT_FALSE(is_remote_uri("/abs/a.bin"));
  EXPECT_FALSE(is_remote_uri("dir/a:b.png"));
  EXPECT_FALSE(is_remote_uri(""));
}

TEST(UriFilePath, DecodesAndDropsDotAndEmptySegments) {
  EXPECT_EQ(file_path_ok("scene.bin"), "scene.bin");
  EXPECT_EQ(file_path_ok("my%20tex.png"), "my tex.png");
  EXPECT_EQ(file_path_ok("./textures/./a.png"), "textures/a.png");
  EXPECT_EQ(file_path_ok("textures//a.png"), "textures/a.png");
  EXPECT_EQ(file_path_ok("a%2Fb.bin"), "a/b.bin");  // an encoded slash is a slash once decoded
  EXPECT_EQ(file_path_ok("dir/"), "dir");
  EXPECT_EQ(file_path_ok("a%3Ab.bin"), "a:b.bin");        // a colon after decoding is part of the name
  EXPECT_EQ(file_path_ok("sub/x:y.bin"), "sub/x:y.bin");  // a colon after a slash is no scheme
}

TEST(UriFilePath, KeepsClimbingAndAbsolutePathsForTheReadersPolicy) {
  EXPECT_EQ(file_path_ok("../../etc/passwd"), "../../etc/passwd");
  EXPECT_EQ(file_path_ok("%2E%2E/%2e%2e/etc/passwd"), "../../etc/passwd");
  EXPECT_EQ(file_path_ok("a/../../b"), "a/../../b");  // ".." is not folded: a may be a symlink
  EXPECT_EQ(file_path_ok("%2Fetc%2Fpasswd"), "/etc/passwd");
  EXPECT_EQ(file_path_ok("/etc/passwd"), "/etc/passwd");
  EXPECT_EQ(file_path_ok("%2Fproc%2Fself%2Fenviron"), "/proc/self/environ");
  EXPECT_EQ(file_path_ok("//host/share/a.bin"), "/host/share/a.bin");
}

TEST(UriFilePath, RefusesAnEmptyUri) { expect_file_path_refused("", "is empty"); }

TEST(UriFilePath, RefusesEverySchemeIncludingFile) {
  expect_file_path_refused("file:///etc/passwd", "'file:'");
  expect_file_path_refused("FILE:/etc/passwd", "'FILE:'");
  expect_file_path_refused("file:passwd", "only relative file references");
  expect_file_path_refused("C:/Windows/win.ini", "'C:'");
  expect_file_path_refused("http://example.com/a.bin", "'http:'");  // buffers are never fetched
  // A long scheme is shown cut short: the message stays one short line.
  const auto long_scheme = uri_file_path(std::string(10000, 'x') + ":y");
  ASSERT_FALSE(long_scheme.has_value());
  EXPECT_LT(long_scheme.error().message.size(), 120u);
}

TEST(UriFilePath, RefusesMalformedPercentEncoding) {
  for (const char* uri : {"a%", "a%4", "a%zz.bin", "%G0", "a%2"})
    expect_file_path_refused(uri, "'%' not followed by two hex digits");
}

TEST(UriFilePath, RefusesANulByte) {
  expect_file_path_refused("a.bin%00.png", "NUL");
  expect_file_path_refused("%00", "NUL");
}

TEST(UriFilePath, RefusesAUriThatNamesNoFile) {
  for (const char* uri : {"/", ".", "./", "%2F", "//", "./.", "%2E"}) expect_file_path_refused(uri, "names no file");
}

TEST(LexicallyNormalPath, FoldsDotsAndEmptySegments) {
  EXPECT_EQ(lexically_normal_path("a/./b//c/"), "a/b/c");
  EXPECT_EQ(lexically_normal_path("a/b/../c"), "a/c");
  EXPECT_EQ(lexically_normal_path("a/.."), "");
  EXPECT_EQ(lexically_normal_path("../a/../../b"), "../../b");
  EXPECT_EQ(lexically_normal_path("/../etc"), "/etc");
  EXPECT_EQ(lexically_normal_path("/a/b/../../.."), "/");
  EXPECT_EQ(lexically_normal_path(""), "");
  EXPECT_EQ(lexically_normal_path("/"), "/");
}

TEST(JoinPath, AppendsRelativePathsAndKeepsAbsoluteOnes) {
  EXPECT_EQ(join_path("/assets/fox", "textures/a.png"), "/assets/fox/textures/a.png");
  EXPECT_EQ(join_path("/assets/fox", "../../etc/passwd"), "/etc/passwd");
  EXPECT_EQ(join_path("/assets/fox", "/etc/passwd"), "/etc/passwd");
  EXPECT_EQ(join_path("/assets/fox/", "./a/../b.bin"), "/assets/fox/b.bin");
}

TEST(PathIsInside, AcceptsTheRootAndWhatLiesBelowIt) {
  EXPECT_TRUE(path_is_inside("/assets/fox/a.bin", "/assets/fox"));
  EXPECT_TRUE(path_is_inside("/assets/fox/sub/../a.bin", "/assets/fox/"));
  EXPECT_TRUE(path_is_inside("/assets/fox", "/assets/fox"));
  EXPECT_TRUE(path_is_inside("/etc/passwd", "/"));
  EXPECT_TRUE(path_is_inside("a/b", ""));
  EXPECT_TRUE(path_is_inside("a/../b", "."));
  EXPECT_TRUE(path_is_inside("../x/y", "../x"));
}

TEST(PathIsInside, RefusesEscapesSiblingsAndMixedKinds) {
  EXPECT_FALSE(path_is_inside("/assets/fox/../../etc/passwd", "/assets/fox"));
  EXPECT_FALSE(path_is_inside("/assets/foxes/a.bin", "/assets/fox"));  // a sibling sharing a prefix
  EXPECT_FALSE(path_is_inside("/assets", "/assets/fox"));
  EXPECT_FALSE(path_is_inside("../a.bin", ""));
  EXPECT_FALSE(path_is_inside("a/../../b", "."));
  EXPECT_FALSE(path_is_inside("../../y", ".."));
  EXPECT_FALSE(path_is_inside("/etc/passwd", ""));  // absolute path, relative root
  EXPECT_FALSE(path_is_inside("etc/passwd", "/"));  // relative path, absolute root
}

TEST(ImageMime, SniffsTheLeadingBytes) {
  const std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  const std::vector<std::uint8_t> jpeg = {0xFF, 0xD8, 0xFF, 0xE0};
  const std::vector<std::uint8_t> webp = {'R', 'I', 'F', 'F', 0, 0, 0, 0, 'W', 'E', 'B', 'P'};
  const std::vector<std::uint8_t> ktx2 = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB};
  EXPECT_EQ(image_mime(png, ""), "image/png");
  EXPECT_EQ(image_mime(jpeg, ""), "image/jpeg");
  EXPECT_EQ(image_mime(webp, ""), "image/webp");
  EXPECT_EQ(image_mime(ktx2, ""), "image/ktx2");
  // The bytes win over a misleading extension.
  EXPECT_EQ(image_mime(jpeg, "texture.png"), "image/jpeg");
  EXPECT_EQ(image_mime(png, "texture.jpg"), "image/png");
}

TEST(ImageMime, FallsBackToTheExtensionIgnoringCase) {
  const std::vector<std::uint8_t> unknown = {1, 2, 3, 4};
  EXPECT_EQ(image_mime(unknown, "a.png"), "image/png");
  EXPECT_EQ(image_mime(unknown, "a.PNG"), "image/png");
  EXPECT_EQ(image_mime(unknown, "dir/a.jpg"), "image/jpeg");
  EXPECT_EQ(image_mime(unknown, "a.JPEG"), "image/jpeg");
  EXPECT_EQ(image_mime(unknown, "a.webp"), "image/webp");
  EXPECT_EQ(image_mime(unknown, "a.ktx2"), "image/ktx2");
  EXPECT_EQ(image_mime({}, "a.png"), "image/png");
}

TEST(ImageMime, IsOctetStreamWhenNothingMatches) {
  const std::vector<std::uint8_t> riff_not_webp = {'R', 'I', 'F', 'F', 0, 0, 0, 0, 'W', 'A', 'V', 'E'};
  EXPECT_EQ(image_mime(riff_not_webp, "sound.wav"), "application/octet-stream");
  EXPECT_EQ(image_mime({}, ""), "application/octet-stream");
  EXPECT_EQ(image_mime(std::vector<std::uint8_t>{0x89, 'P'}, "png"), "application/octet-stream");
}

}  // namespace
}  // namespace anim
