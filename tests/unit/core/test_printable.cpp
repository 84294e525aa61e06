// printable(): non-printable bytes escaped, valid UTF-8 and plain text unchanged.
#include <catch2/catch.hpp>

#include <string>

#include "edwards/core/Printable.hpp"

using edwards::printable;

TEST_CASE("printable escapes control bytes, DEL, C1 controls and invalid UTF-8; keeps text and UTF-8") {
    CHECK(printable("plain text 1.5e-3, [x]") == "plain text 1.5e-3, [x]");
    CHECK(printable("a\nb\tc") == "a\nb\tc");
    CHECK(printable("\x1b[31mred") == "\\x1b[31mred");  // a terminal escape cannot act
    CHECK(printable(std::string("nul\0x", 5)) == "nul\\x00x");
    CHECK(printable("\x7f") == "\\x7f");
    CHECK(printable("caf\xc3\xa9 \xce\xbc m \xe2\x86\x92 \xf0\x9f\x99\x82") == "caf\xc3\xa9 \xce\xbc m \xe2\x86\x92 \xf0\x9f\x99\x82");
    CHECK(printable("\xc2\x85") == "\\xc2\\x85");          // U+0085, a C1 control
    CHECK(printable("\xff\xfe") == "\\xff\\xfe");          // never valid in UTF-8
    CHECK(printable("\xc3") == "\\xc3");                   // a sequence cut short
    CHECK(printable("\xe0\x80\x80") == "\\xe0\\x80\\x80");  // overlong
    CHECK(printable("\xed\xa0\x80") == "\\xed\\xa0\\x80");  // a UTF-16 surrogate
}
