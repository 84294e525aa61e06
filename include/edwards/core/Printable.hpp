// Text from outside (file contents quoted in an error message) made safe to print on a terminal.
#pragma once
#include <string>
#include <string_view>

namespace edwards {

/// `text` with every byte that is not printable written as \xNN: control characters (but newline
/// and tab), DEL, C1 controls and bytes that are not valid UTF-8. Valid UTF-8 text is unchanged, so
/// a message stays readable while a terminal escape sequence from a binary file cannot act.
std::string printable(std::string_view text);

}  // namespace edwards
