#pragma once
// A 5x7 bitmap font for captions and colour-bar labels: digits, upper-case letters (lower
// case is drawn as upper case) and a few signs. Each glyph is 7 rows of 5 bits, MSB left.
#include <cstdint>

namespace bonnet {

/// The 7 row bitmasks of a character; unknown characters are blank.
const uint8_t* glyph_rows(char c);

}  // namespace bonnet
