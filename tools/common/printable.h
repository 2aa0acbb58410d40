// Error and warning lines as printable UTF-8: the bytes of untrusted names and parser messages escaped.
#pragma once

#include <string>
#include <string_view>

namespace anim::tools {

// `text` with every byte that is not part of printable UTF-8 written as \xNN: ASCII control
// characters (newline and tab included, so one message stays one line), DEL, bytes of invalid or
// overlong UTF-8 sequences and surrogates, C1 controls (U+0080..U+009F) and the bidirectional
// overrides and isolates (U+202A..U+202E, U+2066..U+2069) that would make a terminal show the line
// in another order than it is. Everything else passes unchanged, so valid text reads as it is.
std::string printable(std::string_view text);

}  // namespace anim::tools
